C     Stand-in for the include file Abaqus/Explicit provides to VUMAT in
C     double precision (vaba_param_dp.inc: double precision implicit typing
C     and the block parameters), so the shim compiles here as it does under
C     `abaqus job=... user=qrhyper_vumat.f double=both`.
      IMPLICIT REAL*8(A-H,O-Z)
      PARAMETER (J_SYS_DIMENSION = 2, N_VEC_LENGTH = 136)
      PARAMETER (MAXBLK = N_VEC_LENGTH)
