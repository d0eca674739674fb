/* qrh_scalar.h - scalar type of a kernel template (re-includable, no include guard).
 *
 * Kernels whose derivatives we verify by complex step are written once for the scalar
 * type QS and included twice: as double (names unchanged) and, with QRH_CX defined, as
 * double _Complex (names suffixed _cx). Inside a template use only these macros for
 * arithmetic that must stay analytic: QABS is the sign-based absolute value (|x| of the
 * real part times x's sign), never cabs; comparisons go through QRE.
 * QVEXP(n, x, e, em1): e^x and e^x - 1 of n arguments at once (src/core/qrh_vexp.h).
 * Parameters travel separately from the material (const QS *p: the model's parameters,
 * then kappa), so the complex instance takes complex parameters (complex step in
 * parameter space, used by the fitter) with the same qrh_material for the discrete data.
 * QSEPT is the record of the separable route (qrhyper/model.h).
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
#ifdef QRH_CX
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
#define QS double
#define QFN(name) name
#define QRE(x) (x)
#define QSQRT sqrt
#define QEXP exp
#define QLOG log
#define QLOG1P log1p
#define QEXPM1 expm1
#define QPOW pow
#define QCBRT cbrt
#define QSINH sinh
#define QCOSH cosh
#define QPOINT qrh_point
#define QSEPT qrh_sep_terms
#define QVEXP qrhi_vexp
#endif
#define QABS(x) (QRE(x) < 0 ? -(x) : (x))
/* e^x - 1 (x a plain variable): expm1 where it matters, |x| < 1/2 (relative accuracy
 * near 0), else exp(x) - 1, which is within 3 ulp there and half the cost. */
#define QEXPM1_FAST(x) (QRE(x) < 0.5 && QRE(x) > -0.5 ? QEXPM1(x) : QEXP(x) - 1.0)
