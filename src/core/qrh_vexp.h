/* qrh_vexp.h - e^x and e^x - 1 for two doubles at once (internal, double only).
 *
 * The QR-separable energies need up to six exponentials per point (three stretches
 * l^alpha = e^{alpha e}, three shears e^{beta g^2}), each both as e^x and as e^x - 1 (W
 * near F = I). Through libm that is exp or expm1 one call at a time (expm1 where
 * |x| < 1/2, 13 ns); this kernel evaluates two arguments per call in SSE2 lanes (GCC and
 * clang vector extensions, no intrinsics, no tables) and returns both forms:
 *
 *   n = round(x / ln2),  r = x - n ln2  (Cody-Waite: ln2_hi has 32 bits, so n ln2_hi
 *   is exact; the rounding error of r is carried as a correction),
 *   |r| <= ln2/2:  p = e^r - 1 = r + r^2/2! + ... + r^13/13!  (Estrin's scheme; the
 *                  truncation r^14/14! < 1.3e-17 |r|),
 *   e^x = 2^n (1 + p),   e^x - 1 = 2^n (p + (1 - 2^-n))
 * (1 - 2^-n is exact for |n| <= 53; for n = 0 the second form is p itself).
 * Accuracy against long-double references over 4 x 10^6 arguments
 * (tests/test_core_vexp.c): e^x within 1.0 ulp, e^x - 1 within 2.1 ulp (the cancellation
 * in p + 1/2 at n = 1, r < 0). Arguments outside [-708, 709], NaN included, take libm
 * (exp, expm1) lane by lane, so overflow still gives inf and the callers' guards see it.
 * In `qrhyper bench` this made qr-separable 15 % faster (stress) than exp/expm1 calls. */
#ifndef QRH_VEXP_H
#define QRH_VEXP_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
typedef double qrhi_v2d __attribute__((vector_size(16)));
typedef int64_t qrhi_v2i __attribute__((vector_size(16)));
typedef uint64_t qrhi_v2u __attribute__((vector_size(16)));

/* the kernels of qrh_elem_t.h for two lanes (the same source as the scalar log/cbrt and
 * the batched kernel's lanes, so the three agree operation for operation) */
#define QE_T qrhi_v2d
#define QE_I qrhi_v2i
#define QE_U qrhi_v2u
#define QE_BITS(x) ((qrhi_v2i)(x))
#define QE_REAL(i) ((qrhi_v2d)(i))
#define QE_FN(name) name##_v2
#include "qrh_elem_t.h"
#include "qrh_elem_unset.h"

/* e = e^x, em1 = e^x - 1 for x[0], x[1]. */
static inline void qrhi_vexp2(const double x[2], double e[2], double em1[2]) {
  if (!(x[0] >= -708.0 && x[0] <= 709.0 && x[1] >= -708.0 && x[1] <= 709.0)) {
    for (int k = 0; k < 2; k++) e[k] = exp(x[k]), em1[k] = expm1(x[k]);
    return;
  }
  const qrhi_v2d v = {x[0], x[1]};
  qrhi_v2d ev, mv;
  qrhi_exp_kernel_v2(v, &ev, &mv); /* the algorithm above, qrh_elem_t.h */
  e[0] = ev[0], e[1] = ev[1];
  em1[0] = mv[0], em1[1] = mv[1];
}
#else
static inline void qrhi_vexp2(const double x[2], double e[2], double em1[2]) {
  for (int k = 0; k < 2; k++) e[k] = exp(x[k]), em1[k] = expm1(x[k]);
}
#endif

/* n arguments (n even or odd), pairs through qrhi_vexp2. */
static inline void qrhi_vexp(int n, const double *x, double *e, double *em1) {
  int k = 0;
  for (; k + 1 < n; k += 2) qrhi_vexp2(x + k, e + k, em1 + k);
  if (k < n) {
    const double xx[2] = {x[k], 0.0};
    double ee[2], mm[2];
    qrhi_vexp2(xx, ee, mm);
    e[k] = ee[0], em1[k] = mm[0];
  }
}

/* The complex-step instance (models' _cx templates): the same two results through cexp;
 * e - 1 loses relative accuracy of the real part near 0, which the derivatives (the
 * imaginary parts) do not need. */
#include <complex.h>
#undef I
static inline void qrhi_vexp_cx(int n, const double _Complex *x, double _Complex *e,
                                double _Complex *em1) {
  for (int k = 0; k < n; k++) e[k] = cexp(x[k]), em1[k] = e[k] - 1.0;
}

#endif
