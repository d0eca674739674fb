/* card_check.c - every *USER MATERIAL constant qrhyper prints is read back by CalculiX's own
 * reading rule (gfortran, tests/fortran/card_reader.f90: the first 20 characters of each
 * field as F20.0) to the same double, or within the bound qrh_umat_format_constant
 * reports (issue 12, item 10: %.17g fields of 21-24 characters were misread or rejected).
 *   card_check READER QRHYPER_CLI
 * Values: 4 x 10^4 random doubles, log-uniform in magnitude 1e-300 .. 1e300, both signs;
 * integers, the values of the issue (5e-05, 2.200000000000002e-07); and the PROPS blocks of
 * `qrhyper props` for every registry model with its example parameters in Pa, kPa, MPa and
 * GPa (parameters with unit kPa scaled by 1e3, 1, 1e-3, 1e-6). Exit 1 on any mismatch. */
#include <inttypes.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "qrhyper/qrhyper.h"

#define NRAND 40000
#define MAXV (NRAND + 64)

static double uniform(uint64_t *s) {
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

/* Run the Fortran reader on the text in path; fill got[] with what it read (NaN for
 * ERROR); returns the number of values. */
static int read_back(const char *reader, const char *path, double *got, int max) {
  char cmd[4096];
  snprintf(cmd, sizeof cmd, "%s < %s", reader, path);
  FILE *f = popen(cmd, "r");
  if (!f) return -1;
  char line[64];
  int n = 0;
  while (n < max && fgets(line, sizeof line, f)) {
    if (strncmp(line, "ERROR", 5) == 0) {
      got[n++] = NAN;
      continue;
    }
    uint64_t b = strtoull(line, NULL, 16);
    memcpy(&got[n++], &b, sizeof b);
  }
  pclose(f);
  return n;
}

int main(int argc, char **argv) {
  if (argc < 3) {
    fprintf(stderr, "usage: card_check READER QRHYPER_CLI\n");
    return 2;
  }
  static double x[MAXV], got[MAXV], bound[MAXV];
  int n = 0;
  uint64_t seed = 12;
  const double special[] = {0.0, 1.0, 30.0, 201.0, 5e-05, 2.200000000000002e-07, -17.518739016025314,
                            1.546166836932354, 1e300, -1e-300, 123456789012345678.0,
                            -1.2345678901234567e-300, 0.1, 1.0 / 3.0};
  for (size_t k = 0; k < sizeof special / sizeof special[0]; k++) x[n++] = special[k];
  for (int k = 0; k < NRAND; k++) {
    const double e = -300.0 + 600.0 * uniform(&seed), m = pow(10.0, e);
    x[n++] = (uniform(&seed) < 0.5 ? -1 : 1) * m * (1.0 + uniform(&seed));
  }
  char path[] = "/tmp/qrh_cardsXXXXXX";
  int fd = mkstemp(path);
  if (fd < 0) return 2;
  FILE *f = fdopen(fd, "w");
  size_t longest = 0;
  int inexact = 0;
  double worst_bound = 0;
  for (int k = 0; k < n; k++) {
    char buf[QRH_UMAT_FIELD_CHARS + 1];
    if (qrh_umat_format_constant(x[k], buf, &bound[k]) != QRH_OK) return 1;
    if (strlen(buf) > longest) longest = strlen(buf);
    if (bound[k] > 0) inexact++;
    if (bound[k] > worst_bound) worst_bound = bound[k];
    fprintf(f, "%s%s", buf, (k % 8 == 7 || k == n - 1) ? "\n" : ", ");
  }
  fclose(f);
  int m = read_back(argv[1], path, got, MAXV);
  remove(path);
  int bad = 0;
  double worst = 0;
  if (m != n) {
    fprintf(stderr, "card_check: the reader returned %d values for %d fields\n", m, n);
    return 1;
  }
  for (int k = 0; k < n; k++) {
    const double err = x[k] == 0 ? fabs(got[k]) : fabs(got[k] - x[k]) / fabs(x[k]);
    const double lim = x[k] < 0 ? 5e-13 : 5e-14;
    if (!(err <= bound[k] * (1 + 1e-12)) || !(bound[k] <= lim) || (bound[k] == 0 && got[k] != x[k])) {
      if (bad++ < 10)
        fprintf(stderr, "card_check: %.17g read back as %.17g (rel. %.3g, stated %.3g)\n", x[k],
                got[k], err, bound[k]);
    }
    if (err > worst) worst = err;
  }
  printf("card_check: %d values (%d random in 1e-300..1e300): fields <= %zu characters, "
         "%d exact, %d as close as 20 characters allow (worst %.2g, stated), read back by "
         "F20.0 worst %.2g\n",
         n, NRAND, longest, n - inexact, inexact, worst_bound, worst);
  if (longest > QRH_UMAT_FIELD_CHARS) bad++;

  /* the cards of `qrhyper props`: every registry model, example parameters in four units */
  static const double unit[4] = {1e3, 1.0, 1e-3, 1e-6};
  int ncards = 0, nfields = 0, ninexact = 0;
  double worst_card = 0;
  /* with --explicit --density RHO too: a brain-tissue density in the unit system of the
   * moduli (kg/m^3 with Pa, t/mm^3 with MPa; kPa and GPa as mass units make them consistent) */
  static const double density[4] = {1040.0, 1.04, 1.04e-9, 1.04e-12};
  int nexplicit = 0;
  for (int im = 0; qrh_model_at(im); im++)
    for (int u = 0; u < 8; u++) {
      const int expl = u >= 4;
      const qrh_model_type *t = qrh_model_at(im);
      double p[QRH_MAX_PARAMS];
      char plist[QRH_MAX_PARAMS * 32] = "";
      for (int k = 0; k < qrh_model_nparam(t); k++) {
        const qrh_param_info *pi = qrh_model_param(t, k);
        p[k] = pi->example * (strcmp(pi->unit, "kPa") == 0 ? unit[u % 4] : 1.0);
        size_t l = strlen(plist);
        snprintf(plist + l, sizeof plist - l, "%s%.17g", k ? "," : "", p[k]);
      }
      qrh_material mat;
      double props[64];
      int np = 0, mode;
      if (qrh_material_setup(&mat, t, NULL, p, qrh_model_nparam(t), NULL) ||
          qrh_umat_props_encode(&mat, expl ? QRH_UMAT_STRESS_ONLY : 0, props, 64, &np, NULL))
        return 1;
      char cmd[8192], out[] = "/tmp/qrh_cardpXXXXXX", dout[] = "/tmp/qrh_carddXXXXXX";
      int fo = mkstemp(out), fd = mkstemp(dout);
      if (fo < 0 || fd < 0) return 2;
      close(fo), close(fd);
      char eopt[64] = "";
      if (expl) snprintf(eopt, sizeof eopt, " --explicit --density %.17g", density[u % 4]);
      snprintf(cmd, sizeof cmd,
               "%s props --model %s --params %s --name @ABAQUS_QRHYPER%s | "
               "awk '/^\\*DENSITY/ {getline; print > \"%s\"; next} "
               "/^\\*USER MATERIAL/ {c = 1; next} c && /^\\*\\*/ {next} c && NF {print} "
               "c && /^\\*/ {exit}' | head -c 100000 > %s",
               argv[2], qrh_model_name(t), plist, eopt, dout, out);
      if (system(cmd) != 0) return 1;
      static double g[256];
      int k = read_back(argv[1], out, g, 256);
      remove(out);
      if (expl) { /* the *DENSITY card, read like a constant */
        double rho;
        char buf[QRH_UMAT_FIELD_CHARS + 1];
        double stated;
        qrh_umat_format_constant(density[u % 4], buf, &stated);
        if (read_back(argv[1], dout, &rho, 1) != 1 ||
            !(fabs(rho - density[u % 4]) <= stated * (1 + 1e-12) * density[u % 4])) {
          fprintf(stderr, "card_check: %s: *DENSITY %.17g not read back\n", qrh_model_name(t), density[u % 4]);
          bad++;
        }
        nexplicit++;
      }
      remove(dout);
      /* the card may end with CalculiX's temperature line (0.) */
      if (k < np) {
        fprintf(stderr, "card_check: %s: %d values read, %d constants\n", qrh_model_name(t), k, np);
        bad++;
        continue;
      }
      for (int j = 0; j < np; j++) {
        char buf[QRH_UMAT_FIELD_CHARS + 1];
        double stated;
        qrh_umat_format_constant(props[j], buf, &stated);
        const double err = props[j] == 0 ? fabs(g[j]) : fabs(g[j] - props[j]) / fabs(props[j]);
        if (!(err <= stated * (1 + 1e-12)) || (stated == 0 && g[j] != props[j])) {
          fprintf(stderr, "card_check: %s (unit x %g): PROPS(%d) = %.17g read back as %.17g\n",
                  qrh_model_name(t), unit[u % 4], j + 1, props[j], g[j]);
          bad++;
        }
        if (stated > 0) ninexact++;
        if (err > worst_card) worst_card = err;
      }
      /* and the block decodes (what the UMAT does with what CalculiX read) */
      qrh_material back;
      if (qrh_umat_props_decode(g, np, &back, &mode, NULL) != QRH_OK) bad++;
      ncards++;
      nfields += np;
    }
  printf("card_check: %d `qrhyper props` cards (%d models x Pa, kPa, MPa, GPa, implicit and "
         "--explicit: %d *DENSITY cards), %d constants read back by F20.0 and decoded: %d exact, "
         "%d within the stated bound (worst %.2g)\n",
         ncards, qrh_model_count(), nexplicit, nfields, nfields - ninexact, ninexact, worst_card);
  if (bad) fprintf(stderr, "card_check: %d failures\n", bad);
  return bad ? 1 : 0;
}
