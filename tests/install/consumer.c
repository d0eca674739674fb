/* consumer.c - a tiny external program built against an installed qrhyper using only
 * `pkg-config --cflags --libs qrhyper` (tests/install.mk, check-install). It checks that
 * the header and the linked library agree on the version and that one point evaluates
 * (neo-Hookean under simple shear: sigma_12 = mu gamma / J^{5/3}... with J = 1, exactly
 * mu gamma, to 1e-14 relative). Exit status 0 on success. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <qrhyper/qrhyper.h>

int main(void) {
  if (strcmp(qrh_version(), QRH_VERSION_STRING) != 0) {
    fprintf(stderr, "consumer: header %s, library %s\n", QRH_VERSION_STRING, qrh_version());
    return 1;
  }
  const double p[2] = {2.0, 100.0}, g = 0.3;
  const double F[9] = {1, g, 0, 0, 1, 0, 0, 0, 1};
  qrh_material m;
  qrh_point pt;
  qrh_error e;
  if (qrh_material_init(&m, "qr-neo-hookean", "II.1", p, 2, &e) ||
      qrh_eval(&m, F, QRH_WANT_DDSDDE, &pt, &e)) {
    fprintf(stderr, "consumer: %s\n", e.msg);
    return 1;
  }
  const double want = p[0] * g; /* isochoric simple shear: sigma_12 = mu gamma */
  if (!(fabs(pt.cauchy[QRH_12] - want) <= 1e-14 * want)) {
    fprintf(stderr, "consumer: sigma_12 = %.17g, expected %.17g\n", pt.cauchy[QRH_12], want);
    return 1;
  }
  printf("consumer: qrhyper %s from pkg-config, %d models, sigma_12 = %.15g (mu gamma)\n",
         qrh_version(), qrh_model_count(), pt.cauchy[QRH_12]);
  return 0;
}
