/* lm.c - Levenberg-Marquardt fit of model parameters to test curves (qrhyper.h: qrh_fit_run).
 *
 * Objective: f(p) = sum_m w_m sum_i (P_m(x_i; p) - y_i)^2 over the given modes, residuals
 * r_i = sqrt(w_m) (P - y). Parameters are mapped to unconstrained u (THEORY section 6
 * admissibility, intervals of the registry rows):
 *   (lo, inf)  p = lo + e^u      (-inf, hi)  p = hi - e^u
 *   (lo, hi)   p = lo + (hi - lo) / (1 + e^-u)      (-inf, inf)  p = u
 *   NONZERO with lo < 0 < hi: the sign of the start is kept (interval (0, hi) or (lo, 0)).
 * Every trial point goes through qrh_material_setup (intervals and the model's check);
 * an inadmissible or non-evaluable trial is rejected like an uphill step.
 * Exact Jacobian dr/du = sqrt(w) dP/dp dp/du (qrh_fit_response: complex step +
 * implicit lateral-stretch derivative). Step: the damped, Marquardt-scaled least-squares
 * problem [J; sqrt(lambda) D] d = [-r; 0] solved by LAPACK dgels (QR); damping update of
 * Nielsen (1999). Parameters whose Jacobian column vanishes at every start (e.g. kappa at
 * J = 1) are dropped and held. */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "qrh_internal.h"

extern void dgels_(const char *trans, const int *m, const int *n, const int *nrhs, double *a,
                   const int *lda, double *b, const int *ldb, double *work, const int *lwork,
                   int *info);

enum { T_ID = 0, T_LO, T_HI, T_BOX };

typedef struct {
  int kind;
  double lo, hi;
} xform;

typedef struct {
  const qrh_fit_problem *pb;
  int np, nf, mtot;
  int idx[QRH_MAX_PARAMS];   /* free parameter k -> parameter index */
  int state[QRH_MAX_PARAMS];
  double hold[QRH_MAX_PARAMS];
  xform xf[QRH_MAX_PARAMS];  /* per parameter index */
  double *r, *Jm, *rt, *A, *b, *work;  /* work arrays */
  int lwork;
} lm_ctx;

void qrh_fit_problem_init(qrh_fit_problem *pb, const qrh_model_type *type) {
  memset(pb, 0, sizeof *pb);
  pb->type = type;
  pb->vol = QRH_VOL_QUADRATIC;
  for (int m = 0; m < QRH_FIT_NMODES; m++) pb->weight[m] = 1.0;
  pb->max_iter = 300;
  pb->nstarts = 6;
}

static double to_p(const xform *t, double u) {
  switch (t->kind) {
    case T_LO: return t->lo + exp(u);
    case T_HI: return t->hi - exp(u);
    case T_BOX: return t->lo + (t->hi - t->lo) / (1.0 + exp(-u));
    default: return u;
  }
}
static double dp_du(const xform *t, double u) {
  switch (t->kind) {
    case T_LO: return exp(u);
    case T_HI: return -exp(u);
    case T_BOX: {
      double s = 1.0 / (1.0 + exp(-u));
      return (t->hi - t->lo) * s * (1.0 - s);
    }
    default: return 1.0;
  }
}
/* u of p; p strictly inside the effective interval (caller nudges). */
static double to_u(const xform *t, double p) {
  switch (t->kind) {
    case T_LO: return log(p - t->lo);
    case T_HI: return log(t->hi - p);
    case T_BOX: return log((p - t->lo) / (t->hi - p));
    default: return p;
  }
}

/* Effective interval and transform for parameter info pi at start value p; moves p
 * strictly inside when it sits on a closed bound. */
static void make_xform(const qrh_param_info *pi, double *p, xform *t) {
  double lo = pi->lo, hi = pi->hi;
  if ((pi->flags & QRH_PARAM_NONZERO) && lo < 0 && hi > 0) {
    if (*p >= 0) lo = 0;
    else hi = 0;
  }
  int flo = isfinite(lo), fhi = isfinite(hi);
  t->lo = lo, t->hi = hi;
  t->kind = flo && fhi ? T_BOX : flo ? T_LO : fhi ? T_HI : T_ID;
  double span = flo && fhi ? hi - lo : 1.0;
  double eps = 1e-6 * (fabs(*p) > 0 ? fabs(*p) : 1.0);
  if (eps > 1e-3 * span) eps = 1e-3 * span;
  if (flo && *p <= lo) *p = lo + eps;
  if (fhi && *p >= hi) *p = hi - eps;
}

/* Full parameter vector from u. */
static void params_of(const lm_ctx *c, const double *u, double *p) {
  for (int j = 0; j < c->np; j++) p[j] = c->hold[j];
  for (int k = 0; k < c->nf; k++) p[c->idx[k]] = to_p(&c->xf[c->idx[k]], u[k]);
}

static int make_material(const qrh_fit_problem *pb, const double *p, qrh_material *m,
                         qrh_error *err) {
  int st = qrh_material_setup(m, pb->type, pb->kase, p, qrh_model_nparam(pb->type), err);
  if (st == QRH_OK) st = qrh_material_set_vol(m, pb->vol, err);
  return st;
}

/* Residuals r (mtot) and, if Jm != NULL, the Jacobian (column-major mtot x nf) w.r.t. u.
 * With all_cols, Jm has np columns (one per parameter, derivative w.r.t. p) instead. */
static int residuals(const lm_ctx *c, const double *p, const double *u, double *r,
                     double *Jm, int all_cols, qrh_error *err) {
  const qrh_fit_problem *pb = c->pb;
  qrh_material m;
  int st = make_material(pb, p, &m, err);
  if (st != QRH_OK) return st;
  unsigned long mask = 0;
  if (all_cols)
    for (int j = 0; j < c->np; j++) mask |= 1ul << j;
  else
    for (int k = 0; k < c->nf; k++) mask |= 1ul << c->idx[k];
  double dP[QRH_MAX_PARAMS];
  int i = 0;
  for (int md = 0; md < QRH_FIT_NMODES; md++) {
    const qrh_fit_data *d = pb->data[md];
    if (!d) continue;
    double sw = sqrt(pb->weight[md]);
    for (int q = 0; q < d->n; q++, i++) {
      double P;
      st = qrh_fit_response(&m, md, d->x[q], Jm ? mask : 0, &P, Jm ? dP : NULL, err);
      if (st != QRH_OK) return st;
      r[i] = sw * (P - d->y[q]);
      if (!isfinite(r[i])) return qrhi_error_set(err, QRH_ERR_DOMAIN, "non-finite residual");
      if (Jm) {
        if (all_cols)
          for (int j = 0; j < c->np; j++) Jm[(size_t)j * c->mtot + i] = sw * dP[j];
        else
          for (int k = 0; k < c->nf; k++)
            Jm[(size_t)k * c->mtot + i] = sw * dP[c->idx[k]] * dp_du(&c->xf[c->idx[k]], u[k]);
      }
    }
  }
  return QRH_OK;
}

static double sumsq(const double *r, int n) {
  double s = 0;
  for (int i = 0; i < n; i++) s += r[i] * r[i];
  return s;
}

typedef struct {
  double cost;
  int iter, conv;
  char reason[96];
} lm_out;

/* One LM run from u (in/out). */
static int lm_run(lm_ctx *c, double *u, lm_out *o, qrh_error *err) {
  const int m = c->mtot, n = c->nf, mr = m + n;
  double p[QRH_MAX_PARAMS], un[QRH_MAX_PARAMS], D[QRH_MAX_PARAMS], d[QRH_MAX_PARAMS];
  params_of(c, u, p);
  int st = residuals(c, p, u, c->r, c->Jm, 0, err);
  if (st != QRH_OK) return st;
  double cost = sumsq(c->r, m), lambda = 1e-3, nu = 2;
  for (int k = 0; k < n; k++) D[k] = 0;
  o->iter = 0;
  o->conv = 0;
  snprintf(o->reason, sizeof o->reason, "iteration limit");
  for (int it = 0; it < c->pb->max_iter; it++) {
    /* Marquardt scaling and the gradient test (cosine between r and the columns) */
    double rn = sqrt(cost), gmax = 0;
    for (int k = 0; k < n; k++) {
      double cn = 0, g = 0;
      for (int i = 0; i < m; i++) {
        double v = c->Jm[(size_t)k * m + i];
        cn += v * v;
        g += v * c->r[i];
      }
      cn = sqrt(cn);
      if (cn > D[k]) D[k] = cn;
      if (cn > 0 && rn > 0 && fabs(g) / (cn * rn) > gmax) gmax = fabs(g) / (cn * rn);
    }
    if (rn == 0 || gmax <= 1e-9) {
      o->conv = 1;
      snprintf(o->reason, sizeof o->reason, "gradient test (cosine %.2g)", gmax);
      break;
    }
    int accepted = 0;
    double costn = 0, pred = 0, dnorm = 0, unorm = 0;
    while (!accepted && lambda < 1e30) {
      /* [J; sqrt(lambda) D] d = [-r; 0], column-major, leading dimension mr */
      for (int k = 0; k < n; k++) {
        for (int i = 0; i < m; i++) c->A[(size_t)k * mr + i] = c->Jm[(size_t)k * m + i];
        for (int q = 0; q < n; q++)
          c->A[(size_t)k * mr + m + q] = q == k ? sqrt(lambda) * (D[k] > 0 ? D[k] : 1.0) : 0.0;
      }
      for (int i = 0; i < m; i++) c->b[i] = -c->r[i];
      for (int q = 0; q < n; q++) c->b[m + q] = 0;
      int one = 1, info = 0;
      dgels_("N", &mr, &n, &one, c->A, &mr, c->b, &mr, c->work, &c->lwork, &info);
      if (info != 0) {
        lambda *= nu, nu *= 2;
        continue;
      }
      int ok = 1;
      for (int k = 0; k < n; k++) {
        d[k] = c->b[k];
        un[k] = u[k] + d[k];
        if (!isfinite(un[k]) || fabs(un[k]) > 700) ok = 0;
      }
      /* predicted reduction: |r|^2 - |r + J d|^2 */
      double lin = 0;
      for (int i = 0; i < m; i++) {
        double v = c->r[i];
        for (int k = 0; k < n; k++) v += c->Jm[(size_t)k * m + i] * d[k];
        lin += v * v;
      }
      pred = cost - lin;
      double pn[QRH_MAX_PARAMS];
      if (ok) {
        params_of(c, un, pn);
        qrh_error e2;
        ok = residuals(c, pn, un, c->rt, NULL, 0, &e2) == QRH_OK;
      }
      if (ok) {
        costn = sumsq(c->rt, m);
        ok = costn < cost;
      }
      if (!ok) {
        lambda *= nu, nu *= 2;
        continue;
      }
      accepted = 1;
      double rho = pred > 0 ? (cost - costn) / pred : 0;
      double f = 1.0 - pow(2 * rho - 1, 3);
      lambda *= f > 1.0 / 3 ? f : 1.0 / 3;
      if (lambda < 1e-15) lambda = 1e-15;
      nu = 2;
      dnorm = unorm = 0;
      for (int k = 0; k < n; k++) {
        double s = D[k] > 0 ? D[k] : 1.0;
        dnorm += s * s * d[k] * d[k];
        unorm += s * s * u[k] * u[k];
      }
    }
    o->iter = it + 1;
    if (!accepted) {
      o->conv = gmax <= 1e-6;
      snprintf(o->reason, sizeof o->reason, "no downhill step (damping limit, cosine %.2g)", gmax);
      break;
    }
    double red = cost - costn;
    memcpy(u, un, sizeof(double) * (size_t)n);
    cost = costn;
    params_of(c, u, p);
    st = residuals(c, p, u, c->r, c->Jm, 0, err);
    if (st != QRH_OK) return st;
    if (red <= 1e-13 * cost && pred <= 1e-13 * cost) {
      o->conv = 1;
      snprintf(o->reason, sizeof o->reason, "relative cost reduction < 1e-13");
      break;
    }
    if (sqrt(dnorm) <= 1e-11 * (sqrt(unorm) + 1e-11)) {
      o->conv = 1;
      snprintf(o->reason, sizeof o->reason, "relative step < 1e-11");
      break;
    }
  }
  o->cost = cost;
  return QRH_OK;
}

/* Initial slope of a curve: least squares through the origin over the smallest strains. */
static double data_slope(const qrh_fit_data *d) {
  if (!d) return 0;
  double sx = 0, sy = 0;
  int k = d->n / 4 > 3 ? d->n / 4 : 3;
  /* the k points of smallest |strain| (simple selection, n is small) */
  int used[4096] = {0};
  if (d->n > 4096) return 0;
  for (int t = 0; t < k && t < d->n; t++) {
    int best = -1;
    double bv = HUGE_VAL;
    for (int i = 0; i < d->n; i++) {
      double e = fabs(d->mode == QRH_FIT_SHEAR ? d->x[i] : d->x[i] - 1.0);
      if (!used[i] && e < bv) bv = e, best = i;
    }
    used[best] = 1;
    double e = d->mode == QRH_FIT_SHEAR ? d->x[best] : d->x[best] - 1.0;
    sx += e * e;
    sy += e * d->y[best];
  }
  return sx > 0 ? sy / sx : 0;
}

static int is_stress_unit(const char *u) { return u && strstr(u, "Pa") != NULL; }

int qrh_fit_run(const qrh_fit_problem *pb, qrh_fit_result *res, qrh_error *err) {
  if (!pb || !pb->type || !res) return qrhi_error_set(err, QRH_ERR_ARG, "qrh_fit_run: NULL argument");
  memset(res, 0, sizeof *res);
  const qrh_model_type *T = pb->type;
  if (!qrhi_model_has_cx(T)) /* the exact Jacobian is a complex step in the parameters */
    return qrhi_error_set(err, QRH_ERR_UNSUPPORTED,
                          "model %s has no complex-step instance: qrh_fit_run needs it for the "
                          "exact Jacobian",
                          T->name);
  lm_ctx c;
  memset(&c, 0, sizeof c);
  c.pb = pb;
  c.np = qrh_model_nparam(T);
  res->np = c.np;
  if (c.np > (int)(8 * sizeof(unsigned long)) || c.np > QRH_MAX_PARAMS)
    return qrhi_error_set(err, QRH_ERR_ARG, "qrh_fit_run: too many parameters (%d)", c.np);
  for (int md = 0; md < QRH_FIT_NMODES; md++)
    if (pb->data[md]) {
      if (pb->data[md]->mode != md || pb->data[md]->n < 3)
        return qrhi_error_set(err, QRH_ERR_ARG, "qrh_fit_run: %s data malformed", qrh_fit_mode_name(md));
      if (!(pb->weight[md] > 0) || !isfinite(pb->weight[md]))
        return qrhi_error_set(err, QRH_ERR_ARG, "weight of %s = %g must be finite and > 0",
                             qrh_fit_mode_name(md), pb->weight[md]);
      c.mtot += pb->data[md]->n;
      res->npts[md] = pb->data[md]->n;
    }
  if (c.mtot == 0) return qrhi_error_set(err, QRH_ERR_ARG, "qrh_fit_run: no data (give at least one mode)");
  int nst = pb->nstarts < 1 ? 1 : pb->nstarts > QRH_FIT_MAX_STARTS ? QRH_FIT_MAX_STARTS : pb->nstarts;

  /* base point: example values, caller's starts, fixed values */
  double base[QRH_MAX_PARAMS];
  for (int j = 0; j < c.np; j++) {
    const qrh_param_info *pi = qrh_model_param(T, j);
    base[j] = pb->fixed[j] ? pb->fix_value[j] : pb->has_start[j] ? pb->start[j] : pi->example;
    int st = qrh_param_check(pi, base[j], err);
    if (st != QRH_OK) return st;
    c.state[j] = pb->fixed[j] ? QRH_FIT_FIXED : QRH_FIT_FREE;
    c.hold[j] = base[j];
  }
  {
    qrh_material mb;
    int st = make_material(pb, base, &mb, err);
    if (st != QRH_OK) return st;
  }

  /* modulus scale from the data's initial slopes vs the model's small-strain moduli */
  double scale = 1.0;
  {
    qrh_material mb;
    double G0 = 0, E0 = 0;
    make_material(pb, base, &mb, NULL);
    if (qrh_fit_small_strain(&mb, &G0, &E0, NULL) == QRH_OK) {
      double cs = 0, cu = 0, su = 0;
      int nu_ = 0;
      if (pb->data[QRH_FIT_SHEAR] && G0 > 0) cs = data_slope(pb->data[QRH_FIT_SHEAR]) / G0;
      for (int md = 0; md < 2; md++)
        if (pb->data[md] && E0 > 0) su += data_slope(pb->data[md]) / E0, nu_++;
      if (nu_) cu = su / nu_;
      if (cs > 0 && cu > 0) scale = sqrt(cs * cu);
      else if (cs > 0) scale = cs;
      else if (cu > 0) scale = cu;
      if (!(scale > 1e-8 && scale < 1e8)) scale = 1.0;
    }
  }

  /* deterministic starts */
  double starts[QRH_FIT_MAX_STARTS][QRH_MAX_PARAMS];
  int ns = 0;
  static const double shape_f[QRH_FIT_MAX_STARTS] = {1, 0.25, 4, 1, 0.25, 1, 4, 1};
  static const int flip[QRH_FIT_MAX_STARTS] = {0, 0, 0, 1, 1, 0, 1, 0};
  static const double mod_f[QRH_FIT_MAX_STARTS] = {1, 1, 1, 1, 1, 0, 1, 0.1};
  for (int s = 0; s < QRH_FIT_MAX_STARTS && ns < nst; s++) {
    double *q = starts[ns];
    for (int j = 0; j < c.np; j++) {
      const qrh_param_info *pi = qrh_model_param(T, j);
      q[j] = base[j];
      if (c.state[j] != QRH_FIT_FREE || pb->has_start[j]) continue;
      double v = base[j];
      if (is_stress_unit(pi->unit)) v *= mod_f[s] > 0 ? scale * mod_f[s] : 1.0;
      else {
        v *= shape_f[s];
        if (flip[s] && (pi->flags & QRH_PARAM_NONZERO)) v = -v;
      }
      if (qrh_param_check(pi, v, NULL) == QRH_OK) q[j] = v;
    }
    qrh_material mt;
    if (make_material(pb, q, &mt, NULL) != QRH_OK) continue;
    int dup = 0;
    for (int t = 0; t < ns && !dup; t++) dup = memcmp(starts[t], q, sizeof(double) * (size_t)c.np) == 0;
    if (!dup) ns++;
  }
  if (ns == 0) return qrhi_error_set(err, QRH_ERR_NOCONV, "no admissible starting point");

  c.r = malloc(sizeof(double) * (size_t)c.mtot);
  c.rt = malloc(sizeof(double) * (size_t)c.mtot);
  c.Jm = malloc(sizeof(double) * (size_t)c.mtot * (size_t)c.np);
  c.A = malloc(sizeof(double) * (size_t)(c.mtot + c.np) * (size_t)c.np);
  c.b = malloc(sizeof(double) * (size_t)(c.mtot + c.np));
  int st = QRH_OK;
  if (!c.r || !c.rt || !c.Jm || !c.A || !c.b) {
    st = qrhi_error_set(err, QRH_ERR_ARG, "out of memory");
    goto out;
  }

  /* drop parameters without influence: Jacobian column (relative sensitivity p dP/dp)
   * negligible at every start */
  {
    int negl[QRH_MAX_PARAMS], nvalid = 0;
    for (int j = 0; j < c.np; j++) negl[j] = 1;
    for (int s = 0; s < ns; s++) {
      if (residuals(&c, starts[s], NULL, c.r, c.Jm, 1, NULL) != QRH_OK) continue;
      nvalid++;
      double cn[QRH_MAX_PARAMS], mx = 0;
      for (int j = 0; j < c.np; j++) {
        double v = 0;
        for (int i = 0; i < c.mtot; i++) v += c.Jm[(size_t)j * c.mtot + i] * c.Jm[(size_t)j * c.mtot + i];
        cn[j] = sqrt(v) * (fabs(starts[s][j]) > 0 ? fabs(starts[s][j]) : 1.0);
        if (c.state[j] == QRH_FIT_FREE && cn[j] > mx) mx = cn[j];
      }
      for (int j = 0; j < c.np; j++)
        if (!(cn[j] <= 1e-10 * mx)) negl[j] = 0;
    }
    if (nvalid == 0) {
      st = qrhi_error_set(err, QRH_ERR_NOCONV, "model %s cannot be evaluated at any starting point",
                         T->name);
      goto out;
    }
    for (int j = 0; j < c.np; j++)
      if (c.state[j] == QRH_FIT_FREE && negl[j]) {
        c.state[j] = QRH_FIT_DROPPED;
        for (int s = 0; s < ns; s++) starts[s][j] = base[j];
      }
  }
  for (int j = 0; j < c.np; j++)
    if (c.state[j] == QRH_FIT_FREE) c.idx[c.nf++] = j;
  res->nfree = c.nf;
  memcpy(res->state, c.state, sizeof c.state);
  {
    int mr = c.mtot + c.nf, n = c.nf > 0 ? c.nf : 1, one = 1, info = 0, lw = -1;
    double wq = 0;
    dgels_("N", &mr, &n, &one, c.A, &mr, c.b, &mr, &wq, &lw, &info);
    c.lwork = info == 0 && wq > 1 ? (int)wq : mr * n + 64;
    c.work = malloc(sizeof(double) * (size_t)c.lwork);
    if (!c.work) {
      st = qrhi_error_set(err, QRH_ERR_ARG, "out of memory");
      goto out;
    }
  }

  res->cost = HUGE_VAL;
  res->best_start = -1;
  res->nstarts = ns;
  for (int s = 0; s < ns; s++) {
    double u[QRH_MAX_PARAMS], p0[QRH_MAX_PARAMS];
    memcpy(p0, starts[s], sizeof p0);
    for (int k = 0; k < c.nf; k++) {
      int j = c.idx[k];
      make_xform(qrh_model_param(T, j), &p0[j], &c.xf[j]);
      u[k] = to_u(&c.xf[j], p0[j]);
    }
    res->start_cost[s] = HUGE_VAL;
    lm_out o;
    double pf[QRH_MAX_PARAMS];
    if (c.nf == 0) {
      if (residuals(&c, p0, u, c.r, NULL, 0, NULL) != QRH_OK) continue;
      o.cost = sumsq(c.r, c.mtot), o.iter = 0, o.conv = 1;
      snprintf(o.reason, sizeof o.reason, "no free parameters");
    } else if (lm_run(&c, u, &o, NULL) != QRH_OK) {
      continue;
    }
    params_of(&c, u, pf);
    res->start_cost[s] = o.cost;
    res->start_iter[s] = o.iter;
    res->start_conv[s] = o.conv;
    res->total_iterations += o.iter;
    /* lowest cost; a converged run wins a tie (relative 1e-10) */
    int tie = res->best_start >= 0 && fabs(o.cost - res->cost) <= 1e-10 * res->cost;
    int better = res->best_start < 0 || (tie ? o.conv && !res->converged : o.cost < res->cost);
    if (better) {
      res->cost = o.cost;
      res->converged = o.conv;
      res->iterations = o.iter;
      res->best_start = s;
      memcpy(res->p, pf, sizeof pf);
      snprintf(res->reason, sizeof res->reason, "%s", o.reason);
    }
  }
  if (res->best_start < 0) {
    st = qrhi_error_set(err, QRH_ERR_NOCONV, "model %s: every start failed to evaluate", T->name);
    goto out;
  }
  {
    qrh_material mb;
    st = make_material(pb, res->p, &mb, err);
    for (int md = 0; st == QRH_OK && md < QRH_FIT_NMODES; md++)
      if (pb->data[md]) st = qrh_fit_score(&mb, pb->data[md], &res->r2[md], &res->rmse[md], err);
  }
out:
  free(c.r);
  free(c.rt);
  free(c.Jm);
  free(c.A);
  free(c.b);
  free(c.work);
  return st;
}
