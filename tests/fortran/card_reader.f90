! card_reader.f90 - reads *USER MATERIAL data lines the way CalculiX 2.20 does
! (usermaterials.f: each comma-separated field, blanks removed, read as
! read(textpart(i)(1:20),'(f20.0)',iostat=istat)) and prints every value as the hex of its
! 64 bits, or ERROR for a field CalculiX would reject. Used by tests/fortran/card_check.c.
program card_reader
  use, intrinsic :: iso_fortran_env, only: int64, real64
  implicit none
  character(len=1320) :: line
  character(len=132) :: field
  integer :: ios, i, j, istat
  real(real64) :: value
  do
    read(*, '(a)', iostat=ios) line
    if (ios /= 0) exit
    field = ' '
    j = 0
    do i = 1, len_trim(line) + 1
      if (i > len_trim(line) .or. line(i:i) == ',') then
        if (j > 0) then
          read(field(1:20), '(f20.0)', iostat=istat) value
          if (istat /= 0) then
            write(*, '(a)') 'ERROR'
          else
            write(*, '(z16.16)') transfer(value, 0_int64)
          end if
        end if
        field = ' '
        j = 0
      else if (line(i:i) /= ' ') then
        j = j + 1
        if (j <= 132) field(j:j) = line(i:i)
      end if
    end do
  end do
end program card_reader
