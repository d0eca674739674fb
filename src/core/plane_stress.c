/* plane_stress.c - the plane-stress point (qrhyper.h: qrh_eval_plane_stress): F33 such
 * that sigma33 = 0 for a given in-plane deformation, with the statically condensed
 * tangent. Physics, not ABI: the UMAT's NTENS = 3 adapter calls it. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qrh_internal.h"

void qrhi_plane_stress_condense(const double t[36], double out[36]) {
  memcpy(out, t, 36 * sizeof(double));
  const double d = t[6 * 2 + 2];
  for (int a = 0; a < 6; a++)
    for (int b = 0; b < 6; b++) out[6 * a + b] = t[6 * a + b] - t[6 * a + 2] * t[6 * 2 + b] / d;
}

/* Newton on F33 for tau33 = 0. With the 33 direction decoupled (F13 = F23 = F31 = F32 = 0)
 * d tau33 / d F33 = J DDSDDE_3333 / F33. */
int qrh_eval_plane_stress(const qrh_material *m, const double F0[9], double *f33io, double *W,
                          double sigma[6], double ddsdde[36], qrh_error *err) {
  if (!m || !m->type || !F0 || !f33io || !sigma)
    return qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval_plane_stress: NULL argument");
  double F[9];
  memcpy(F, F0, sizeof F);
  F[2] = F[5] = F[6] = F[7] = 0.0;
  double f33 = *f33io;
  if (!(isfinite(f33) && f33 > 0)) {
    const double a = F[0] * F[4] - F[1] * F[3];
    f33 = isfinite(a) && a > 0 ? 1.0 / a : 1.0;
  }
  qrh_point pt;
  int converged = 0;
  for (int it = 0; it < 60; it++) {
    F[8] = f33;
    int st = qrh_eval(m, F, QRH_WANT_DDSDDE, &pt, err);
    if (st != QRH_OK) return st;
    if (converged) break;
    const double k33 = pt.J * pt.ddsdde[6 * 2 + 2] / f33;
    if (!(k33 > 0) || !isfinite(k33)) break;
    const double step = pt.tau[2] / k33;
    double next = f33 - step;
    if (!(next > 0)) next = 0.5 * f33;
    /* quadratic convergence: after a step below 1e-10 F33 the residual is at round-off;
     * one more evaluation at the updated F33 gives the returned state */
    converged = fabs(next - f33) <= 1e-10 * f33 || pt.tau[2] == 0.0;
    f33 = next;
  }
  if (!converged)
    return qrhi_error_set(err, QRH_ERR_NOCONV,
                          "plane stress: local Newton on F33 did not converge (F33 = %.6g, "
                          "sigma33 = %.3g)",
                          f33, pt.cauchy[2]);
  double t[36];
  qrhi_plane_stress_condense(pt.ddsdde, t);
  if (!qrhi_all_finite(t, 36))
    return qrhi_error_set(err, QRH_ERR_DOMAIN,
                          "plane stress: condensed tangent overflows (non-finite)");
  memcpy(sigma, pt.cauchy, sizeof pt.cauchy);
  if (ddsdde) memcpy(ddsdde, t, sizeof t);
  if (W) *W = pt.energy;
  *f33io = f33;
  return QRH_OK;
}
