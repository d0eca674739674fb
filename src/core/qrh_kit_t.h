/* qrh_kit_t.h - helpers for model code (template: included once per scalar pass by
 * src/core/model_instance.c before the model file; no include guard). */

/* S(a, d) = sinh(a d) / sinh(d), smooth through d = 0: the divided differences of the
 * PRINCIPAL route (qrhyper/model.h). By its Taylor series
 *   S = a [1 + (a^2 - 1) d^2/6 + (a^2 - 1)(3a^2 - 7) d^4/360]
 * when max(|a|, 1)|d| < 1e-3 (truncation below (a d)^6/5040 < 2e-22), directly otherwise. */
static inline QS QFN(qrhi_sinh_ratio)(QS a, QS d) {
  const double ar = fabs(QRE(a)), dr = fabs(QRE(d));
  if ((ar > 1.0 ? ar : 1.0) * dr < 1e-3) {
    const QS a2 = a * a, d2 = d * d;
    return a * (1.0 + (a2 - 1.0) * d2 / 6.0 + (a2 - 1.0) * (3.0 * a2 - 7.0) * d2 * d2 / 360.0);
  }
  return QSINH(a * d) / QSINH(d);
}
