/* route_classical_t.h - the routes of the classical isotropic models (template; THEORY.md
 * sections 5-6; included by eval_t.h for double and double _Complex). Each evaluates the
 * model at F (the core passes F = R: objective models only) and returns W, the Kirchhoff
 * stress tau[6] and, when ctau is non-NULL, the tangent of the Jaumann rate of Kirchhoff
 * stress ctau[36] (= J DDSDDE; tensor components, engineering-shear columns).
 *
 *   RESPONSE     the model's own isochoric stress and Truesdell tangent; the core adds
 *                U(J) and the Jaumann terms (classical_jaumann).
 *   INVARIANTS   W = psi(I1b, I2b) + U(J), bbar = J^{-2/3} F F^T, I1b = tr bbar,
 *                I2b = (I1b^2 - tr bbar^2)/2. Fictitious stress and tangent (Holzapfel
 *                2000, sections 6.4-6.6, pushed forward with Fbar; Kirchhoff form):
 *                  taub = 2 (psi1 + I1b psi2) bbar - 2 psi2 bbar^2,  tau_iso = dev taub
 *                  cb   = 4 [(psi11 + 2 I1b psi12 + psi2 + I1b^2 psi22) bbar(x)bbar
 *                         - (psi12 + I1b psi22)(bbar(x)bbar^2 + bbar^2(x)bbar)
 *                         + psi22 bbar^2(x)bbar^2 - psi2 I_bbar],
 *                         (I_bbar)_ijkl = (b_ik b_jl + b_il b_jk)/2
 *                  c_iso = P cb P + 2/3 tr(taub) P - 2/3 (tau_iso(x)1 + 1(x)tau_iso),
 *                  P = II - 1/3 1(x)1.
 *   PRINCIPAL    W = sum_a w(eb_a) + U(J), eb_a the isochoric principal log stretches
 *                (Valanis-Landel; the Ogden models). With s_a = w'(eb_a), t_a = w''(eb_a),
 *                  tau = sum_a beta_a n_a (x) n_a,  beta_a = s_a - (s1+s2+s3)/3 + J U'(J),
 *                and the Jaumann rate of an isotropic tau(b) (derived for this project from
 *                b' = l b + b l^T and n_a' in the eigenbasis; the spin cancels)
 *                  (tau^J)_aa = sum_b (d beta_a / d e_b) d_bb,
 *                  d beta_a / d e_b = t_a delta_ab - (t_a + t_b)/3 + (t1+t2+t3)/9
 *                                     + J (U' + J U''),
 *                  (tau^J)_ab = theta_ab d_ab (a != b), theta_ab = (beta_a - beta_b)
 *                  coth(e_a - e_b) = phi_ab cosh(e_a - e_b),
 *                phi_ab = (s_a - s_b) / sinh(e_a - e_b) from the model, smooth through
 *                coincident stretches (F = I, equibiaxial, pure dilatation): no
 *                perturbation of the stretches is needed.
 *                Eigenvectors: cyclic Jacobi on bbar (3x3). Within a cluster of equal
 *                stretches they are arbitrary, but every coefficient is continuous there,
 *                so stress and tangent are unaffected. The complex instance does not run
 *                Jacobi on complex numbers (eigenvector derivatives ~ 1/gap would amplify
 *                the rounding of beta_a - beta_b near coincidence): it diagonalizes the
 *                real part, B = V diag(b) V^T, and carries the O(h) imaginary part X to
 *                first order (Daleckii-Krein): eigenvalues b_a + i X'_aa, X' = V^T X V, and
 *                off-diagonal stress tau'_ab = (beta_a - beta_b)/(b_a - b_b) i X'_ab
 *                = phi_ab / (2 lb_a lb_b) i X'_ab, again smooth through coincidence. This
 *                is exact for the imaginary part of W and tau (h = 1e-30, first order);
 *                the imaginary part of the complex tangent omits the eigenvector-rotation
 *                terms (nothing uses second derivatives).
 * In every route the volumetric part is the core's: c_vol = J (U' + J U'') 1(x)1
 * - 2 J U' II (Truesdell), and the Jaumann tangent adds
 * 1/2 (d_ik t_jl + t_ik d_jl + d_il t_jk + t_il d_jk) of the total tau. */

static inline QS QFN(det3)(const QS F[9]) {
  return F[0] * (F[4] * F[8] - F[5] * F[7]) - F[1] * (F[3] * F[8] - F[5] * F[6]) +
         F[2] * (F[3] * F[7] - F[4] * F[6]);
}

/* J = det F and bbar = J^{-2/3} F F^T (full 3x3); 0 when J <= 0. */
static inline int QFN(bbar_of)(const QS F[9], QS *J, QS b3[9]) {
  *J = QFN(det3)(F);
  if (!(QRE(*J) > 0)) return 0;
  const QS j23 = QPOW(*J, -2.0 / 3.0);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      b3[3 * i + j] =
          j23 * (F[3 * i] * F[3 * j] + F[3 * i + 1] * F[3 * j + 1] + F[3 * i + 2] * F[3 * j + 2]);
  return 1;
}

/* ctau = c_iso + c_vol + stress terms of the Jaumann rate of the total tau. */
static void QFN(classical_jaumann)(QS J, QS dU, QS d2U, const QS tau[6], const QS c[36],
                                   QS ctau[36]) {
  static const int vi[6] = QRH_VOIGT_ROW_INIT, vj[6] = QRH_VOIGT_COL_INIT;
  QS t[9];
  QRH_UNROLL(6) for (int I = 0; I < 6; I++) t[3 * vi[I] + vj[I]] = t[3 * vj[I] + vi[I]] = tau[I];
  /* (unrolled: the index tests fold at compile time) */
  QRH_UNROLL(6) for (int I = 0; I < 6; I++) {
    const int i = vi[I], j = vj[I];
    QRH_UNROLL(6) for (int K = 0; K < 6; K++) {
      const int k = vi[K], l = vj[K];
      const double ii = I == K ? (I < 3 ? 1.0 : 0.5) : 0.0; /* symmetric identity II */
      const double oo = (I < 3 && K < 3) ? 1.0 : 0.0;       /* 1 (x) 1 */
      const QS cc = c[6 * I + K] + J * (dU + J * d2U) * oo - 2.0 * J * dU * ii;
      const QS s = (i == k ? t[3 * j + l] : 0) + (j == l ? t[3 * i + k] : 0) +
                   (i == l ? t[3 * j + k] : 0) + (j == k ? t[3 * i + l] : 0);
      ctau[6 * I + K] = cc + 0.5 * s;
    }
  }
}

static int QFN(response_route)(const qrh_material *m, const QS *p, const QS F[9], QS *W,
                               QS tau[6], QS ctau[36]) {
  const QS J = QFN(det3)(F);
  if (!(QRE(J) > 0)) return QRH_ERR_DOMAIN;
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, &d2U);
  QS c[36];
  *W = U;
  QRH_UNROLL(6) for (int I = 0; I < 6; I++) tau[I] = I < 3 ? J * dU : 0.0;
  if (ctau)
    QRH_UNROLL(36) for (int k = 0; k < 36; k++) c[k] = 0;
  const int st = QROUTE(m, response)(m, p, F, J, W, tau, ctau ? c : NULL);
  if (st != QRH_OK) return st;
  if (ctau) QFN(classical_jaumann)(J, dU, d2U, tau, c, ctau);
  return QRH_OK;
}

static int QFN(invariants_route)(const qrh_material *m, const QS *p, const QS F[9], QS *W,
                                 QS tau[6], QS ctau[36]) {
  static const int vi[6] = QRH_VOIGT_ROW_INIT, vj[6] = QRH_VOIGT_COL_INIT;
  QS J, b3[9]; /* bbar, full 3x3 */
  if (!QFN(bbar_of)(F, &J, b3)) return QRH_ERR_DOMAIN;
  QS bb3[9]; /* bbar^2 */
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      bb3[3 * i + j] = b3[3 * i] * b3[j] + b3[3 * i + 1] * b3[3 + j] + b3[3 * i + 2] * b3[6 + j];
  QS b[6], bb[6];
  for (int I = 0; I < 6; I++) {
    b[I] = b3[3 * vi[I] + vj[I]];
    bb[I] = bb3[3 * vi[I] + vj[I]];
  }
  const QS i1 = b[0] + b[1] + b[2];
  const QS i2 = 0.5 * (i1 * i1 - (bb[0] + bb[1] + bb[2]));
  QS d[6] = {0, 0, 0, 0, 0, 0};
  int st = QROUTE(m, invariants)(m, p, i1, i2, d);
  if (st != QRH_OK) return st;
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, &d2U);
  *W = d[0] + U;
  const QS a1 = 2.0 * (d[1] + i1 * d[2]), a2 = -2.0 * d[2];
  QS tb[6], tiso[6];
  for (int I = 0; I < 6; I++) tb[I] = a1 * b[I] + a2 * bb[I];
  const QS trtb = tb[0] + tb[1] + tb[2];
  for (int I = 0; I < 6; I++) tiso[I] = tb[I] - (I < 3 ? trtb / 3.0 : 0.0);
  for (int I = 0; I < 6; I++) tau[I] = tiso[I] + (I < 3 ? J * dU : 0.0);
  if (!ctau) return QRH_OK;
  /* fictitious tangent cb (tensor components) */
  const QS k_bb = 4.0 * (d[3] + 2.0 * i1 * d[4] + d[2] + i1 * i1 * d[5]);
  const QS k_mix = -4.0 * (d[4] + i1 * d[5]);
  const QS k_b2b2 = 4.0 * d[5];
  const QS k_id = -4.0 * d[2];
  QS cb[36];
  for (int I = 0; I < 6; I++) {
    const int i = vi[I], j = vj[I];
    for (int K = 0; K < 6; K++) {
      const int k = vi[K], l = vj[K];
      QS ib = 0.5 * (b3[3 * i + k] * b3[3 * j + l] + b3[3 * i + l] * b3[3 * j + k]);
      cb[6 * I + K] = k_bb * b[I] * b[K] + k_mix * (b[I] * bb[K] + bb[I] * b[K]) +
                      k_b2b2 * bb[I] * bb[K] + k_id * ib;
    }
  }
  /* P cb P = cb - 1/3 (1 (x) r + r (x) 1) + s/9 1 (x) 1, r_K = sum_{J normal} cb_JK */
  QS r[6], s = 0, c[36];
  for (int K = 0; K < 6; K++) r[K] = cb[K] + cb[6 + K] + cb[12 + K];
  for (int K = 0; K < 3; K++) s += r[K];
  for (int I = 0; I < 6; I++) {
    const double nI = I < 3 ? 1.0 : 0.0;
    for (int K = 0; K < 6; K++) {
      const double nK = K < 3 ? 1.0 : 0.0;
      const double ii = I == K ? (I < 3 ? 1.0 : 0.5) : 0.0; /* symmetric identity II */
      const double oo = nI * nK;                             /* 1 (x) 1 */
      c[6 * I + K] = cb[6 * I + K] - (nI * r[K] + r[I] * nK) / 3.0 + s * oo / 9.0 +
                     2.0 / 3.0 * trtb * (ii - oo / 3.0) - 2.0 / 3.0 * (tiso[I] * nK + nI * tiso[K]);
    }
  }
  QFN(classical_jaumann)(J, dU, d2U, tau, c, ctau);
  return QRH_OK;
}

#ifndef QRH_CX
/* Cyclic Jacobi (real pass only): a (3x3 symmetric, row major) -> diagonal; V columns =
 * eigenvectors, a_in = V diag V^T. */
static void qrhi_jacobi3(double a[9], double V[9]) {
  static const int pp[3] = {0, 0, 1}, qq[3] = {1, 2, 2};
  for (int k = 0; k < 9; k++) V[k] = (k % 4 == 0) ? 1.0 : 0.0;
  for (int sweep = 0; sweep < 60; sweep++) {
    int any = 0;
    for (int r = 0; r < 3; r++) {
      const int p = pp[r], q = qq[r];
      const double apq = a[3 * p + q];
      const double sc = fabs(a[3 * p + p]) + fabs(a[3 * q + q]);
      /* Below eps^2 relative the rotation changes nothing representable; going further
       * lets apq^2 underflow (t = 2apq/0 -> NaN for equal eigenvalues). */
      if (fabs(apq) <= 0x1p-104 * sc) {
        a[3 * p + q] = a[3 * q + p] = 0;
        continue;
      }
      any = 1;
      const double D = a[3 * q + q] - a[3 * p + p];
      const double sq = hypot(D, 2.0 * apq);
      const double t = 2.0 * apq / (D >= 0 ? D + sq : D - sq);
      const double c = 1.0 / sqrt(1.0 + t * t), s = t * c;
      /* a <- G^T a G with G = rotation in the (p, q) plane */
      for (int k = 0; k < 3; k++) {
        const double akp = a[3 * k + p], akq = a[3 * k + q];
        a[3 * k + p] = c * akp - s * akq;
        a[3 * k + q] = s * akp + c * akq;
      }
      for (int k = 0; k < 3; k++) {
        const double apk = a[3 * p + k], aqk = a[3 * q + k];
        a[3 * p + k] = c * apk - s * aqk;
        a[3 * q + k] = s * apk + c * aqk;
      }
      a[3 * p + q] = a[3 * q + p] = 0;
      for (int k = 0; k < 3; k++) {
        const double vkp = V[3 * k + p], vkq = V[3 * k + q];
        V[3 * k + p] = c * vkp - s * vkq;
        V[3 * k + q] = s * vkp + c * vkq;
      }
    }
    if (!any) break;
  }
}
#endif

static int QFN(principal_route)(const qrh_material *m, const QS *p, const QS F[9], QS *W,
                                QS tau[6], QS ctau[36]) {
  static const int vi[6] = QRH_VOIGT_ROW_INIT, vj[6] = QRH_VOIGT_COL_INIT;
  QS J, a[9], V[9]; /* a = bbar */
  if (!QFN(bbar_of)(F, &J, a)) return QRH_ERR_DOMAIN;
#ifdef QRH_CX
  /* eigenvectors of the real part only; the imaginary part X (O(h)) to first order */
  double Br[9], Vr[9];
  QS Xp[9];
  for (int k = 0; k < 9; k++) Br[k] = creal(a[k]);
  qrhi_jacobi3(Br, Vr);
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) {
      double x = 0;
      for (int k = 0; k < 3; k++)
        for (int l = 0; l < 3; l++) x += Vr[3 * k + i] * cimag(a[3 * k + l]) * Vr[3 * l + j];
      Xp[3 * i + j] = x;
    }
  for (int k = 0; k < 9; k++) V[k] = Vr[k];
  for (int k = 0; k < 3; k++) a[4 * k] = Br[4 * k] + Xp[4 * k] * _Complex_I;
#else
  qrhi_jacobi3(a, V);
#endif
  QS eb[3]; /* isochoric log stretches; sum is 0 up to round-off, enforced below */
  for (int k = 0; k < 3; k++) eb[k] = 0.5 * QLOG1P(a[4 * k] - 1.0);
  {
    const QS mean = (eb[0] + eb[1] + eb[2]) / 3.0;
    for (int k = 0; k < 3; k++) eb[k] -= mean;
  }
  QS U, dU, d2U;
  QFN(qrhi_vol)(m->vol, p[qrhi_kappa_index(m->type)], J, &U, &dU, &d2U);
  QS w = U, sp[3] = {0, 0, 0}, tp[3] = {0, 0, 0}, phi[3] = {0, 0, 0};
  const int st = QROUTE(m, principal)(m, p, eb, &w, sp, tp, phi);
  if (st != QRH_OK) return st;
  *W = w;
  const QS smean = (sp[0] + sp[1] + sp[2]) / 3.0, pv = J * dU;
  QS beta[3], dd[3];
  for (int k = 0; k < 3; k++) beta[k] = sp[k] - smean + pv;
  for (int S = 3; S < 6; S++) dd[S - 3] = eb[vi[S]] - eb[vj[S]];
  /* tau = V tau' V^T, tau' = diag(beta) (+ first-order off-diagonal in the complex pass:
   * (beta_a - beta_b)/(b_a - b_b) i X'_ab = phi_ab / (2 lb_a lb_b) i X'_ab) */
  QS tp3[9] = {beta[0], 0, 0, 0, beta[1], 0, 0, 0, beta[2]};
#ifdef QRH_CX
  for (int S = 3; S < 6; S++) {
    const int A = vi[S], B = vj[S];
    const QS x = phi[S - 3] / (2.0 * QEXP(eb[A] + eb[B])) * Xp[3 * A + B] * _Complex_I;
    tp3[3 * A + B] = tp3[3 * B + A] = x;
  }
#endif
  for (int I = 0; I < 6; I++) {
    const int i = vi[I], j = vj[I];
    QS x = 0;
    for (int k = 0; k < 3; k++)
      for (int l = 0; l < 3; l++) x += V[3 * i + k] * tp3[3 * k + l] * V[3 * j + l];
    tau[I] = x;
  }
  if (!ctau) return QRH_OK;
  /* tangent in the eigenframe (tensor components, engineering columns) */
  QS ce[36];
  for (int k = 0; k < 36; k++) ce[k] = 0;
  const QS T = tp[0] + tp[1] + tp[2], kv = J * (dU + J * d2U);
  for (int A = 0; A < 3; A++)
    for (int B = 0; B < 3; B++)
      ce[6 * A + B] = (A == B ? tp[A] : 0.0) - (tp[A] + tp[B]) / 3.0 + T / 9.0 + kv;
  for (int S = 3; S < 6; S++) /* c_abab = theta_ab / 2 = phi_ab cosh(d_ab) / 2 */
    ce[6 * S + S] = 0.5 * phi[S - 3] * QCOSH(dd[S - 3]);
  /* rotate: ctau = M ce M^T, M = sym_push(V) (stress components from eigenframe) */
  QS M[36], tmp[36];
  for (int I = 0; I < 6; I++) {
    const int i = vi[I], j = vj[I];
    for (int K = 0; K < 6; K++) {
      const int k = vi[K], l = vj[K];
      QS v = V[3 * i + k] * V[3 * j + l];
      if (k != l) v += V[3 * i + l] * V[3 * j + k];
      M[6 * I + K] = v;
    }
  }
  for (int I = 0; I < 6; I++)
    for (int K = 0; K < 6; K++) {
      QS s = 0;
      for (int P = 0; P < 6; P++) s += M[6 * I + P] * ce[6 * P + K];
      tmp[6 * I + K] = s;
    }
  for (int I = 0; I < 6; I++)
    for (int K = 0; K < 6; K++) {
      QS s = 0;
      for (int P = 0; P < 6; P++) s += tmp[6 * I + P] * M[6 * K + P];
      ctau[6 * I + K] = s;
    }
  return QRH_OK;
}
