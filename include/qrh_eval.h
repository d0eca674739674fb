/* qrh_eval.h - stresses and consistent tangents at one material point
 * (THEORY.md sections 4 and 5).
 *
 * Pipeline for F (global frame, row major):
 *   1. material frame: Fm = A^T F A (A = material axes; identity by default)
 *   2. Fm = Q R (qrh_qr), J = det F
 *   3. QR kind: v = (J, l, g) from R by the material's case (qrh_case_params), model
 *      energy W(v) with gradient and Hessian, G = dW/dR, Kirchhoff stress in the Q frame
 *      tau^_ij = sum_{k>=j} G_ik R_jk (i <= j), Jaumann tangent in the Q frame exactly.
 *      DIRECT kind: the model's own response evaluated at F = R (objectivity).
 *   4. rotate with A Q to the global frame; sigma = tau / J; S = F^-1 tau F^-T;
 *      DDSDDE = ctau / J; spatial c = ctau - (stress terms); material = pull-back of c.
 * All tangents are exact (analytic); no finite differences in the library.
 */
#ifndef QRH_EVAL_H
#define QRH_EVAL_H

#include "qrh_types.h"
#include "qrh_model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What to compute (stress and energy are always computed). */
enum {
  QRH_WANT_DDSDDE = 1u,    /* Abaqus NLGEOM tangent: Jaumann rate of tau / J */
  QRH_WANT_SPATIAL = 2u,   /* spatial tangent c_ijkl (Truesdell rate of tau) */
  QRH_WANT_MATERIAL = 4u,  /* material tangent 2 dS/dC = dS/dE */
  QRH_WANT_ALL = 7u
};

/* Results at one point; all tensors in the global frame, canonical Voigt order. */
typedef struct qrh_point {
  double J;                 /* det F */
  double lambda[3];         /* tri-axial stretch of the distortion (Rbar_ii) */
  double gamma[3];          /* shear parameters g12, g13, g23 of the material's case */
  double energy;            /* W per unit reference volume */
  double Q[9];              /* Gram rotation (material frame) */
  double R[6];              /* upper-triangular factor, r[6] layout (material frame) */
  double tau[6];            /* Kirchhoff stress */
  double cauchy[6];         /* Cauchy stress sigma = tau / J */
  double pk2[6];            /* 2nd Piola-Kirchhoff stress S = F^-1 tau F^-T */
  double ddsdde[36];        /* if QRH_WANT_DDSDDE */
  double spatial[36];       /* if QRH_WANT_SPATIAL */
  double material[36];      /* if QRH_WANT_MATERIAL */
} qrh_point;

/* Evaluate at F (row major). Errors: NONFINITE, DOMAIN (det F <= 0, energy undefined),
 * LAPACK. On error *out is left fully defined (zero) and err names the reason. */
int qrh_eval(const qrh_material *m, const double F[9], unsigned want, qrh_point *out,
             qrh_error *err);

/* The UMAT path: Cauchy stress sigma[6] and, when ddsdde is non-NULL, the Abaqus NLGEOM
 * tangent (as qrh_eval's ddsdde), with the energy in *W (W may be NULL) and nothing
 * else: no qrh_point record, no PK2, separable models through their fused form. Agrees
 * with qrh_eval to round-off (tests/test_core_stress.c). Same errors as qrh_eval; on
 * error sigma, ddsdde and *W are zero. */
int qrh_eval_cauchy(const qrh_material *m, const double F[9], double *W, double sigma[6],
                    double ddsdde[36], qrh_error *err);

/* The total-Lagrangian UMAT path: from C (Voigt c[6], global frame) the 2nd
 * Piola-Kirchhoff stress S[6] and, when dSdE is non-NULL, the material tangent dS/dE
 * (as qrh_eval_C's material), with W (may be NULL), and nothing else. Agrees with
 * qrh_eval_C to round-off (tests/test_core_stress.c). Errors: NONFINITE, DOMAIN (C not
 * positive definite, energy undefined, overflow); on error S, dSdE and *W are zero. */
int qrh_eval_pk2(const qrh_material *m, const double c[6], double *W, double S[6],
                 double dSdE[36], qrh_error *err);

/* Many points through qrh_eval_cauchy: F is n x 9, W n (may be NULL), sigma n x 6,
 * ddsdde n x 36 (NULL: stress only). Stops at the first error, returns it with
 * *ifail = its index (n when all succeeded); points before it are filled. */
int qrh_eval_cauchy_many(const qrh_material *m, int n, const double *F, double *W,
                         double *sigma, double *ddsdde, int *ifail, qrh_error *err);

/* Total-Lagrangian evaluation from the right Cauchy-Green tensor C (Voigt c[6], global
 * frame): fills J, lambda, gamma, energy, R, pk2 and (if QRH_WANT_MATERIAL) material;
 * tau and cauchy are returned for the rotation-free representative F = R (Q = I).
 * Errors: NONFINITE, DOMAIN (C not positive definite). */
int qrh_eval_C(const qrh_material *m, const double c[6], unsigned want, qrh_point *out,
               qrh_error *err);

/* Many points: F is n x 9, results n records; stops at the first error and returns it
 * with *ifail = index of that point (n when all succeeded). */
int qrh_eval_many(const qrh_material *m, int n, const double *F, unsigned want,
                  qrh_point *out, int *ifail, qrh_error *err);

/* Tangent conversions (pure helpers, canonical Voigt with engineering-shear columns). */
/* c = ctau - 1/2 (d_ik t_jl + t_ik d_jl + d_il t_jk + t_il d_jk): Jaumann -> Truesdell. */
void qrh_tangent_jaumann_to_spatial(const double tau[6], const double ctau[36],
                                    double c[36]);
/* material = M(F^-1) c M(F^-1)^T (pull-back of a spatial tangent). */
void qrh_tangent_pull_back(const double Finv[9], const double c[36], double L[36]);

#ifdef __cplusplus
}
#endif
#endif
