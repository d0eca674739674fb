/* model_instance.c - compiles one model file (QRH_MODEL_SOURCE, set by the Makefile to
 * models/NAME.c) twice, GSL's *_source.c pattern: first with QS = double, then with
 * QS = double _Complex and QFN(f) = f_cx (the complex-step instance). QRH_FIRST_PASS is 1
 * in the first pass only: the model's declarations (parameter enum, rows, descriptor) sit
 * in an `#if QRH_FIRST_PASS` block at the top of its file (qrhyper/model.h). Every
 * model file (every models/NAME.c but registry.c) is built this way; nothing else is needed to add one. */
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
