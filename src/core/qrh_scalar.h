/* qrh_scalar.h - scalar type of a kernel template (re-includable, no include guard).
 *
 * Kernels whose derivatives we verify by complex step are written once for the scalar
 * type QS and included twice: as double (names unchanged) and, with QRH_CX defined, as
 * double _Complex (names suffixed _cx). Inside a template use only these macros for
 * arithmetic that must stay analytic: QABS is the sign-based absolute value (|x| of the
 * real part times x's sign), never cabs; comparisons go through QRE.
 * QVEXP(n, x, e, em1): e^x and e^x - 1 of n arguments at once (src/core/qrh_vexp.h).
 * QLOG, QLOG1P and QCBRT of the double instance are the library's own (qrh_elem.h), the
 * same kernels as the lane instance's, so that the batched kernel matches the scalar path
 * bit for bit.
 * Parameters travel separately from the material (const QS *p: the model's parameters,
 * then kappa), so the complex instance takes complex parameters (complex step in
 * parameter space, used by the fitter) with the same qrh_material for the discrete data.
 * QSEPT is the record of the separable route (qrhyper/model.h).
 * With QRH_LANE_PASS defined (and QRH_LANE_ISA 0/1/2 for SSE2/AVX2/AVX-512) the scalar type is
 * a vector of QRH_LANE_N = 2/4/8 doubles, one point per lane (the lane instance,
 * qrhyper/model.h; QLI, QLU its masks and unsigned integers), names are suffixed
 * _sse2/_avx2/_avx512 and the functions come from qrh_lanes_t.h; QRE reads lane 0
 * (parameters only), and what has no lane version is left undefined.
 */
#undef QS
#undef QFN
#undef QRE
#undef QSQRT
#undef QEXP
#undef QLOG
#undef QLOG1P
#undef QEXPM1
#undef QPOW
#undef QCBRT
#undef QSINH
#undef QCOSH
#undef QABS
#undef QPOINT
#undef QSEPT
#undef QEXPM1_FAST
#undef QVEXP
#undef QRH_LANE_SUFFIX
#undef QRH_LANE_N
#undef QLI
#undef QLU
#if defined(QRH_LANE_PASS)
#if QRH_LANE_ISA == 2
#define QRH_LANE_SUFFIX _avx512
#define QRH_LANE_N 8
#define QS qrh_v8d
#define QLI qrh_v8i
#define QLU qrh_v8u
#define QSEPT qrh_sep_terms_v8
#elif QRH_LANE_ISA == 1
#define QRH_LANE_SUFFIX _avx2
#define QRH_LANE_N 4
#define QS qrh_v4d
#define QLI qrh_v4i
#define QLU qrh_v4u
#define QSEPT qrh_sep_terms_v4
#else
#define QRH_LANE_SUFFIX _sse2
#define QRH_LANE_N 2
#define QS qrh_v2d
#define QLI qrh_v2i
#define QLU qrh_v2u
#define QSEPT qrh_sep_terms_v2
#endif
#define QRH_LCAT2_(a, b) a##b
#define QRH_LCAT_(a, b) QRH_LCAT2_(a, b)
#define QFN(name) QRH_LCAT_(name, QRH_LANE_SUFFIX)
#define QRE(x) ((x)[0])
#define QSQRT QFN(qrhi_lane_sqrt)
#define QEXP QFN(qrhi_lane_exp)
#define QLOG QFN(qrhi_lane_log)
#define QLOG1P QFN(qrhi_lane_log1p)
#define QEXPM1 QFN(qrhi_lane_expm1)
#define QCBRT QFN(qrhi_lane_cbrt)
#define QVEXP QFN(qrhi_lane_vexp)
#elif defined(QRH_CX)
#include <complex.h>
#undef I /* complex.h's I would shadow our index names; use _Complex_I */
#define QS double _Complex
#define QFN(name) name##_cx
#define QRE(x) creal(x)
#define QSQRT csqrt
#define QEXP cexp
#define QLOG clog
#define QLOG1P(x) clog(1.0 + (x))
#define QEXPM1(x) (cexp(x) - 1.0)
#define QPOW cpow
#define QCBRT(x) cpow((x), 1.0 / 3.0)
#define QSINH csinh
#define QCOSH ccosh
#define QPOINT qrhi_point_cx
#define QSEPT qrh_sep_terms_cx
#define QVEXP qrhi_vexp_cx
#else
#include <math.h>
#include "qrh_elem.h"
#define QS double
#define QFN(name) name
#define QRE(x) (x)
#define QSQRT sqrt
#define QEXP exp
#define QLOG qrhi_elem_log
#define QLOG1P qrhi_elem_log1p
#define QEXPM1 expm1
#define QPOW pow
#define QCBRT qrhi_elem_cbrt
#define QSINH sinh
#define QCOSH cosh
#define QPOINT qrh_point
#define QSEPT qrh_sep_terms
#define QVEXP qrhi_vexp
#endif
#ifndef QRH_LANE_PASS
#define QABS(x) (QRE(x) < 0 ? -(x) : (x))
/* e^x - 1 (x a plain variable): expm1 where it matters, |x| < 1/2 (relative accuracy
 * near 0), else exp(x) - 1, which is within 3 ulp there and half the cost. */
#define QEXPM1_FAST(x) (QRE(x) < 0.5 && QRE(x) > -0.5 ? QEXPM1(x) : QEXP(x) - 1.0)
#endif
