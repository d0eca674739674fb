/* qrh_elem.h - the library's own log, log1p, cbrt (double), the scalar instance of
 * qrh_elem_t.h. The double pipeline uses them (qrh_scalar.h: QLOG, QLOG1P, QCBRT) so that
 * the batched stress kernel, whose lanes run the same kernels (qrh_lanes_t.h), returns
 * exactly the scalar path's numbers: libm's functions cannot be vectorized, and matching
 * them to the last bit in lanes would need their tables. log and log1p are fdlibm's
 * algorithms, cbrt FreeBSD's (Bruce Evans); measured against long double in
 * tests/test_core_block.c: log 0.79 ulp, log1p 1.10 ulp (libm's about 0.5), cbrt 0.67 ulp;
 * throughput on the development machine log 4.8 ns (libm 3.8), cbrt 5.1 ns (libm 9.6).
 * Arguments outside the fast range take libm (NaN, Inf, zero, negative, subnormal), so the
 * callers' guards see libm's results there. Switching from libm moved the scalar results by
 * ulps: the full-precision columns of `make demo` differ in their last digits from 0.3.0. */
#ifndef QRH_ELEM_H
#define QRH_ELEM_H

#include <float.h>
#include <math.h>
#include <stdint.h>
#include <string.h>

static inline int64_t qrhi_elem_bits(double x) {
  int64_t i;
  memcpy(&i, &x, sizeof i);
  return i;
}
static inline double qrhi_elem_real(int64_t i) {
  double x;
  memcpy(&x, &i, sizeof x);
  return x;
}
#define QE_T double
#define QE_I int64_t
#define QE_U uint64_t
#define QE_BITS(x) qrhi_elem_bits(x)
#define QE_REAL(i) qrhi_elem_real(i)
#define QE_FN(name) name##_d
#include "qrh_elem_t.h"
#include "qrh_elem_unset.h"

static inline double qrhi_elem_log(double x) {
  return x >= DBL_MIN && x <= DBL_MAX ? qrhi_log_core_d(x) : log(x);
}

static inline double qrhi_elem_log1p(double x) {
  if (x >= QRHI_LOG1P_NEAR_LO && x < QRHI_LOG1P_NEAR_HI) return qrhi_log1p_near_d(x);
  return x > -1.0 && x < 1e300 ? qrhi_log1p_far_d(x) : log1p(x);
}

static inline double qrhi_elem_cbrt(double x) {
  return x >= DBL_MIN && x <= DBL_MAX ? qrhi_cbrt_core_d(x) : cbrt(x);
}

#endif
