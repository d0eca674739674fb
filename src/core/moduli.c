/* moduli.c - small-strain moduli of the registry models (include/qrh_moduli.h).
 *
 * Closed forms (THEORY.md section 6; second-order expansion of W at F = I with isochoric
 * log strains x_i and engineering shears g_c: every U(J) has U''(1) = kappa):
 *   neo-hookean, qr-neo-hookean        mu
 *   mooney-rivlin, qr-mooney-rivlin    2 (c10 + c01)
 *   yeoh                               2 c10
 *   ogden-N                            sum_p mu_p      (2mu/alpha^2 form: W ~ sum mu_p x:x)
 *   gent, demiray                      mu
 *   qr-separable family                mu_stretch = sum_p mu_p (Ogden type; sum_i l_i^a - 3
 *                                      = a^2/2 sum x_i^2 + O(x^3) since sum x_i = 0) or mu
 *                                      (log-quadratic); mu_shear[c] = mu_c (exponential)
 *                                      or 2 c1_c (polynomial), since g_c = 2 eps_c + O(eps^2)
 *                                      in every decomposition case.
 */
#include <math.h>
#include <string.h>

#include "qrh_internal.h"
#include "qrh_moduli.h"
#include "qrsep_family.h"

extern void dsyev_(const char *jobz, const char *uplo, const int *n, double *a, const int *lda,
                   double *w, double *work, const int *lwork, int *info, size_t ljobz,
                   size_t luplo);

static void set_iso(qrh_moduli *o, double mu, double kappa) {
  o->mu_stretch = mu;
  o->mu_shear[0] = o->mu_shear[1] = o->mu_shear[2] = mu;
  o->kappa = kappa;
}

/* 1 when a closed form is known for this model (fills o), 0 otherwise. */
static int closed_form(const qrh_model_type *t, const double *p, qrh_moduli *o) {
  const char *n = t->name;
  const int np = t->nparam;
  if (!strcmp(n, "neo-hookean") || !strcmp(n, "qr-neo-hookean")) {
    set_iso(o, p[0], p[1]);
  } else if (!strcmp(n, "mooney-rivlin") || !strcmp(n, "qr-mooney-rivlin")) {
    set_iso(o, 2.0 * (p[0] + p[1]), p[2]);
  } else if (!strcmp(n, "yeoh")) {
    set_iso(o, 2.0 * p[0], p[3]);
  } else if (!strcmp(n, "ogden-1") || !strcmp(n, "ogden-2") || !strcmp(n, "ogden-3")) {
    double mu = 0;
    for (int k = 0; k + 1 < np; k += 2) mu += p[k];
    set_iso(o, mu, p[np - 1]);
  } else if (!strcmp(n, "gent") || !strcmp(n, "demiray")) {
    set_iso(o, p[0], p[2]);
  } else if (!strcmp(n, "qr-separable")) {
    set_iso(o, p[0], p[4]);
    o->mu_shear[0] = o->mu_shear[1] = o->mu_shear[2] = p[2];
  } else if (!strncmp(n, "qr-separable-", 13) && t->config) {
    const qrhi_qrsep_config *c = (const qrhi_qrsep_config *)t->config;
    double mu = 0;
    if (c->nterm == 0)
      mu = p[0];
    else
      for (int k = 0; k < c->nterm; k++) mu += p[2 * k];
    set_iso(o, mu, p[np - 1]);
    const int s0 = qrhi_qrsep_shear0(c), ns = qrhi_qrsep_nshear(c);
    for (int k = 0; k < 3; k++) {
      const double *q = p + s0 + (c->per_comp ? k * ns : 0);
      o->mu_shear[k] = c->shear == QRHI_SHEAR_POLY ? 2.0 * q[0] : q[0];
    }
  } else {
    return 0;
  }
  return 1;
}

static void finish(qrh_moduli *o) {
  const double tol = 1e-12 * fabs(o->mu_stretch);
  o->isotropic = 1;
  for (int k = 0; k < 3; k++)
    if (fabs(o->mu_shear[k] - o->mu_stretch) > tol) o->isotropic = 0;
}

/* DDSDDE at F = I in the material frame (qrh_internal.h). */
int qrhi_identity_tangent(const qrh_material *m, double D[36], qrh_error *err) {
  if (!m || !m->type)
    return qrh_error_set(err, QRH_ERR_ARG, "material not set up (call qrh_material_init)");
  qrh_material mm = *m;
  mm.has_axes = 0;
  static const double I3[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  qrh_point pt;
  int st = qrh_eval(&mm, I3, QRH_WANT_DDSDDE, &pt, err);
  if (st != QRH_OK) return st;
  memcpy(D, pt.ddsdde, sizeof pt.ddsdde);
  return QRH_OK;
}

int qrh_moduli_from_tangent(const qrh_material *m, qrh_moduli *out, qrh_error *err) {
  if (!out) return qrh_error_set(err, QRH_ERR_ARG, "qrh_moduli_from_tangent: NULL output");
  memset(out, 0, sizeof *out);
  double D[36];
  int st = qrhi_identity_tangent(m, D, err);
  if (st != QRH_OK) return st;
  double s = 0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++) s += D[6 * a + b];
  out->kappa = s / 9.0;
  /* D_aa - D_ab = 2 mu (1 - 1/3 + 1/3) = 2 mu for a != b */
  out->mu_stretch = ((D[0] - D[1]) + (D[7] - D[8]) + (D[14] - D[12])) / 6.0;
  for (int k = 0; k < 3; k++) out->mu_shear[k] = D[7 * (3 + k)];
  out->closed_form = 0;
  finish(out);
  return QRH_OK;
}

int qrh_moduli_get(const qrh_material *m, qrh_moduli *out, qrh_error *err) {
  if (!out) return qrh_error_set(err, QRH_ERR_ARG, "qrh_moduli_get: NULL output");
  memset(out, 0, sizeof *out);
  if (!m || !m->type)
    return qrh_error_set(err, QRH_ERR_ARG, "material not set up (call qrh_material_init)");
  if (closed_form(m->type, m->p, out)) {
    out->closed_form = 1;
    finish(out);
    return QRH_OK;
  }
  return qrh_moduli_from_tangent(m, out, err);
}

void qrh_moduli_matrix(const qrh_moduli *mod, double D[36]) {
  for (int k = 0; k < 36; k++) D[k] = 0;
  for (int a = 0; a < 3; a++)
    for (int b = 0; b < 3; b++)
      D[6 * a + b] = mod->kappa + 2.0 * mod->mu_stretch * ((a == b ? 1.0 : 0.0) - 1.0 / 3.0);
  for (int k = 0; k < 3; k++) D[7 * (3 + k)] = mod->mu_shear[k];
}

int qrh_moduli_identity_eigen(const qrh_material *m, double eig[6], qrh_error *err) {
  if (!eig) return qrh_error_set(err, QRH_ERR_ARG, "qrh_moduli_identity_eigen: NULL output");
  double D[36], A[36];
  int st = qrhi_identity_tangent(m, D, err);
  if (st != QRH_OK) return st;
  for (int i = 0; i < 6; i++)
    for (int j = 0; j < 6; j++) A[6 * i + j] = 0.5 * (D[6 * i + j] + D[6 * j + i]);
  const int n = 6, lwork = 64;
  int info = 0;
  double work[64];
  dsyev_("N", "U", &n, A, &n, eig, work, &lwork, &info, 1, 1);
  if (info != 0) return qrh_error_set(err, QRH_ERR_LAPACK, "LAPACK dsyev failed (info %d)", info);
  return QRH_OK;
}
