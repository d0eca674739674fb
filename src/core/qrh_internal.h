/* qrh_internal.h - declarations shared inside the library (not installed).
 * Internal names use the qrhi_ prefix and are not exported from libqrhyper.so. */
#ifndef QRH_INTERNAL_H
#define QRH_INTERNAL_H

#include "qrh_types.h"
#include "qrh_kinematics.h"
#include "qrh_cases.h"
#include "qrh_model.h"
#include "qrh_eval.h"

/* det F <= QRH_SINGULAR_TOL |f1||f2||f3| (Hadamard's bound) counts as det F <= 0: such a
 * determinant has no correct digit in double precision. */
#define QRH_SINGULAR_TOL (64 * 2.220446049250313e-16)

/* Full unrolling of the kernels' fixed-size loops (GCC >= 8; a hint, no-op elsewhere). */
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 8
#define QRH_PRAGMA(x) _Pragma(#x)
#define QRH_UNROLL(n) QRH_PRAGMA(GCC unroll n)
#else
#define QRH_UNROLL(n)
#endif

/* Real instances of the kernel templates. */
int qrhi_qr_gs(const double F[9], double Q[9], double r[6]);
int qrhi_qr_lapack(const double F[9], double Q[9], double r[6]);
void qrhi_case_params(qrh_case_shape s, const double r[6], double v[7], double dv[42],
                      double d2v[252]);
int qrhi_eval(const qrh_material *m, const double F[9], unsigned want, qrh_point *out,
              qrh_error *err);
/* Evaluate the model at F = R in the material Q frame: energy, QR variables, Kirchhoff
 * stress tau_hat and (if ctau non-NULL) the Jaumann tangent J*DDSDDE, all in the Q frame. */
int qrhi_eval_qframe(const qrh_material *m, const double r[6], double *W, double v[7],
                     double tau[6], double ctau[36]);

/* The generic route only (v non-NULL), bypassing a model's fused separable form: the
 * reference the fused route is tested against. */
int qrhi_eval_qframe_generic(const qrh_material *m, const double r[6], double *W,
                             double v[7], double tau[6], double ctau[36]);

/* DDSDDE at F = I in the material frame (axes ignored), src/moduli.c. */
int qrhi_identity_tangent(const qrh_material *m, double D[36], qrh_error *err);

/* Dense helpers. */
void qrhi_sym_push(const double A[9], double M[36]);
void qrhi_tangent_rotate(const double M[36], const double t[36], double out[36]);
void qrhi_tangent_rotate_sym(const double M[36], const double t[36], double s, double out[36]);
void qrhi_mat3_mul(const double a[9], const double b[9], double c[9]);
void qrhi_mat3_transpose(const double a[9], double t[9]);
void qrhi_upper_inverse(const double r[6], double rinv[9]);
void qrhi_sym6_mul(const double M[36], const double x[6], double y[6]);
int qrhi_all_finite(const double *x, int n);
void qrhi_jaumann_to_spatial(const double tau[6], const double ctau[36], double c[36]);

#endif
