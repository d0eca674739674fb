/* qrh_model.h - model descriptors, the registry and material setup.
 *
 * A model is a const descriptor (qrh_model_type): a stable name and integer id, one row
 * per parameter (name, unit, valid interval, meaning, example value), and its energy
 * functions. Two kinds:
 *   QRH_KIND_QR      W = W(J, l1, l2, l3, g12, g13, g23) in the QR variables of the
 *                    material's decomposition case; the core turns value, gradient and
 *                    Hessian into stresses and tangents (THEORY sections 4-5).
 *   QRH_KIND_DIRECT  classical models coded independently (invariants or principal
 *                    stretches) that return Kirchhoff stress and the Jaumann tangent of
 *                    their own; the core only rotates them.
 * Parameters are validated once, at qrh_material_init; the per-point path never
 * re-checks them.
 */
#ifndef QRH_MODEL_H
#define QRH_MODEL_H

#include "qrh_types.h"
#include "qrh_cases.h"

#ifdef __cplusplus
extern "C" {
#endif

#define QRH_MAX_PARAMS 32

/* Flags on a parameter's interval [lo, hi]. */
enum {
  QRH_PARAM_LO_OPEN = 1u,  /* lo excluded */
  QRH_PARAM_HI_OPEN = 2u,  /* hi excluded */
  QRH_PARAM_NONZERO = 4u   /* 0 excluded (e.g. Ogden exponents) */
};

typedef struct qrh_param_info {
  const char *name;     /* identifier used by the CLI, PROPS docs and fits: "mu" */
  const char *unit;     /* "kPa", "-", ... (a hint: the library is unit-agnostic) */
  double lo, hi;        /* valid interval; -HUGE_VAL / HUGE_VAL for unbounded */
  unsigned flags;       /* QRH_PARAM_* */
  double example;       /* realistic example value (soft tissue, kPa) */
  const char *meaning;  /* one line */
} qrh_param_info;

/* Volumetric energy U(J) shared by all models with a bulk modulus kappa. */
enum qrh_vol {
  QRH_VOL_QUADRATIC = 0, /* kappa/2 (J-1)^2        (default; Abaqus/CalculiX D1 = 2/kappa) */
  QRH_VOL_LOG = 1,       /* kappa/2 (ln J)^2 */
  QRH_VOL_SIMO = 2,      /* kappa/4 (J^2 - 1 - 2 ln J) */
  QRH_NVOL = 3
};
const char *qrh_vol_name(int vol);            /* "quadratic", "log", "simo" */
int qrh_vol_find(const char *name);           /* -1 when unknown */
/* U, dU/dJ, d2U/dJ2 (any may be NULL except U). J > 0. */
void qrh_vol_eval(int vol, double kappa, double J, double *U, double *dU, double *d2U);

enum qrh_kind { QRH_KIND_QR = 1, QRH_KIND_DIRECT = 2 };

typedef struct qrh_material qrh_material;
typedef struct qrh_model_type qrh_model_type;

/* QR kind: W and its gradient g[7] and Hessian H[49] (row major) in the QR variables
 * v = (J, l1, l2, l3, g12, g13, g23). g and H may be NULL when not wanted. */
typedef int (*qrh_energy_qr_fn)(const qrh_material *m, const double v[7], double *W,
                                double g[7], double H[49]);
/* DIRECT kind: energy W, Kirchhoff stress tau[6] and the tangent of the Jaumann rate of
 * Kirchhoff stress ctau[36] (= J * DDSDDE, engineering-shear columns) at F; ctau may be
 * NULL. F arrives in the material frame (the core passes F = R: the model must be
 * objective). */
typedef int (*qrh_response_fn)(const qrh_material *m, const double F[9], double *W,
                               double tau[6], double ctau[36]);

/* Optional fused form of a QR-kind energy that is separable in the QR variables
 * (THEORY.md section 6),
 *   W = U(J) + sum_i f_i(e_i) + sum_c h_c(g_c),   e_i = ln l_i (e1 + e2 + e3 = 0),
 *   c = 12, 13, 23 (g[0], g[1], g[2]).
 * The model returns W and the scalar derivatives below; the library assembles stress and
 * tangent from them in closed form (src/separable_t.h) instead of the generic chain rule
 * through dv and d2v. Only the deviatoric part of df enters (sum_i a_ij = 0), so a model
 * may return f_i' minus any common constant: f_i' - f_i'(0) keeps full relative accuracy
 * near l = 1. Must agree with the model's energy(); tests check both routes. */
typedef struct qrh_sep_terms {
  double W;
  double dU, d2U;       /* U'(J), U''(J) */
  double df[3], d2f[3]; /* f_i'(e_i) (up to a common constant), f_i''(e_i) */
  double dh[3], d2h[3]; /* h_c'(g_c), h_c''(g_c) */
} qrh_sep_terms;
/* tangent = 0: d2U, d2f, d2h need not be set. Returns QRH_OK or QRH_ERR_DOMAIN. */
typedef int (*qrh_separable_fn)(const qrh_material *m, double J, const double e[3],
                                const double g[3], int tangent, qrh_sep_terms *t);

/* Optional direct form of a QR-kind energy that does not depend on the decomposition case
 * (e.g. qr-neo-hookean: sum_ij Rbar_ij^2 = J^{-2/3} |R|^2): W, its gradient G = dW/dr and
 * Hessian Hr = d2W/dr2 (row major 6x6; NULL: not wanted) in r = (R11, R22, R33, R12,
 * R13, R23). The library then skips the parameter map. Must agree with energy() in every
 * case; tests check both routes. */
typedef int (*qrh_energy_r_fn)(const qrh_material *m, const double r[6], double *W,
                               double G[6], double Hr[36]);

struct qrh_model_type {
  const char *name;          /* stable id: lower case, hyphenated ("qr-separable") */
  int id;                    /* stable integer id used in UMAT PROPS(1) */
  int kind;                  /* enum qrh_kind */
  const char *summary;       /* one line */
  const char *energy_text;   /* the energy formula, plain text */
  int nparam;
  const qrh_param_info *param;
  int uses_vol;              /* 1 when the model has a volumetric term chosen by vol */
  /* Extra admissibility beyond per-parameter intervals (may be NULL). */
  int (*check)(const double *p, qrh_error *err);
  qrh_energy_qr_fn energy;       /* QRH_KIND_QR */
  qrh_response_fn response;      /* QRH_KIND_DIRECT */
  /* Complex-step instances of the same code (tests only; may be NULL). The complex
   * signatures are declared in src/qrh_cx.h; stored here type-erased. */
  void (*energy_cx)(void);
  void (*response_cx)(void);
  const void *config;        /* variant data shared by descriptors of one family */
  /* Optional fused form (QR kind, separable energies; may be NULL) and its complex
   * instance (type-erased like energy_cx). */
  qrh_separable_fn separable;
  void (*separable_cx)(void);
  /* Optional direct form W(R) (QR kind, case-independent energies; may be NULL) and its
   * complex instance. */
  qrh_energy_r_fn energy_r;
  void (*energy_r_cx)(void);
};

/* The registry: a NULL-terminated array of descriptors, in documentation order. */
extern const qrh_model_type *const qrh_models[];
int qrh_model_count(void);
/* The descriptors themselves (also reachable through qrh_models[] and qrh_model_find). */
extern const qrh_model_type qrh_model_neo_hookean;
extern const qrh_model_type qrh_model_mooney_rivlin;
extern const qrh_model_type qrh_model_yeoh;
extern const qrh_model_type qrh_model_ogden_1;
extern const qrh_model_type qrh_model_ogden_2;
extern const qrh_model_type qrh_model_ogden_3;
extern const qrh_model_type qrh_model_gent;
extern const qrh_model_type qrh_model_demiray;
extern const qrh_model_type qrh_model_qr_neo_hookean;
extern const qrh_model_type qrh_model_qr_mooney_rivlin;
extern const qrh_model_type qrh_model_qr_separable;
extern const qrh_model_type qrh_model_qr_separable_2;
extern const qrh_model_type qrh_model_qr_separable_3;
extern const qrh_model_type qrh_model_qr_separable_poly;
extern const qrh_model_type qrh_model_qr_separable_log;
extern const qrh_model_type qrh_model_qr_separable_aniso;
extern const qrh_model_type qrh_model_qr_separable_poly_aniso;
extern const qrh_model_type qrh_model_qr_separable_log_poly;
const qrh_model_type *qrh_model_find(const char *name);   /* NULL when unknown */
const qrh_model_type *qrh_model_by_id(int id);            /* NULL when unknown */

/* A material: model + validated parameters + decomposition case + options.
 * Plain data, set up once (qrh_material_init) and then shared read-only by any number
 * of threads. */
struct qrh_material {
  const qrh_model_type *type;
  const qrh_case *kase;         /* decomposition case (QR kind; default qrh_case_default) */
  qrh_case_shape shape;         /* derived from kase at init */
  int vol;                      /* enum qrh_vol */
  int qr_method;                /* enum qrh_qr_method */
  int has_axes;                 /* 1 when axes[] holds a material frame */
  double axes[9];               /* orthonormal A, columns = material axes in global */
  int nparam;
  double p[QRH_MAX_PARAMS];
};

/* Validate and set up. case_id may be NULL (default case); p has np entries in the order
 * of type->param. Errors: UNKNOWN_MODEL, UNKNOWN_CASE, PARAM_COUNT, PARAM_RANGE,
 * NONFINITE, each with a message naming parameter, value, interval and unit. */
int qrh_material_init(qrh_material *m, const char *model, const char *case_id,
                      const double *p, int np, qrh_error *err);
/* Same with a descriptor and case pointer. */
int qrh_material_setup(qrh_material *m, const qrh_model_type *type, const qrh_case *kase,
                       const double *p, int np, qrh_error *err);
/* Options (validated): volumetric function, QR method. */
int qrh_material_set_vol(qrh_material *m, int vol, qrh_error *err);
int qrh_material_set_qr_method(qrh_material *m, int method, qrh_error *err);
/* Material frame from two directions a (first axis) and b (in the 1-2 plane):
 * e1 = a/|a|, e2 = Gram-Schmidt of b, e3 = e1 x e2. Errors: ARG when a, b are parallel
 * or zero, NONFINITE. */
int qrh_material_set_axes(qrh_material *m, const double a[3], const double b[3],
                          qrh_error *err);

/* Check one parameter value against its row (used by init; public for tools). */
int qrh_param_check(const qrh_param_info *pi, double value, qrh_error *err);
/* Index of a parameter by name, -1 when absent. */
int qrh_param_index(const qrh_model_type *type, const char *name);

#ifdef __cplusplus
}
#endif
#endif
