/* model_impl.h - what a model file needs (internal).
 *
 * Pattern of a model file models/NAME.c (one file per energy family):
 *
 *   #ifndef QRH_TEMPLATE_PASS
 *   #include "model_impl.h"
 *   #define QRH_TEMPLATE_PASS
 *   #include "qrh_scalar.h"          // pass 1: double
 *   #include "NAME.c"
 *   #define QRH_CX
 *   #include "qrh_scalar.h"          // pass 2: double _Complex (complex-step tests)
 *   #include "NAME.c"
 *   #undef QRH_CX
 *   #undef QRH_TEMPLATE_PASS
 *   ... parameter table and const qrh_model_type descriptor(s) ...
 *   #else
 *   ... energy code written once with QS / QFN / QSQRT ... (see src/qrh_scalar.h)
 *   #endif
 *
 * The descriptor points .energy (or .response) at the double instance and
 * .energy_cx (.response_cx) at the complex one through QRH_CX_FN.
 */
#ifndef QRH_MODEL_IMPL_H
#define QRH_MODEL_IMPL_H

#include <math.h>
#include <string.h>

#include "qrh_internal.h"
#include "qrh_cx.h"
#include "qrh_vexp.h"

#define QRH_CX_FN(f) ((void (*)(void))(f))
#define QRH_INF HUGE_VAL

#endif
