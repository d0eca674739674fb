/* qr_separable_family.c - the QR-separable family with selectable parts (THEORY.md
 * section 6): tri-axial stretch and simple shears of the material's decomposition case
 * enter separately,
 *   W = U(J) + W_L(l1, l2, l3) + sum_{c = 12, 13, 23} W_G,c(g_c)
 *   W_L = sum_p 2mu_p/alpha_p^2 sum_i (l_i^alpha_p - 1)     (Ogden type, N = 1..3 terms)
 *       or mu sum_i (ln l_i)^2                             (log-quadratic)
 *   W_G,c = mu_c/(2 beta_c) (exp(beta_c g_c^2) - 1)        (exponential; beta_c = 0: mu_c/2 g^2)
 *       or c1 g_c^2 + c2 g_c^4 + c3 g_c^6                  (polynomial, k <= 3)
 *   with one constant set for all three shears or one set per shear (suffix _12, _13, _23),
 *   U(J) chosen by the material's vol option (quadratic, log, simo).
 * Each variant is a distinct registry name/id (so CLI and UMAT PROPS, which carry only the
 * id, can select it); the parameter layout is described in models/qrsep_family.h. The
 * basic variant qr-separable (id 30: one Ogden term, exponential shears) lives in
 * models/qr_separable.c and is identical to {nterm 1, exp, one set}.
 *
 * The Hessian in v is diagonal; coded by hand. l^alpha - 1 = expm1(alpha ln l) keeps
 * relative accuracy near l = 1. Small strain (F -> I): shear modulus from stretching
 * sum_p mu_p (Ogden type) or mu (log-quadratic); from simple shear c: mu_c (exponential)
 * or 2 c1_c (polynomial); bulk modulus kappa (src/moduli.c).
 * Admissibility: mu_p > 0, alpha_p != 0, mu > 0, mu_c > 0, beta_c >= 0, c1 > 0,
 * c2 >= 0, c3 >= 0 (sufficient for W_G convex in g), kappa > 0. */
#ifndef QRH_TEMPLATE_PASS
#include "model_impl.h"
#include "qrsep_family.h"
#define QRH_TEMPLATE_PASS
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_separable_family.c"
#define QRH_CX
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_separable_family.c"
#undef QRH_CX
#undef QRH_TEMPLATE_PASS

#define P_MU(n, ex) {n, "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, ex, "stretch modulus (Ogden type, 2mu/alpha^2 form)"}
#define P_ALPHA(n, ex) {n, "-", -QRH_INF, QRH_INF, QRH_PARAM_NONZERO, ex, "stretch exponent"}
#define P_MULOG(ex) {"mu", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, ex, "stretch modulus of mu sum (ln l_i)^2"}
#define P_MUS(n, ex, w) {n, "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, ex, "shear modulus of " w}
#define P_BETA(n, ex, w) {n, "-", 0, QRH_INF, 0, ex, "exponential stiffening of " w " (0: quadratic)"}
#define P_C1(n, ex, w) {n, "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, ex, "coefficient of g^2, " w " (shear modulus 2 c1)"}
#define P_C2(n, ex, w) {n, "kPa", 0, QRH_INF, 0, ex, "coefficient of g^4, " w}
#define P_C3(n, ex, w) {n, "kPa", 0, QRH_INF, 0, ex, "coefficient of g^6, " w}
#define P_KAPPA {"kappa", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 50.0, "bulk modulus"}

static const qrh_param_info qrs2_params[] = {
    P_MU("mu1", 1.0), P_ALPHA("alpha1", -18.0), P_MU("mu2", 0.5), P_ALPHA("alpha2", 4.0),
    P_MUS("mu_s", 1.0, "all three shears"), P_BETA("beta", 5.0, "all three shears"), P_KAPPA};
static const qrh_param_info qrs3_params[] = {
    P_MU("mu1", 0.8), P_ALPHA("alpha1", -18.0), P_MU("mu2", 0.4), P_ALPHA("alpha2", 4.0),
    P_MU("mu3", 0.3), P_ALPHA("alpha3", -4.0), P_MUS("mu_s", 1.0, "all three shears"), P_BETA("beta", 5.0, "all three shears"),
    P_KAPPA};
static const qrh_param_info qrspoly_params[] = {
    P_MU("mu", 1.5), P_ALPHA("alpha", -18.0), P_C1("c1", 0.5, "all three shears"), P_C2("c2", 1.0, "all three shears"),
    P_C3("c3", 2.0, "all three shears"), P_KAPPA};
static const qrh_param_info qrslog_params[] = {
    P_MULOG(1.5), P_MUS("mu_s", 1.0, "all three shears"), P_BETA("beta", 5.0, "all three shears"), P_KAPPA};
static const qrh_param_info qrsaniso_params[] = {
    P_MU("mu", 1.5), P_ALPHA("alpha", -18.0),
    P_MUS("mu_12", 1.0, "shear 12"), P_BETA("beta_12", 5.0, "shear 12"),
    P_MUS("mu_13", 0.8, "shear 13"), P_BETA("beta_13", 4.0, "shear 13"),
    P_MUS("mu_23", 0.6, "shear 23"), P_BETA("beta_23", 3.0, "shear 23"), P_KAPPA};
static const qrh_param_info qrspolyaniso_params[] = {
    P_MU("mu", 1.5), P_ALPHA("alpha", -18.0),
    P_C1("c1_12", 0.5, "shear 12"), P_C2("c2_12", 1.0, "shear 12"), P_C3("c3_12", 2.0, "shear 12"),
    P_C1("c1_13", 0.4, "shear 13"), P_C2("c2_13", 0.8, "shear 13"), P_C3("c3_13", 1.5, "shear 13"),
    P_C1("c1_23", 0.3, "shear 23"), P_C2("c2_23", 0.6, "shear 23"), P_C3("c3_23", 1.0, "shear 23"), P_KAPPA};
static const qrh_param_info qrslogpoly_params[] = {
    P_MULOG(1.5), P_C1("c1", 0.5, "all three shears"), P_C2("c2", 1.0, "all three shears"), P_C3("c3", 2.0, "all three shears"), P_KAPPA};

static const qrhi_qrsep_config qrs_cfg[7] = {
    {2, QRHI_SHEAR_EXP, 0},  {3, QRHI_SHEAR_EXP, 0},  {1, QRHI_SHEAR_POLY, 0},
    {0, QRHI_SHEAR_EXP, 0},  {1, QRHI_SHEAR_EXP, 1},  {1, QRHI_SHEAR_POLY, 1},
    {0, QRHI_SHEAR_POLY, 0},
};

#define QRS_DESC(sym, nm, idn, sum, txt, tab, k)                                   \
  const qrh_model_type sym = {                                                      \
      .name = nm,                                                                   \
      .id = idn,                                                                    \
      .kind = QRH_KIND_QR,                                                          \
      .summary = sum,                                                               \
      .energy_text = txt,                                                           \
      .nparam = (int)(sizeof tab / sizeof tab[0]),                                  \
      .param = tab,                                                                 \
      .uses_vol = 1,                                                                \
      .energy = qrsf_energy,                                                        \
      .energy_cx = QRH_CX_FN(qrsf_energy_cx),                                       \
      .config = &qrs_cfg[k],                                                        \
      .separable = qrsf_separable,                                                  \
      .separable_cx = QRH_CX_FN(qrsf_separable_cx),                                 \
  }

QRS_DESC(qrh_model_qr_separable_2, "qr-separable-2", 31,
         "QR-separable: 2-term Ogden-type stretch + exponential shears + U(J)",
         "W = sum_{p=1,2} 2mu_p/alpha_p^2 sum_i (l_i^alpha_p - 1) + mu_s/(2beta) sum_c (exp(beta g_c^2) - 1) + U(J)",
         qrs2_params, 0);
QRS_DESC(qrh_model_qr_separable_3, "qr-separable-3", 32,
         "QR-separable: 3-term Ogden-type stretch + exponential shears + U(J)",
         "W = sum_{p=1..3} 2mu_p/alpha_p^2 sum_i (l_i^alpha_p - 1) + mu_s/(2beta) sum_c (exp(beta g_c^2) - 1) + U(J)",
         qrs3_params, 1);
QRS_DESC(qrh_model_qr_separable_poly, "qr-separable-poly", 33,
         "QR-separable: Ogden-type stretch + polynomial shears + U(J)",
         "W = 2mu/alpha^2 sum_i (l_i^alpha - 1) + sum_c (c1 g_c^2 + c2 g_c^4 + c3 g_c^6) + U(J)",
         qrspoly_params, 2);
QRS_DESC(qrh_model_qr_separable_log, "qr-separable-log", 34,
         "QR-separable: log-quadratic stretch + exponential shears + U(J)",
         "W = mu sum_i (ln l_i)^2 + mu_s/(2beta) sum_c (exp(beta g_c^2) - 1) + U(J)",
         qrslog_params, 3);
QRS_DESC(qrh_model_qr_separable_aniso, "qr-separable-aniso", 35,
         "QR-separable: Ogden-type stretch + exponential shears, one set per shear (12, 13, 23)",
         "W = 2mu/alpha^2 sum_i (l_i^alpha - 1) + sum_c mu_c/(2beta_c) (exp(beta_c g_c^2) - 1) + U(J)",
         qrsaniso_params, 4);
QRS_DESC(qrh_model_qr_separable_poly_aniso, "qr-separable-poly-aniso", 36,
         "QR-separable: Ogden-type stretch + polynomial shears, one set per shear (12, 13, 23)",
         "W = 2mu/alpha^2 sum_i (l_i^alpha - 1) + sum_c (c1_c g_c^2 + c2_c g_c^4 + c3_c g_c^6) + U(J)",
         qrspolyaniso_params, 5);
QRS_DESC(qrh_model_qr_separable_log_poly, "qr-separable-log-poly", 37,
         "QR-separable: log-quadratic stretch + polynomial shears + U(J)",
         "W = mu sum_i (ln l_i)^2 + sum_c (c1 g_c^2 + c2 g_c^4 + c3 g_c^6) + U(J)",
         qrslogpoly_params, 6);
#else

static int QFN(qrsf_energy)(const QMAT *m, const QS v[7], QS *W, QS g[7], QS H[49]) {
  const qrhi_qrsep_config *cf = (const qrhi_qrsep_config *)m->type->config;
  const QS *p = m->p;
  QS w = 0, dU, d2U;
  QFN(qrhi_vol)(m->vol, p[m->nparam - 1], v[0], &w, &dU, &d2U);
  if (g) g[0] = dU;
  if (H) {
    for (int k = 0; k < 49; k++) H[k] = 0;
    H[0] = d2U;
  }
  /* W_L */
  for (int i = 1; i <= 3; i++) {
    const QS x = QLOG(v[i]), il = 1.0 / v[i];
    QS gi = 0, hi = 0;
    if (cf->nterm == 0) {
      const QS mu = p[0];
      w += mu * x * x;
      gi = 2.0 * mu * x * il;
      hi = 2.0 * mu * (1.0 - x) * il * il;
    } else {
      for (int t = 0; t < cf->nterm; t++) {
        const QS mu = p[2 * t], al = p[2 * t + 1];
        const QS ax = al * x, cs = 2.0 * mu / (al * al), em1 = QEXPM1_FAST(ax); /* l^al - 1 */
        w += cs * em1;
        gi += cs * al * (1.0 + em1) * il;
        hi += cs * al * (al - 1.0) * (1.0 + em1) * il * il;
      }
    }
    if (g) g[i] = gi;
    if (H) H[8 * i] = hi;
  }
  /* W_G */
  const int s0 = qrhi_qrsep_shear0(cf), ns = qrhi_qrsep_nshear(cf);
  for (int c = 0; c < 3; c++) {
    const QS *q = p + s0 + (cf->per_comp ? c * ns : 0);
    const QS y = v[4 + c], x = y * y;
    QS gc, hc;
    if (cf->shear == QRHI_SHEAR_POLY) {
      w += x * (q[0] + x * (q[1] + x * q[2]));
      gc = y * (2.0 * q[0] + x * (4.0 * q[1] + 6.0 * x * q[2]));
      hc = 2.0 * q[0] + x * (12.0 * q[1] + 30.0 * x * q[2]);
    } else {
      const QS mus = q[0], beta = q[1], bx = beta * x, em1 = QEXPM1_FAST(bx), e = 1.0 + em1;
      if (QRE(beta) > 0)
        w += 0.5 * mus / beta * em1;
      else /* beta = 0 (complex step may carry an imaginary part): exact series */
        w += 0.5 * mus * x * (1.0 + bx / 2.0 + bx * bx / 6.0);
      gc = mus * y * e;
      hc = mus * (1.0 + 2.0 * bx) * e;
    }
    if (g) g[4 + c] = gc;
    if (H) H[8 * (4 + c)] = hc;
  }
  *W = w;
  return QRH_OK;
}

/* The same energy in the fused separable form (include/qrh_model.h, qrh_sep_terms):
 * Ogden type f(e) = sum_p cs_p (e^{alpha_p e} - 1), returned as f' - sum_p cs_p alpha_p
 * (a common constant) for accuracy near l = 1; log-quadratic f = mu e^2. */
static int QFN(qrsf_separable)(const QMAT *m, QS J, const QS e[3], const QS g[3], int tangent,
                               QSEPT *t) {
  const qrhi_qrsep_config *cf = (const qrhi_qrsep_config *)m->type->config;
  const QS *p = m->p;
  QS w = 0;
  QFN(qrhi_vol)(m->vol, p[m->nparam - 1], J, &w, &t->dU, &t->d2U);
  const int s0 = qrhi_qrsep_shear0(cf), ns = qrhi_qrsep_nshear(cf);
  const int nt = cf->nterm, sexp = cf->shear != QRHI_SHEAR_POLY;
  /* every exponential at once: e^{alpha_k e_i} (3 nt), then e^{beta_c g_c^2} (3) */
  QS x[12], ex[12], em1[12];
  int nx = 0;
  for (int k = 0; k < nt; k++)
    for (int i = 0; i < 3; i++) x[nx++] = p[2 * k + 1] * e[i];
  if (sexp)
    for (int c = 0; c < 3; c++) x[nx++] = p[s0 + (cf->per_comp ? c * ns : 0) + 1] * g[c] * g[c];
  QVEXP(nx, x, ex, em1);
  for (int i = 0; i < 3; i++) {
    QS df = 0, d2f = 0;
    if (nt == 0) {
      w += p[0] * e[i] * e[i];
      df = 2.0 * p[0] * e[i];
      d2f = 2.0 * p[0];
    } else {
      for (int k = 0; k < nt; k++) {
        const QS mu = p[2 * k], al = p[2 * k + 1], cs = 2.0 * mu / (al * al);
        w += cs * em1[3 * k + i];
        df += cs * al * em1[3 * k + i];
        d2f += cs * al * al * ex[3 * k + i];
      }
    }
    t->df[i] = df;
    if (tangent) t->d2f[i] = d2f;
  }
  for (int c = 0; c < 3; c++) {
    const QS *q = p + s0 + (cf->per_comp ? c * ns : 0);
    const QS y = g[c], xx = y * y;
    QS hc, h2;
    if (!sexp) {
      w += xx * (q[0] + xx * (q[1] + xx * q[2]));
      hc = y * (2.0 * q[0] + xx * (4.0 * q[1] + 6.0 * xx * q[2]));
      h2 = 2.0 * q[0] + xx * (12.0 * q[1] + 30.0 * xx * q[2]);
    } else {
      const QS mus = q[0], beta = q[1], bx = x[3 * nt + c];
      const QS ec = ex[3 * nt + c], mc = em1[3 * nt + c];
      if (QRE(beta) > 0)
        w += 0.5 * mus / beta * mc;
      else /* beta = 0: the exact series, as in qrsf_energy */
        w += 0.5 * mus * xx * (1.0 + bx / 2.0 + bx * bx / 6.0);
      hc = mus * y * ec;
      h2 = mus * (1.0 + 2.0 * bx) * ec;
    }
    t->dh[c] = hc;
    if (tangent) t->d2h[c] = h2;
  }
  t->W = w;
  return QRH_OK;
}

#endif
