/* separable_t.h - fused stress and Jaumann tangent, in the Q frame, for energies separable
 * in the QR variables (template; THEORY.md sections 3-6; included by eval_t.h):
 *   W = U(J) + sum_i f_i(e_i) + sum_c h_c(g_c),   e_i = ln l_i,   c = 12, 13, 23.
 *
 * Diagonal of R in log variables x_j = ln R_jj: J = exp(x1 + x2 + x3) and
 * e_i = sum_j a_ij x_j, a_ij = d_ij - 1/3. With phi_j = dW/dx_j and psi_jk = d2W/dx_j dx_k
 * (J and stretch parts only),
 *   phi_j  = U' J + f_j' - (f_1' + f_2' + f_3')/3                  (deviatoric in f')
 *   psi_jk = U'' J^2 + U' J + f_j'' d_jk - (f_j'' + f_k'')/3 + (f_1'' + f_2'' + f_3'')/9
 *   dW/dR_jj = phi_j / R_jj,   d2W/dR_jj dR_kk = (psi_jk - d_jk phi_j) / (R_jj R_kk).
 * Two logarithms give all three e_i: 3 e_1 = ln(R11^2 / (R22 R33)), 3 e_2 likewise,
 * e_3 = -e_1 - e_2 (no cube root).
 * Shears of the case (src/core/cases_t.h): g12 = R12 / R_pp, g23 = R23 / R_qq,
 * g13 = N / R_tt with N = R13 - b R12 R23 / R22; each adds h_c' dg_c to the gradient and
 * h_c'' dg_c (x) dg_c + h_c' d2g_c to the Hessian in r, over its few nonzero entries.
 * The Kirchhoff stress and Jaumann tangent then follow from G = dW/dR and Hr as in the
 * generic route (tau_map, ctau_from_hessian in route_qr_t.h). U(J) is the core's: t.W starts
 * at U and the model adds its terms (qrhyper/model.h). */

/* Hessian in r of h(g) for a quotient shear g = r_a / R_pp (g12: a = R12; g23: a = R23):
 * h'' dg (x) dg + h' d2g with dg = d (d[0] on a, d[1] = -g/R_pp on p) and d2g: (a, p)
 * -1/R_pp^2, (p, p) 2 g/R_pp^2. */
static inline void QFN(sep_quotient_hessian)(int a, int p, QS g, QS irp, const QS d[2], QS h1,
                                             QS h2, QS Hr[36]) {
  const QS hp = h1 * irp * irp, o = h2 * d[0] * d[1] - hp;
  Hr[6 * a + a] += h2 * d[0] * d[0];
  Hr[6 * a + p] += o;
  Hr[6 * p + a] += o;
  Hr[6 * p + p] += h2 * d[1] * d[1] + 2.0 * g * hp;
}

static int QFN(sep_qframe)(const qrh_material *m, const QS *p, const QS r[6], QS *W, QS v[7],
                           QS tau[6], QS ctau[36]) {
  const qrh_case_shape sh = m->shape;
  const int pp = sh.right[0] ? 0 : 1, q = sh.right[2] ? 1 : 2, t = sh.right[1] ? 0 : 2;
  const int b = sh.b12_23;
  const QS r12 = r[0] * r[1], J = r12 * r[2], iJ = 1.0 / J; /* one division for all 1/R_ii */
  const QS ir[3] = {r[1] * r[2] * iJ, r[0] * r[2] * iJ, r12 * iJ};
  QS e[3];
  e[0] = QLOG(r[0] * r[0] * (ir[1] * ir[2])) * (1.0 / 3.0);
  e[1] = QLOG(r[1] * r[1] * (ir[0] * ir[2])) * (1.0 / 3.0);
  e[2] = -e[0] - e[1];
  const QS N = b ? r[4] - r[3] * r[5] * ir[1] : r[4];
  const QS g[3] = {r[3] * ir[pp], N * ir[t], r[5] * ir[q]};
  if (v) {
    const QS c = 1.0 / QCBRT(J);
    v[0] = J;
    for (int i = 0; i < 3; i++) v[1 + i] = r[i] * c, v[4 + i] = g[i];
  }
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, &d2U);
  QSEPT s;
  s.W = U;
  const int st = QROUTE(m, separable)(m, p, e, g, ctau != NULL, &s);
  if (st != QRH_OK) return st;
  *W = s.W;
  /* gradient G = dW/dR (r layout) */
  const QS mf = (s.df[0] + s.df[1] + s.df[2]) * (1.0 / 3.0), uj = dU * J;
  const QS phi[3] = {uj + (s.df[0] - mf), uj + (s.df[1] - mf), uj + (s.df[2] - mf)};
  QS G[6] = {phi[0] * ir[0], phi[1] * ir[1], phi[2] * ir[2], 0, 0, 0};
  /* dg12 = (R12: 1/R_pp, R_pp: -g12/R_pp), dg23 likewise */
  const QS d12[2] = {ir[pp], -g[0] * ir[pp]}, d23[2] = {ir[q], -g[2] * ir[q]};
  /* dg13 = w dN + N dw, w = 1/R_tt: R13: w, R_tt: -g13 w and, when b = 1,
   * R12: -R23/R22 w, R23: -R12/R22 w, R22: R12 R23/R22^2 w */
  const QS w = ir[t], bw = b ? ir[1] * w : 0.0;
  const QS d13[5] = {w, -g[1] * w, -r[5] * bw, -r[3] * bw, r[3] * r[5] * ir[1] * bw};
  G[3] += s.dh[0] * d12[0];
  G[pp] += s.dh[0] * d12[1];
  G[5] += s.dh[2] * d23[0];
  G[q] += s.dh[2] * d23[1];
  G[4] += s.dh[1] * d13[0];
  G[t] += s.dh[1] * d13[1];
  if (b) G[3] += s.dh[1] * d13[2], G[5] += s.dh[1] * d13[3], G[1] += s.dh[1] * d13[4];
  QFN(tau_map)(r, G, 1, tau);
  if (!ctau) return QRH_OK;
  /* Hessian in r (symmetric): the J-stretch block, then each shear's few entries. */
  QS Hr[36] = {0};
  {
    const QS sf = s.d2f[0] + s.d2f[1] + s.d2f[2];
    const QS c0 = d2U * J * J + uj + sf * (1.0 / 9.0);
    QRH_UNROLL(3) for (int j = 0; j < 3; j++)
      QRH_UNROLL(3) for (int k = 0; k < 3; k++) {
        QS psi = c0 - (s.d2f[j] + s.d2f[k]) * (1.0 / 3.0);
        if (j == k) psi += s.d2f[j] - phi[j];
        Hr[6 * j + k] = psi * (ir[j] * ir[k]);
      }
  }
  QFN(sep_quotient_hessian)(3, pp, g[0], ir[pp], d12, s.dh[0], s.d2h[0], Hr);
  QFN(sep_quotient_hessian)(5, q, g[2], ir[q], d23, s.dh[2], s.d2h[2], Hr);
  /* g13 = N w: h'' dg (x) dg + h' (d2N w + dN (x) dw + dw (x) dN + N d2w), dw = -w^2 on
   * R_tt, d2w = 2 w^3 */
  {
    const QS x13 = s.d2h[1], h1 = s.dh[1], hw = -h1 * w * w;
    const int nk = b ? 5 : 2;
    const int k13[5] = {4, t, 3, 5, 1};
    const QS dN[5] = {1.0, 0.0, -r[5] * ir[1], -r[3] * ir[1], r[3] * r[5] * ir[1] * ir[1]};
    for (int x = 0; x < nk; x++) {
      const QS cx = x13 * d13[x];
      for (int y = 0; y < nk; y++) Hr[6 * k13[x] + k13[y]] += cx * d13[y];
      Hr[6 * k13[x] + t] += hw * dN[x];
      Hr[6 * t + k13[x]] += hw * dN[x];
    }
    Hr[6 * t + t] += 2.0 * h1 * N * w * w * w;
    if (b) {
      const QS i1 = ir[1], c = h1 * i1 * w, c5 = c * r[5] * i1, c3 = c * r[3] * i1;
      Hr[6 * 3 + 5] -= c;
      Hr[6 * 5 + 3] -= c;
      Hr[6 * 3 + 1] += c5;
      Hr[6 * 1 + 3] += c5;
      Hr[6 * 5 + 1] += c3;
      Hr[6 * 1 + 5] += c3;
      Hr[6 * 1 + 1] -= 2.0 * c3 * r[5] * i1;
    }
  }
  QFN(ctau_from_hessian)(r, Hr, tau, ctau);
  return QRH_OK;
}

