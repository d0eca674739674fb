/* fuzz_csv.c - libFuzzer target (2a): arbitrary bytes as CSV text through the fitting
 * data parser qrh_fit_data_parse (src/fit/data.c), first byte = test mode (including
 * invalid ones). Invariants (abort = finding): on success n >= 3 and all x, y finite with
 * x > 0 for stretch modes; on error a message and an empty record. ASan checks the parser's
 * reads (the text is an exact-size heap copy) and LeakSanitizer its frees. */
#include <stdio.h>
#include <stdlib.h>

#include "fuzz_common.h"
#include "qrh_internal.h"
#include "qrh_internal.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (size < 1) return 0;
  const int mode = (int)(data[0] % 5) - 1; /* -1 .. 3: two invalid modes */
  char *text = malloc(size);
  if (!text) abort();
  memcpy(text, data + 1, size - 1);
  text[size - 1] = '\0';
  qrh_fit_data d;
  qrh_error e;
  memset(&e, 0, sizeof e);
  int st = qrh_fit_data_parse(text, "fuzz.csv", mode, &d, &e);
  if (st == QRH_OK) {
    if (d.n < 3 || !d.x || !d.y) abort();
    for (int k = 0; k < d.n; k++) {
      if (!isfinite(d.x[k]) || !isfinite(d.y[k])) abort();
      if (mode != QRH_FIT_SHEAR && !(d.x[k] > 0)) abort();
    }
    qrh_fit_data_free(&d);
  } else {
    if (e.msg[0] == '\0' || memchr(e.msg, '\0', sizeof e.msg) == NULL) abort();
    qrh_fit_data_free(&d); /* must be safe on the empty record */
  }
  free(text);
  return 0;
}
