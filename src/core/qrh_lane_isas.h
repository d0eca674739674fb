/* qrh_lane_isas.h - instantiate the lane template QRH_LANE_BODY (a header name, e.g.
 * "block_t.h" or a model file) once per instruction set: ISA 0 (SSE2 or the portable
 * vectors), and on x86 ISA 1 (AVX2) and 2 (AVX-512). Each instance stands in its own
 * qrh_lane_begin.h / qrh_lane_end.h region after qrh_scalar.h and qrh_lanes_t.h in lane
 * mode. Define QRH_LANE_PASS and QRH_LANE_BODY first; no include guard (block.c and
 * model_instance.c include it once each). */
#if !defined(QRH_LANE_PASS) || !defined(QRH_LANE_BODY)
#error "define QRH_LANE_PASS and QRH_LANE_BODY before including qrh_lane_isas.h"
#endif

#define QRH_LANE_ISA 0
#include "qrh_lane_begin.h"
#include "qrh_scalar.h"
#include "qrh_lanes_t.h"
#include QRH_LANE_BODY
#include "qrh_lane_end.h"
#undef QRH_LANE_ISA

#if defined(__x86_64__) || defined(__i386__)
#define QRH_LANE_ISA 1
#include "qrh_lane_begin.h"
#include "qrh_scalar.h"
#include "qrh_lanes_t.h"
#include QRH_LANE_BODY
#include "qrh_lane_end.h"
#undef QRH_LANE_ISA

#define QRH_LANE_ISA 2
#include "qrh_lane_begin.h"
#include "qrh_scalar.h"
#include "qrh_lanes_t.h"
#include QRH_LANE_BODY
#include "qrh_lane_end.h"
#undef QRH_LANE_ISA
#endif
