/* qrh_cx.h - complex-step instances of the kernels (internal; used by tests).
 * The same template code as the double path, compiled for double _Complex, so that
 * Im f(x + i h dx) / h gives derivatives to round-off (h = 1e-30). */
#ifndef QRH_CX_H
#define QRH_CX_H

#include <complex.h>
#undef I
#include "qrh_model.h"
#include "qrh_eval.h"

typedef double _Complex qrh_cx;

/* Mirror of qrh_point for the complex instance (same field names). */
typedef struct qrhi_point_cx {
  qrh_cx J, lambda[3], gamma[3], energy;
  qrh_cx Q[9], R[6];
  qrh_cx tau[6], cauchy[6], pk2[6];
  qrh_cx ddsdde[36], spatial[36], material[36];
} qrhi_point_cx;

/* Complex mirror of qrh_material: same fields, complex parameters, so model templates
 * read m->p[k], m->vol, m->shape identically in both instances. Built from a real
 * material by qrhi_material_cx_from with optional imaginary parts of the parameters
 * (complex step in parameter space: Im f / h = df/dp exactly). */
typedef struct qrhi_material_cx {
  const qrh_model_type *type;
  const qrh_case *kase;
  qrh_case_shape shape;
  int vol;
  int qr_method;
  int has_axes;
  double axes[9];
  int nparam;
  qrh_cx p[QRH_MAX_PARAMS];
} qrhi_material_cx;
/* p_im may be NULL (all zero). */
void qrhi_material_cx_from(const qrh_material *m, const double *p_im, qrhi_material_cx *out);

typedef int (*qrh_energy_qr_cx_fn)(const qrhi_material_cx *m, const qrh_cx v[7], qrh_cx *W,
                                   qrh_cx g[7], qrh_cx H[49]);
typedef int (*qrh_response_cx_fn)(const qrhi_material_cx *m, const qrh_cx F[9], qrh_cx *W,
                                  qrh_cx tau[6], qrh_cx ctau[36]);

/* Complex mirror of qrh_sep_terms and the separable energy signature. */
typedef struct qrhi_sep_terms_cx {
  qrh_cx W, dU, d2U, df[3], d2f[3], dh[3], d2h[3];
} qrhi_sep_terms_cx;
typedef int (*qrh_separable_cx_fn)(const qrhi_material_cx *m, qrh_cx J, const qrh_cx e[3],
                                   const qrh_cx g[3], int tangent, qrhi_sep_terms_cx *t);

typedef int (*qrh_energy_r_cx_fn)(const qrhi_material_cx *m, const qrh_cx r[6], qrh_cx *W,
                                  qrh_cx G[6], qrh_cx Hr[36]);

int qrhi_qr_gs_cx(const qrh_cx F[9], qrh_cx Q[9], qrh_cx r[6]);
void qrhi_case_params_cx(qrh_case_shape s, const qrh_cx r[6], qrh_cx v[7], qrh_cx dv[42],
                         qrh_cx d2v[252]);
/* Full point evaluation in complex arithmetic (Gram-Schmidt path only). */
int qrhi_eval_cx(const qrhi_material_cx *m, const qrh_cx F[9], unsigned want,
                 qrhi_point_cx *out, qrh_error *err);

#endif
