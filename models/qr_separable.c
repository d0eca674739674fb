/* qr_separable.c - the QR-separable model of the dissertation (THEORY.md section 6):
 * tri-axial stretch and shears enter separately,
 *   W = 2 mu/alpha^2 sum_i (l_i^alpha - 1) + mu_s/(2 beta) sum_c (exp(beta g_c^2) - 1)
 *       + U(J),   c in {12, 13, 23} of the material's case,
 * beta = 0 being the limit mu_s/2 g_c^2. The Hessian in v is diagonal; coded by hand.
 * Near l = 1, l^alpha - 1 = expm1(alpha ln l) keeps relative accuracy. */
#ifndef QRH_TEMPLATE_PASS
#include "model_impl.h"
#define QRH_TEMPLATE_PASS
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_separable.c"
#define QRH_CX
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_separable.c"
#undef QRH_CX
#undef QRH_TEMPLATE_PASS

/* Example values: the human-cortex fit of `make demo` (Budday et al. 2017 data, rounded). */
static const qrh_param_info qrsep_params[] = {
    {"mu", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 1.55, "stretch modulus (Ogden-type, 2mu/alpha^2 form)"},
    {"alpha", "-", -QRH_INF, QRH_INF, QRH_PARAM_NONZERO, -17.5, "stretch exponent"},
    {"mu_s", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 1.11, "shear modulus of the simple shears"},
    {"beta", "-", 0, QRH_INF, 0, 22.2, "exponential shear stiffening (0: quadratic)"},
    {"kappa", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 50.0, "bulk modulus"},
};

const qrh_model_type qrh_model_qr_separable = {
    .name = "qr-separable",
    .id = 30,
    .kind = QRH_KIND_QR,
    .summary = "QR-separable: Ogden-type tri-axial stretch + exponential shears + U(J)",
    .energy_text = "W = 2mu/alpha^2 sum_i (l_i^alpha - 1) + mu_s/(2beta) sum_c (exp(beta g_c^2) - 1) + U(J)",
    .nparam = 5,
    .param = qrsep_params,
    .uses_vol = 1,
    .energy = qrsep_energy,
    .energy_cx = QRH_CX_FN(qrsep_energy_cx),
    .separable = qrsep_separable,
    .separable_cx = QRH_CX_FN(qrsep_separable_cx),
};
#else

static int QFN(qrsep_energy)(const QMAT *m, const QS v[7], QS *W, QS g[7], QS H[49]) {
  const QS mu = m->p[0], alpha = m->p[1], mus = m->p[2], beta = m->p[3], kappa = m->p[4];
  const QS cs = 2.0 * mu / (alpha * alpha);
  QS w = 0, dU, d2U;
  QFN(qrhi_vol)(m->vol, kappa, v[0], &w, &dU, &d2U);
  if (g) g[0] = dU;
  if (H) {
    for (int k = 0; k < 49; k++) H[k] = 0;
    H[0] = d2U;
  }
  for (int i = 1; i <= 3; i++) {
    const QS x = alpha * QLOG(v[i]);
    const QS em1 = QEXPM1_FAST(x); /* l^alpha - 1 (one log, one exponential) */
    const QS la = 1.0 + em1;                      /* l^alpha */
    w += cs * em1;
    if (g) g[i] = cs * alpha * la / v[i];
    if (H) H[8 * i] = cs * alpha * (alpha - 1.0) * la / (v[i] * v[i]);
  }
  for (int c = 4; c <= 6; c++) {
    QS x = v[c] * v[c];
    const QS bx = beta * x;
    const QS em1 = QEXPM1_FAST(bx); /* exp(beta g^2) - 1, shared by W, g and H */
    const QS e = 1.0 + em1;
    if (QRE(beta) > 0) {
      w += 0.5 * mus / beta * em1;
    } else { /* beta = 0 (a complex step may carry beta's imaginary part): series of
              * (exp(bx) - 1)/b = x (1 + bx/2 + (bx)^2/6), exact at b = 0 */
      w += 0.5 * mus * x * (1.0 + bx / 2.0 + bx * bx / 6.0);
    }
    if (g) g[c] = mus * v[c] * e;
    if (H) H[8 * c] = mus * (1.0 + 2.0 * beta * x) * e;
  }
  *W = w;
  return QRH_OK;
}

/* The same energy in the fused separable form (qrh_sep_terms, include/qrh_model.h):
 * f(e) = cs (e^{alpha e} - 1), f' - cs alpha = cs alpha (e^{alpha e} - 1),
 * f'' = cs alpha^2 e^{alpha e}; h(g) = mu_s/(2 beta) (e^{beta g^2} - 1),
 * h' = mu_s g e^{beta g^2}, h'' = mu_s (1 + 2 beta g^2) e^{beta g^2}. */
static int QFN(qrsep_separable)(const QMAT *m, QS J, const QS e[3], const QS g[3], int tangent,
                                QSEPT *t) {
  const QS mu = m->p[0], alpha = m->p[1], mus = m->p[2], beta = m->p[3], kappa = m->p[4];
  const QS cs = 2.0 * mu / (alpha * alpha);
  QS w = 0;
  QFN(qrhi_vol)(m->vol, kappa, J, &w, &t->dU, &t->d2U);
  /* the six exponentials at once: e^{alpha e_i}, e^{beta g_c^2} */
  const QS x[6] = {alpha * e[0], alpha * e[1], alpha * e[2],
                   beta * g[0] * g[0], beta * g[1] * g[1], beta * g[2] * g[2]};
  QS ex[6], em1[6];
  QVEXP(6, x, ex, em1);
  for (int i = 0; i < 3; i++) {
    w += cs * em1[i];
    t->df[i] = cs * alpha * em1[i];
    if (tangent) t->d2f[i] = cs * alpha * alpha * ex[i];
  }
  for (int c = 0; c < 3; c++) {
    const QS bx = x[3 + c], xx = g[c] * g[c];
    if (QRE(beta) > 0)
      w += 0.5 * mus / beta * em1[3 + c];
    else /* beta = 0: the exact series, as in qrsep_energy */
      w += 0.5 * mus * xx * (1.0 + bx / 2.0 + bx * bx / 6.0);
    t->dh[c] = mus * g[c] * ex[3 + c];
    if (tangent) t->d2h[c] = mus * (1.0 + 2.0 * bx) * ex[3 + c];
  }
  t->W = w;
  return QRH_OK;
}

#endif
