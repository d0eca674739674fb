/* cases_t.h - the parameter map of a decomposition case and its first and second
 * derivatives with respect to r = (R11, R22, R33, R12, R13, R23) (template;
 * THEORY.md sections 2-3).
 *
 *   J = R11 R22 R33,   l_i = R_ii J^{-1/3}            (ln l_i = sum_j (d_ij - 1/3) ln R_jj)
 *   g12 = R12 / R_pp,  p = 1 if the 12 shear stands right of L, else 2
 *   g23 = R23 / R_qq,  q = 2 if the 23 shear stands right of L, else 3
 *   g13 = (R13 - b R12 R23 / R22) / R_ss,   s = 1 if right of L, else 3,
 *         b = [12 factor left of 23 factor]
 * (From THEORY step 3: n_ij = R_ij / R_jj, g'13 = n13 - b n12 n23; step 4 multiplies
 * the shears right of L by l_j / l_i = R_jj / R_ii.) R_ii > 0 is a precondition. */
void QFN(qrhi_case_params)(qrh_case_shape s, const QS r[6], QS v[7], QS dv[42],
                           QS d2v[252]) {
  const int p = s.right[0] ? 0 : 1, q = s.right[2] ? 1 : 2, t = s.right[1] ? 0 : 2;
  const double b = s.b12_23 ? 1.0 : 0.0;
  const QS J = r[0] * r[1] * r[2];
  const QS c = 1.0 / QCBRT(J);
  const QS N = r[4] - b * r[3] * r[5] / r[1];
  v[0] = J;
  for (int i = 0; i < 3; i++) v[1 + i] = r[i] * c;
  v[4] = r[3] / r[p];
  v[5] = N / r[t];
  v[6] = r[5] / r[q];
  if (!dv) return;
  for (int k = 0; k < 42; k++) dv[k] = 0;
  /* J */
  dv[0] = r[1] * r[2];
  dv[1] = r[0] * r[2];
  dv[2] = r[0] * r[1];
  /* l_i: d l_i / d R_jj = l_i a_ij / R_jj, a_ij = d_ij - 1/3 */
  const QS ir[3] = {1.0 / r[0], 1.0 / r[1], 1.0 / r[2]};
  QRH_UNROLL(3) for (int i = 0; i < 3; i++)
    QRH_UNROLL(3) for (int j = 0; j < 3; j++) dv[6 * (1 + i) + j] = v[1 + i] * ((i == j) - 1.0 / 3.0) * ir[j];
  /* g12 = R12 / R_pp */
  dv[6 * 4 + 3] = 1.0 / r[p];
  dv[6 * 4 + p] = -v[4] / r[p];
  /* g23 = R23 / R_qq */
  dv[6 * 6 + 5] = 1.0 / r[q];
  dv[6 * 6 + q] += -v[6] / r[q];
  /* g13 = N w, w = 1 / R_tt (t != 1, so w and the R22 in N are independent) */
  const QS w = 1.0 / r[t];
  QS dN[6] = {0, 0, 0, 0, 0, 0};
  dN[4] = 1.0;
  dN[3] = -b * r[5] / r[1];
  dN[5] = -b * r[3] / r[1];
  dN[1] = b * r[3] * r[5] / (r[1] * r[1]);
  for (int a = 0; a < 6; a++) dv[6 * 5 + a] = dN[a] * w;
  dv[6 * 5 + t] += -N * w * w;
  if (!d2v) return;
  for (int k = 0; k < 252; k++) d2v[k] = 0;
  QS *h;
  /* J: d2J / dR_ii dR_jj = R_kk (i != j) */
  h = d2v;
  h[6 * 0 + 1] = h[6 * 1 + 0] = r[2];
  h[6 * 0 + 2] = h[6 * 2 + 0] = r[1];
  h[6 * 1 + 2] = h[6 * 2 + 1] = r[0];
  /* l_i: l_i (a_ij a_ik - d_jk a_ij) / (R_jj R_kk) */
  QRH_UNROLL(3) for (int i = 0; i < 3; i++) {
    h = d2v + 36 * (1 + i);
    QRH_UNROLL(3) for (int j = 0; j < 3; j++)
      QRH_UNROLL(3) for (int k = 0; k < 3; k++) {
        double aij = (i == j) - 1.0 / 3.0, aik = (i == k) - 1.0 / 3.0;
        h[6 * j + k] = v[1 + i] * (aij * aik - (j == k) * aij) * (ir[j] * ir[k]);
      }
  }
  /* g12 */
  h = d2v + 36 * 4;
  h[6 * 3 + p] = h[6 * p + 3] = -1.0 / (r[p] * r[p]);
  h[6 * p + p] = 2.0 * v[4] / (r[p] * r[p]);
  /* g23 */
  h = d2v + 36 * 6;
  h[6 * 5 + q] = h[6 * q + 5] = -1.0 / (r[q] * r[q]);
  h[6 * q + q] = 2.0 * v[6] / (r[q] * r[q]);
  /* g13 = N w: d2 = d2N w + dN (x) dw + dw (x) dN + N d2w */
  h = d2v + 36 * 5;
  if (b != 0.0) {
    const QS i1 = 1.0 / r[1], i2 = i1 * i1;
    h[6 * 3 + 5] = h[6 * 5 + 3] = -i1 * w;
    h[6 * 3 + 1] = h[6 * 1 + 3] = r[5] * i2 * w;
    h[6 * 5 + 1] = h[6 * 1 + 5] = r[3] * i2 * w;
    h[6 * 1 + 1] = -2.0 * r[3] * r[5] * i2 * i1 * w;
  }
  const QS dw = -w * w;
  for (int a = 0; a < 6; a++) {
    h[6 * a + t] += dN[a] * dw;
    h[6 * t + a] += dN[a] * dw;
  }
  h[6 * t + t] += 2.0 * N * w * w * w;
}
