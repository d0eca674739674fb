/* cli_common.c - option parsing shared by the subcommands. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"

int cli_fail(const char *cmd, const char *fmt, ...) {
  va_list ap;
  fprintf(stderr, "qrhyper %s: ", cmd);
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  fputc('\n', stderr);
  return 2;
}

static int in_list(const char *s, const char *const *list) {
  for (int k = 0; list && list[k]; k++)
    if (strcmp(s, list[k]) == 0) return 1;
  return 0;
}

int cli_check_options(const char *cmd, int argc, char **argv, const char *const *allowed,
                      const char *const *flags) {
  for (int k = 1; k < argc; k++) {
    if (in_list(argv[k], flags)) continue;
    if (in_list(argv[k], allowed)) {
      if (k + 1 >= argc) return cli_fail(cmd, "option %s needs a value", argv[k]);
      k++;
      continue;
    }
    if (strncmp(argv[k], "--", 2) == 0)
      return cli_fail(cmd, "unknown option %s (see `qrhyper help`)", argv[k]);
    return cli_fail(cmd, "unexpected argument '%s'", argv[k]);
  }
  return 0;
}

const char *cli_opt(int argc, char **argv, const char *name) {
  const char *v = NULL;
  for (int k = 1; k + 1 < argc; k++)
    if (strcmp(argv[k], name) == 0) v = argv[++k];
  return v;
}

int cli_flag(int argc, char **argv, const char *name) {
  for (int k = 1; k < argc; k++)
    if (strcmp(argv[k], name) == 0) return 1;
  return 0;
}

int cli_opt_all(int argc, char **argv, const char *name, const char **out, int max) {
  int n = 0;
  for (int k = 1; k + 1 < argc; k++)
    if (strcmp(argv[k], name) == 0) {
      if (n < max) out[n] = argv[k + 1];
      n++;
      k++;
    }
  return n;
}

int cli_parse_double(const char *cmd, const char *what, const char *s, double *out) {
  char *end;
  errno = 0;
  double x = strtod(s, &end);
  while (*end == ' ') end++;
  if (end == s || *end != '\0' || errno == ERANGE || !isfinite(x))
    return cli_fail(cmd, "%s: '%s' is not a finite number", what, s);
  *out = x;
  return 0;
}

int cli_parse_doubles(const char *cmd, const char *what, const char *s, double *out, int max,
                      int *n) {
  int k = 0;
  const char *p = s;
  for (;;) {
    char buf[64];
    const char *c = strchr(p, ',');
    size_t len = c ? (size_t)(c - p) : strlen(p);
    if (len == 0 || len >= sizeof buf)
      return cli_fail(cmd, "%s: bad list '%s' (comma-separated numbers)", what, s);
    if (k >= max) return cli_fail(cmd, "%s: more than %d values in '%s'", what, max, s);
    memcpy(buf, p, len);
    buf[len] = '\0';
    char label[96];
    snprintf(label, sizeof label, "%s entry %d", what, k + 1);
    if (cli_parse_double(cmd, label, buf, &out[k])) return 2;
    k++;
    if (!c) break;
    p = c + 1;
  }
  *n = k;
  return 0;
}

int cli_material(const char *cmd, int argc, char **argv, qrh_material *m) {
  const char *name = cli_opt(argc, argv, "--model");
  if (!name) return cli_fail(cmd, "--model NAME is required (see `qrhyper models`)");
  const qrh_model_type *t = qrh_model_find(name);
  if (!t) return cli_fail(cmd, "unknown model '%s' (see `qrhyper models`)", name);
  double p[QRH_MAX_PARAMS];
  int np = 0;
  const char *ps = cli_opt(argc, argv, "--params");
  if (ps) {
    if (cli_parse_doubles(cmd, "--params", ps, p, QRH_MAX_PARAMS, &np)) return 2;
  } else {
    np = qrh_model_nparam(t);
    for (int k = 0; k < np; k++) p[k] = qrh_model_param(t, k)->example;
  }
  const qrh_case *c = NULL;
  qrh_error e;
  const char *cs = cli_opt(argc, argv, "--case");
  if (cs && qrh_case_lookup(cs, &c, &e)) return cli_fail(cmd, "%s", e.msg);
  if (qrh_material_setup(m, t, c, p, np, &e)) return cli_fail(cmd, "%s", e.msg);
  const char *vs = cli_opt(argc, argv, "--vol");
  if (vs) {
    int vol = qrh_vol_find(vs);
    if (vol < 0) return cli_fail(cmd, "--vol: unknown volumetric function '%s' (quadratic, log, simo)", vs);
    qrh_material_set_vol(m, vol, NULL);
  }
  const char *qs = cli_opt(argc, argv, "--qr");
  if (qs) {
    if (strcmp(qs, "gs") == 0) qrh_material_set_qr_method(m, QRH_QR_GRAM_SCHMIDT, NULL);
    else if (strcmp(qs, "lapack") == 0) qrh_material_set_qr_method(m, QRH_QR_LAPACK, NULL);
    else return cli_fail(cmd, "--qr: '%s' is not gs or lapack", qs);
  }
  return 0;
}

void cli_json_array(FILE *f, const double *x, int n) {
  fputc('[', f);
  for (int k = 0; k < n; k++) fprintf(f, "%s%.17g", k ? ", " : "", x[k]);
  fputc(']', f);
}
