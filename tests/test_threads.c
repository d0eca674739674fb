/* test_threads.c - thread safety of the per-point path (issue 7).
 *
 * Materials are plain data set up once and shared read-only (qrh_model.h); the per-point
 * path has no mutable globals. Here 4 threads evaluate different inputs concurrently
 * (each thread its own slice of points, every thread cycling through all shared
 * materials: every registry model, several cases, LAPACK QR, material axes), many
 * times over so the evaluations overlap, and every qrh_point record must equal the
 * serial result bit for bit (memcmp). Error messages (qrh_error) are checked the same
 * way for an error-path input. umat_ is covered by tests/test_umat.c (UMAT helper). */
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "qrh_test.h"

enum { NTHREAD = 4, NPT = 96, NMAT_MAX = 64, NREP = 20 };

static qrh_material mats[NMAT_MAX];
static int nmat;
static double Fs[NTHREAD][NPT][9];
static qrh_point serial[NTHREAD][NPT];
static qrh_point par[NTHREAD][NPT];
static char serial_msg[NTHREAD][QRH_MSG_LEN], par_msg[NTHREAD][QRH_MSG_LEN];

/* Point k of slice t uses material (t + k) % nmat, all outputs requested. */
static int eval_slice(int t, qrh_point *out, char *msg) {
  int bad = 0;
  for (int k = 0; k < NPT; k++) {
    qrh_error e;
    if (qrh_eval(&mats[(t + k) % nmat], Fs[t][k], QRH_WANT_ALL, &out[k], &e) != QRH_OK) bad++;
  }
  /* error path: det F < 0 */
  const double Fbad[9] = {1, 0.2, 0, 0, 1, 0, 0, 0, -0.5 - 0.1 * t};
  qrh_point pt;
  qrh_error e;
  memset(&e, 0, sizeof e);
  if (qrh_eval(&mats[t % nmat], Fbad, QRH_WANT_ALL, &pt, &e) == QRH_OK) bad++;
  memcpy(msg, e.msg, QRH_MSG_LEN);
  return bad;
}

static void *worker(void *arg) {
  const int t = (int)(size_t)arg;
  static qrh_point tmp[NTHREAD][NPT];
  static char tmsg[NTHREAD][QRH_MSG_LEN];
  long bad = 0;
  for (int r = 0; r < NREP; r++) {
    bad += eval_slice(t, tmp[t], tmsg[t]);
    /* keep the first repetition's record; later ones must equal it too */
    if (r == 0) {
      memcpy(par[t], tmp[t], sizeof par[t]);
      memcpy(par_msg[t], tmsg[t], QRH_MSG_LEN);
    } else if (memcmp(par[t], tmp[t], sizeof par[t]) != 0) {
      bad += 1000;
    }
  }
  return (void *)bad;
}

static void setup_materials(void) {
  static const char *const cases[] = {"I.1", "I.7", "II.9", "II.24"};
  nmat = 0;
  for (int mi = 0; qrh_model_at(mi); mi++) {
    const qrh_model_type *t = qrh_model_at(mi);
    double p[QRH_MAX_PARAMS];
    for (int k = 0; k < qrh_model_nparam(t); k++) p[k] = qrh_model_param(t, k)->example;
    for (int ci = 0; ci < 4 && nmat + 2 <= NMAT_MAX; ci++) {
      qrh_error e;
      qrh_material *m = &mats[nmat];
      assert_int_equal(qrh_material_setup(m, t, qrh_case_find(cases[ci]), p, qrh_model_nparam(t), &e), QRH_OK);
      if (ci == 1) assert_int_equal(qrh_material_set_qr_method(m, QRH_QR_LAPACK, &e), QRH_OK);
      if (ci == 2) {
        const double a[3] = {0.3, 1, 0.2}, b[3] = {1, 0, 1};
        assert_int_equal(qrh_material_set_axes(m, a, b, &e), QRH_OK);
      }
      nmat++;
    }
  }
  assert_true(nmat >= 4);
}

static void test_threads_bitwise(void **state) {
  (void)state;
  setup_materials();
  qrh_rng rng = {4242};
  for (int t = 0; t < NTHREAD; t++)
    for (int k = 0; k < NPT; k++) qrh_rng_deformation(&rng, 0.5, 2.0, Fs[t][k]);
  /* serial reference */
  for (int t = 0; t < NTHREAD; t++) assert_int_equal(eval_slice(t, serial[t], serial_msg[t]), 0);
  pthread_t th[NTHREAD];
  for (int t = 0; t < NTHREAD; t++)
    assert_int_equal(pthread_create(&th[t], NULL, worker, (void *)(size_t)t), 0);
  long bad = 0;
  for (int t = 0; t < NTHREAD; t++) {
    void *rv;
    assert_int_equal(pthread_join(th[t], &rv), 0);
    bad += (long)rv;
  }
  assert_int_equal(bad, 0);
  int differ = 0;
  for (int t = 0; t < NTHREAD; t++) {
    for (int k = 0; k < NPT; k++)
      if (memcmp(&serial[t][k], &par[t][k], sizeof(qrh_point)) != 0) {
        printf("thread %d point %d differs from the serial result\n", t, k);
        differ++;
      }
    if (memcmp(serial_msg[t], par_msg[t], QRH_MSG_LEN) != 0) differ++;
  }
  printf("%d threads x %d repetitions x %d points (%d materials): %d records differ\n", NTHREAD,
         NREP, NPT, nmat, differ);
  assert_int_equal(differ, 0);
}

int main(void) {
  const struct CMUnitTest tests[] = {cmocka_unit_test(test_threads_bitwise)};
  return cmocka_run_group_tests(tests, NULL, NULL);
}
