/* model_instance.c - compiles one model file (QRH_MODEL_SOURCE, set by the Makefile to
 * models/NAME.c) twice, GSL's *_source.c pattern: first with QS = double, then with
 * QS = double _Complex and QFN(f) = f_cx (the complex-step instance). QRH_FIRST_PASS is 1
 * in the first pass only: the model's declarations (parameter enum, rows, descriptor) sit
 * in an `#if QRH_FIRST_PASS` block at the top of its file (qrhyper/model.h). Every
 * model file (every models/NAME.c but registry.c) is built this way; nothing else is needed to add one.
 * A model that declares a lane instance (QRH_MODEL_LANES_SEPARABLE or _QR_DIRECT,
 * qrhyper/model.h) is compiled three more times, QS a vector of 2, 4, 8 doubles, once per
 * instruction set (SSE2, AVX2, AVX-512; qrh_lane_begin.h), and its table fn##_lanes is
 * defined here. */
#ifndef QRH_MODEL_SOURCE
#error "QRH_MODEL_SOURCE (the model file) must be defined by the build"
#endif

#include <math.h>
#include <string.h>

#include "qrh_internal.h"
#include "qrh_vexp.h"

#define QRH_FIRST_PASS 1
#include "qrh_scalar.h"
#include "qrh_kit_t.h"
#include QRH_MODEL_SOURCE
#undef QRH_FIRST_PASS

#define QRH_FIRST_PASS 0
#define QRH_CX
#include "qrh_scalar.h"
#include "qrh_kit_t.h"
#include QRH_MODEL_SOURCE
#undef QRH_CX

#if defined(QRH_MODEL_LANES_SEPARABLE) || defined(QRH_MODEL_LANES_QR_DIRECT)
#if QRH_HAVE_LANES
#define QRH_LANE_PASS
#define QRH_LANE_BODY QRH_MODEL_SOURCE
#include "qrh_lane_isas.h"
#undef QRH_LANE_BODY
#if defined(__x86_64__) || defined(__i386__)
#define QRH_LANE_FN(f, isa) QRH_LCAT_(f, isa)
#else
#define QRH_LANE_FN(f, isa) NULL /* non-x86: the portable instance only */
#endif
#undef QRH_LANE_PASS
#if defined(QRH_MODEL_LANES_SEPARABLE)
static const qrhi_lane_fns QRH_LCAT_(QRH_MODEL_LANES_SEPARABLE, _lanes) = {
    .separable_sse2 = QRH_LCAT_(QRH_MODEL_LANES_SEPARABLE, _sse2),
    .separable_avx2 = QRH_LANE_FN(QRH_MODEL_LANES_SEPARABLE, _avx2),
    .separable_avx512 = QRH_LANE_FN(QRH_MODEL_LANES_SEPARABLE, _avx512)};
#else
static const qrhi_lane_fns QRH_LCAT_(QRH_MODEL_LANES_QR_DIRECT, _lanes) = {
    .qr_direct_sse2 = QRH_LCAT_(QRH_MODEL_LANES_QR_DIRECT, _sse2),
    .qr_direct_avx2 = QRH_LANE_FN(QRH_MODEL_LANES_QR_DIRECT, _avx2),
    .qr_direct_avx512 = QRH_LANE_FN(QRH_MODEL_LANES_QR_DIRECT, _avx512)};
#endif
#else /* no vector extensions: an empty table (the batched kernel uses the scalar path) */
#define QRH_LCAT2_(a, b) a##b
#define QRH_LCAT_(a, b) QRH_LCAT2_(a, b)
#if defined(QRH_MODEL_LANES_SEPARABLE)
static const qrhi_lane_fns QRH_LCAT_(QRH_MODEL_LANES_SEPARABLE, _lanes) = {NULL};
#else
static const qrhi_lane_fns QRH_LCAT_(QRH_MODEL_LANES_QR_DIRECT, _lanes) = {NULL};
#endif
#endif
#endif
