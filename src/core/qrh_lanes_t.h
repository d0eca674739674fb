/* qrh_lanes_t.h - elementary functions of QRH_LANE_N doubles at once (template: include
 * after qrh_scalar.h with QRH_LANE_PASS and QRH_LANE_ISA defined, inside the ISA's region,
 * qrh_lane_begin.h; no include guard). GCC/clang vector extensions; the square root is the
 * one intrinsic per instruction set (IEEE sqrt, correctly rounded everywhere).
 * exp, expm1, log, log1p and cbrt are the kernels of qrh_elem_t.h, the same source as the
 * scalar pipeline's (qrh_elem.h, and qrh_vexp.h's qrhi_vexp2 for exp): a lane returns
 * exactly what the scalar function returns (tested in tests/test_core_block.c). Arguments outside the fast range (exp: [-708, 709] or NaN;
 * log, cbrt: not a positive normal number; log1p: outside (-1, 1e300)) take libm lane by
 * lane, as the scalar functions do, so overflow, NaN and zero keep libm's results. */
#ifndef QRH_LANE_PASS
#error "qrh_lanes_t.h is the lane instance's math (define QRH_LANE_PASS)"
#endif

#include <float.h>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

/* the helpers take and return vectors by value: internal, always inlined (no ABI) */
#define QRH_LANE_INLINE static inline __attribute__((always_inline))

QRH_LANE_INLINE QS QFN(qrhi_lane_splat)(double x) { return x - (QS){0}; } /* x in every lane */

/* a where mask, b elsewhere (vector casts are bit casts) */
QRH_LANE_INLINE QS QFN(qrhi_lane_select)(QLI mask, QS a, QS b) {
  return (QS)((mask & (QLI)a) | (~mask & (QLI)b));
}

/* Any lane of the mask set. */
QRH_LANE_INLINE int QFN(qrhi_lane_any)(QLI mask) {
#if (defined(__x86_64__) || defined(__i386__)) && QRH_LANE_ISA == 2
  return _mm512_test_epi64_mask((__m512i)mask, (__m512i)mask) != 0;
#elif (defined(__x86_64__) || defined(__i386__)) && QRH_LANE_ISA == 1
  return !_mm256_testz_si256((__m256i)mask, (__m256i)mask);
#elif defined(__x86_64__)
  return _mm_movemask_pd((__m128d)mask) != 0;
#else
  long long acc = 0;
  for (int k = 0; k < QRH_LANE_N; k++) acc |= mask[k];
  return acc != 0;
#endif
}

QRH_LANE_INLINE QS QFN(qrhi_lane_sqrt)(QS x) {
#if (defined(__x86_64__) || defined(__i386__)) && QRH_LANE_ISA == 2
  return (QS)_mm512_sqrt_pd((__m512d)x);
#elif (defined(__x86_64__) || defined(__i386__)) && QRH_LANE_ISA == 1
  return (QS)_mm256_sqrt_pd((__m256d)x);
#elif defined(__x86_64__)
  return (QS)_mm_sqrt_pd((__m128d)x);
#else
  for (int k = 0; k < QRH_LANE_N; k++) x[k] = sqrt(x[k]);
  return x;
#endif
}

#define QE_T QS
#define QE_I QLI
#define QE_U QLU
#define QE_BITS(x) ((QLI)(x))
#define QE_REAL(i) ((QS)(i))
#define QE_FN(name) QFN(name)
#include "qrh_elem_t.h"
#include "qrh_elem_unset.h"

/* e = e^x, em1 = e^x - 1 (the scalar pipeline's QVEXP, qrhi_vexp2, lane by lane). */
QRH_LANE_INLINE void QFN(qrhi_lane_exp_both)(QS x, QS *e, QS *em1) {
  const QLI in = (x >= -708.0) & (x <= 709.0);
  QS ev, mv;
  QFN(qrhi_exp_kernel)(QFN(qrhi_lane_select)(in, x, QFN(qrhi_lane_splat)(0.0)), &ev, &mv);
  if (QFN(qrhi_lane_any)(~in))
    for (int k = 0; k < QRH_LANE_N; k++)
      if (!in[k]) ev[k] = exp(x[k]), mv[k] = expm1(x[k]);
  *e = ev;
  *em1 = mv;
}

QRH_LANE_INLINE QS QFN(qrhi_lane_exp)(QS x) {
  QS e, m;
  QFN(qrhi_lane_exp_both)(x, &e, &m);
  return e;
}

QRH_LANE_INLINE QS QFN(qrhi_lane_expm1)(QS x) {
  QS e, m;
  QFN(qrhi_lane_exp_both)(x, &e, &m);
  return m;
}

/* QVEXP: n arguments (each a lane vector); one range test for all of them on the fast
 * path (the same values as n calls of qrhi_lane_exp_both). */
QRH_LANE_INLINE void QFN(qrhi_lane_vexp)(int n, const QS *x, QS *e, QS *em1) {
  QLI in = ~(QLI){0};
  for (int k = 0; k < n; k++) in &= (x[k] >= -708.0) & (x[k] <= 709.0);
  if (QFN(qrhi_lane_any)(~in)) {
    for (int k = 0; k < n; k++) QFN(qrhi_lane_exp_both)(x[k], e + k, em1 + k);
    return;
  }
  for (int k = 0; k < n; k++) QFN(qrhi_exp_kernel)(x[k], e + k, em1 + k);
}

/* qrhi_elem_log, qrhi_elem_log1p, qrhi_elem_cbrt (qrh_elem.h), lane by lane. */
QRH_LANE_INLINE QS QFN(qrhi_lane_log)(QS x) {
  const QLI ok = (x >= DBL_MIN) & (x <= DBL_MAX);
  QS y = QFN(qrhi_log_core)(QFN(qrhi_lane_select)(ok, x, QFN(qrhi_lane_splat)(1.0)));
  if (QFN(qrhi_lane_any)(~ok))
    for (int j = 0; j < QRH_LANE_N; j++)
      if (!ok[j]) y[j] = log(x[j]);
  return y;
}

QRH_LANE_INLINE QS QFN(qrhi_lane_log1p)(QS x) {
  const QLI near = (x >= QRHI_LOG1P_NEAR_LO) & (x < QRHI_LOG1P_NEAR_HI);
  const QLI far = ~near & (x > -1.0) & (x < 1e300);
  const QS one = QFN(qrhi_lane_splat)(1.0), zero = QFN(qrhi_lane_splat)(0.0);
  QS y = QFN(qrhi_lane_select)(near, QFN(qrhi_log1p_near)(QFN(qrhi_lane_select)(near, x, zero)),
                               zero);
  if (QFN(qrhi_lane_any)(far))
    y = QFN(qrhi_lane_select)(far, QFN(qrhi_log1p_far)(QFN(qrhi_lane_select)(far, x, one)), y);
  const QLI other = ~(near | far);
  if (QFN(qrhi_lane_any)(other))
    for (int j = 0; j < QRH_LANE_N; j++)
      if (other[j]) y[j] = log1p(x[j]);
  return y;
}

QRH_LANE_INLINE QS QFN(qrhi_lane_cbrt)(QS x) {
  const QLI ok = (x >= DBL_MIN) & (x <= DBL_MAX);
  QS y = QFN(qrhi_cbrt_core)(QFN(qrhi_lane_select)(ok, x, QFN(qrhi_lane_splat)(1.0)));
  if (QFN(qrhi_lane_any)(~ok))
    for (int j = 0; j < QRH_LANE_N; j++)
      if (!ok[j]) y[j] = cbrt(x[j]);
  return y;
}
