/* qrhyper.h - umbrella header of qrhyper, hyperelastic models built on the
 * upper-triangular (QR) decomposition of the deformation gradient.
 * See README.md for the API overview and THEORY.md references in each header. */
#ifndef QRHYPER_H
#define QRHYPER_H

#define QRH_VERSION_MAJOR 0
#define QRH_VERSION_MINOR 2
#define QRH_VERSION_PATCH 0
#define QRH_VERSION_STRING "0.2.0"

#include "qrh_types.h"
#include "qrh_kinematics.h"
#include "qrh_cases.h"
#include "qrh_model.h"
#include "qrh_eval.h"
#include "qrh_moduli.h"
#include "qrh_fit.h"
#include "qrh_driver.h"

#ifdef __cplusplus
extern "C" {
#endif
/* Version of the library actually linked (compare with QRH_VERSION_STRING). */
const char *qrh_version(void);
#ifdef __cplusplus
}
#endif
#endif
