/* umat.c - the Abaqus/Standard UMAT ABI adapter (Fortran by-reference calling convention)
 * and its PROPS layout; the contract is in include/qrh_umat.h.
 *
 * This is the only place that converts between the canonical layout (qrh_types.h:
 * row-major 3x3, Voigt {11,22,33,12,13,23}, row-major 6x6) and the Fortran one
 * (DFGRD1(i,j) column-major, DDSDDE(NTENS,NTENS) column-major, NTENS = 6/4/3 subsets).
 *
 *   NLGEOM  (Abaqus, CalculiX @ABAQUSNL_): Cauchy stress and the Jaumann tangent
 *           DDSDDE = (tangent of the Jaumann rate of tau) / J, THEORY section 5.
 *   TL      (CalculiX @ABAQUS_): C = I + 2E from STRAN + DSTRAN, S and dS/dE (the
 *           material tangent, THEORY section 5 "Total-Lagrangian exchange").
 *
 * Shared state: the report-once table below (C11 atomics) is the only object with static
 * storage that is written; everything else works on the caller's arrays and the stack.
 */
#include "qrh_umat.h"

#include <float.h>
#include <math.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

#include "qrhyper.h"

/* ---------------------------------------------------------------- PROPS layout */

int qrh_umat_nprops(const qrh_model_type *type, int with_axes) {
  if (!type) return -1;
  return QRH_UMAT_NHEAD + (with_axes ? QRH_UMAT_NAXES : 0) + type->nparam;
}

/* x is an integer in [lo, hi]: *out = its value. */
static int as_int(double x, int lo, int hi, int *out) {
  if (!isfinite(x) || x != floor(x) || x < lo || x > hi) return 0;
  *out = (int)x;
  return 1;
}

int qrh_umat_props_decode(const double *props, int nprops, qrh_material *m, int *mode,
                          qrh_error *err) {
  if (!m || !mode) return qrh_error_set(err, QRH_ERR_ARG, "qrh_umat_props_decode: NULL output");
  memset(m, 0, sizeof *m);
  *mode = QRH_UMAT_AUTO;
  if (nprops < QRH_UMAT_NHEAD || !props)
    return qrh_error_set(err, QRH_ERR_PARAM_COUNT,
                         "NPROPS = %d: need at least %d constants (model id, case code, "
                         "options; see `qrhyper props`)",
                         nprops, QRH_UMAT_NHEAD);
  int id, code, opt;
  if (!as_int(props[0], 1, 1000000, &id))
    return qrh_error_set(err, QRH_ERR_UNKNOWN_MODEL,
                         "PROPS(1) = %g is not a model id (a positive integer; see "
                         "`qrhyper models`)",
                         props[0]);
  const qrh_model_type *type = qrh_model_by_id(id);
  if (!type)
    return qrh_error_set(err, QRH_ERR_UNKNOWN_MODEL,
                         "PROPS(1) = %d is not a registered model id (see `qrhyper models`)",
                         id);
  const qrh_case *kase = NULL;
  if (!as_int(props[1], 0, 1000000, &code) || (code != 0 && !(kase = qrh_case_by_code(code))))
    return qrh_error_set(err, QRH_ERR_UNKNOWN_CASE,
                         "PROPS(2) = %g is not a case code (0 default, 101..112 = I.1..I.12, "
                         "201..224 = II.1..II.24)",
                         props[1]);
  if (!as_int(props[2], 0, 299, &opt) || (opt % 10) >= QRH_NVOL || (opt / 10) % 10 > 1)
    return qrh_error_set(err, QRH_ERR_ARG,
                         "PROPS(3) = %g is not an option code V + 10 A + 100 M (V volumetric "
                         "0..%d, A axes 0/1, M convention 0 auto, 1 NLGEOM, 2 total "
                         "Lagrangian)",
                         props[2], QRH_NVOL - 1);
  const int vol = opt % 10, axes = (opt / 10) % 10;
  const int need = qrh_umat_nprops(type, axes);
  if (nprops != need)
    return qrh_error_set(err, QRH_ERR_PARAM_COUNT,
                         "NPROPS = %d but model %s (id %d)%s needs %d constants (3 + %s%d "
                         "parameters)",
                         nprops, type->name, id, axes ? " with axes" : "", need,
                         axes ? "6 axes + " : "", type->nparam);
  if (vol != QRH_VOL_QUADRATIC && !type->uses_vol)
    return qrh_error_set(err, QRH_ERR_ARG,
                         "PROPS(3) = %d: model %s has no volumetric term, V must be 0", opt,
                         type->name);
  const int p0 = QRH_UMAT_NHEAD + (axes ? QRH_UMAT_NAXES : 0);
  qrh_error e;
  int st = qrh_material_setup(m, type, kase, props + p0, type->nparam, &e);
  if (st != QRH_OK) {
    /* Name the PROPS index of the offending parameter when the message names one. */
    int bad = -1;
    for (int k = 0; k < type->nparam && bad < 0; k++)
      if (qrh_param_check(&type->param[k], props[p0 + k], NULL) != QRH_OK) bad = k;
    if (bad >= 0)
      return qrh_error_set(err, st, "PROPS(%d): %s", p0 + bad + 1, e.msg);
    return qrh_error_set(err, st, "PROPS(%d..%d): %s", p0 + 1, p0 + type->nparam, e.msg);
  }
  if (vol != QRH_VOL_QUADRATIC) qrh_material_set_vol(m, vol, NULL);
  if (axes) {
    st = qrh_material_set_axes(m, props + 3, props + 6, &e);
    if (st != QRH_OK) {
      memset(m, 0, sizeof *m);
      return qrh_error_set(err, st, "PROPS(4..9) = (%g, %g, %g), (%g, %g, %g): %s", props[3],
                           props[4], props[5], props[6], props[7], props[8], e.msg);
    }
  }
  *mode = opt / 100;
  return QRH_OK;
}

int qrh_umat_props_encode(const qrh_material *m, int mode, double *props, int max, int *n,
                          qrh_error *err) {
  if (n) *n = 0;
  if (!m || !m->type || !props || !n)
    return qrh_error_set(err, QRH_ERR_ARG, "qrh_umat_props_encode: NULL argument");
  if (mode < QRH_UMAT_AUTO || mode > QRH_UMAT_TL)
    return qrh_error_set(err, QRH_ERR_ARG, "convention %d is not 0 auto, 1 NLGEOM, 2 TL", mode);
  const int need = qrh_umat_nprops(m->type, m->has_axes);
  if (max < need)
    return qrh_error_set(err, QRH_ERR_ARG, "PROPS buffer of %d entries, need %d", max, need);
  int k = 0;
  props[k++] = m->type->id;
  props[k++] = m->kase ? m->kase->code : 0;
  props[k++] = m->vol + 10 * (m->has_axes ? 1 : 0) + 100 * mode;
  if (m->has_axes) {
    for (int i = 0; i < 3; i++) props[k++] = m->axes[3 * i + 0]; /* a = e1 (column 0) */
    for (int i = 0; i < 3; i++) props[k++] = m->axes[3 * i + 1]; /* b = e2 (column 1) */
  }
  for (int j = 0; j < m->type->nparam; j++) props[k++] = m->p[j];
  *n = k;
  return QRH_OK;
}

/* ---------------------------------------------------------------- failure report */

/* Report-once table: FNV-1a hashes of the material names already reported. Claimed with
 * compare-exchange, so concurrent failures of one material print one line. */
#define REPORT_SLOTS 64
static _Atomic uint_least64_t reported[REPORT_SLOTS];
static atomic_flag report_overflow = ATOMIC_FLAG_INIT;

/* Length of the Fortran name without trailing blanks/NULs (at most 80). */
static size_t name_length(const char *name, size_t len) {
  if (!name) return 0;
  if (len > 80) len = (uint32_t)len; /* a caller that passed a 32-bit int length */
  if (len > 80) len = 80;
  size_t n = 0;
  while (n < len && name[n] != '\0') n++;
  while (n > 0 && name[n - 1] == ' ') n--;
  return n;
}

static int first_report(const char *name, size_t n) {
  uint_least64_t h = 1469598103934665603u;
  for (size_t k = 0; k < n; k++) h = (h ^ (unsigned char)name[k]) * 1099511628211u;
  if (h == 0) h = 1;
  for (int k = 0; k < REPORT_SLOTS; k++) {
    _Atomic uint_least64_t *slot = &reported[(h + (uint_least64_t)k) % REPORT_SLOTS];
    uint_least64_t cur = atomic_load(slot);
    if (cur == h) return 0;
    if (cur == 0) {
      uint_least64_t zero = 0;
      if (atomic_compare_exchange_strong(slot, &zero, h)) return 1;
      if (zero == h) return 0;
    }
  }
  return !atomic_flag_test_and_set(&report_overflow);
}

/* ---------------------------------------------------------------- the adapter */

typedef struct umat_call {
  double *stress, *statev, *ddsdde, *sse, *pnewdt;
  const double *stran, *dstran, *props, *dfgrd1;
  const char *cmname;
  size_t name_len;
  int ndi, nshr, ntens, nstatv, nprops, noel, npt;
} umat_call;

/* Component maps of the three NTENS layouts into the canonical Voigt order. */
static const int MAP6[6] = {0, 1, 2, 3, 4, 5};
static const int MAP4[4] = {0, 1, 2, 3};
static const int MAP3[3] = {0, 1, 3};

static const int *layout(int ndi, int nshr, int ntens) {
  if (ndi == 3 && nshr == 3 && ntens == 6) return MAP6;
  if (ndi == 3 && nshr == 1 && ntens == 4) return MAP4;
  if (ndi == 2 && nshr == 1 && ntens == 3) return MAP3;
  return NULL;
}

/* Write a canonical 6x6 row-major tangent t into the Fortran DDSDDE(n, n) subset. */
static void put_tangent(const umat_call *u, const int *map, const double t[36]) {
  const int n = u->ntens;
  for (int a = 0; a < n; a++)
    for (int b = 0; b < n; b++) u->ddsdde[a + n * b] = t[6 * map[a] + map[b]];
}

/* Plane stress (map == MAP3): condense the 33 row and column out of t. */
static void condense33(const double t[36], double out[36]) {
  memcpy(out, t, 36 * sizeof(double));
  const double d = t[6 * 2 + 2];
  for (int a = 0; a < 6; a++)
    for (int b = 0; b < 6; b++) out[6 * a + b] = t[6 * a + b] - t[6 * a + 2] * t[6 * 2 + b] / d;
}

static int all_finite36(const double t[36]) {
  for (int k = 0; k < 36; k++)
    if (!isfinite(t[k])) return 0;
  return 1;
}

static void fail(const umat_call *u, const qrh_material *m, int material_ok, const int *map,
                 const char *reason) {
  /* Abaqus passes a large PNEWDT, CalculiX -1 ("no request"): anything outside
   * (0, QRH_UMAT_PNEWDT_CUT] becomes the cut */
  if (u->pnewdt && !(*u->pnewdt > 0 && *u->pnewdt <= QRH_UMAT_PNEWDT_CUT))
    *u->pnewdt = QRH_UMAT_PNEWDT_CUT;
  if (u->sse) *u->sse = 0.0;
  if (map && u->ddsdde) {
    const int n = u->ntens;
    qrh_point ref;
    static const double I[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    int wrote = 0;
    if (material_ok && qrh_eval(m, I, QRH_WANT_DDSDDE, &ref, NULL) == QRH_OK) {
      double t[36];
      if (map == MAP3) condense33(ref.ddsdde, t); else memcpy(t, ref.ddsdde, sizeof t);
      if (all_finite36(t)) { /* huge moduli can overflow the condensation */
        put_tangent(u, map, t);
        wrote = 1;
      }
    }
    if (!wrote) {
      for (int a = 0; a < n; a++)
        for (int b = 0; b < n; b++) u->ddsdde[a + n * b] = a == b ? 1.0 : 0.0;
    }
  }
  size_t nl = name_length(u->cmname, u->name_len);
  if (first_report(u->cmname ? u->cmname : "", nl))
    fprintf(stderr,
            "qrhyper UMAT: material %.*s, element %d, integration point %d: %s; PNEWDT set to "
            "%g (further failures of this material are not reported)\n",
            (int)nl, u->cmname ? u->cmname : "", u->noel, u->npt, reason, QRH_UMAT_PNEWDT_CUT);
}

static int is_tl_name(const char *name, size_t n) {
  static const char pre[] = "@ABAQUS_";
  if (n < sizeof pre - 1) return 0;
  for (size_t k = 0; k < sizeof pre - 1; k++) {
    char c = name[k];
    if (c >= 'a' && c <= 'z') c = (char)(c - 'a' + 'A');
    if (c != pre[k]) return 0;
  }
  return 1;
}

static void run(const umat_call *u, int entry_mode) {
  const int *map = layout(u->ndi, u->nshr, u->ntens);
  qrh_material m;
  int mode;
  qrh_error e;
  char why[QRH_MSG_LEN + 64];
  if (!map) {
    snprintf(why, sizeof why,
             "NDI = %d, NSHR = %d, NTENS = %d is not supported (3/3/6, 3/1/4 or 2/1/3)", u->ndi,
             u->nshr, u->ntens);
    fail(u, NULL, 0, NULL, why);
    return;
  }
  if (qrh_umat_props_decode(u->props, u->nprops, &m, &mode, &e) != QRH_OK) {
    fail(u, NULL, 0, map, e.msg);
    return;
  }
  if (mode == QRH_UMAT_AUTO) mode = entry_mode;
  if (mode == QRH_UMAT_AUTO)
    mode = is_tl_name(u->cmname, name_length(u->cmname, u->name_len)) ? QRH_UMAT_TL
                                                                      : QRH_UMAT_NLGEOM;
  qrh_point pt;
  const int n = u->ntens;
  if (mode == QRH_UMAT_TL) {
    if (map == MAP3) {
      fail(u, &m, 1, map, "plane stress (NTENS = 3) is not supported by the total-Lagrangian "
                          "convention");
      return;
    }
    /* THEORY section 5: C = I + 2E; E in Voigt form with engineering shears. */
    double c[6] = {1, 1, 1, 0, 0, 0};
    for (int k = 0; k < n; k++) {
      const double Ek = u->stran[k] + u->dstran[k];
      c[map[k]] = map[k] < 3 ? 1.0 + 2.0 * Ek : Ek;
    }
    double S[6], dd[36], w; /* the lean entry: S and dS/dE only */
    if (qrh_eval_pk2(&m, c, &w, S, dd, &e) != QRH_OK) {
      fail(u, &m, 1, map, e.msg);
      return;
    }
    for (int k = 0; k < n; k++) u->stress[k] = S[map[k]];
    put_tangent(u, map, dd);
    *u->sse = w;
    return;
  }
  /* NLGEOM: F from DFGRD1 (column-major: DFGRD1(i,j) = d[i + 3j]). */
  double F[9];
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) F[3 * i + j] = u->dfgrd1[i + 3 * j];
  if (map != MAP3) { /* the lean entry: Cauchy stress and DDSDDE only */
    double sig[6], dd[36], w;
    if (qrh_eval_cauchy(&m, F, &w, sig, dd, &e) != QRH_OK) {
      fail(u, &m, 1, map, e.msg);
      return;
    }
    for (int k = 0; k < n; k++) u->stress[k] = sig[map[k]];
    put_tangent(u, map, dd);
    *u->sse = w;
    return;
  }
  /* Plane stress: Newton on F33 for tau33 = 0. With the 33 direction decoupled
   * (F13 = F23 = F31 = F32 = 0) d tau33 / d F33 = J DDSDDE_3333 / F33. */
  F[2] = F[5] = F[6] = F[7] = 0.0;
  double f33 = 0.0;
  if (u->nstatv >= 1 && u->statev && isfinite(u->statev[0]) && u->statev[0] > 0)
    f33 = u->statev[0];
  else if (isfinite(F[8]) && F[8] > 0)
    f33 = F[8];
  else {
    const double a = F[0] * F[4] - F[1] * F[3];
    f33 = isfinite(a) && a > 0 ? 1.0 / a : 1.0;
  }
  int converged = 0;
  for (int it = 0; it < 60; it++) {
    F[8] = f33;
    if (qrh_eval(&m, F, QRH_WANT_DDSDDE, &pt, &e) != QRH_OK) {
      fail(u, &m, 1, map, e.msg);
      return;
    }
    if (converged) break;
    const double k33 = pt.J * pt.ddsdde[6 * 2 + 2] / f33;
    if (!(k33 > 0) || !isfinite(k33)) break;
    const double step = pt.tau[2] / k33;
    double next = f33 - step;
    if (!(next > 0)) next = 0.5 * f33;
    /* quadratic convergence: after a step below 1e-10 F33 the residual is at round-off;
     * one more evaluation at the updated F33 gives the returned state */
    converged = fabs(next - f33) <= 1e-10 * f33 || pt.tau[2] == 0.0;
    f33 = next;
  }
  if (!converged) {
    snprintf(why, sizeof why,
             "plane stress: local Newton on F33 did not converge (F33 = %.6g, sigma33 = %.3g)",
             f33, pt.cauchy[2]);
    fail(u, &m, 1, map, why);
    return;
  }
  double t[36];
  condense33(pt.ddsdde, t);
  if (!all_finite36(t)) {
    fail(u, &m, 1, map, "plane stress: condensed tangent overflows (non-finite)");
    return;
  }
  for (int k = 0; k < n; k++) u->stress[k] = pt.cauchy[map[k]];
  put_tangent(u, map, t);
  *u->sse = pt.energy;
  if (u->nstatv >= 1 && u->statev) u->statev[0] = f33;
}

static void entry(int entry_mode, double *STRESS, double *STATEV, double *DDSDDE, double *SSE,
                  const double *STRAN, const double *DSTRAN, const char *CMNAME, const int *NDI,
                  const int *NSHR, const int *NTENS, const int *NSTATV, const double *PROPS,
                  const int *NPROPS, double *PNEWDT, const double *DFGRD1, const int *NOEL,
                  const int *NPT, size_t CMNAME_len) {
  umat_call u = {
      .stress = STRESS, .statev = STATEV, .ddsdde = DDSDDE, .sse = SSE, .pnewdt = PNEWDT,
      .stran = STRAN, .dstran = DSTRAN, .props = PROPS, .dfgrd1 = DFGRD1,
      .cmname = CMNAME, .name_len = CMNAME_len,
      .ndi = NDI ? *NDI : -1, .nshr = NSHR ? *NSHR : -1, .ntens = NTENS ? *NTENS : -1,
      .nstatv = NSTATV ? *NSTATV : 0, .nprops = NPROPS ? *NPROPS : 0,
      .noel = NOEL ? *NOEL : -1, .npt = NPT ? *NPT : -1,
  };
  if (!STRESS || !DDSDDE || !SSE || !PNEWDT || !STRAN || !DSTRAN || !DFGRD1 || !PROPS) {
    umat_call v = u;
    v.ntens = 0; /* nothing can be written safely but PNEWDT */
    fail(&v, NULL, 0, NULL, "NULL argument array");
    return;
  }
  run(&u, entry_mode);
}

#define QRH_UMAT_PASS                                                                    \
  STRESS, STATEV, DDSDDE, SSE, STRAN, DSTRAN, CMNAME, NDI, NSHR, NTENS, NSTATV, PROPS,   \
      NPROPS, PNEWDT, DFGRD1, NOEL, NPT, CMNAME_len
#define QRH_UMAT_UNUSED                                                                  \
  (void)SPD, (void)SCD, (void)RPL, (void)DDSDDT, (void)DRPLDE, (void)DRPLDT, (void)TIME, \
      (void)DTIME, (void)TEMP, (void)DTEMP, (void)PREDEF, (void)DPRED, (void)COORDS,     \
      (void)DROT, (void)CELENT, (void)DFGRD0, (void)LAYER, (void)KSPT, (void)KSTEP,      \
      (void)KINC

/* umat_ and umat are weak: a user's own UMAT (e.g. the Abaqus shim of the README, which
 * calls qrhyper_umat_nlgeom_) overrides them when linked with libqrhyper.a or .so. */
#if defined(__GNUC__)
#define QRH_WEAK __attribute__((weak))
#else
#define QRH_WEAK
#endif
QRH_WEAK void umat_(QRH_UMAT_ARGS) {
  QRH_UMAT_UNUSED;
  entry(QRH_UMAT_AUTO, QRH_UMAT_PASS);
}
QRH_WEAK void umat(QRH_UMAT_ARGS) {
  QRH_UMAT_UNUSED;
  entry(QRH_UMAT_AUTO, QRH_UMAT_PASS);
}
void qrhyper_umat_nlgeom_(QRH_UMAT_ARGS) {
  QRH_UMAT_UNUSED;
  entry(QRH_UMAT_NLGEOM, QRH_UMAT_PASS);
}
void qrhyper_umat_tl_(QRH_UMAT_ARGS) {
  QRH_UMAT_UNUSED;
  entry(QRH_UMAT_TL, QRH_UMAT_PASS);
}
