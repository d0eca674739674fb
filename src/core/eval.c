/* eval.c - the per-point entry points (THEORY.md sections 4-5). The arithmetic lives in
 * eval_t.h, compiled here for double and for double _Complex (complex-step tests). */
#include <float.h>
#include <math.h>
#include <string.h>

#include "qrh_internal.h"

#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "eval_t.h"
#define QRH_CX
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "eval_t.h"
#undef QRH_CX
#include "qrh_scalar.h"

int qrhi_eval(const qrh_material *m, const double F[9], unsigned want, qrh_point *out,
              qrh_error *err) {
  return eval_point(m, m->p, F, want, out, err);
}

int qrhi_model_has_cx(const qrh_model_type *t) {
  switch (t->route) {
  case QRH_ROUTE_QR_ENERGY: return t->fn.qr_energy.cx != NULL;
  case QRH_ROUTE_QR_SEPARABLE: return t->fn.separable.cx != NULL;
  case QRH_ROUTE_QR_DIRECT: return t->fn.qr_direct.cx != NULL;
  case QRH_ROUTE_INVARIANTS: return t->fn.invariants.cx != NULL;
  case QRH_ROUTE_PRINCIPAL: return t->fn.principal.cx != NULL;
  case QRH_ROUTE_RESPONSE: return t->fn.response.cx != NULL;
  default: return 0;
  }
}

int qrhi_eval_cx(const qrh_material *m, const qrh_cx *p, const qrh_cx F[9], unsigned want,
                 qrhi_point_cx *out, qrh_error *err) {
  if (!m || !m->type || !out) {
    if (out) memset(out, 0, sizeof *out);
    return qrhi_error_set(err, QRH_ERR_ARG, "material not set up (call qrh_material_init)");
  }
  if (!qrhi_model_has_cx(m->type)) {
    memset(out, 0, sizeof *out);
    return qrhi_error_set(err, QRH_ERR_UNSUPPORTED,
                          "model %s has no complex-step instance (complex-step derivatives "
                          "and exact fit Jacobians are unavailable)",
                          m->type->name);
  }
  qrh_cx pc[QRH_MAX_PARAMS];
  if (!p) {
    for (int k = 0; k < m->nparam; k++) pc[k] = m->p[k];
    p = pc;
  }
  return eval_point_cx(m, p, F, want, out, err);
}

static int check_material(const qrh_material *m, qrh_error *err) {
  if (!m || !m->type)
    return qrhi_error_set(err, QRH_ERR_ARG, "material not set up (call qrh_material_init)");
  return QRH_OK;
}

int qrh_eval(const qrh_material *m, const double F[9], unsigned want, qrh_point *out,
             qrh_error *err) {
  if (!out) return qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval: NULL output");
  int st = check_material(m, err);
  if (st == QRH_OK && !F) st = qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval: NULL F");
  if (st != QRH_OK) {
    memset(out, 0, sizeof *out);
    return st;
  }
  return eval_point(m, m->p, F, want, out, err);
}

typedef int (*qframe_fn)(const qrh_material *m, const double *p, const double r[6], double *W,
                         double v[7], double tau[6], double ctau[36]);

/* The model in the Q frame (qrhi_eval_qframe, or the generic route) with the error
 * message of an energy that is undefined at this R. */
static int model_qframe_by(qframe_fn fn, const qrh_material *m, const double r[6], double *W,
                           double v[7], double tau[6], double ctau[36], qrh_error *err) {
  if (fn(m, m->p, r, W, v, tau, ctau) == QRH_OK) return QRH_OK;
  return qrhi_error_set(err, QRH_ERR_DOMAIN, "model %s: energy undefined at J = %.6g",
                        m->type->name, r[0] * r[1] * r[2]);
}

static int model_qframe(const qrh_material *m, const double r[6], double *W, double v[7],
                        double tau[6], double ctau[36], qrh_error *err) {
  return model_qframe_by(qrhi_eval_qframe, m, r, W, v, tau, ctau, err);
}

/* Common tail of the lean entries: the overflow guard (z = sum of x * 0 over the outputs:
 * NaN exactly when one of them is not finite), W, and zeroed outputs (a[6], b[36], either
 * may be NULL) on any error. */
static int lean_finish(const qrh_material *m, int st, double z, double w, const double r[6],
                       double *W, double *a, double *b, qrh_error *err) {
  if (st == QRH_OK) {
    if (isfinite(z)) {
      if (W) *W = w;
      return QRH_OK;
    }
    st = qrhi_error_set(err, QRH_ERR_DOMAIN,
                       "model %s: non-finite stress or tangent (overflow) at J = %.6g",
                       m->type->name, r[0] * r[1] * r[2]);
  }
  if (W) *W = 0;
  if (a) memset(a, 0, 6 * sizeof *a);
  if (b) memset(b, 0, 36 * sizeof *b);
  return st;
}

static int lean_cauchy(qframe_fn fn, const qrh_material *m, const double F[9], double *W,
                       double sigma[6], double ddsdde[36], qrh_error *err) {
  int st = check_material(m, err);
  if (st == QRH_OK && (!F || !sigma))
    st = qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval_cauchy: NULL F or sigma");
  double Q[9], Qg[9], r[6], w = 0, th[6], ch[36], z = 0;
  if (st == QRH_OK) st = eval_frame(m, F, Q, Qg, r, err);
  /* 1/J now: the division overlaps the model evaluation instead of following it */
  const double iJ = st == QRH_OK ? 1.0 / (r[0] * r[1] * r[2]) : 0.0;
  if (st == QRH_OK) st = model_qframe_by(fn, m, r, &w, NULL, th, ddsdde ? ch : NULL, err);
  if (st == QRH_OK) {
    /* sigma = Qg tau^ Qg^T / J; DDSDDE = M(Qg) ctau M(Qg)^T / J (the pipeline's last step) */
    double t[6];
    sym_rotate(Qg, th, t);
    z = w * 0.0;
    for (int k = 0; k < 6; k++) sigma[k] = t[k] * iJ, z += sigma[k] * 0.0;
    if (ddsdde) {
      double MQ[36];
      qrhi_sym_push(Qg, MQ);
      qrhi_tangent_rotate_sym(MQ, ch, iJ, ddsdde);
      for (int k = 0; k < 36; k++) z += ddsdde[k] * 0.0;
    }
  }
  return lean_finish(m, st, z, w, r, W, sigma, ddsdde, err);
}

int qrh_eval_cauchy(const qrh_material *m, const double F[9], double *W, double sigma[6],
                    double ddsdde[36], qrh_error *err) {
  return lean_cauchy(qrhi_eval_qframe, m, F, W, sigma, ddsdde, err);
}

int qrhi_eval_cauchy_generic(const qrh_material *m, const double F[9], double *W,
                             double sigma[6], double ddsdde[36], qrh_error *err) {
  return lean_cauchy(qrhi_eval_qframe_generic, m, F, W, sigma, ddsdde, err);
}

int qrh_eval_cauchy_many(const qrh_material *m, int n, const double *F, double *W,
                         double *sigma, double *ddsdde, int *ifail, qrh_error *err) {
  if (ifail) *ifail = 0;
  if (n < 0 || (n > 0 && (!F || !sigma)))
    return qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval_cauchy_many: bad arguments (n = %d)", n);
  if (!ddsdde && n > 0) { /* stress only: the batched kernel (block.c) on the AoS arrays */
    int st = check_material(m, err);
    if (st != QRH_OK) return st;
    const double *Fp[9];
    double *sp[6];
    for (int c = 0; c < 9; c++) Fp[c] = F + c;
    for (int c = 0; c < 6; c++) sp[c] = sigma + c;
    qrh_error e;
    const int first = qrhi_stress_block(m, qrhi_lane_isa_best(), n, Fp, 9, sp, 6, W, NULL, &e);
    if (ifail) *ifail = first;
    if (first == n) return QRH_OK;
    if (err) *err = e;
    return e.code;
  }
  for (int k = 0; k < n; k++) {
    int st = qrh_eval_cauchy(m, F + 9 * k, W ? W + k : NULL, sigma + 6 * k,
                             ddsdde ? ddsdde + 36 * k : NULL, err);
    if (st != QRH_OK) {
      if (ifail) *ifail = k;
      return st;
    }
  }
  if (ifail) *ifail = n;
  return QRH_OK;
}

int qrh_eval_pk2(const qrh_material *m, const double c[6], double *W, double S[6],
                 double dSdE[36], qrh_error *err) {
  int st = check_material(m, err);
  if (st == QRH_OK && (!c || !S))
    st = qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval_pk2: NULL C or S");
  double cm[6], r[6], w = 0, th[6], ch[36], z = 0;
  if (st == QRH_OK) {
    if (m->has_axes) { /* Cm = A^T C A */
      double At[9], MAt[36];
      qrhi_mat3_transpose(m->axes, At);
      qrhi_sym_push(At, MAt);
      qrhi_sym6_mul(MAt, c, cm);
    } else {
      memcpy(cm, c, sizeof cm);
    }
    st = qrhi_cholesky(cm, r, err);
  }
  if (st == QRH_OK) st = model_qframe(m, r, &w, NULL, th, dSdE ? ch : NULL, err);
  if (st == QRH_OK) {
    /* S = A (R^-1 tau^ R^-T) A^T; dS/dE = M(A R^-1) (ctau - stress terms) M(A R^-1)^T,
     * the pull-back of the Truesdell tangent (the pipeline's last step), symmetric */
    double Ri[9], P[9];
    qrhi_upper_inverse(r, Ri);
    if (m->has_axes)
      qrhi_mat3_mul(m->axes, Ri, P);
    else
      memcpy(P, Ri, sizeof P);
    sym_rotate(P, th, S);
    z = w * 0.0;
    for (int k = 0; k < 6; k++) z += S[k] * 0.0;
    if (dSdE) {
      double cs[36], MP[36];
      qrhi_jaumann_to_spatial(th, ch, cs);
      qrhi_sym_push(P, MP);
      qrhi_tangent_rotate_sym(MP, cs, 1.0, dSdE);
      for (int k = 0; k < 36; k++) z += dSdE[k] * 0.0;
    }
  }
  return lean_finish(m, st, z, w, r, W, S, dSdE, err);
}

int qrhi_eval_C(const qrh_material *m, const double c[6], unsigned want, qrh_point *out,
               qrh_error *err) {
  if (!out) return qrhi_error_set(err, QRH_ERR_ARG, "qrhi_eval_C: NULL output");
  memset(out, 0, sizeof *out);
  int st = check_material(m, err);
  if (st != QRH_OK) return st;
  if (!c) return qrhi_error_set(err, QRH_ERR_ARG, "qrhi_eval_C: NULL C");
  double cm[6], MA[36], MAt[36], At[9];
  if (m->has_axes) { /* Cm = A^T C A */
    qrhi_mat3_transpose(m->axes, At);
    qrhi_sym_push(At, MAt);
    qrhi_sym6_mul(MAt, c, cm);
    qrhi_sym_push(m->axes, MA);
  } else {
    memcpy(cm, c, sizeof cm);
  }
  double r[6];
  st = qrhi_cholesky(cm, r, err);
  if (st != QRH_OK) return st;
  const int tang = (want & QRH_WANT_ALL) != 0;
  double W, v[7], th[6], ch[36];
  st = model_qframe(m, r, &W, v, th, tang ? ch : NULL, err);
  if (st != QRH_OK) return st;
  out->J = v[0];
  for (int k = 0; k < 3; k++) out->lambda[k] = v[1 + k], out->gamma[k] = v[4 + k];
  out->energy = W;
  out->Q[0] = out->Q[4] = out->Q[8] = 1.0;
  memcpy(out->R, r, sizeof r);
  double Ri[9], MRi[36], sm[6];
  qrhi_upper_inverse(r, Ri);
  qrhi_sym_push(Ri, MRi);
  qrhi_sym6_mul(MRi, th, sm);
  if (m->has_axes) {
    qrhi_sym6_mul(MA, sm, out->pk2);
    qrhi_sym6_mul(MA, th, out->tau);
  } else {
    memcpy(out->pk2, sm, sizeof sm);
    memcpy(out->tau, th, sizeof th);
  }
  for (int k = 0; k < 6; k++) out->cauchy[k] = out->tau[k] / v[0];
  if (want & QRH_WANT_MATERIAL) {
    double cs[36], Lm[36];
    qrhi_jaumann_to_spatial(th, ch, cs);
    qrhi_tangent_rotate(MRi, cs, Lm);
    if (m->has_axes)
      qrhi_tangent_rotate(MA, Lm, out->material);
    else
      memcpy(out->material, Lm, sizeof Lm);
  }
  int ok = isfinite(W) && qrhi_all_finite(out->pk2, 6) &&
           (!(want & QRH_WANT_MATERIAL) || qrhi_all_finite(out->material, 36));
  if (!ok) {
    memset(out, 0, sizeof *out);
    return qrhi_error_set(err, QRH_ERR_DOMAIN,
                         "model %s: non-finite stress or tangent (overflow) at J = %.6g",
                         m->type->name, v[0]);
  }
  return QRH_OK;
}

int qrh_eval_many(const qrh_material *m, int n, const double *F, unsigned want,
                  qrh_point *out, int *ifail, qrh_error *err) {
  if (ifail) *ifail = 0;
  if (n < 0 || (n > 0 && (!F || !out)))
    return qrhi_error_set(err, QRH_ERR_ARG, "qrh_eval_many: bad arguments (n = %d)", n);
  for (int k = 0; k < n; k++) {
    int st = qrh_eval(m, F + 9 * k, want, out + k, err);
    if (st != QRH_OK) {
      if (ifail) *ifail = k;
      return st;
    }
  }
  if (ifail) *ifail = n;
  return QRH_OK;
}
