/* svk_umat.c - a reference user material for timing only (run_decks.py, explicit timing):
 * St. Venant-Kirchhoff, S = lambda tr(E) 1 + 2 mu E with lambda = kappa - 2 mu/3, the
 * least work a total-Lagrangian material can do (PROPS(1) = mu, PROPS(2) = kappa; NTENS 6).
 * Loaded by CalculiX as @ABAQUS_SVKFLOOR from libSVKFLOOR.so, it measures what CalculiX's
 * user-material interface itself costs (umat_abaqus.f, the external-behaviour lookup by
 * name, resultsmech's extra per-point work for user materials) against the built-in
 * NEO HOOKE: the floor under any UMAT's whole-run ratio. Not part of libqrhyper. */
#include <stddef.h>

void umat_(double *STRESS, double *STATEV, double *DDSDDE, double *SSE, double *SPD,
           double *SCD, double *RPL, double *DDSDDT, double *DRPLDE, double *DRPLDT,
           const double *STRAN, const double *DSTRAN, const double *TIME, const double *DTIME,
           const double *TEMP, const double *DTEMP, const double *PREDEF, const double *DPRED,
           const char *CMNAME, const int *NDI, const int *NSHR, const int *NTENS,
           const int *NSTATV, const double *PROPS, const int *NPROPS, const double *COORDS,
           const double *DROT, double *PNEWDT, const double *CELENT, const double *DFGRD0,
           const double *DFGRD1, const int *NOEL, const int *NPT, const int *LAYER,
           const int *KSPT, const int *KSTEP, int *KINC, size_t CMNAME_len) {
  (void)STATEV, (void)SPD, (void)SCD, (void)RPL, (void)DDSDDT, (void)DRPLDE, (void)DRPLDT;
  (void)TIME, (void)DTIME, (void)TEMP, (void)DTEMP, (void)PREDEF, (void)DPRED, (void)CMNAME;
  (void)NDI, (void)NSHR, (void)NSTATV, (void)NPROPS, (void)COORDS, (void)DROT, (void)PNEWDT;
  (void)CELENT, (void)DFGRD0, (void)DFGRD1, (void)NOEL, (void)NPT, (void)LAYER, (void)KSPT;
  (void)KSTEP, (void)KINC, (void)CMNAME_len;
  const int n = *NTENS;
  const double mu = PROPS[0], lam = PROPS[1] - 2.0 * mu / 3.0;
  double E[6] = {0, 0, 0, 0, 0, 0};
  for (int k = 0; k < n && k < 6; k++) E[k] = STRAN[k] + DSTRAN[k]; /* engineering shears */
  const double tr = E[0] + E[1] + E[2];
  for (int k = 0; k < n && k < 6; k++) STRESS[k] = k < 3 ? lam * tr + 2.0 * mu * E[k] : mu * E[k];
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++)
      DDSDDE[a + n * b] = (a < 3 && b < 3 ? lam : 0.0) + (a == b ? (a < 3 ? 2.0 * mu : mu) : 0.0);
  *SSE = 0.5 * (lam * tr * tr) + mu * (E[0] * E[0] + E[1] * E[1] + E[2] * E[2]) +
         0.5 * mu * (E[3] * E[3] + E[4] * E[4] + E[5] * E[5]);
}
