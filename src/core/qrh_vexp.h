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

/* e = e^x, em1 = e^x - 1 for x[0], x[1]. */
static inline void qrhi_vexp2(const double x[2], double e[2], double em1[2]) {
  if (!(x[0] >= -708.0 && x[0] <= 709.0 && x[1] >= -708.0 && x[1] <= 709.0)) {
    for (int k = 0; k < 2; k++) e[k] = exp(x[k]), em1[k] = expm1(x[k]);
    return;
  }
  const qrhi_v2d v = {x[0], x[1]};
  const double shifter = 0x1.8p52; /* adding it rounds to an integer in the low bits */
  const qrhi_v2d t = v * 0x1.71547652b82fep0 + shifter; /* x / ln2 + shifter */
  const qrhi_v2d n = t - shifter;
  /* r = rh + rl: rh = x - n ln2_hi is exact (ln2_hi has 32 bits); the rounding error c of
   * r = rh - n ln2_lo is carried into p below */
  const qrhi_v2d rh = v - n * 0x1.62e42fee00000p-1, rl = n * -0x1.a39ef35793c76p-33;
  const qrhi_v2d r = rh + rl, c = (rh - r) + rl;
  /* p = e^r - 1 = r + r^2 Q(r), Q = sum_{k=2}^{13} r^(k-2)/k!, by Estrin's scheme (short
   * dependency chains; Horner's is about 3x deeper) */
  const qrhi_v2d r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const qrhi_v2d a0 = r * (1.0 / 6) + 0.5, a1 = r * (1.0 / 120) + 1.0 / 24;
  const qrhi_v2d a2 = r * (1.0 / 5040) + 1.0 / 720, a3 = r * (1.0 / 362880) + 1.0 / 40320;
  const qrhi_v2d a4 = r * (1.0 / 39916800) + 1.0 / 3628800;
  const qrhi_v2d a5 = r * (1.0 / 6227020800.0) + 1.0 / 479001600;
  const qrhi_v2d b0 = a0 + a1 * r2, b1 = a2 + a3 * r2, b2 = a4 + a5 * r2;
  const qrhi_v2d p0 = r + r2 * ((b0 + b1 * r4) + b2 * r8);
  const qrhi_v2d p = p0 + (c + c * p0); /* e^(r + c) - 1 */
  /* 2^n and 2^-n from the integer n in t's low bits (|n| <= 1023: normal numbers) */
  qrhi_v2i ti;
  memcpy(&ti, &t, sizeof ti);
  const qrhi_v2i ni = ti - 0x4338000000000000LL; /* bits of the shifter */
  const qrhi_v2i si = (ni + 1023) << 52, sj = (1023 - ni) << 52;
  qrhi_v2d s, sinv;
  memcpy(&s, &si, sizeof s);
  memcpy(&sinv, &sj, sizeof sinv);
  const qrhi_v2d ev = s + s * p, mv = s * (p + (1.0 - sinv));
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
