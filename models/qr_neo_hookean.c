/* qr_neo_hookean.c - neo-Hookean written in the QR variables of the material's case
 * (THEORY.md section 4):
 *   W = mu/2 (sum_ij Rbar_ij^2 - 3) + U(J),   Rbar = J^{-1/3} R
 * with Rbar rebuilt from (l, g) by the case's inverse map:
 *   Rbar_ii = l_i,  Rbar12 = g12 l_p,  Rbar23 = g23 l_q,
 *   Rbar13 = g13 l_s + b Rbar12 Rbar23 / l2
 * (p, q, s, b as in src/cases_t.h). Equals the classical neo-Hookean for every F and every
 * case; the tests use it to cross-check the whole QR route. Derivatives hand-coded
 * (qr-mooney-rivlin uses the same inverse map through jets, models/qr_rbar_t.h).
 * The per-point path uses the direct form qrnh_energy_r (W as a function of R, no case
 * map: the energy does not depend on the case); tests/test_core_stress.c checks it against
 * this generic form in all 36 cases. */
#ifndef QRH_TEMPLATE_PASS
#include "model_impl.h"
#define QRH_TEMPLATE_PASS
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_neo_hookean.c"
#define QRH_CX
#include "qrh_scalar.h"
#include "qrh_vol_t.h"
#include "qr_neo_hookean.c"
#undef QRH_CX
#undef QRH_TEMPLATE_PASS

static const qrh_param_info qrnh_params[] = {
    {"mu", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 1.0, "shear modulus"},
    {"kappa", "kPa", 0, QRH_INF, QRH_PARAM_LO_OPEN, 50.0, "bulk modulus (Abaqus D1 = 2/kappa)"},
};

const qrh_model_type qrh_model_qr_neo_hookean = {
    .name = "qr-neo-hookean",
    .id = 20,
    .kind = QRH_KIND_QR,
    .summary = "neo-Hookean written in QR variables (equals neo-hookean for every case)",
    .energy_text = "W = mu/2 (sum_ij Rbar_ij(l, g)^2 - 3) + U(J)",
    .nparam = 2,
    .param = qrnh_params,
    .uses_vol = 1,
    .energy = qrnh_energy,
    .energy_cx = QRH_CX_FN(qrnh_energy_cx),
    .energy_r = qrnh_energy_r,
    .energy_r_cx = QRH_CX_FN(qrnh_energy_r_cx),
};
#else

/* Symmetric pair update H_ij += w, H_ji += w (i != j) or H_ii += 2w (i == j). */
static inline void QFN(qrnh_pair)(QS H[49], QS w, int i, int j) {
  H[7 * i + j] += w;
  H[7 * j + i] += w;
}

/* W = mu/2 (S - 3) + U(J), S = l1^2 + l2^2 + l3^2 + a^2 + d^2 + c^2 with
 *   a = Rbar12 = g12 l_p,  c = Rbar23 = g23 l_q,  d = Rbar13 = g13 l_s + b a c / l2.
 * Gradient and Hessian by the product rule, hand-coded and sparse (this is the per-point
 * path): a and c depend on two variables each, d on two (b = 0) or up to seven (b = 1). */
static int QFN(qrnh_energy)(const QMAT *m, const QS v[7], QS *W, QS g[7], QS H[49]) {
  const QS mu = m->p[0], kappa = m->p[1];
  const qrh_case_shape s = m->shape;
  const int ip = s.right[0] ? 1 : 2, iq = s.right[2] ? 2 : 3, is = s.right[1] ? 1 : 3;
  const QS a = v[4] * v[ip], c = v[6] * v[iq], d0 = v[5] * v[is];
  const QS e = s.b12_23 ? a * c / v[2] : 0;
  const QS d = d0 + e;
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, kappa, v[0], &U, &dU, &d2U);
  *W = 0.5 * mu * (v[1] * v[1] + v[2] * v[2] + v[3] * v[3] + a * a + c * c + d * d - 3.0) + U;
  if (!g) return QRH_OK;
  /* da = v[ip] e_4 + v4 e_ip, dc = v[iq] e_6 + v6 e_iq, dd = v[is] e_5 + v5 e_is
   * (+ (c da + a dc)/l2 - e/l2 e_2 when b = 1) */
  const int ia[2] = {4, ip}, ic[2] = {6, iq};
  const QS va[2] = {v[ip], v[4]}, vc[2] = {v[iq], v[6]};
  QS dd[7] = {0, 0, 0, 0, 0, 0, 0};
  dd[5] = v[is];
  dd[is] += v[5];
  if (s.b12_23) {
    const QS il2 = 1.0 / v[2];
    for (int q = 0; q < 2; q++) {
      dd[ia[q]] += c * va[q] * il2;
      dd[ic[q]] += a * vc[q] * il2;
    }
    dd[2] -= e * il2;
  }
  /* g = mu/2 dS = mu (l_i e_i + a da + c dc + d dd) */
  for (int k = 0; k < 7; k++) g[k] = mu * d * dd[k];
  for (int i = 1; i <= 3; i++) g[i] += mu * v[i];
  for (int q = 0; q < 2; q++) {
    g[ia[q]] += mu * a * va[q];
    g[ic[q]] += mu * c * vc[q];
  }
  g[0] += dU;
  if (!H) return QRH_OK;
  /* H = mu (I_l + da da^T + a Ha + dc dc^T + c Hc + dd dd^T + d Hd) */
  for (int k = 0; k < 49; k++) H[k] = 0;
  for (int i = 1; i <= 3; i++) H[8 * i] = mu;
  for (int x = 0; x < 2; x++)
    for (int y = 0; y < 2; y++) {
      H[7 * ia[x] + ia[y]] += mu * va[x] * va[y];
      H[7 * ic[x] + ic[y]] += mu * vc[x] * vc[y];
    }
  for (int x = 0; x < 7; x++) {
    const QS w = mu * dd[x];
    if (w != 0)
      for (int y = 0; y < 7; y++) H[7 * x + y] += w * dd[y];
  }
  QFN(qrnh_pair)(H, mu * a, 4, ip); /* Ha: d2a/dg12 dl_p = 1 */
  QFN(qrnh_pair)(H, mu * c, 6, iq);
  QFN(qrnh_pair)(H, mu * d, 5, is); /* Hd0 */
  if (s.b12_23) {                    /* Hd += He, e = a c / l2 */
    const QS l2 = v[2], w = mu * d / l2;
    for (int x = 0; x < 2; x++) /* da dc^T + dc da^T */
      for (int y = 0; y < 2; y++) QFN(qrnh_pair)(H, w * va[x] * vc[y], ia[x], ic[y]);
    QFN(qrnh_pair)(H, w * c, 4, ip);
    QFN(qrnh_pair)(H, w * a, 6, iq);
    /* - (d(ac) e_l2^T + e_l2 d(ac)^T) / l2, d(ac) = c da + a dc */
    for (int q = 0; q < 2; q++) {
      QFN(qrnh_pair)(H, -w * c * va[q] / l2, ia[q], 2);
      QFN(qrnh_pair)(H, -w * a * vc[q] / l2, ic[q], 2);
    }
    H[16] += 2.0 * w * a * c / (l2 * l2);
  }
  H[0] += d2U;
  return QRH_OK;
}

/* The same energy without the parameter map (case-independent): with c = J^{-2/3} and
 * S = |R|^2 = sum of the six r_a^2, sum_ij Rbar_ij^2 = c S, so
 *   W = mu/2 (c S - 3) + U(J),   J = R11 R22 R33,
 *   dc/dr_a = -2/3 c / r_a,  d2c/dr_a dr_b = 4/9 c / (r_a r_b) + 2/3 c d_ab / r_a^2
 *   (a, b diagonal entries; zero otherwise), dJ/dr_a = J / r_a, d2J = J / (r_a r_b), a != b. */
static int QFN(qrnh_energy_r)(const QMAT *m, const QS r[6], QS *W, QS G[6], QS Hr[36]) {
  const QS mu = m->p[0], kappa = m->p[1];
  const QS J = r[0] * r[1] * r[2], iJ = 1.0 / J;
  const QS ir[3] = {r[1] * r[2] * iJ, r[0] * r[2] * iJ, r[0] * r[1] * iJ};
  const QS c = 1.0 / (QCBRT(J) * QCBRT(J));
  QS S = 0;
  for (int a = 0; a < 6; a++) S += r[a] * r[a];
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, kappa, J, &U, &dU, &d2U);
  *W = 0.5 * mu * (c * S - 3.0) + U;
  /* dW/dr_a = mu/2 (c_a S + 2 c r_a) + U' J_a */
  const QS h = 0.5 * mu;
  QS ca[3];
  for (int a = 0; a < 3; a++) ca[a] = (-2.0 / 3.0) * c * ir[a];
  for (int a = 0; a < 6; a++) G[a] = mu * c * r[a];
  for (int a = 0; a < 3; a++) G[a] += h * ca[a] * S + dU * J * ir[a];
  if (!Hr) return QRH_OK;
  /* d2W = mu/2 (c_ab S + 2 c_a r_b + 2 c_b r_a + 2 c d_ab) + U'' J_a J_b + U' J_ab */
  for (int a = 0; a < 6; a++)
    for (int b = 0; b < 6; b++) {
      QS x = a == b ? mu * c : 0.0;
      if (a < 3) x += mu * ca[a] * r[b];
      if (b < 3) x += mu * ca[b] * r[a];
      if (a < 3 && b < 3) {
        const QS cab = (4.0 / 9.0) * c * ir[a] * ir[b] + (a == b ? (2.0 / 3.0) * c * ir[a] * ir[a] : 0.0);
        x += h * cab * S + d2U * J * J * ir[a] * ir[b] + (a != b ? dU * J * ir[a] * ir[b] : 0.0);
      }
      Hr[6 * a + b] = x;
    }
  return QRH_OK;
}

#endif
