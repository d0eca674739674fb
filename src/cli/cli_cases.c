/* cli_cases.c - `qrhyper cases`: one line per case, ID<TAB>FACTORS<TAB>CLASS. */
#include <math.h>
#include <string.h>

#include "cli.h"

int cli_cases(int argc, char **argv) {
  static const char *const none[] = {NULL};
  if (cli_check_options("cases", argc, argv, none, none)) return 2;
  for (int k = 0; k < QRH_NCASES; k++) {
    char buf[64];
    const qrh_case *c = qrh_case_at(k);
    printf("%s\t%s\t%s\n", c->id, qrh_case_factors_text(c, buf, sizeof buf), qrh_case_class(c)->id);
  }
  return 0;
}

