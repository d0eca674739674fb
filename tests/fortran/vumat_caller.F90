! vumat_caller.F90 - calls the qrhyper VUMAT exactly as Abaqus/Explicit does (implicit
! interface, every argument by reference, cmname CHARACTER*80 with its hidden length,
! arrays (nblock, ncomp), symmetric tensors (11, 22, 33, 12, 23, 31), defgrad (11, 22, 33,
! 12, 23, 31, 21, 32, 13) or (11, 22, 33, 12, 21) for nshr = 1) and compares with the C API
! (ref.c: qrh_eval_cauchy, closed-form moduli). For random F this program forms the polar
! decomposition F = R U itself (LAPACK dsyev on C = F^T F) and checks
!   stressNew = R^T sigma(F) R            (tol_sigma = 1e-12 relative to max |sigma|),
!   enerInternNew = W(F) / rho0           (tol_energy = 1e-12; density = rho0 / det F_mid),
! in blocks of 1, 7 and 136 points, 3-D and plane strain, three models (qr-separable and
! qr-neo-hookean through the lane kernel, ogden-1 through the scalar path); the packaging
! call (stepTime = totalTime = 0: stressOld + D : strainInc); failing points (NaN, det U < 0)
! beside good ones (stressOld kept, last state variable 0, the good points unchanged).
program vumat_caller
  use, intrinsic :: ieee_arithmetic
  use iso_c_binding
  implicit none
  interface
    integer(c_int) function ref_cauchy(model, params, np, f, sigma, w, d) bind(C, name='ref_cauchy')
      import :: c_int, c_double
      integer(c_int), value :: model, np
      real(c_double) :: params(*), f(3, 3), sigma(6), w, d(36)
    end function
  end interface
  external vumat
  double precision, parameter :: tol_sigma = 1d-12, tol_energy = 1d-12, rho0 = 1.1d-3
  integer :: npass = 0, nfail = 0, im, ib, ip
  integer, parameter :: nbs(3) = (/ 1, 7, 136 /)
  double precision :: worst_s = 0d0, worst_e = 0d0, worst_p = 0d0
  double precision :: p2(2), p5(5), p3(3)
  integer :: seed(64)

  seed = 20261215
  call random_seed(put=seed(1:size_seed()))
  p2 = (/ 1.0d0, 50.0d0 /)                         ! qr-neo-hookean (id 20): mu, kappa
  p5 = (/ 1.5d0, -18.0d0, 1.0d0, 5.0d0, 50.0d0 /)  ! qr-separable (id 30)
  p3 = (/ 1.5d0, -18.0d0, 50.0d0 /)                ! ogden-1 (id 4): mu, alpha, kappa
  do im = 1, 3
    do ib = 1, 3
      do ip = 0, 1
        select case (im)
        case (1)
          call one_block(30, p5, nbs(ib), merge(1, 3, ip == 1), 'TISSUE_SEP')
        case (2)
          call one_block(20, p2, nbs(ib), merge(1, 3, ip == 1), 'TISSUE_NH')
        case default
          call one_block(4, p3, nbs(ib), merge(1, 3, ip == 1), 'TISSUE_OG')
        end select
      end do
    end do
  end do
  call packaging(30, p5)
  call packaging(20, p2)
  call failures(30, p5)
  write (*, '(a, es10.3)') 'MEASURED fortran_vumat_sigma_vs_c_api ', worst_s
  write (*, '(a, es10.3)') 'MEASURED fortran_vumat_energy_vs_c_api ', worst_e
  write (*, '(a, es10.3)') 'MEASURED fortran_vumat_packaging_vs_moduli ', worst_p
  write (*, '(i0, a, i0, a)') npass, ' passed, ', nfail, ' failed'
  if (nfail > 0) error stop 1

contains

  integer function size_seed()
    call random_seed(size=size_seed)
    size_seed = min(size_seed, 64)
  end function

  ! a random F: an in-plane rotation (plane) or a random rotation, times I + A
  subroutine random_f(plane, f)
    logical, intent(in) :: plane
    double precision, intent(out) :: f(3, 3)
    double precision :: q(4), a(3, 3), r(3, 3), n, th
    integer :: i
    call random_number(a)
    a = 0.5d0 * (a - 0.5d0)
    do i = 1, 3
      a(i, i) = a(i, i) + 1d0
    end do
    if (plane) then
      a(1, 3) = 0; a(2, 3) = 0; a(3, 1) = 0; a(3, 2) = 0
      call random_number(th)
      th = 6d0 * (th - 0.5d0)
      r = 0
      r(1, 1) = cos(th); r(1, 2) = -sin(th); r(2, 1) = sin(th); r(2, 2) = cos(th); r(3, 3) = 1
    else
      call random_number(q)
      q = q - 0.5d0
      n = sqrt(sum(q * q))
      q = q / n
      r(1, 1) = 1 - 2 * (q(3)**2 + q(4)**2); r(1, 2) = 2 * (q(2) * q(3) - q(1) * q(4))
      r(1, 3) = 2 * (q(2) * q(4) + q(1) * q(3)); r(2, 1) = 2 * (q(2) * q(3) + q(1) * q(4))
      r(2, 2) = 1 - 2 * (q(2)**2 + q(4)**2); r(2, 3) = 2 * (q(3) * q(4) - q(1) * q(2))
      r(3, 1) = 2 * (q(2) * q(4) - q(1) * q(3)); r(3, 2) = 2 * (q(3) * q(4) + q(1) * q(2))
      r(3, 3) = 1 - 2 * (q(2)**2 + q(3)**2)
    end if
    f = matmul(r, a)
  end subroutine

  ! F = R U by the eigen-decomposition of C = F^T F
  subroutine polar(f, u, r)
    double precision, intent(in) :: f(3, 3)
    double precision, intent(out) :: u(3, 3), r(3, 3)
    double precision :: c(3, 3), w(3), work(64), ui(3, 3)
    integer :: info, i, j
    c = matmul(transpose(f), f)
    call dsyev('V', 'U', 3, c, 3, w, work, 64, info)
    if (info /= 0) error stop 2
    do i = 1, 3
      do j = 1, 3
        u(i, j) = sum(c(i, :) * c(j, :) * sqrt(w))
        ui(i, j) = sum(c(i, :) * c(j, :) / sqrt(w))
      end do
    end do
    r = matmul(f, ui)
  end subroutine

  subroutine pack_sym(a, nshr, v)   ! 3x3 symmetric -> (11, 22, 33, 12, 23, 31)
    double precision, intent(in) :: a(3, 3)
    integer, intent(in) :: nshr
    double precision, intent(out) :: v(:)
    v(1) = a(1, 1); v(2) = a(2, 2); v(3) = a(3, 3); v(4) = a(1, 2)
    if (nshr == 3) then
      v(5) = a(2, 3); v(6) = a(3, 1)
    end if
  end subroutine

  subroutine pack_f(f, nshr, v)     ! F -> (11, 22, 33, 12, 23, 31, 21, 32, 13) or (.., 12, 21)
    double precision, intent(in) :: f(3, 3)
    integer, intent(in) :: nshr
    double precision, intent(out) :: v(:)
    v(1) = f(1, 1); v(2) = f(2, 2); v(3) = f(3, 3); v(4) = f(1, 2)
    if (nshr == 3) then
      v(5) = f(2, 3); v(6) = f(3, 1); v(7) = f(2, 1); v(8) = f(3, 2); v(9) = f(1, 3)
    else
      v(5) = f(2, 1)
    end if
  end subroutine

  ! canonical sigma (11 22 33 12 13 23) as a 3x3 matrix
  subroutine unpack_canonical(s, a)
    double precision, intent(in) :: s(6)
    double precision, intent(out) :: a(3, 3)
    a(1, 1) = s(1); a(2, 2) = s(2); a(3, 3) = s(3)
    a(1, 2) = s(4); a(2, 1) = s(4); a(1, 3) = s(5); a(3, 1) = s(5); a(2, 3) = s(6); a(3, 2) = s(6)
  end subroutine

  subroutine call_vumat(nb, nshr, nstatev, props, nprops, steptime, name, stretch, defgrad, &
                        density, straininc, stressold, stateold, stressnew, statenew, enew)
    integer, intent(in) :: nb, nshr, nstatev, nprops
    double precision, intent(in) :: props(*), steptime
    character(len=*), intent(in) :: name
    double precision, intent(in) :: stretch(nb, *), defgrad(nb, *), density(nb), straininc(nb, *)
    double precision, intent(in) :: stressold(nb, *), stateold(nb, *)
    double precision, intent(out) :: stressnew(nb, *), statenew(nb, *), enew(nb)
    character(len=80) :: cmname
    double precision :: coordmp(nb, 3), charlength(nb), relspininc(nb, 3), tempold(nb)
    double precision :: fieldold(nb, 1), enerinternold(nb), enerinelasold(nb), tempnew(nb)
    double precision :: fieldnew(nb, 1), enerinelasnew(nb), totaltime, dt
    integer :: ndir, nfieldv, lanneal
    cmname = name
    ndir = 3; nfieldv = 0; lanneal = 0
    coordmp = 0; charlength = 0.1d0; relspininc = 0; tempold = 0; tempnew = 0
    fieldold = 0; fieldnew = 0; enerinternold = 0; enerinelasold = 0
    totaltime = steptime; dt = 1d-5
    call vumat(nb, ndir, nshr, nstatev, nfieldv, nprops, lanneal, steptime, totaltime, dt, &
               cmname, coordmp, charlength, props, density, straininc, relspininc, tempold, &
               stretch, defgrad, fieldold, stressold, stateold, enerinternold, enerinelasold, &
               tempnew, stretch, defgrad, fieldnew, stressnew, statenew, enew, enerinelasnew)
  end subroutine

  subroutine one_block(model, params, nb, nshr, name)
    integer, intent(in) :: model, nb, nshr
    double precision, intent(in) :: params(:)
    character(len=*), intent(in) :: name
    double precision :: props(16), f(3, 3, nb), r(3, 3, nb), u(3, 3), fk(3, 3)
    double precision :: stretch(nb, 6), defgrad(nb, 9), density(nb), straininc(nb, 6)
    double precision :: stressold(nb, 6), stateold(nb, 2), stressnew(nb, 6), statenew(nb, 2)
    double precision :: enew(nb), sig(6), w, d(36), s3(3, 3), sh(6), m, e, detf
    integer :: k, c, nprops, st, nc
    logical :: bad
    nc = 3 + nshr
    nprops = 3 + size(params)
    props(1) = model; props(2) = 0; props(3) = 0
    props(4:3 + size(params)) = params
    do k = 1, nb
      call random_f(nshr == 1, f(:, :, k))
      call polar(f(:, :, k), u, r(:, :, k))
      call pack_sym(u, nshr, stretch(k, :))
      call pack_f(f(:, :, k), nshr, defgrad(k, :))
      fk = f(:, :, k)
      detf = fk(1, 1) * (fk(2, 2) * fk(3, 3) - fk(2, 3) * fk(3, 2)) - fk(1, 2) * (fk(2, 1) * fk(3, 3) - &
             fk(2, 3) * fk(3, 1)) + fk(1, 3) * (fk(2, 1) * fk(3, 2) - fk(2, 2) * fk(3, 1))
      density(k) = rho0 / detf   ! defgradOld = defgradNew: F_mid = F
    end do
    straininc = 0; stressold = 0.5d0; stateold = 3d0
    call call_vumat(nb, nshr, 2, props, nprops, 0.01d0, name, stretch, defgrad, density, &
                    straininc, stressold, stateold, stressnew, statenew, enew)
    bad = .false.
    do k = 1, nb
      st = ref_cauchy(model, params, size(params), f(:, :, k), sig, w, d)
      if (st /= 0) bad = .true.
      call unpack_canonical(sig, s3)
      s3 = matmul(transpose(r(:, :, k)), matmul(s3, r(:, :, k)))
      call pack_sym(s3, nshr, sh)
      m = maxval(abs(sh(1:nc)))
      do c = 1, nc
        e = abs(stressnew(k, c) - sh(c)) / m
        worst_s = max(worst_s, e)
        if (e > tol_sigma) bad = .true.
      end do
      e = abs(enew(k) - w / rho0) / max(abs(w / rho0), m / rho0)
      worst_e = max(worst_e, e)
      if (e > tol_energy .or. statenew(k, 2) /= 1d0 .or. statenew(k, 1) /= 3d0) bad = .true.
    end do
    if (bad) then
      nfail = nfail + 1
      write (*, '(a, a, i0, a, i0, a, i0)') 'FAIL  ', trim(name), model, ' nblock ', nb, ' nshr ', nshr
    else
      npass = npass + 1
      write (*, '(a, a, a, i0, a, i0, a, i0, a, es10.3)') 'ok    ', trim(name), ' model ', model, &
        ' nblock ', nb, ' nshr ', nshr, ' max sigma^ diff ', worst_s
    end if
  end subroutine

  ! packaging call: stressOld + D : strainInc (engineering shears 2 strainInc(k, 4..6))
  subroutine packaging(model, params)
    integer, intent(in) :: model
    double precision, intent(in) :: params(:)
    integer, parameter :: nb = 7
    double precision :: props(16), stretch(nb, 6), defgrad(nb, 9), density(nb), de(nb, 6)
    double precision :: so(nb, 6), sto(nb, 1), sn(nb, 6), stn(nb, 1), en(nb), sig(6), w, d(36)
    double precision :: eye(3, 3), ref, m, e
    integer :: k, a, b, nprops, st
    integer, parameter :: can(6) = (/ 1, 2, 3, 4, 6, 5 /)  ! VUMAT column -> canonical
    logical :: bad
    nprops = 3 + size(params)
    props(1) = model; props(2) = 0; props(3) = 0
    props(4:3 + size(params)) = params
    eye = 0; eye(1, 1) = 1; eye(2, 2) = 1; eye(3, 3) = 1
    do k = 1, nb
      call pack_sym(eye, 3, stretch(k, :))
      call pack_f(eye, 3, defgrad(k, :))
    end do
    call random_number(de)
    de = 1d-4 * (de - 0.5d0)
    call random_number(so)
    density = rho0; sto = 0
    call call_vumat(nb, 3, 1, props, nprops, 0d0, 'PACKAGING', stretch, defgrad, density, de, &
                    so, sto, sn, stn, en)
    st = ref_cauchy(model, params, size(params), eye, sig, w, d)
    bad = st /= 0
    do k = 1, nb
      m = 0; e = 0
      do a = 1, 6
        ref = so(k, a)
        do b = 1, 6
          ref = ref + d(6 * (can(a) - 1) + can(b)) * de(k, b) * merge(1d0, 2d0, b <= 3)
        end do
        m = max(m, abs(ref)); e = max(e, abs(sn(k, a) - ref))
      end do
      worst_p = max(worst_p, e / m)
      if (e / m > 1d-13 .or. en(k) /= 0d0 .or. stn(k, 1) /= 1d0) bad = .true.
    end do
    if (bad) then
      nfail = nfail + 1
      write (*, '(a, i0)') 'FAIL  packaging call, model ', model
    else
      npass = npass + 1
      write (*, '(a, i0, a, es10.3)') 'ok    packaging call, model ', model, ': stressOld + D : strainInc to ', worst_p
    end if
  end subroutine

  ! failing points in a block of 136: stressOld kept, deletion flag 0, the others unchanged
  subroutine failures(model, params)
    integer, intent(in) :: model
    double precision, intent(in) :: params(:)
    integer, parameter :: nb = 136
    double precision :: props(16), f(3, 3), u(3, 3), r(3, 3), stretch(nb, 6), defgrad(nb, 9)
    double precision :: density(nb), de(nb, 6), so(nb, 6), sto(nb, 2), sn(nb, 6), stn(nb, 2)
    double precision :: en(nb), sn2(nb, 6), stn2(nb, 2), en2(nb)
    integer :: k, nprops
    logical :: bad, isbad
    nprops = 3 + size(params)
    props(1) = model; props(2) = 0; props(3) = 0
    props(4:3 + size(params)) = params
    do k = 1, nb
      call random_f(.false., f)
      call polar(f, u, r)
      call pack_sym(u, 3, stretch(k, :))
      call pack_f(u, 3, defgrad(k, :))
    end do
    density = rho0; de = 0; so = -0.25d0; sto = 7d0
    call call_vumat(nb, 3, 2, props, nprops, 0.01d0, 'FAILURES_GOOD', stretch, defgrad, density, de, &
                    so, sto, sn, stn, en)
    stretch(5, 2) = ieee_value(1d0, ieee_quiet_nan)
    stretch(70, 3) = -1d0; stretch(70, 5) = 0; stretch(70, 6) = 0   ! det U < 0
    call call_vumat(nb, 3, 2, props, nprops, 0.01d0, 'FAILURES_BAD', stretch, defgrad, density, de, &
                    so, sto, sn2, stn2, en2)
    bad = .false.
    do k = 1, nb
      isbad = k == 5 .or. k == 70
      if (isbad) then
        if (any(sn2(k, :) /= so(k, :)) .or. stn2(k, 2) /= 0d0 .or. stn2(k, 1) /= 7d0) bad = .true.
      else
        if (any(sn2(k, :) /= sn(k, :)) .or. en2(k) /= en(k) .or. stn2(k, 2) /= 1d0) bad = .true.
      end if
    end do
    if (bad) then
      nfail = nfail + 1
      write (*, '(a)') 'FAIL  failing points beside good ones'
    else
      npass = npass + 1
      write (*, '(a)') 'ok    failing points (NaN, det U < 0): stressOld kept, flag 0; the other 134 unchanged'
    end if
  end subroutine
end program vumat_caller
