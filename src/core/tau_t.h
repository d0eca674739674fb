/* tau_t.h - the two small maps shared by the scalar routes (eval_t.h, route_qr_t.h) and
 * the lane kernel (block_t.h): tau_map, the gradient dW/dR -> Kirchhoff stress in the Q
 * frame (THEORY.md section 4), and sym_rotate, A X A^T for symmetric X. Template (QS, QFN;
 * no include guard): included once per scalar pass. */

static const int QFN(vi)[6] = QRH_VOIGT_ROW_INIT;
static const int QFN(vj)[6] = QRH_VOIGT_COL_INIT;

/* y = T x, T the linear map from a gradient G (r layout) to tau^ (Voigt) at fixed R:
 * tau^_ij = sum_{k >= j} G_ik R_jk (THEORY section 4); 10 nonzero coefficients. */
static inline void QFN(tau_map)(const QS r[6], const QS *x, int stride, QS *y) {
  const QS x0 = x[0], x1 = x[stride], x2 = x[2 * stride], x3 = x[3 * stride],
           x4 = x[4 * stride], x5 = x[5 * stride];
  y[0] = r[0] * x0 + r[3] * x3 + r[4] * x4;
  y[stride] = r[1] * x1 + r[5] * x5;
  y[2 * stride] = r[2] * x2;
  y[3 * stride] = r[1] * x3 + r[5] * x4;
  y[4 * stride] = r[2] * x4;
  y[5 * stride] = r[2] * x5;
}

/* y = A X A^T for symmetric X (Voigt x[6], tensor components), by 3x3 products. */
static void QFN(sym_rotate)(const QS A[9], const QS x[6], QS y[6]) {
  const QS X[9] = {x[0], x[3], x[4], x[3], x[1], x[5], x[4], x[5], x[2]};
  QS T[9];
  QRH_UNROLL(3) for (int i = 0; i < 3; i++)
    QRH_UNROLL(3) for (int j = 0; j < 3; j++)
      T[3 * i + j] = A[3 * i] * X[j] + A[3 * i + 1] * X[3 + j] + A[3 * i + 2] * X[6 + j];
  QRH_UNROLL(6) for (int I = 0; I < 6; I++) {
    const int i = QFN(vi)[I], j = QFN(vj)[I];
    y[I] = T[3 * i] * A[3 * j] + T[3 * i + 1] * A[3 * j + 1] + T[3 * i + 2] * A[3 * j + 2];
  }
}
