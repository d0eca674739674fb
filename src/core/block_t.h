/* block_t.h - the batched stress kernel: QRH_LANE_N points at once, one per vector lane
 * (template; block.c instantiates it once per instruction set through qrh_lane_isas.h,
 * after qrh_scalar.h and qrh_lanes_t.h in lane mode; it brings qrh_vol_t.h and tau_t.h).
 *
 * Stress only (W and the Cauchy stress; explicit codes need no tangent) for the two routes
 * that need no per-point branching: QR_SEPARABLE and QR_DIRECT, with the model's own terms
 * from its lane instance (qrhyper/model.h; the energy is written once, in the model file).
 * The core's part - material frame, Gram-Schmidt QR, the QR variables, the volumetric
 * term, the gradient dW/dR, tau_map, the rotation to the global frame - follows the scalar
 * pipeline operation for operation (eval_frame in eval_t.h, qrhi_qr_gs in kinematics_t.h,
 * the stress halves of sep_qframe in separable_t.h and qr_direct_qframe in route_qr_t.h,
 * lean_cauchy in eval.c) with the same elementary functions (qrh_elem_t.h), so a lane
 * equals the scalar path bit for bit (tests/test_core_block.c: block_vs_scalar_rel = 0).
 * Any lane the scalar path would reject or that ends non-finite (det F <= 0, numerically
 * singular F, NaN or Inf in F, overflow) is flagged, and block.c evaluates that point
 * through qrh_eval_cauchy instead (its status, message and zeroed output). */

#include "qrh_vol_t.h"
#include "tau_t.h"

/* The material frame and the QR of the lanes' F (global, row major): r (r[6] layout), the
 * rotation Qg = A Q to the global frame; bad gets the lanes qrhi_qr_gs or eval_frame
 * rejects. Bad lanes leave with R = I, Qg = I (finite input to the model). */
static void QFN(lane_frame)(const qrh_material *m, const QS F[9], QS Qg[9], QS r[6],
                            QLI *bad) {
  QS z = F[0] * 0.0;
  for (int k = 1; k < 9; k++) z += F[k] * 0.0;
  QLI b = ~(z == z); /* NaN exactly when an entry is Inf or NaN */
  QS Fm[9];
  if (m->has_axes) { /* Fm = A^T F A as qrhi_mat3_mul computes it */
    const double *A = m->axes;
    QS t9[9];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        t9[3 * i + j] = A[i] * F[j] + A[3 + i] * F[3 + j] + A[6 + i] * F[6 + j];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        Fm[3 * i + j] = t9[3 * i] * A[j] + t9[3 * i + 1] * A[3 + j] + t9[3 * i + 2] * A[6 + j];
  } else {
    for (int k = 0; k < 9; k++) Fm[k] = F[k];
  }
  /* qrhi_qr_gs (kinematics_t.h, THEORY section 1) */
  const QS f1[3] = {Fm[0], Fm[3], Fm[6]}, f2[3] = {Fm[1], Fm[4], Fm[7]};
  const QS f3[3] = {Fm[2], Fm[5], Fm[8]};
  const QS a1 = f1[0] * f1[0] + f1[1] * f1[1] + f1[2] * f1[2];
  const QS zero = QFN(qrhi_lane_splat)(0.0), one = QFN(qrhi_lane_splat)(1.0);
  b |= ~(a1 > 0.0);
  const QS n1 = QSQRT(a1), s1 = 1.0 / a1, i1 = n1 * s1;
  const QS b12 = f1[0] * f2[0] + f1[1] * f2[1] + f1[2] * f2[2];
  const QS b13 = f1[0] * f3[0] + f1[1] * f3[1] + f1[2] * f3[2];
  const QS p12 = b12 * s1;
  QS v2[3] = {f2[0] - p12 * f1[0], f2[1] - p12 * f1[1], f2[2] - p12 * f1[2]};
  const QS c = (f1[0] * v2[0] + f1[1] * v2[1] + f1[2] * v2[2]) * s1;
  for (int k = 0; k < 3; k++) v2[k] -= c * f1[k];
  const QS r12 = (p12 + c) * n1, r13 = b13 * i1;
  const QS q1[3] = {f1[0] / n1, f1[1] / n1, f1[2] / n1};
  const QS a2 = v2[0] * v2[0] + v2[1] * v2[1] + v2[2] * v2[2];
  b |= ~(a2 > 0.0);
  const QS n2 = QSQRT(a2);
  const QS q2[3] = {v2[0] / n2, v2[1] / n2, v2[2] / n2};
  const QS r23 = q2[0] * f3[0] + q2[1] * f3[1] + q2[2] * f3[2];
  const QS q3[3] = {q1[1] * q2[2] - q1[2] * q2[1], q1[2] * q2[0] - q1[0] * q2[2],
                    q1[0] * q2[1] - q1[1] * q2[0]};
  const QS r33 = q3[0] * f3[0] + q3[1] * f3[1] + q3[2] * f3[2];
  b |= ~(r33 > 0.0);
  {
    const QS j = n1 * n2 * r33;
    const QS h2 = a1 * (f2[0] * f2[0] + f2[1] * f2[1] + f2[2] * f2[2]) *
                  (f3[0] * f3[0] + f3[1] * f3[1] + f3[2] * f3[2]);
    b |= j * j <= QRH_SINGULAR_TOL * QRH_SINGULAR_TOL * h2;
  }
  const QS rr[6] = {n1, n2, r33, r12, r13, r23};
  const int any_bad = QFN(qrhi_lane_any)(b); /* rare: sanitize only then */
  for (int k = 0; k < 6; k++)
    r[k] = any_bad ? QFN(qrhi_lane_select)(b, k < 3 ? one : zero, rr[k]) : rr[k];
  QS Q[9];
  for (int i = 0; i < 3; i++) {
    Q[3 * i + 0] = q1[i];
    Q[3 * i + 1] = q2[i];
    Q[3 * i + 2] = q3[i];
  }
  if (m->has_axes) { /* Qg = A Q */
    const double *A = m->axes;
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++)
        Qg[3 * i + j] = A[3 * i] * Q[j] + A[3 * i + 1] * Q[3 + j] + A[3 * i + 2] * Q[6 + j];
  } else {
    for (int k = 0; k < 9; k++) Qg[k] = Q[k];
  }
  if (any_bad)
    for (int k = 0; k < 9; k++) Qg[k] = QFN(qrhi_lane_select)(b, k % 4 == 0 ? one : zero, Qg[k]);
  *bad |= b;
}

/* QR_SEPARABLE in the Q frame, stress part of sep_qframe (separable_t.h, THEORY sections
 * 3-6): W and tau^. Returns the model's status. */
static int QFN(lane_separable)(const qrh_material *m, const QS *p, const QS r[6], QS *W,
                               QS tau[6]) {
  const qrh_case_shape sh = m->shape;
  const int pp = sh.right[0] ? 0 : 1, q = sh.right[2] ? 1 : 2, t = sh.right[1] ? 0 : 2;
  const int b = sh.b12_23;
  const QS r12 = r[0] * r[1], J = r12 * r[2], iJ = 1.0 / J;
  const QS ir[3] = {r[1] * r[2] * iJ, r[0] * r[2] * iJ, r12 * iJ};
  QS e[3];
  e[0] = QLOG(r[0] * r[0] * (ir[1] * ir[2])) * (1.0 / 3.0);
  e[1] = QLOG(r[1] * r[1] * (ir[0] * ir[2])) * (1.0 / 3.0);
  e[2] = -e[0] - e[1];
  const QS N = b ? r[4] - r[3] * r[5] * ir[1] : r[4];
  const QS g[3] = {r[3] * ir[pp], N * ir[t], r[5] * ir[q]};
  QS U, dU;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, NULL);
  QSEPT s;
  s.W = U;
  const int st = m->type->lanes->QRH_LCAT_(separable, QRH_LANE_SUFFIX)(m, p, e, g, 0, &s);
  if (st != QRH_OK) return st;
  *W = s.W;
  const QS mf = (s.df[0] + s.df[1] + s.df[2]) * (1.0 / 3.0), uj = dU * J;
  const QS phi[3] = {uj + (s.df[0] - mf), uj + (s.df[1] - mf), uj + (s.df[2] - mf)};
  const QS zero = QFN(qrhi_lane_splat)(0.0);
  QS G[6] = {phi[0] * ir[0], phi[1] * ir[1], phi[2] * ir[2], zero, zero, zero};
  const QS d12[2] = {ir[pp], -g[0] * ir[pp]}, d23[2] = {ir[q], -g[2] * ir[q]};
  const QS w = ir[t];
  G[3] += s.dh[0] * d12[0];
  G[pp] += s.dh[0] * d12[1];
  G[5] += s.dh[2] * d23[0];
  G[q] += s.dh[2] * d23[1];
  G[4] += s.dh[1] * w;
  G[t] += s.dh[1] * (-g[1] * w);
  if (b) {
    const QS bw = ir[1] * w;
    G[3] += s.dh[1] * (-r[5] * bw);
    G[5] += s.dh[1] * (-r[3] * bw);
    G[1] += s.dh[1] * (r[3] * r[5] * ir[1] * bw);
  }
  QFN(tau_map)(r, G, 1, tau);
  return QRH_OK;
}

/* QR_DIRECT in the Q frame, stress part of qr_direct_qframe (route_qr_t.h). */
static int QFN(lane_direct)(const qrh_material *m, const QS *p, const QS r[6], QS *W,
                            QS tau[6]) {
  const QS J = r[0] * r[1] * r[2], iJ = 1.0 / J;
  const QS ir[3] = {r[1] * r[2] * iJ, r[0] * r[2] * iJ, r[0] * r[1] * iJ};
  QS U, dU;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, NULL);
  const QS zero = QFN(qrhi_lane_splat)(0.0);
  QS G[6] = {dU * J * ir[0], dU * J * ir[1], dU * J * ir[2], zero, zero, zero};
  *W = U;
  const int st = m->type->lanes->QRH_LCAT_(qr_direct, QRH_LANE_SUFFIX)(m, p, r, W, G, NULL);
  if (st != QRH_OK) return st;
  QFN(tau_map)(r, G, 1, tau);
  return QRH_OK;
}

/* One block of lanes: F (global) -> W, sigma (canonical Voigt); bad gets the lanes to redo
 * through the scalar path. Returns the route's status (not OK: redo the whole block). */
static int QFN(lane_block)(const qrh_material *m, const QS *p, const QS F[9], QS *W,
                           QS sigma[6], QLI *bad) {
  QS Qg[9], r[6], th[6], w;
  QFN(lane_frame)(m, F, Qg, r, bad);
  const QS iJ = 1.0 / (r[0] * r[1] * r[2]);
  const int st = m->type->route == QRH_ROUTE_QR_SEPARABLE ? QFN(lane_separable)(m, p, r, &w, th)
                                                         : QFN(lane_direct)(m, p, r, &w, th);
  if (st != QRH_OK) return st;
  QS t[6]; /* lean_cauchy: sigma = Qg tau^ Qg^T / J, and its overflow guard */
  QFN(sym_rotate)(Qg, th, t);
  QS z = w * 0.0;
  for (int k = 0; k < 6; k++) sigma[k] = t[k] * iJ, z += sigma[k] * 0.0;
  *bad |= ~(z == z);
  *W = w;
  return QRH_OK;
}

/* n points: F component c (row-major index 3 i + j) of point k at F[c][k * fs], sigma
 * component c at sigma[c][k * ss], W[k] (may be NULL). Lanes that need the scalar path
 * are listed in redo[] (point indices, ascending); returns their number. The model must
 * have a lane instance for this ISA. */
static int QFN(qrhi_stress_lanes)(const qrh_material *m, int n, const double *const F[9],
                                  int fs, double *const sigma[6], int ss, double *W,
                                  int *redo) {
  QS p[QRH_MAX_PARAMS];
  for (int k = 0; k < m->nparam; k++) p[k] = QFN(qrhi_lane_splat)(m->p[k]);
  int nredo = 0;
  for (int b0 = 0; b0 < n; b0 += QRH_LANE_N) {
    const int nl = n - b0 < QRH_LANE_N ? n - b0 : QRH_LANE_N;
    QS Fl[9], sl[6], wl;
#if defined(__GNUC__)
    /* nine (or six) short input streams restart at every block: the hardware prefetcher
     * sees each too late, so ask for the lines 32 points ahead (no effect on results) */
    if (fs == 1 && b0 + 32 < n)
      for (int c = 0; c < 9; c++) __builtin_prefetch(F[c] + b0 + 32, 0, 3);
#endif
    for (int c = 0; c < 9; c++) {
      if (fs == 1 && nl == QRH_LANE_N) {
        memcpy(&Fl[c], F[c] + b0, sizeof Fl[c]);
      } else {
        Fl[c] = QFN(qrhi_lane_splat)(c % 4 == 0 ? 1.0 : 0.0); /* padding lanes: F = I */
        for (int l = 0; l < nl; l++) Fl[c][l] = F[c][(size_t)(b0 + l) * (size_t)fs];
      }
    }
    QLI bad = {0};
    if (QFN(lane_block)(m, p, Fl, &wl, sl, &bad) != QRH_OK) bad = ~(QLI){0};
    if (ss == 1 && nl == QRH_LANE_N && !QFN(qrhi_lane_any)(bad)) { /* whole vectors */
      for (int c = 0; c < 6; c++) memcpy(sigma[c] + b0, &sl[c], sizeof sl[c]);
      if (W) memcpy(W + b0, &wl, sizeof wl);
      continue;
    }
    for (int l = 0; l < nl; l++) {
      if (bad[l]) {
        redo[nredo++] = b0 + l;
        continue;
      }
      const size_t o = (size_t)(b0 + l) * (size_t)ss;
      for (int c = 0; c < 6; c++) sigma[c][o] = sl[c][l];
      if (W) W[b0 + l] = wl[l];
    }
  }
  return nredo;
}

/* rho0[k] = d[k] det((A + B) / 2) and e[k] = w[k] / rho0[k] for n points, A and B
 * (row-major 3x3 components, NULL: the entry is 0) at A[c][k], B[c][k]: the reference
 * density from the current density of the midstep configuration and the energy per unit
 * mass (vumat.c). The same arithmetic in lanes and in the tail. */
static void QFN(qrhi_mid_density_lanes)(int n, const double *const A[9], const double *const B[9],
                                        const double *d, const double *w, double *rho0,
                                        double *e) {
  int k = 0;
  for (; k + QRH_LANE_N <= n; k += QRH_LANE_N) {
    QS f[9], a, b, dv;
    for (int c = 0; c < 9; c++) {
      if (!A[c]) {
        f[c] = QFN(qrhi_lane_splat)(0.0);
        continue;
      }
      memcpy(&a, A[c] + k, sizeof a);
      memcpy(&b, B[c] + k, sizeof b);
      f[c] = 0.5 * (a + b);
    }
    memcpy(&dv, d + k, sizeof dv);
    const QS r = dv * (f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) +
                       f[2] * (f[3] * f[7] - f[4] * f[6]));
    memcpy(rho0 + k, &r, sizeof r);
    QS wv;
    memcpy(&wv, w + k, sizeof wv);
    const QS ev = wv / r;
    memcpy(e + k, &ev, sizeof ev);
  }
  for (; k < n; k++) {
    double f[9];
    for (int c = 0; c < 9; c++) f[c] = A[c] ? 0.5 * (A[c][k] + B[c][k]) : 0.0;
    rho0[k] = d[k] * (f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) +
                      f[2] * (f[3] * f[7] - f[4] * f[6]));
    e[k] = w[k] / rho0[k];
  }
}

/* Test hook (qrhi_lane_elem, block.c): the lane elementary functions on QRH_LANE_N values
 * (which: 0 log, 1 log1p, 2 cbrt, 3 exp, 4 expm1). */
static void QFN(lane_elem)(int which, const double *x, double *y) {
  QS v, r;
  memcpy(&v, x, sizeof v);
  switch (which) {
  case 0: r = QLOG(v); break;
  case 1: r = QLOG1P(v); break;
  case 2: r = QCBRT(v); break;
  case 3: r = QEXP(v); break;
  default: r = QEXPM1(v); break;
  }
  memcpy(y, &r, sizeof r);
}
