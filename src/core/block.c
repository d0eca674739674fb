/* block.c - the batched structure-of-arrays stress kernel (explicit codes: vumat_,
 * qrh_eval_cauchy_soa, the stress-only qrh_eval_cauchy_many). The lane kernel (block_t.h)
 * is compiled here three times, for SSE2 (the x86-64 baseline; 2 points per vector), AVX2
 * (4) and AVX-512 (8), and the best one the CPU supports is chosen at run time
 * (__builtin_cpu_supports, once). Every
 * region rounds every operation alike (no contraction into fused multiply-adds,
 * qrh_lane_begin.h), so the three give bit-identical results and the choice is a matter of
 * speed only. Models without a lane instance (qrhyper/model.h: routes other than
 * QR_SEPARABLE and QR_DIRECT) and points the lanes flag (det F <= 0, NaN, overflow) go
 * through qrh_eval_cauchy, one point at a time. No heap, no locks; results depend on
 * nothing but the input (not on the block size, the position in a block or the thread). */
#include <math.h>
#include <stdatomic.h>
#include <string.h>

#include "qrh_internal.h"

#if QRH_HAVE_LANES
#define QRH_LANE_PASS
#define QRH_LANE_BODY "block_t.h"
#include "qrh_lane_isas.h"
#undef QRH_LANE_BODY

#undef QRH_LANE_PASS
#include "qrh_scalar.h"
#endif

const char *qrhi_lane_isa_name(int isa) {
  switch (isa) {
  case QRHI_ISA_SSE2: return "SSE2";
  case QRHI_ISA_AVX2: return "AVX2";
  case QRHI_ISA_AVX512: return "AVX-512";
  default: return "unknown";
  }
}

int qrhi_lane_isa_supported(int isa) {
#if QRH_HAVE_LANES && (defined(__x86_64__) || defined(__i386__)) && defined(__GNUC__)
  __builtin_cpu_init();
  switch (isa) {
  case QRHI_ISA_SSE2: return 1;
  case QRHI_ISA_AVX2: return __builtin_cpu_supports("avx2") != 0;
  case QRHI_ISA_AVX512:
    return __builtin_cpu_supports("avx512f") != 0 && __builtin_cpu_supports("avx512dq") != 0;
  default: return 0;
  }
#elif QRH_HAVE_LANES
  return isa == QRHI_ISA_SSE2; /* the portable instance (generic vectors) */
#else
  (void)isa;
  return 0;
#endif
}

int qrhi_lane_isa_best(void) {
  static _Atomic int best = -2; /* -2: not yet decided; every thread decides the same */
  int b = atomic_load_explicit(&best, memory_order_relaxed);
  if (b == -2) {
    b = -1;
    for (int isa = QRHI_ISA_SSE2; isa < QRHI_NISA; isa++)
      if (qrhi_lane_isa_supported(isa)) b = isa;
    atomic_store_explicit(&best, b, memory_order_relaxed);
  }
  return b;
}

int qrhi_model_has_lanes(const qrh_model_type *t) {
#if QRH_HAVE_LANES
  if (!t || !t->lanes) return 0;
  if (t->route == QRH_ROUTE_QR_SEPARABLE) return t->lanes->separable_sse2 != NULL;
  if (t->route == QRH_ROUTE_QR_DIRECT) return t->lanes->qr_direct_sse2 != NULL;
#else
  (void)t;
#endif
  return 0;
}

/* Point k through the scalar path (its status; zero output on error). */
static int scalar_point(const qrh_material *m, int k, const double *const F[9], int fs,
                        double *const sigma[6], int ss, double *W, qrh_error *err) {
  double Fk[9], s[6], w;
  for (int c = 0; c < 9; c++) Fk[c] = F[c][(size_t)k * (size_t)fs];
  const int st = qrh_eval_cauchy(m, Fk, &w, s, NULL, err);
  for (int c = 0; c < 6; c++) sigma[c][(size_t)k * (size_t)ss] = s[c];
  if (W) W[k] = w;
  return st;
}

int qrhi_stress_block(const qrh_material *m, int isa, int n, const double *const F[9], int fs,
                      double *const sigma[6], int ss, double *W, int *status, qrh_error *err) {
  int first = n;
  int lanes = isa >= 0 && qrhi_model_has_lanes(m->type) && qrhi_lane_isa_supported(isa);
#if !(defined(__x86_64__) || defined(__i386__))
  lanes = lanes && isa == QRHI_ISA_SSE2;
#endif
  if (!lanes) {
    for (int k = 0; k < n; k++) {
      const int st = scalar_point(m, k, F, fs, sigma, ss, W, first == n ? err : NULL);
      if (status) status[k] = st;
      if (st != QRH_OK && first == n) first = k;
    }
    return first;
  }
#if QRH_HAVE_LANES
  /* in chunks, so that the list of points to redo fits on the stack */
  enum { CHUNK = 256 }; /* a multiple of every vector width */
  int redo[CHUNK];
  for (int c0 = 0; c0 < n; c0 += CHUNK) {
    const int nc = n - c0 < CHUNK ? n - c0 : CHUNK;
    const double *Fc[9];
    double *sc[6];
    for (int c = 0; c < 9; c++) Fc[c] = F[c] + (size_t)c0 * (size_t)fs;
    for (int c = 0; c < 6; c++) sc[c] = sigma[c] + (size_t)c0 * (size_t)ss;
    double *Wc = W ? W + c0 : NULL;
    int nredo;
#if defined(__x86_64__) || defined(__i386__)
    if (isa == QRHI_ISA_AVX512)
      nredo = qrhi_stress_lanes_avx512(m, nc, Fc, fs, sc, ss, Wc, redo);
    else if (isa == QRHI_ISA_AVX2)
      nredo = qrhi_stress_lanes_avx2(m, nc, Fc, fs, sc, ss, Wc, redo);
    else
#endif
      nredo = qrhi_stress_lanes_sse2(m, nc, Fc, fs, sc, ss, Wc, redo);
    if (status)
      for (int k = 0; k < nc; k++) status[c0 + k] = QRH_OK;
    for (int j = 0; j < nredo; j++) {
      const int k = redo[j];
      const int st = scalar_point(m, k, Fc, fs, sc, ss, Wc, first == n ? err : NULL);
      if (status) status[c0 + k] = st;
      if (st != QRH_OK && first == n) first = c0 + k;
    }
  }
#endif
  return first;
}

int qrhi_lane_elem(int isa, int which, int n, const double *x, double *y) {
  if (!qrhi_lane_isa_supported(isa)) return -1;
#if QRH_HAVE_LANES
  static const int width[QRHI_NISA] = {2, 4, 8};
  for (int k = 0; k < n; k += width[isa]) {
    double xb[8], yb[8];
    const int m = n - k < width[isa] ? n - k : width[isa];
    for (int j = 0; j < width[isa]; j++) xb[j] = j < m ? x[k + j] : 1.0;
#if defined(__x86_64__) || defined(__i386__)
    if (isa == QRHI_ISA_AVX512) lane_elem_avx512(which, xb, yb);
    else if (isa == QRHI_ISA_AVX2) lane_elem_avx2(which, xb, yb);
    else
#endif
      lane_elem_sse2(which, xb, yb);
    for (int j = 0; j < m; j++) y[k + j] = yb[j];
  }
  return 0;
#else
  (void)which, (void)n, (void)x, (void)y;
  return -1;
#endif
}

void qrhi_mid_density(int n, const double *const A[9], const double *const B[9],
                      const double *d, const double *w, double *rho0, double *e) {
#if QRH_HAVE_LANES
  const int isa = qrhi_lane_isa_best();
#if defined(__x86_64__) || defined(__i386__)
  if (isa == QRHI_ISA_AVX512) qrhi_mid_density_lanes_avx512(n, A, B, d, w, rho0, e);
  else if (isa == QRHI_ISA_AVX2) qrhi_mid_density_lanes_avx2(n, A, B, d, w, rho0, e);
  else
#endif
    qrhi_mid_density_lanes_sse2(n, A, B, d, w, rho0, e);
#else
  for (int k = 0; k < n; k++) {
    double f[9];
    for (int c = 0; c < 9; c++) f[c] = A[c] ? 0.5 * (A[c][k] + B[c][k]) : 0.0;
    rho0[k] = d[k] * (f[0] * (f[4] * f[8] - f[5] * f[7]) - f[1] * (f[3] * f[8] - f[5] * f[6]) +
                      f[2] * (f[3] * f[7] - f[4] * f[6]));
    e[k] = w[k] / rho0[k];
  }
#endif
}

int qrh_eval_cauchy_soa(const qrh_material *m, int n, const double *F, int ldf, double *W,
                        double *sigma, int lds, int *status, qrh_error *err) {
  if (!m || !m->type)
    return qrhi_error_set(err, QRH_ERR_ARG, "material not set up (call qrh_material_init)");
  if (n < 0 || (n > 0 && (!F || !sigma)) || ldf < n || lds < n)
    return qrhi_error_set(err, QRH_ERR_ARG,
                          "qrh_eval_cauchy_soa: bad arguments (n = %d, ldf = %d, lds = %d: "
                          "need n >= 0, ldf >= n, lds >= n, F and sigma non-NULL)",
                          n, ldf, lds);
  const double *Fp[9];
  double *sp[6];
  for (int c = 0; c < 9; c++) Fp[c] = F + (size_t)c * (size_t)ldf;
  for (int c = 0; c < 6; c++) sp[c] = sigma + (size_t)c * (size_t)lds;
  qrh_error e;
  const int first = qrhi_stress_block(m, qrhi_lane_isa_best(), n, Fp, 1, sp, 1, W, status, &e);
  if (first == n) return QRH_OK;
  if (err) *err = e;
  return e.code;
}
