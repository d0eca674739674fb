/* material.c - parameter validation and material setup (done once, never per point). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "qrh_internal.h"
#include "qrh_cx.h"

#include "qrh_scalar.h"
#include "qrh_vol_t.h"

static const char *const vol_names[QRH_NVOL] = {"quadratic", "log", "simo"};

const char *qrh_vol_name(int vol) {
  return vol >= 0 && vol < QRH_NVOL ? vol_names[vol] : "unknown";
}

int qrh_vol_find(const char *name) {
  for (int k = 0; name && k < QRH_NVOL; k++)
    if (strcmp(name, vol_names[k]) == 0) return k;
  return -1;
}

void qrh_vol_eval(int vol, double kappa, double J, double *U, double *dU, double *d2U) {
  qrhi_vol(vol, kappa, J, U, dU, d2U);
}

int qrh_model_count(void) {
  int n = 0;
  while (qrh_models[n]) n++;
  return n;
}

const qrh_model_type *qrh_model_find(const char *name) {
  for (int k = 0; name && qrh_models[k]; k++)
    if (strcmp(qrh_models[k]->name, name) == 0) return qrh_models[k];
  return NULL;
}

const qrh_model_type *qrh_model_by_id(int id) {
  for (int k = 0; qrh_models[k]; k++)
    if (qrh_models[k]->id == id) return qrh_models[k];
  return NULL;
}

int qrh_param_index(const qrh_model_type *type, const char *name) {
  for (int k = 0; type && name && k < type->nparam; k++)
    if (strcmp(type->param[k].name, name) == 0) return k;
  return -1;
}

/* "[0, inf)" style text of a parameter's interval. */
static void interval_text(const qrh_param_info *pi, char *buf, size_t len) {
  char lo[32], hi[32];
  if (isinf(pi->lo)) snprintf(lo, sizeof lo, "-inf"); else snprintf(lo, sizeof lo, "%g", pi->lo);
  if (isinf(pi->hi)) snprintf(hi, sizeof hi, "inf"); else snprintf(hi, sizeof hi, "%g", pi->hi);
  snprintf(buf, len, "%c%s, %s%c%s", (pi->flags & QRH_PARAM_LO_OPEN) || isinf(pi->lo) ? '(' : '[',
           lo, hi, (pi->flags & QRH_PARAM_HI_OPEN) || isinf(pi->hi) ? ')' : ']',
           (pi->flags & QRH_PARAM_NONZERO) ? " excluding 0" : "");
}

/* The message text is formatted only on failure: the UMAT decodes PROPS at every call. */
int qrh_param_check(const qrh_param_info *pi, double x, qrh_error *err) {
  char iv[96];
  if (!isfinite(x)) {
    interval_text(pi, iv, sizeof iv);
    return qrh_error_set(err, QRH_ERR_NONFINITE, "parameter %s = %g is not finite (valid %s %s)",
                         pi->name, x, iv, pi->unit);
  }
  int ok = x >= pi->lo && x <= pi->hi;
  if ((pi->flags & QRH_PARAM_LO_OPEN) && x == pi->lo) ok = 0;
  if ((pi->flags & QRH_PARAM_HI_OPEN) && x == pi->hi) ok = 0;
  if ((pi->flags & QRH_PARAM_NONZERO) && x == 0.0) ok = 0;
  if (!ok) {
    interval_text(pi, iv, sizeof iv);
    return qrh_error_set(err, QRH_ERR_PARAM_RANGE, "parameter %s = %g %s is outside %s (%s)",
                         pi->name, x, pi->unit, iv, pi->meaning);
  }
  return QRH_OK;
}

int qrh_material_setup(qrh_material *m, const qrh_model_type *type, const qrh_case *kase,
                       const double *p, int np, qrh_error *err) {
  if (!m) return qrh_error_set(err, QRH_ERR_ARG, "qrh_material_setup: NULL material");
  memset(m, 0, sizeof *m);
  if (!type) return qrh_error_set(err, QRH_ERR_UNKNOWN_MODEL, "no model given");
  if (np != type->nparam)
    return qrh_error_set(err, QRH_ERR_PARAM_COUNT, "model %s takes %d parameters, got %d",
                         type->name, type->nparam, np);
  if (np > 0 && !p) return qrh_error_set(err, QRH_ERR_ARG, "NULL parameter array");
  for (int k = 0; k < np; k++) {
    int st = qrh_param_check(&type->param[k], p[k], err);
    if (st != QRH_OK) return st;
  }
  if (type->check) {
    int st = type->check(p, err);
    if (st != QRH_OK) return st;
  }
  m->type = type;
  m->kase = kase ? kase : qrh_case_default();
  m->shape = qrh_case_shape_of(m->kase);
  m->vol = QRH_VOL_QUADRATIC;
  m->qr_method = QRH_QR_GRAM_SCHMIDT;
  m->nparam = np;
  for (int k = 0; k < np; k++) m->p[k] = p[k];
  return QRH_OK;
}

int qrh_material_init(qrh_material *m, const char *model, const char *case_id,
                      const double *p, int np, qrh_error *err) {
  const qrh_model_type *type = qrh_model_find(model);
  if (!type) {
    if (m) memset(m, 0, sizeof *m);
    return qrh_error_set(err, QRH_ERR_UNKNOWN_MODEL,
                         "unknown model '%s' (see `qrhyper models`)", model ? model : "(null)");
  }
  const qrh_case *c = NULL;
  if (case_id) {
    int st = qrh_case_lookup(case_id, &c, err);
    if (st != QRH_OK) {
      if (m) memset(m, 0, sizeof *m);
      return st;
    }
  }
  return qrh_material_setup(m, type, c, p, np, err);
}

int qrh_material_set_vol(qrh_material *m, int vol, qrh_error *err) {
  if (!m) return qrh_error_set(err, QRH_ERR_ARG, "NULL material");
  if (vol < 0 || vol >= QRH_NVOL)
    return qrh_error_set(err, QRH_ERR_ARG,
                         "unknown volumetric function %d (0 quadratic, 1 log, 2 simo)", vol);
  m->vol = vol;
  return QRH_OK;
}

int qrh_material_set_qr_method(qrh_material *m, int method, qrh_error *err) {
  if (!m) return qrh_error_set(err, QRH_ERR_ARG, "NULL material");
  if (method != QRH_QR_GRAM_SCHMIDT && method != QRH_QR_LAPACK)
    return qrh_error_set(err, QRH_ERR_ARG, "unknown QR method %d (0 Gram-Schmidt, 1 LAPACK)",
                         method);
  m->qr_method = method;
  return QRH_OK;
}

int qrh_material_set_axes(qrh_material *m, const double a[3], const double b[3],
                          qrh_error *err) {
  if (!m || !a || !b) return qrh_error_set(err, QRH_ERR_ARG, "NULL argument");
  if (!qrhi_all_finite(a, 3) || !qrhi_all_finite(b, 3))
    return qrh_error_set(err, QRH_ERR_NONFINITE, "material axis with a NaN or Inf entry");
  double na = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(na > 0)) return qrh_error_set(err, QRH_ERR_ARG, "material axis a is zero");
  double e1[3] = {a[0] / na, a[1] / na, a[2] / na};
  double d = e1[0] * b[0] + e1[1] * b[1] + e1[2] * b[2];
  double e2[3] = {b[0] - d * e1[0], b[1] - d * e1[1], b[2] - d * e1[2]};
  double nb = sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
  double n2 = sqrt(e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2]);
  if (!(n2 > 1e-8 * nb))
    return qrh_error_set(err, QRH_ERR_ARG, "material axes a and b are parallel or b is zero");
  for (int k = 0; k < 3; k++) e2[k] /= n2;
  double e3[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2],
                  e1[0] * e2[1] - e1[1] * e2[0]};
  for (int i = 0; i < 3; i++) {
    m->axes[3 * i + 0] = e1[i];
    m->axes[3 * i + 1] = e2[i];
    m->axes[3 * i + 2] = e3[i];
  }
  m->has_axes = 1;
  return QRH_OK;
}

void qrhi_material_cx_from(const qrh_material *m, const double *p_im, qrhi_material_cx *out) {
  out->type = m->type;
  out->kase = m->kase;
  out->shape = m->shape;
  out->vol = m->vol;
  out->qr_method = m->qr_method;
  out->has_axes = m->has_axes;
  memcpy(out->axes, m->axes, sizeof out->axes);
  out->nparam = m->nparam;
  for (int k = 0; k < QRH_MAX_PARAMS; k++)
    out->p[k] = m->p[k] + (p_im && k < m->nparam ? p_im[k] : 0.0) * _Complex_I;
}
