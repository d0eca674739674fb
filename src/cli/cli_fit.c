/* cli_fit.c - `qrhyper fit`: fit a model's parameters to tension, compression and shear
 * curves (qrh_fit_run), report parameters, R^2 / RMSE per mode, small-strain moduli, the
 * *USER MATERIAL block (PROPS layout, qrh_umat_props_encode), plots and a JSON file.
 * All inputs are validated before anything is written to --out DIR. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

extern char **environ;

#define FIT_MAXREP 32
#define FIT_CURVE 121

static const char *state_text(int s) {
  return s == QRH_FIT_FREE ? "fitted" : s == QRH_FIT_FIXED ? "fixed" : "held";
}

/* "name=value" against the model's parameter rows. */
static int parse_assign(const char *cmd, const char *opt, const char *s, const qrh_model_type *t,
                        int *j, double *v) {
  const char *eq = strchr(s, '=');
  if (!eq || eq == s)
    return cli_fail(cmd, "%s: '%s' is not name=value (parameters of %s: see `qrhyper models`)",
                    opt, s, qrh_model_name(t));
  char name[64];
  size_t len = (size_t)(eq - s);
  if (len >= sizeof name) return cli_fail(cmd, "%s: parameter name too long in '%s'", opt, s);
  memcpy(name, s, len);
  name[len] = '\0';
  *j = qrh_model_param_index(t, name);
  if (*j < 0) {
    char list[256] = "";
    for (int k = 0; k < qrh_model_nparam(t); k++) {
      size_t n = strlen(list);
      snprintf(list + n, sizeof list - n, "%s%s", k ? ", " : "", qrh_model_param(t, k)->name);
    }
    return cli_fail(cmd, "%s: model %s has no parameter '%s' (parameters: %s)", opt, qrh_model_name(t),
                    name, list);
  }
  char what[96];
  snprintf(what, sizeof what, "%s %s", opt, name);
  if (cli_parse_double(cmd, what, eq + 1, v)) return 2;
  qrh_error e;
  if (qrh_param_check(qrh_model_param(t, *j), *v, &e)) return cli_fail(cmd, "%s: %s", opt, e.msg);
  return 0;
}

static double now_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void json_str(FILE *f, const char *s) {
  fputc('"', f);
  for (; s && *s; s++) {
    if (*s == '"' || *s == '\\') fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20) fprintf(f, "\\u%04x", *s);
    else fputc(*s, f);
  }
  fputc('"', f);
}

/* gnuplot single-quoted string: '' stands for one quote. */
static void gp_str(FILE *f, const char *s) {
  fputc('\'', f);
  for (; *s; s++) {
    if (*s == '\'') fputc('\'', f);
    fputc(*s, f);
  }
  fputc('\'', f);
}

static int mkdir_p(const char *dir) {
  char buf[4096];
  if (strlen(dir) >= sizeof buf) {
    errno = ENAMETOOLONG;
    return -1;
  }
  strcpy(buf, dir);
  for (char *p = buf + 1; *p; p++)
    if (*p == '/') {
      *p = '\0';
      if (mkdir(buf, 0777) && errno != EEXIST) return -1;
      *p = '/';
    }
  if (mkdir(buf, 0777) && errno != EEXIST) return -1;
  struct stat st;
  if (stat(buf, &st) != 0) return -1;
  if (!S_ISDIR(st.st_mode)) {
    errno = ENOTDIR;
    return -1;
  }
  return 0;
}

/* The *USER MATERIAL block exactly as `qrhyper props` prints it (cli_props, PROPS layout
 * of qrhyper.h), for the fitted material; to stdout or, with fd redirection, to a file.
 * Returns 0 on success. */
static int props_block(const qrh_material *m, const char *matname, const char *target,
                       const char *path) {
  char pbuf[QRH_MAX_PARAMS * 26 + 8] = "";
  for (int j = 0; j < m->nparam; j++) {
    size_t n = strlen(pbuf);
    snprintf(pbuf + n, sizeof pbuf - n, "%s%.17g", j ? "," : "", m->p[j]);
  }
  char *av[16];
  int ac = 0;
  av[ac++] = "props";
  av[ac++] = "--model", av[ac++] = (char *)qrh_model_name(m->type);
  av[ac++] = "--case", av[ac++] = (char *)m->kase->id;
  av[ac++] = "--params", av[ac++] = pbuf;
  av[ac++] = "--vol", av[ac++] = (char *)qrh_vol_name(m->vol);
  if (matname) av[ac++] = "--name", av[ac++] = (char *)matname;
  if (target) av[ac++] = "--for", av[ac++] = (char *)target;
  av[ac] = NULL;
  if (!path) return cli_props(ac, av);
  fflush(stdout);
  int saved = dup(STDOUT_FILENO);
  int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
  if (saved < 0 || fd < 0) {
    if (saved >= 0) close(saved);
    if (fd >= 0) close(fd);
    return -1;
  }
  dup2(fd, STDOUT_FILENO);
  close(fd);
  int rc = cli_props(ac, av);
  fflush(stdout);
  dup2(saved, STDOUT_FILENO);
  close(saved);
  return rc;
}

/* Fitted curve on a grid covering the data (and the reference state). */
static int curve(const qrh_material *m, const qrh_fit_data *d, double *x, double *y) {
  double lo = d->mode == QRH_FIT_SHEAR ? 0 : 1, hi = lo;
  for (int i = 0; i < d->n; i++) {
    if (d->x[i] < lo) lo = d->x[i];
    if (d->x[i] > hi) hi = d->x[i];
  }
  for (int k = 0; k < FIT_CURVE; k++) {
    x[k] = lo + (hi - lo) * k / (FIT_CURVE - 1);
    if (qrh_fit_response(m, d->mode, x[k], 0, &y[k], NULL, NULL) != QRH_OK) return -1;
  }
  return 0;
}

static int run_gnuplot(const char *script) {
  pid_t pid;
  char *argv[] = {"gnuplot", (char *)script, NULL};
  if (posix_spawnp(&pid, "gnuplot", NULL, NULL, argv, environ) != 0) return -1;
  int status;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : -1;
}

int cli_fit(int argc, char **argv) {
  static const char *const cmd = "fit";
  static const char *const opts[] = {"--model", "--case", "--vol", "--tension", "--compression",
                                     "--shear", "--weights", "--fix", "--start", "--out",
                                     "--starts", "--name", "--for", "--repeat", NULL};
  static const char *const flags[] = {"--no-plot", NULL};
  if (cli_check_options(cmd, argc, argv, opts, flags)) return 2;
  int calculix;
  if (cli_target(cmd, cli_opt(argc, argv, "--for"), &calculix) ||
      cli_check_material_name(cmd, cli_opt(argc, argv, "--name"), calculix))
    return 2;
  const char *mname = cli_opt(argc, argv, "--model");
  if (!mname) return cli_fail(cmd, "--model NAME is required (see `qrhyper models`)");
  const qrh_model_type *t = qrh_model_find(mname);
  if (!t) return cli_fail(cmd, "unknown model '%s' (see `qrhyper models`)", mname);
  qrh_error e;
  qrh_fit_problem pb;
  qrh_fit_problem_init(&pb, t);
  const char *cs = cli_opt(argc, argv, "--case");
  if (cs && qrh_case_lookup(cs, &pb.kase, &e)) return cli_fail(cmd, "%s", e.msg);
  const char *vs = cli_opt(argc, argv, "--vol");
  if (vs) {
    pb.vol = qrh_vol_find(vs);
    if (pb.vol < 0) return cli_fail(cmd, "--vol: unknown volumetric function '%s' (quadratic, log, simo)", vs);
  }
  const char *ws = cli_opt(argc, argv, "--weights");
  if (ws) {
    int n = 0;
    if (cli_parse_doubles(cmd, "--weights", ws, pb.weight, 3, &n)) return 2;
    if (n != 3) return cli_fail(cmd, "--weights needs 3 values wt,wc,ws (got %d)", n);
    for (int k = 0; k < 3; k++)
      if (!(pb.weight[k] > 0))
        return cli_fail(cmd, "--weights: weight %d = %g must be > 0", k + 1, pb.weight[k]);
  }
  const char *ss = cli_opt(argc, argv, "--starts");
  if (ss) {
    double v;
    if (cli_parse_double(cmd, "--starts", ss, &v)) return 2;
    if (v < 1 || v > QRH_FIT_MAX_STARTS || v != floor(v))
      return cli_fail(cmd, "--starts: %g is not an integer in [1, %d]", v, QRH_FIT_MAX_STARTS);
    pb.nstarts = (int)v;
  }
  int repeat = 1;
  const char *rs = cli_opt(argc, argv, "--repeat");
  if (rs) {
    double v;
    if (cli_parse_double(cmd, "--repeat", rs, &v)) return 2;
    if (v < 1 || v > 1000 || v != floor(v))
      return cli_fail(cmd, "--repeat: %g is not an integer in [1, 1000]", v);
    repeat = (int)v;
  }
  const char *as[FIT_MAXREP];
  int na = cli_opt_all(argc, argv, "--fix", as, FIT_MAXREP);
  if (na > FIT_MAXREP) return cli_fail(cmd, "--fix given more than %d times", FIT_MAXREP);
  for (int k = 0; k < na; k++) {
    int j;
    double v;
    if (parse_assign(cmd, "--fix", as[k], t, &j, &v)) return 2;
    pb.fixed[j] = 1, pb.fix_value[j] = v;
  }
  na = cli_opt_all(argc, argv, "--start", as, FIT_MAXREP);
  if (na > FIT_MAXREP) return cli_fail(cmd, "--start given more than %d times", FIT_MAXREP);
  for (int k = 0; k < na; k++) {
    int j;
    double v;
    if (parse_assign(cmd, "--start", as[k], t, &j, &v)) return 2;
    if (pb.fixed[j])
      return cli_fail(cmd, "--start %s: parameter is also given in --fix", qrh_model_param(t, j)->name);
    pb.has_start[j] = 1, pb.start[j] = v;
  }
  static const char *const mode_opt[3] = {"--tension", "--compression", "--shear"};
  const char *files[3];
  qrh_fit_data data[3];
  memset(data, 0, sizeof data);
  int nmodes = 0, rc = 2;
  for (int md = 0; md < 3; md++) {
    files[md] = cli_opt(argc, argv, mode_opt[md]);
    if (!files[md]) continue;
    if (qrh_fit_data_read(files[md], md, &data[md], &e)) {
      cli_fail(cmd, "%s: %s", mode_opt[md], e.msg);
      goto done;
    }
    pb.data[md] = &data[md];
    nmodes++;
  }
  if (!nmodes) {
    cli_fail(cmd, "no data: give at least one of --tension, --compression, --shear FILE");
    goto done;
  }
  const char *out = cli_opt(argc, argv, "--out");
  const char *matname = cli_opt(argc, argv, "--name");
  qrh_fit_result res;
  /* timing (benchmark figure, --repeat N: median of N identical fits) */
  double times[1000], elapsed = 0;
  for (int k = 0; k < repeat; k++) {
    double t0 = now_s();
    int st = qrh_fit_run(&pb, &res, &e);
    times[k] = now_s() - t0;
    if (st != QRH_OK) {
      cli_fail(cmd, "%s", e.msg);
      goto done;
    }
  }
  for (int a = 1; a < repeat; a++) /* insertion sort, small n */
    for (int b = a; b > 0 && times[b] < times[b - 1]; b--) {
      double tmp = times[b];
      times[b] = times[b - 1], times[b - 1] = tmp;
    }
  elapsed = repeat % 2 ? times[repeat / 2] : 0.5 * (times[repeat / 2 - 1] + times[repeat / 2]);
  qrh_material m;
  if (qrh_material_setup(&m, t, pb.kase, res.p, qrh_model_nparam(t), &e) ||
      qrh_material_set_vol(&m, pb.vol, &e)) {
    cli_fail(cmd, "fitted parameters rejected: %s", e.msg);
    goto done;
  }
  qrh_moduli mod;
  qrh_error em;
  int have_mod = qrh_material_moduli(&m, QRH_MODULI_AUTO, &mod, &em) == QRH_OK;
  /* report */
  printf("qrhyper fit: model %s, case %s, %d free parameter%s, data:", qrh_model_name(t), m.kase->id,
         res.nfree, res.nfree == 1 ? "" : "s");
  for (int md = 0; md < 3; md++)
    if (pb.data[md]) printf(" %s %d (w %g)", qrh_fit_mode_name(md), res.npts[md], pb.weight[md]);
  printf("\nparameters:\n");
  for (int j = 0; j < qrh_model_nparam(t); j++) {
    printf("  %-8s = %-14.8g %-4s %s", qrh_model_param(t, j)->name, res.p[j], qrh_model_param(t, j)->unit,
           state_text(res.state[j]));
    if (res.state[j] == QRH_FIT_DROPPED && strcmp(qrh_model_param(t, j)->name, "kappa") == 0)
      printf(" (no influence on the objective: every test is isochoric, J = 1; choose it for "
             "the FE model with --fix kappa=VALUE)");
    else if (res.state[j] == QRH_FIT_DROPPED)
      printf(" (no influence on the given tests: held at its start value)");
    printf("\n");
  }
  printf("optimizer: Levenberg-Marquardt (exact Jacobian, dgels), %d start%s, best start %d: "
         "%d iterations, cost %.6g, %s (%s)\n",
         res.nstarts, res.nstarts == 1 ? "" : "s", res.best_start, res.iterations, res.cost,
         res.converged ? "converged" : "NOT converged", res.reason);
  printf("fit time: %.2f ms (%d starts, %d LM iterations in total", elapsed * 1e3, res.nstarts,
         res.total_iterations);
  if (repeat > 1) printf("; median of %d runs, min %.2f ms", repeat, times[0] * 1e3);
  printf(")\n");
  printf("  mode          n   R2         RMSE\n");
  for (int md = 0; md < 3; md++)
    if (pb.data[md])
      printf("  %-12s %3d   %-9.5f  %.5g %s\n", qrh_fit_mode_name(md), res.npts[md], res.r2[md],
             res.rmse[md], qrh_model_param(t, 0)->unit);
  if (have_mod)
    printf("small-strain moduli (qrh_material_moduli%s): mu_stretch = %.6g, mu_shear(12) = %.6g %s; "
           "incompressible Young's modulus E0 = 3 mu_stretch = %.6g %s; kappa = %.6g %s%s\n",
           mod.closed_form ? ", closed form" : ", from DDSDDE at F = I", mod.mu_stretch,
           mod.mu_shear[0], qrh_model_param(t, 0)->unit, 3 * mod.mu_stretch, qrh_model_param(t, 0)->unit, mod.kappa,
           qrh_model_param(t, 0)->unit, mod.isotropic ? " (isotropic)" : " (mu_stretch != mu_shear: anisotropic at small strain)");
  else
    printf("small-strain moduli: not available (%s)\n", em.msg);
  printf("*USER MATERIAL block (qrhyper props):\n");
  fflush(stdout);
  int have_block = props_block(&m, matname, cli_opt(argc, argv, "--for"), NULL) == 0;
  if (!have_block) printf("*USER MATERIAL block missing: `qrhyper props` failed for this material\n");
  printf("R2");
  for (int md = 0; md < 3; md++) {
    if (pb.data[md]) printf(" %s=%.4f", qrh_fit_mode_name(md), res.r2[md]);
    else printf(" %s=-", qrh_fit_mode_name(md));
  }
  printf("\n");

  rc = res.converged ? 0 : 1;
  if (!res.converged)
    fprintf(stderr, "qrhyper fit: warning: the optimizer did not converge (%s)\n", res.reason);
  if (!out) goto done;
  if (mkdir_p(out)) {
    rc = cli_fail(cmd, "--out %s: cannot create directory (%s)", out, strerror(errno));
    goto done;
  }
  size_t ol = strlen(out);
  char *path = malloc(ol + 64);
  if (!path) {
    rc = cli_fail(cmd, "out of memory");
    goto done;
  }
  /* plots: gnuplot script with inline data blocks, one SVG per mode */
  int plotted[3] = {0, 0, 0}, do_plot = !cli_flag(argc, argv, "--no-plot");
  snprintf(path, ol + 64, "%s/fit.gp", out);
  FILE *g = fopen(path, "w");
  if (!g) {
    rc = cli_fail(cmd, "cannot write %s (%s)", path, strerror(errno));
    free(path);
    goto done;
  }
  fprintf(g, "# qrhyper fit: data and fitted curves, model %s (regenerate: gnuplot fit.gp)\n",
          qrh_model_name(t));
  fprintf(g, "set terminal svg size 640,480 dynamic enhanced font 'sans,12'\n");
  fprintf(g, "set key top left\nset grid\n");
  for (int md = 0; md < 3; md++) {
    if (!pb.data[md]) continue;
    const qrh_fit_data *d = pb.data[md];
    double cx[FIT_CURVE], cy[FIT_CURVE];
    if (curve(&m, d, cx, cy)) continue;
    const char *mn = qrh_fit_mode_name(md);
    fprintf(g, "$data_%s << EOD\n", mn);
    for (int i = 0; i < d->n; i++) fprintf(g, "%.10g %.10g\n", d->x[i], d->y[i]);
    fprintf(g, "EOD\n$fit_%s << EOD\n", mn);
    for (int i = 0; i < FIT_CURVE; i++) fprintf(g, "%.10g %.10g\n", cx[i], cy[i]);
    fprintf(g, "EOD\n");
    char o[96];
    snprintf(o, sizeof o, "/fit_%s.svg", mn);
    char *op = malloc(ol + sizeof o);
    if (!op) continue;
    snprintf(op, ol + sizeof o, "%s%s", out, o);
    fprintf(g, "set output ");
    gp_str(g, op);
    free(op);
    fprintf(g, "\nset title '%s: %s, R^2 = %.4f'\n", mn, qrh_model_name(t), res.r2[md]);
    fprintf(g, "set xlabel '%s'\nset ylabel 'nominal stress %s [%s]'\n",
            md == QRH_FIT_SHEAR ? "amount of shear {/Symbol g}" : "stretch {/Symbol l}",
            md == QRH_FIT_SHEAR ? "P_{12}" : "P_{11}", qrh_model_param(t, 0)->unit);
    fprintf(g, "plot $data_%s with points pt 7 ps 0.8 title 'data', "
               "$fit_%s with lines lw 2 title '%s fit'\n",
            mn, mn, qrh_model_name(t));
    plotted[md] = 1;
  }
  fprintf(g, "unset output\n");
  fclose(g);
  int gp_ok = do_plot && run_gnuplot(path) == 0;
  if (do_plot && !gp_ok)
    fprintf(stderr, "qrhyper fit: warning: gnuplot failed or is not installed; the plot "
                    "script %s is kept (gnuplot-nox)\n", path);
  if (have_block) {
    snprintf(path, ol + 64, "%s/umat_props.inp", out);
    if (props_block(&m, matname, cli_opt(argc, argv, "--for"), path) != 0)
      fprintf(stderr, "qrhyper fit: warning: could not write %s\n", path);
  }
  snprintf(path, ol + 64, "%s/fit.json", out);
  FILE *j = fopen(path, "w");
  if (!j) {
    rc = cli_fail(cmd, "cannot write %s (%s)", path, strerror(errno));
    free(path);
    goto done;
  }
  fprintf(j, "{\n  \"model\": ");
  json_str(j, qrh_model_name(t));
  fprintf(j, ",\n  \"model_id\": %d,\n  \"case\": ", qrh_model_id(t));
  json_str(j, m.kase->id);
  fprintf(j, ",\n  \"vol\": ");
  json_str(j, qrh_vol_name(m.vol));
  fprintf(j, ",\n  \"parameters\": [");
  for (int k = 0; k < qrh_model_nparam(t); k++) {
    fprintf(j, "%s\n    {\"name\": ", k ? "," : "");
    json_str(j, qrh_model_param(t, k)->name);
    fprintf(j, ", \"unit\": ");
    json_str(j, qrh_model_param(t, k)->unit);
    fprintf(j, ", \"value\": %.17g, \"state\": \"%s\"}", res.p[k], state_text(res.state[k]));
  }
  fprintf(j, "\n  ],\n  \"modes\": {");
  int first = 1;
  for (int md = 0; md < 3; md++) {
    if (!pb.data[md]) continue;
    fprintf(j, "%s\n    \"%s\": {\"file\": ", first ? "" : ",", qrh_fit_mode_name(md));
    json_str(j, files[md]);
    fprintf(j, ", \"n\": %d, \"weight\": %.17g, \"r2\": %.17g, \"rmse\": %.17g, \"plot\": ",
            res.npts[md], pb.weight[md], res.r2[md], res.rmse[md]);
    if (gp_ok && plotted[md]) fprintf(j, "\"fit_%s.svg\"}", qrh_fit_mode_name(md));
    else fprintf(j, "null}");
    first = 0;
  }
  fprintf(j, "\n  },\n  \"optimizer\": {\"method\": \"levenberg-marquardt\", \"jacobian\": "
             "\"exact (complex step + implicit lateral stretch)\", \"starts\": %d, "
             "\"best_start\": %d, \"iterations\": %d, \"total_iterations\": %d, \"cost\": "
             "%.17g, \"converged\": %s, \"reason\": ",
          res.nstarts, res.best_start, res.iterations, res.total_iterations, res.cost,
          res.converged ? "true" : "false");
  json_str(j, res.reason);
  fprintf(j, ", \"start_costs\": [");
  for (int s = 0; s < res.nstarts; s++)
    fprintf(j, "%s%.17g", s ? ", " : "", isfinite(res.start_cost[s]) ? res.start_cost[s] : -1.0);
  fprintf(j, "], \"elapsed_s\": %.6g},\n", elapsed);
  if (have_mod)
    fprintf(j, "  \"small_strain\": {\"mu_stretch\": %.17g, \"mu_shear\": [%.17g, %.17g, %.17g], "
               "\"E0_incompressible\": %.17g, \"kappa\": %.17g, \"isotropic\": %s},\n",
            mod.mu_stretch, mod.mu_shear[0], mod.mu_shear[1], mod.mu_shear[2], 3 * mod.mu_stretch,
            mod.kappa, mod.isotropic ? "true" : "false");
  else
    fprintf(j, "  \"small_strain\": null,\n");
  fprintf(j, "  \"umat_props\": ");
  if (have_block) {
    double props[64];
    int n = 0;
    qrh_umat_props_encode(&m, QRH_UMAT_AUTO, props, 64, &n, NULL);
    cli_json_array(j, props, n);
  } else {
    fprintf(j, "null");
  }
  fprintf(j, ",\n  \"r2\": {");
  for (int md = 0, c = 0; md < 3; md++)
    if (pb.data[md]) fprintf(j, "%s\"%s\": %.17g", c++ ? ", " : "", qrh_fit_mode_name(md), res.r2[md]);
  fprintf(j, "}\n}\n");
  fclose(j);
  free(path);
  printf("wrote %s/fit.json%s%s\n", out, have_block ? ", umat_props.inp" : "",
         gp_ok ? ", fit.gp and fit_*.svg" : ", fit.gp");
done:
  for (int md = 0; md < 3; md++) qrh_fit_data_free(&data[md]);
  return rc;
}
