/* qrh_elem_t.h - the arithmetic of the library's own log, log1p, cbrt and exp kernels,
 * written once for a scalar or a vector type (template without include guard: define
 * QE_T (double or qrh_lanes), QE_I and QE_U (int64_t / uint64_t or the lane integer
 * types), QE_BITS(x) and QE_REAL(i) (the bit pattern of a QE_T as QE_I and back) and
 * QE_FN(name) first).
 * The scalar instance (qrh_elem.h) serves the double pipeline, the vector instances
 * (qrh_lanes_t.h) the batched kernel: the same operations in the same order, so a lane
 * returns exactly what the scalar function returns for the same argument, whichever
 * instruction set the lane code was compiled for (no contraction, qrh_lane_begin.h).
 * Only the arguments' checks (libm for what is outside the fast range) are written per
 * type, by the callers. Right shifts are logical (QE_U: the vector units of AVX2 and SSE2
 * have no 64-bit arithmetic shift). */

/* exp: e = e^v, em1 = e^v - 1 for v in [-708, 709]: Cody-Waite reduction, degree-13
 * Estrin polynomial, 2^n from the bits; 1.0 / 2.1 ulp there (derivation and measurement in
 * qrh_vexp.h, whose qrhi_vexp2 is this kernel on two lanes). */
static inline void QE_FN(qrhi_exp_kernel)(QE_T v, QE_T *e, QE_T *em1) {
  const double shifter = 0x1.8p52;
  const QE_T t = v * 0x1.71547652b82fep0 + shifter;
  const QE_T n = t - shifter;
  const QE_T rh = v - n * 0x1.62e42fee00000p-1, rl = n * -0x1.a39ef35793c76p-33;
  const QE_T r = rh + rl, c = (rh - r) + rl;
  const QE_T r2 = r * r, r4 = r2 * r2, r8 = r4 * r4;
  const QE_T a0 = r * (1.0 / 6) + 0.5, a1 = r * (1.0 / 120) + 1.0 / 24;
  const QE_T a2 = r * (1.0 / 5040) + 1.0 / 720, a3 = r * (1.0 / 362880) + 1.0 / 40320;
  const QE_T a4 = r * (1.0 / 39916800) + 1.0 / 3628800;
  const QE_T a5 = r * (1.0 / 6227020800.0) + 1.0 / 479001600;
  const QE_T b0 = a0 + a1 * r2, b1 = a2 + a3 * r2, b2 = a4 + a5 * r2;
  const QE_T p0 = r + r2 * ((b0 + b1 * r4) + b2 * r8);
  const QE_T p = p0 + (c + c * p0);
  const QE_I ni = QE_BITS(t) - 0x4338000000000000LL;
  const QE_T s = QE_REAL((ni + 1023) << 52), sinv = QE_REAL((1023 - ni) << 52);
  *e = s + s * p;
  *em1 = s * (p + (1.0 - sinv));
}

/* log(1 + f) + k ln 2 for f in [sqrt(2)/2 - 1, sqrt(2) - 1] (fdlibm's e_log.c:
 * s = f / (2 + f), degree-14 minimax R(s^2), k ln 2 in two parts; < 1 ulp). */
static inline QE_T QE_FN(qrhi_log_kernel)(QE_T f, QE_T dk) {
  const QE_T s = f / (2.0 + f), z = s * s, w = z * z;
  const QE_T t1 = w * (3.999999999940941908e-01 +
                       w * (2.222219843214978396e-01 + w * 1.531383769920937332e-01));
  const QE_T t2 = z * (6.666666666666735130e-01 +
                       w * (2.857142874366239149e-01 +
                            w * (1.818357216161805012e-01 + w * 1.479819860511658591e-01)));
  const QE_T R = t2 + t1, hfsq = 0.5 * f * f;
  return dk * 6.93147180369123816490e-01 -
         ((hfsq - (s * (hfsq + R) + dk * 1.90821492927058770002e-10)) - f);
}

/* x = 2^k (1 + f) with 1 + f in [sqrt(2)/2, sqrt(2)) for a positive normal x (exact). */
static inline void QE_FN(qrhi_log_reduce)(QE_T x, QE_T *f, QE_T *dk) {
  const long long c = 0x3fe6a09e667f3bcdLL; /* the bits of sqrt(2)/2 */
  const QE_I u = QE_BITS(x) + (0x3ff0000000000000LL - c); /* > 0 for x > 0 */
  const QE_I k = (QE_I)((QE_U)u >> 52) - 0x3ff;
  const QE_T m = QE_REAL((u & 0x000fffffffffffffLL) + c);
  *dk = QE_REAL(k + 0x4338000000000000LL) - 0x1.8p52; /* k as a double (exact: |k| < 2^51) */
  *f = m - 1.0;       /* exact (Sterbenz) */
}

/* log x, positive normal x. */
static inline QE_T QE_FN(qrhi_log_core)(QE_T x) {
  QE_T f, dk;
  QE_FN(qrhi_log_reduce)(x, &f, &dk);
  return QE_FN(qrhi_log_kernel)(f, dk);
}

/* log1p x for x in (-1, 1e300), in two branches the callers choose between:
 * near, sqrt(2)/2 - 1 <= x < sqrt(2) - 1: the kernel on f = x itself (1 + x is never
 * rounded: < 1 ulp, also near 0);
 * far, elsewhere: log(u), u = 1 + x, plus the first-order correction (x - (u - 1)) / u of
 * the rounding of u (fdlibm's s_log1p.c; u - 1 and x - (u - 1) are exact). */
#define QRHI_LOG1P_NEAR_LO (-0.2928932188134524) /* sqrt(2)/2 - 1 */
#define QRHI_LOG1P_NEAR_HI 0.414213562373095     /* sqrt(2) - 1, rounded down */
static inline QE_T QE_FN(qrhi_log1p_near)(QE_T x) { return QE_FN(qrhi_log_kernel)(x, 0.0 * x); }
static inline QE_T QE_FN(qrhi_log1p_far)(QE_T x) {
  const QE_T u = 1.0 + x;
  return QE_FN(qrhi_log_core)(u) + (x - (u - 1.0)) / u;
}

/* cbrt x, positive normal x (FreeBSD's s_cbrt.c, Bruce Evans): 1/3 of the exponent bits
 * for a 5-bit first guess t, a degree-4 polynomial in t^3/x to 23 bits, t rounded away from
 * zero to 23 bits, one Newton step to 53 bits (< 0.667 ulp there). The integer division of
 * the high word by 3 is a multiply-shift: hx / 3 = (hx * 0xAAAAAAAB) >> 33 for hx < 2^32. */
static inline QE_T QE_FN(qrhi_cbrt_core)(QE_T x) {
  const QE_I hx = (QE_I)((QE_U)QE_BITS(x) >> 32);
  const QE_I third = (QE_I)(((QE_U)hx * 0xAAAAAAABULL) >> 33);
  QE_T t = QE_REAL((third + 715094163LL) << 32); /* B1 = (1023 - 1023/3 - 0.0331) 2^20 */
  QE_T r = (t * t) * (t / x);
  t = t * ((1.87595182427177009643 + r * (-1.88497979543377169875 + r * 1.621429720105354466140)) +
           ((r * r) * r) * (-0.758397934778766047437 + r * 0.145996192886612446982));
  t = QE_REAL((QE_BITS(t) + 0x80000000LL) & -0x40000000LL); /* & 0xffffffffc0000000 */
  const QE_T s = t * t, w = t + t;
  r = x / s;
  r = (r - t) / (w + r);
  return t + t * r;
}
