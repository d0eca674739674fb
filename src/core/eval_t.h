/* eval_t.h - stress and tangents from an energy in QR variables (template;
 * THEORY.md sections 4 and 5). Included by eval.c for double and double _Complex. */

#ifdef QRH_CX
#define QENERGY(m) ((qrh_energy_qr_cx_fn)(m)->type->energy_cx)
#define QRESPONSE(m) ((qrh_response_cx_fn)(m)->type->response_cx)
#else
#define QENERGY(m) ((m)->type->energy)
#define QRESPONSE(m) ((m)->type->response)
#endif

static const int QFN(vi)[6] = QRH_VOIGT_ROW_INIT;
static const int QFN(vj)[6] = QRH_VOIGT_COL_INIT;

void QFN(qrhi_mat3_mul)(const QS a[9], const QS b[9], QS c[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      c[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

void QFN(qrhi_mat3_transpose)(const QS a[9], QS t[9]) {
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) t[3 * j + i] = a[3 * i + j];
}

/* M(A): (A X A^T)_voigt = M(A) X_voigt for symmetric X (tensor components). */
void QFN(qrhi_sym_push)(const QS A[9], QS M[36]) {
  QRH_UNROLL(6) for (int I = 0; I < 6; I++) {
    const int i = QFN(vi)[I], j = QFN(vj)[I];
    QRH_UNROLL(3) for (int K = 0; K < 3; K++) M[6 * I + K] = A[3 * i + K] * A[3 * j + K];
    /* shear columns K = 3, 4, 5: (k, l) = (0, 1), (0, 2), (1, 2) */
    M[6 * I + 3] = A[3 * i + 0] * A[3 * j + 1] + A[3 * i + 1] * A[3 * j + 0];
    M[6 * I + 4] = A[3 * i + 0] * A[3 * j + 2] + A[3 * i + 2] * A[3 * j + 0];
    M[6 * I + 5] = A[3 * i + 1] * A[3 * j + 2] + A[3 * i + 2] * A[3 * j + 1];
  }
}

void QFN(qrhi_sym6_mul)(const QS M[36], const QS x[6], QS y[6]) {
  for (int I = 0; I < 6; I++) {
    QS s = 0;
    for (int K = 0; K < 6; K++) s += M[6 * I + K] * x[K];
    y[I] = s;
  }
}

/* out = M t M^T (rotation or pull-back of a tangent with engineering-shear columns:
 * stress transforms with M, engineering strain with M^-T). */
void QFN(qrhi_tangent_rotate)(const QS M[36], const QS t[36], QS out[36]) {
  /* tmp = M t, then out = tmp M^T through Mt = M^T; innermost loops run over contiguous
   * rows (vectorizable). */
  QS tmp[36], Mt[36];
  for (int I = 0; I < 6; I++)
    for (int K = 0; K < 6; K++) Mt[6 * K + I] = M[6 * I + K], tmp[6 * I + K] = 0;
  for (int I = 0; I < 6; I++)
    QRH_UNROLL(6) for (int P = 0; P < 6; P++) {
      const QS a = M[6 * I + P];
      QRH_UNROLL(6) for (int K = 0; K < 6; K++) tmp[6 * I + K] += a * t[6 * P + K];
    }
  for (int k = 0; k < 36; k++) out[k] = 0;
  for (int I = 0; I < 6; I++)
    QRH_UNROLL(6) for (int P = 0; P < 6; P++) {
      const QS a = tmp[6 * I + P];
      QRH_UNROLL(6) for (int K = 0; K < 6; K++) out[6 * I + K] += a * Mt[6 * P + K];
    }
}

/* out = s M t M^T for symmetric t (the Jaumann tangent of a hyperelastic energy is):
 * tmp = s M t in full, then only the upper triangle of tmp M^T, mirrored. */
void QFN(qrhi_tangent_rotate_sym)(const QS M[36], const QS t[36], QS s, QS out[36]) {
  QS tmp[36];
  for (int I = 0; I < 6; I++) {
    QS row[6] = {0, 0, 0, 0, 0, 0};
    QRH_UNROLL(6) for (int P = 0; P < 6; P++) {
      const QS a = M[6 * I + P];
      QRH_UNROLL(6) for (int K = 0; K < 6; K++) row[K] += a * t[6 * P + K];
    }
    QRH_UNROLL(6) for (int K = 0; K < 6; K++) tmp[6 * I + K] = s * row[K];
  }
  for (int I = 0; I < 6; I++)
    for (int K = I; K < 6; K++) {
      QS x = 0;
      QRH_UNROLL(6) for (int P = 0; P < 6; P++) x += tmp[6 * I + P] * M[6 * K + P];
      out[6 * I + K] = out[6 * K + I] = x;
    }
}

/* Inverse of upper-triangular R (r[6] layout) as a full row-major 3x3. */
void QFN(qrhi_upper_inverse)(const QS r[6], QS ri[9]) {
  QS a = 1.0 / r[0], d = 1.0 / r[1], f = 1.0 / r[2];
  ri[0] = a;
  ri[1] = -r[3] * a * d;
  ri[2] = (r[3] * r[5] - r[4] * r[1]) * a * d * f;
  ri[3] = 0;
  ri[4] = d;
  ri[5] = -r[5] * d * f;
  ri[6] = 0;
  ri[7] = 0;
  ri[8] = f;
}

/* Jaumann -> Truesdell: c = ctau - 1/2 (d_ik t_jl + t_ik d_jl + d_il t_jk + t_il d_jk). */
void QFN(qrhi_jaumann_to_spatial)(const QS tau[6], const QS ctau[36], QS c[36]) {
  /* The stress term S_IK = 1/2 (d_ik t_jl + t_ik d_jl + d_il t_jk + t_il d_jk) written out
   * in Voigt order 11 22 33 12 13 23 (symmetric): */
  const QS t11 = tau[0], t22 = tau[1], t33 = tau[2], t12 = tau[3], t13 = tau[4], t23 = tau[5];
  const QS S[36] = {
      2 * t11, 0,       0,       t12,               t13,               0,
      0,       2 * t22, 0,       t12,               0,                 t23,
      0,       0,       2 * t33, 0,                 t13,               t23,
      t12,     t12,     0,       0.5 * (t11 + t22), 0.5 * t23,         0.5 * t13,
      t13,     0,       t13,     0.5 * t23,         0.5 * (t11 + t33), 0.5 * t12,
      0,       t23,     t23,     0.5 * t13,         0.5 * t12,         0.5 * (t22 + t33)};
  QRH_UNROLL(36) for (int k = 0; k < 36; k++) c[k] = ctau[k] - S[k];
}

static void QFN(upper_from_r)(const QS r[6], QS R3[9]) {
  R3[0] = r[0]; R3[1] = r[3]; R3[2] = r[4];
  R3[3] = 0;    R3[4] = r[1]; R3[5] = r[5];
  R3[6] = 0;    R3[7] = 0;    R3[8] = r[2];
}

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

/* Jaumann tangent of Kirchhoff stress in the Q frame (THEORY section 5). Column m = (i, j)
 * of the unit engineering strain rate D^(m) has U = R' R^-1 = e_i (x) e_j, R' = e_i (x)
 * (row j of R), Gram spin = material spin - Z, Z = skew(U), and
 *   ctau e_m = d tau^ [G' = Hr r', R'] - Z tau^ + tau^ Z.
 * r' of column m is row m of T (r'.G = tau^_ij(G)), so the first part is T Hr T^T; the
 * rest is linear in tau^ alone: the R' term puts tau^_pj at (p, i) for p <= i, and the
 * spin term adds 1/2 (t_pi d_qj - t_pj d_qi + t_qi d_pj - t_qj d_pi), together S(tau^)
 * below (symmetric). Hence ctau = T Hr T^T + S(tau^), symmetric like Hr. */
static void QFN(ctau_from_hessian)(const QS r[6], const QS Hr[36], const QS tau[6],
                                   QS ctau[36]) {
  QS TH[36];
  QRH_UNROLL(6) for (int c = 0; c < 6; c++) QFN(tau_map)(r, Hr + c, 6, TH + c); /* T Hr */
  QRH_UNROLL(6) for (int m = 0; m < 6; m++) QFN(tau_map)(r, TH + 6 * m, 1, ctau + 6 * m);
  /* + S(tau^), symmetric, its 18 nonzero entries (rows/columns 11 22 33 12 13 23):
   *   t11 0   0   0              0              0
   *   0   t22 0   t12            0              0
   *   0   0   t33 0              t13            t23
   *   0   t12 0   (t11-t22)/2    -t23/2         t13/2
   *   0   0   t13 -t23/2         (t11-t33)/2    t12/2
   *   0   0   t23 t13/2          t12/2          (t22-t33)/2 */
  const QS t11 = tau[0], t22 = tau[1], t33 = tau[2], t12 = tau[3], t13 = tau[4], t23 = tau[5];
  ctau[0] += t11;
  ctau[7] += t22;
  ctau[14] += t33;
  ctau[9] += t12, ctau[19] += t12;
  ctau[16] += t13, ctau[26] += t13;
  ctau[17] += t23, ctau[32] += t23;
  ctau[21] += 0.5 * (t11 - t22);
  ctau[28] += 0.5 * (t11 - t33);
  ctau[35] += 0.5 * (t22 - t33);
  ctau[22] -= 0.5 * t23, ctau[27] -= 0.5 * t23;
  ctau[23] += 0.5 * t13, ctau[33] += 0.5 * t13;
  ctau[29] += 0.5 * t12, ctau[34] += 0.5 * t12;
}

#include "separable_t.h"

/* Model at F = R in the Q frame: W, v, tau^ and (ctau non-NULL) the Jaumann tangent, by
 * the generic chain rule through the case's parameter map (every model). */
int QFN(qrhi_eval_qframe_generic)(const QMAT *m, const QS r[6], QS *W, QS v[7], QS tau[6],
                                  QS ctau[36]) {
  QS R3[9];
  QFN(upper_from_r)(r, R3);
  if (m->type->kind == QRH_KIND_DIRECT) {
    QFN(qrhi_case_params)(m->shape, r, v, NULL, NULL);
    return QRESPONSE(m)(m, R3, W, tau, ctau);
  }
  QS dv[42], d2v[252], g[7], H[49];
  QFN(qrhi_case_params)(m->shape, r, v, dv, ctau ? d2v : NULL);
  int st = QENERGY(m)(m, v, W, g, ctau ? H : NULL);
  if (st != QRH_OK) return st;
  QS G[6];
  for (int a = 0; a < 6; a++) {
    QS s = 0;
    for (int k = 0; k < 7; k++) s += g[k] * dv[6 * k + a];
    G[a] = s;
  }
  QFN(tau_map)(r, G, 1, tau);
  if (!ctau) return QRH_OK;
  /* Hr = dv^T H dv + sum_k g_k d2v_k. Fixed-size loops are unrolled so the compiler
   * vectorizes across columns; the columns R12, R13, R23 of dv vanish in the rows J, l1,
   * l2, l3 (src/cases_t.h), and a diagonal H (separable energies) takes a short path. */
  QS Hr[36];
  int diag = 1; /* separable energies: H diagonal in v */
  for (int k = 0; k < 7 && diag; k++)
    for (int l = 0; l < 7; l++)
      if (l != k && H[7 * k + l] != 0) {
        diag = 0;
        break;
      }
  if (diag) {
    /* Hr = sum_k H_kk dv_k (x) dv_k: rows J, l only in the R11, R22, R33 block */
    for (int k = 0; k < 36; k++) Hr[k] = 0;
    for (int k = 0; k < 4; k++) {
      const QS hk = H[8 * k];
      QRH_UNROLL(3) for (int a = 0; a < 3; a++) {
        const QS x = hk * dv[6 * k + a];
        QRH_UNROLL(3) for (int b = 0; b < 3; b++) Hr[6 * a + b] += x * dv[6 * k + b];
      }
    }
    for (int k = 4; k < 7; k++) {
      const QS hk = H[8 * k];
      QRH_UNROLL(6) for (int a = 0; a < 6; a++) {
        const QS x = hk * dv[6 * k + a];
        QRH_UNROLL(6) for (int b = 0; b < 6; b++) Hr[6 * a + b] += x * dv[6 * k + b];
      }
    }
  } else {
    QS Hd[42];
    for (int k = 0; k < 7; k++) {
      QRH_UNROLL(3) for (int b = 0; b < 3; b++) {
        QS s = 0;
        QRH_UNROLL(7) for (int l = 0; l < 7; l++) s += H[7 * k + l] * dv[6 * l + b];
        Hd[6 * k + b] = s;
      }
      QRH_UNROLL(3) for (int b = 3; b < 6; b++) {
        QS s = 0;
        QRH_UNROLL(3) for (int l = 4; l < 7; l++) s += H[7 * k + l] * dv[6 * l + b];
        Hd[6 * k + b] = s;
      }
    }
    for (int a = 0; a < 6; a++)
      QRH_UNROLL(6) for (int b = 0; b < 6; b++) {
        QS s = 0;
        QRH_UNROLL(7) for (int k = 0; k < 7; k++) s += dv[6 * k + a] * Hd[6 * k + b];
        Hr[6 * a + b] = s;
      }
  }
  /* + sum_k g_k d2v_k over the blocks where d2v_k can be nonzero (src/cases_t.h):
   * J, l_i: rows/columns R11, R22, R33; g12: {R_pp, R12}; g23: {R_qq, R23};
   * g13: {R_tt, R13} and, when b = 1, also R22, R12, R23. */
  for (int k = 0; k < 4; k++) {
    const QS gk = g[k], *h = d2v + 36 * k;
    QRH_UNROLL(3) for (int a = 0; a < 3; a++)
      QRH_UNROLL(3) for (int b = 0; b < 3; b++) Hr[6 * a + b] += gk * h[6 * a + b];
  }
  {
    const qrh_case_shape sh = m->shape;
    const int p = sh.right[0] ? 0 : 1, q = sh.right[2] ? 1 : 2, t = sh.right[1] ? 0 : 2;
    const QS *h4 = d2v + 36 * 4, *h5 = d2v + 36 * 5, *h6 = d2v + 36 * 6;
    const int i4[4] = {6 * p + p, 6 * p + 3, 6 * 3 + p, 6 * 3 + 3};
    const int i6[4] = {6 * q + q, 6 * q + 5, 6 * 5 + q, 6 * 5 + 5};
    const int i5[4] = {6 * t + t, 6 * t + 4, 6 * 4 + t, 6 * 4 + 4};
    QRH_UNROLL(4) for (int c = 0; c < 4; c++) {
      Hr[i4[c]] += g[4] * h4[i4[c]];
      Hr[i6[c]] += g[6] * h6[i6[c]];
    }
    if (sh.b12_23) {
      const int set[5] = {t, 4, 1, 3, 5};
      for (int x = 0; x < 5; x++)
        QRH_UNROLL(5) for (int y = 0; y < 5; y++) {
          const int a = 6 * set[x] + set[y];
          Hr[a] += g[5] * h5[a];
        }
    } else {
      QRH_UNROLL(4) for (int c = 0; c < 4; c++) Hr[i5[c]] += g[5] * h5[i5[c]];
    }
  }
  QFN(ctau_from_hessian)(r, Hr, tau, ctau);
  return QRH_OK;
}

/* Model at F = R in the Q frame (v may be NULL): the fused route for separable energies
 * (separable_t.h), the direct form W(R) when the model has one, else the generic route. */
int QFN(qrhi_eval_qframe)(const QMAT *m, const QS r[6], QS *W, QS v[7], QS tau[6],
                          QS ctau[36]) {
#ifdef QRH_CX
  if (m->type->separable_cx) return QFN(sep_qframe)(m, r, W, v, tau, ctau);
  const qrh_energy_r_cx_fn er = (qrh_energy_r_cx_fn)m->type->energy_r_cx;
#else
  if (m->type->separable) return QFN(sep_qframe)(m, r, W, v, tau, ctau);
  const qrh_energy_r_fn er = m->type->energy_r;
#endif
  if (er) { /* the direct form W(R): tau^ = T G, ctau = T Hr T^T + S(tau^) */
    if (v) QFN(qrhi_case_params)(m->shape, r, v, NULL, NULL);
    QS G[6], Hr[36];
    const int st = er(m, r, W, G, ctau ? Hr : NULL);
    if (st != QRH_OK) return st;
    QFN(tau_map)(r, G, 1, tau);
    if (ctau) QFN(ctau_from_hessian)(r, Hr, tau, ctau);
    return QRH_OK;
  }
  QS vl[7];
  return QFN(qrhi_eval_qframe_generic)(m, r, W, v ? v : vl, tau, ctau);
}

static inline int QFN(fail_zero)(QPOINT *out, int status) {
  memset(out, 0, sizeof *out);
  return status;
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

/* Steps 1-2 of qrh_eval.h: F finite, Fm = A^T F A, Fm = Q R, Qg = A Q (the rotation from
 * the Q frame to the global frame). Sets err on failure. */
static int QFN(eval_frame)(const QMAT *m, const QS F[9], QS Q[9], QS Qg[9], QS r[6],
                           qrh_error *err) {
  QS z = 0.0; /* x * 0 is NaN exactly when x is Inf or NaN: one branch on the fast path */
  for (int k = 0; k < 9; k++) z += F[k] * 0.0;
  if (!isfinite(QRE(z)))
    for (int k = 0; k < 9; k++)
      if (!isfinite(QRE(F[k])))
        return qrh_error_set(err, QRH_ERR_NONFINITE, "F(%d,%d) = %g is not finite", k / 3 + 1,
                             k % 3 + 1, (double)QRE(F[k]));
  QS Fm[9], t9[9], A[9], At[9];
  if (m->has_axes) { /* Fm = A^T F A */
    for (int k = 0; k < 9; k++) A[k] = m->axes[k];
    QFN(qrhi_mat3_transpose)(A, At);
    QFN(qrhi_mat3_mul)(At, F, t9);
    QFN(qrhi_mat3_mul)(t9, A, Fm);
  } else {
    for (int k = 0; k < 9; k++) Fm[k] = F[k];
  }
  int st;
#ifndef QRH_CX
  if (m->qr_method == QRH_QR_LAPACK)
    st = qrhi_qr_lapack(Fm, Q, r);
  else
#endif
    st = QFN(qrhi_qr_gs)(Fm, Q, r);
  if (st == QRH_ERR_LAPACK) return qrh_error_set(err, st, "LAPACK dgeqrf/dorgqr failed");
  if (st != QRH_OK) {
    double Fr[9];
    for (int k = 0; k < 9; k++) Fr[k] = QRE(F[k]);
    return qrh_error_set(err, QRH_ERR_DOMAIN,
                         "det F = %.6g must be > 0 (numerically singular below %.2g |f1||f2||f3|)",
                         qrh_det3(Fr), QRH_SINGULAR_TOL);
  }
  if (m->has_axes)
    QFN(qrhi_mat3_mul)(A, Q, Qg);
  else
    for (int k = 0; k < 9; k++) Qg[k] = Q[k];
  return QRH_OK;
}

/* Everything at F (global frame): see qrh_eval.h. On error out is all zero. */
int QFN(qrhi_eval)(const QMAT *m, const QS F[9], unsigned want, QPOINT *out,
                   qrh_error *err) {
  /* out is written field by field below; every error return zeroes it (FAILZ) and
   * tangents that were not requested are zeroed explicitly. */
#define FAILZ(status) QFN(fail_zero)(out, (status))
  QS Q[9], Qg[9], r[6], A[9];
  int st = QFN(eval_frame)(m, F, Q, Qg, r, err);
  if (st != QRH_OK) return FAILZ(st);
  for (int k = 0; k < 9; k++) A[k] = m->axes[k];
  const int tang = (want & QRH_WANT_ALL) != 0;
  QS W, v[7], th[6], ch[36];
  st = QFN(qrhi_eval_qframe)(m, r, &W, v, th, tang ? ch : NULL);
  if (st != QRH_OK)
    return FAILZ(qrh_error_set(err, QRH_ERR_DOMAIN, "model %s: energy undefined at J = %.6g",
                         m->type->name, (double)QRE(v[0])));
  /* Rotation to the global frame: Qg = A Q (material axes, then Gram rotation). */
  QS MQ[36];
  if (want & (QRH_WANT_DDSDDE | QRH_WANT_SPATIAL)) QFN(qrhi_sym_push)(Qg, MQ);
  out->J = v[0];
  for (int k = 0; k < 3; k++) out->lambda[k] = v[1 + k], out->gamma[k] = v[4 + k];
  out->energy = W;
  for (int k = 0; k < 9; k++) out->Q[k] = Q[k];
  for (int k = 0; k < 6; k++) out->R[k] = r[k];
  QFN(sym_rotate)(Qg, th, out->tau);
  const QS iJ = 1.0 / v[0];
  for (int k = 0; k < 6; k++) out->cauchy[k] = out->tau[k] * iJ;
  /* S = A (R^-1 tau^ R^-T) A^T */
  QS Ri[9], MRi[36], MA[36], sm[6];
  QFN(qrhi_upper_inverse)(r, Ri);
  QFN(sym_rotate)(Ri, th, sm);
  if (want & QRH_WANT_MATERIAL) QFN(qrhi_sym_push)(Ri, MRi);
  if (m->has_axes && (want & QRH_WANT_MATERIAL)) QFN(qrhi_sym_push)(A, MA);
  if (m->has_axes) {
    QFN(sym_rotate)(A, sm, out->pk2);
  } else {
    for (int k = 0; k < 6; k++) out->pk2[k] = sm[k];
  }
  if (want & QRH_WANT_DDSDDE) {
    QFN(qrhi_tangent_rotate)(MQ, ch, out->ddsdde);
    for (int k = 0; k < 36; k++) out->ddsdde[k] *= iJ;
  } else {
    QRH_UNROLL(36) for (int k = 0; k < 36; k++) out->ddsdde[k] = 0;
  }
  /* (unrolled stores: a rep stos per array costs more than the stores themselves) */
  if (!(want & QRH_WANT_SPATIAL))
    QRH_UNROLL(36) for (int k = 0; k < 36; k++) out->spatial[k] = 0;
  if (!(want & QRH_WANT_MATERIAL))
    QRH_UNROLL(36) for (int k = 0; k < 36; k++) out->material[k] = 0;
  if (want & (QRH_WANT_SPATIAL | QRH_WANT_MATERIAL)) {
    QS cs[36];
    QFN(qrhi_jaumann_to_spatial)(th, ch, cs);
    if (want & QRH_WANT_SPATIAL) QFN(qrhi_tangent_rotate)(MQ, cs, out->spatial);
    if (want & QRH_WANT_MATERIAL) {
      QS Lm[36];
      QFN(qrhi_tangent_rotate)(MRi, cs, Lm);
      if (m->has_axes)
        QFN(qrhi_tangent_rotate)(MA, Lm, out->material);
      else
        for (int k = 0; k < 36; k++) out->material[k] = Lm[k];
    }
  }
  /* Overflow guard: never return a non-finite result as success. */
  /* x * 0 is NaN exactly when x is Inf or NaN: one branch-free sum per array. */
  QS z = W * 0.0;
  for (int k = 0; k < 6; k++) z += out->tau[k] * 0.0 + out->cauchy[k] * 0.0 + out->pk2[k] * 0.0;
  if (want & QRH_WANT_DDSDDE)
    for (int k = 0; k < 36; k++) z += out->ddsdde[k] * 0.0;
  if (want & QRH_WANT_SPATIAL)
    for (int k = 0; k < 36; k++) z += out->spatial[k] * 0.0;
  if (want & QRH_WANT_MATERIAL)
    for (int k = 0; k < 36; k++) z += out->material[k] * 0.0;
  const int ok = isfinite(QRE(z));
  if (!ok) {
    memset(out, 0, sizeof *out);
    return qrh_error_set(err, QRH_ERR_DOMAIN,
                         "model %s: non-finite stress or tangent (overflow) at J = %.6g",
                         m->type->name, (double)QRE(v[0]));
  }
  return QRH_OK;
}

#undef FAILZ
#undef QENERGY
#undef QRESPONSE
