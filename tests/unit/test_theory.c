/* Unit test (label fast) of the theory module (include/snapoff/theory.h):
 * Persson-Brener I(omega), q_c(v), G/G0, F_p ratio, the q0 fit, and the static
 * formulas of spec section 7. Every expected value is derived independently of
 * the library code; the derivation is named beside each check. Exit status 0
 * only if every check passes. */
#include <snapoff/theory.h>
#include "snaptest.h"

static PetscReal RelErr(PetscReal a, PetscReal b) { return PetscAbsReal(a - b) / PetscMax(PetscAbsReal(b), 1e-300); }

/* The supplement's closed form, written here independently of the library:
 * I(w) = (1 - E0/E1)(sqrt(1 + (w tau)^2) - 1)/(w tau), tau the creep time. */
static PetscReal PaperI(PetscReal ratio, PetscReal tau, PetscReal w)
{
  const PetscReal a = w * tau;
  return (1.0 - 1.0 / ratio) * a / (sqrt(1.0 + a * a) + 1.0); /* = (sqrt(1+a^2)-1)/a */
}

/* The supplement's self-consistent equation q/q0 = 1 - I(v q) solved by plain
 * bisection on y = q/q0 in (0, 1] (h(y) = y - 1 + I(v q0 y) increases). */
static PetscReal PaperQcOverQ0(PetscReal ratio, PetscReal tau, PetscReal q0, PetscReal v)
{
  PetscReal lo = 0.0, hi = 1.0;
  for (int it = 0; it < 200; it++) {
    const PetscReal m = 0.5 * (lo + hi);
    if (m - 1.0 + PaperI(ratio, tau, v * q0 * m) > 0) hi = m;
    else lo = m;
  }
  return 0.5 * (lo + hi);
}

/* Brute-force I(omega) for any rheology: composite Simpson in theta
 * (x = sin theta), split into pieces at x = 10^-k so the peak near x = 0 of
 * width ~1/(omega t) is resolved; used only for the multi-arm Prony check. */
static PetscReal BruteI(SnapRheology rh, PetscReal omega)
{
  const int nsub = 4000;
  PetscReal s    = 0.0, edges[12];
  int       ne   = 0;
  edges[ne++]    = 0.0;
  for (int k = 8; k >= 1; k--) edges[ne++] = asin(pow(10.0, -k));
  edges[ne++] = 0.5 * PETSC_PI;
  for (int e = 0; e + 1 < ne; e++) {
    const PetscReal a = edges[e], b = edges[e + 1], h = (b - a) / nsub;
    for (int i = 0; i <= nsub; i++) {
      const PetscReal th = a + i * h, x = sin(th), c = cos(th);
      PetscReal       Ere, Eim, f;
      if (th == 0.0) { /* limit x -> 0: Im{E0/E(xw)}/x -> w d/dw Im{E0/E}|0, tiny-x evaluation */
        const PetscReal xe = 1e-12;
        SnapRheologyComplexModulus(rh, omega * xe, &Ere, &Eim);
        f = (-rh->E_relaxed * Eim / (Ere * Ere + Eim * Eim)) / xe;
      } else {
        SnapRheologyComplexModulus(rh, omega * x, &Ere, &Eim);
        f = (-rh->E_relaxed * Eim / (Ere * Ere + Eim * Eim)) / x;
      }
      s += (i == 0 || i == nsub ? 1.0 : (i % 2 ? 4.0 : 2.0)) * h / 3.0 * c * c * f;
    }
  }
  return 2.0 / PETSC_PI * s;
}

static PetscErrorCode CreateSLS(const char *type, PetscReal ratio, PetscReal tau, SnapRheology *rh)
{
  SnapRheologyParams p;

  PetscFunctionBegin;
  p.E0  = 1.0;
  p.E1  = ratio;
  p.tau = tau;
  PetscCall(SnapRheologyCreate(type, &p, rh));
  PetscFunctionReturn(0);
}

/* 1. I(omega): quadrature = closed form = paper formula; limits */
static PetscErrorCode TestI(void)
{
  const char     *types[]  = {"sls_maxwell", "sls_kelvin"};
  const PetscReal ratios[] = {10.0, 100.0, 1000.0};
  PetscReal       worst    = 0.0;

  PetscFunctionBegin;
  for (int t = 0; t < 2; t++)
    for (int r = 0; r < 3; r++)
      for (int taui = 0; taui < 2; taui++) {
        const PetscReal tau = taui ? 2.5 : 1.0; /* scene -tau: the Kelvin creep time (spec section 3) */
        SnapRheology    rh;
        PetscReal       tc, c1;
        PetscCall(CreateSLS(types[t], ratios[r], tau, &rh));
        /* creep time derived from the coefficients must be the scene's tau
         * (sls_maxwell stores tau_R = tau E0/E1, so tau_c = tau_R E1/E0) */
        PetscCall(SnapTheoryCreepTime(rh, &tc));
        SNAP_CHECK(RelErr(tc, tau) < 1e-14, "%s E1/E0=%g: creep time %.17g, expected %g", types[t], (double)ratios[r], (double)tc, (double)tau);
        /* small-w slope: (sqrt(1+a^2)-1)/a = a/2 - a^3/8 + ..., so c1 = (1-E0/E1) tau/2 */
        PetscCall(SnapTheoryISlope(rh, &c1));
        SNAP_CHECK(RelErr(c1, 0.5 * (1.0 - 1.0 / ratios[r]) * tau) < 1e-13, "%s E1/E0=%g: I slope %.17g, expected %.17g", types[t], (double)ratios[r],
                   (double)c1, (double)(0.5 * (1.0 - 1.0 / ratios[r]) * tau));
        for (int k = -6; k <= 6; k++) { /* omega = 1e-3 .. 1e3, two per decade */
          const PetscReal w = pow(10.0, 0.5 * k), ref = PaperI(ratios[r], tau, w);
          PetscReal       Iq, Ic;
          PetscCall(SnapTheoryI(rh, w, SNAP_THEORY_QUADRATURE, &Iq));
          PetscCall(SnapTheoryI(rh, w, SNAP_THEORY_CLOSED_FORM, &Ic));
          SNAP_CHECK(RelErr(Iq, Ic) < 1e-9, "%s E1/E0=%g tau=%g w=%g: quadrature %.17g vs closed form %.17g", types[t], (double)ratios[r],
                     (double)tau, (double)w, (double)Iq, (double)Ic);
          SNAP_CHECK(RelErr(Ic, ref) < 1e-13, "%s E1/E0=%g tau=%g w=%g: closed form %.17g vs paper %.17g", types[t], (double)ratios[r], (double)tau,
                     (double)w, (double)Ic, (double)ref);
          worst = PetscMax(worst, RelErr(Iq, ref));
        }
        /* omega -> inf: I = (1-E0/E1)(1 - 1/a + O(1/a^2)), a = w tau */
        for (int m = 0; m < 2; m++) {
          const PetscReal w = 1e8;
          PetscReal       Iv, lim = 1.0 - 1.0 / ratios[r];
          PetscCall(SnapTheoryI(rh, w, m ? SNAP_THEORY_QUADRATURE : SNAP_THEORY_CLOSED_FORM, &Iv));
          SNAP_CHECK(Iv < lim && (lim - Iv) / lim < 1.01 / (w * tau) && (lim - Iv) / lim > 0.99 / (w * tau),
                     "%s E1/E0=%g: I(1e8) = %.17g, limit %.17g (method %d)", types[t], (double)ratios[r], (double)Iv, (double)lim, m);
        }
        /* omega -> 0: I/w = c1 (1 - a^2/4 + ...) */
        for (int m = 0; m < 2; m++) {
          const PetscReal w = 1e-4, c1ref = 0.5 * (1.0 - 1.0 / ratios[r]) * tau;
          PetscReal       Iv;
          PetscCall(SnapTheoryI(rh, w, m ? SNAP_THEORY_QUADRATURE : SNAP_THEORY_CLOSED_FORM, &Iv));
          SNAP_CHECK(RelErr(Iv / w, c1ref * (1.0 - 0.25 * w * w * tau * tau)) < 1e-10,
                     "%s E1/E0=%g: I(1e-4)/1e-4 = %.17g, expected slope %.17g (method %d)", types[t], (double)ratios[r], (double)(Iv / w),
                     (double)c1ref, m);
        }
        PetscCall(SnapRheologyDestroy(&rh));
      }
  printf("  I: worst relative deviation quadrature vs paper closed form = %.3g\n", (double)worst);
  PetscFunctionReturn(0);
}

/* 2. Prony: one arm (E1-E0, tau E0/E1) is sls_maxwell; two arms vs brute force */
static PetscErrorCode TestProny(void)
{
  SnapRheologyParams p = {1.0, 100.0, 1.0};
  SnapRheology       pr, mx;
  const PetscReal    q0 = 2.0 * PETSC_PI / 0.019;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "99"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.01"));
  PetscCall(SnapRheologyCreate("prony", &p, &pr));
  PetscCall(SnapRheologyCreate("sls_maxwell", &p, &mx));
  for (int k = -4; k <= 4; k++) {
    const PetscReal v = pow(10.0, k);
    PetscReal       qp, qm, qpc;
    PetscCall(SnapTheoryQc(pr, SNAP_THEORY_QUADRATURE, q0, v, &qp));
    PetscCall(SnapTheoryQc(pr, SNAP_THEORY_CLOSED_FORM, q0, v, &qpc));
    PetscCall(SnapTheoryQc(mx, SNAP_THEORY_CLOSED_FORM, q0, v, &qm));
    SNAP_CHECK(RelErr(qp, qm) < 1e-10, "prony(1 arm) quadrature q_c %.17g vs sls_maxwell %.17g at v=%g", (double)qp, (double)qm, (double)v);
    SNAP_CHECK(RelErr(qpc, qm) < 1e-13, "prony(1 arm) closed form q_c %.17g vs sls_maxwell %.17g at v=%g", (double)qpc, (double)qm, (double)v);
  }
  PetscCall(SnapRheologyDestroy(&pr));
  PetscCall(SnapRheologyDestroy(&mx));

  /* two arms: no closed form (error PETSC_ERR_SUP); quadrature vs brute-force
   * Simpson; I(inf) = 1 - E0/E_inst (Kramers-Kronig: (2/pi) int_0^inf
   * Im{1/E(s)}/s ds = 1/E(0) - 1/E(inf)) */
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "9,90"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "1,0.001"));
  PetscCall(SnapRheologyCreate("prony", &p, &pr));
  {
    PetscErrorCode ierr;
    PetscReal      Iv = 0.0, lim = 1.0 - 1.0 / 100.0;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapTheoryI(pr, 1.0, SNAP_THEORY_CLOSED_FORM, &Iv);
    PetscCall(PetscPopErrorHandler());
    SNAP_CHECK(ierr == PETSC_ERR_SUP, "closed form on a 2-arm prony: error %d, expected PETSC_ERR_SUP", (int)ierr);
    for (int k = -2; k <= 4; k++) {
      const PetscReal w = pow(10.0, k), ref = BruteI(pr, w);
      PetscCall(SnapTheoryI(pr, w, SNAP_THEORY_QUADRATURE, &Iv));
      SNAP_CHECK(RelErr(Iv, ref) < 1e-9, "2-arm prony w=%g: quadrature %.17g vs brute force %.17g", (double)w, (double)Iv, (double)ref);
    }
    PetscCall(SnapTheoryI(pr, 1e12, SNAP_THEORY_QUADRATURE, &Iv));
    SNAP_CHECK(RelErr(Iv, lim) < 1e-8, "2-arm prony: I(1e12) = %.17g, Kramers-Kronig limit %.17g", (double)Iv, (double)lim);
  }
  PetscCall(SnapRheologyDestroy(&pr));
  PetscCall(PetscOptionsClearValue(NULL, "-prony_E"));
  PetscCall(PetscOptionsClearValue(NULL, "-prony_tau"));
  PetscFunctionReturn(0);
}

/* 3. q_c(v): q_c(0) = q0, residual, agreement with the test's own bisection,
 *    monotonicity, plateau */
static PetscErrorCode TestQc(void)
{
  const PetscReal ratios[] = {10.0, 100.0, 1000.0};
  const PetscReal q0       = 2.0 * PETSC_PI / 0.019;
  PetscReal       worstres = 0.0;

  PetscFunctionBegin;
  for (int r = 0; r < 3; r++)
    for (int m = 0; m < 2; m++) {
      const SnapTheoryMethod meth = m ? SNAP_THEORY_QUADRATURE : SNAP_THEORY_CLOSED_FORM;
      SnapRheology           rh;
      PetscReal              qc, G, Gprev = 0.0, Gpl, Fr;
      PetscCall(CreateSLS("sls_kelvin", ratios[r], 1.0, &rh));
      PetscCall(SnapTheoryQc(rh, meth, q0, 0.0, &qc));
      SNAP_CHECK(qc == q0, "q_c(0) = %.17g, expected q0 = %.17g", (double)qc, (double)q0);
      PetscCall(SnapTheoryGPlateau(rh, &Gpl));
      SNAP_CHECK(RelErr(Gpl, ratios[r]) < 1e-14, "G plateau %.17g, expected E1/E0 = %g", (double)Gpl, (double)ratios[r]);
      for (int k = -24; k <= 24; k++) { /* v = 1e-6 .. 1e6, four per decade */
        const PetscReal v = pow(10.0, 0.25 * k);
        PetscReal       Iv, res;
        PetscCall(SnapTheoryQc(rh, meth, q0, v, &qc));
        PetscCall(SnapTheoryI(rh, v * qc, meth, &Iv));
        res      = PetscAbsReal(qc / q0 - (1.0 - Iv)); /* residual of q_c = q0 (1 - I(v q_c)), relative to q0 */
        worstres = PetscMax(worstres, res);
        SNAP_CHECK(res < 1e-12, "E1/E0=%g v=%g method %d: residual %.3g", (double)ratios[r], (double)v, m, (double)res);
        SNAP_CHECK(RelErr(qc / q0, PaperQcOverQ0(ratios[r], 1.0, q0, v)) < 1e-11, "E1/E0=%g v=%g method %d: q_c/q0 %.17g vs bisection %.17g",
                   (double)ratios[r], (double)v, m, (double)(qc / q0), (double)PaperQcOverQ0(ratios[r], 1.0, q0, v));
        PetscCall(SnapTheoryGRatio(rh, meth, q0, v, &G));
        PetscCall(SnapTheoryFpRatio(rh, meth, q0, v, &Fr));
        SNAP_CHECK(G > Gprev && G <= Gpl * (1.0 + 1e-14), "E1/E0=%g v=%g: G/G0 = %.17g not increasing (previous %.17g) or above plateau",
                   (double)ratios[r], (double)v, (double)G, (double)Gprev);
        SNAP_CHECK(RelErr(Fr, pow(G, 2.0 / 3.0)) < 1e-14, "Fp ratio %.17g vs (G/G0)^(2/3) %.17g", (double)Fr, (double)pow(G, 2.0 / 3.0));
        Gprev = G;
      }
      /* plateau: for large u = v q0 tau, y = q_c/q0 ~ r + (1-r)/(u r) with
       * r = E0/E1, so G/G0 = 1/y ~ (E1/E0)(1 - (1-r)/(u r^2)): within 1e-3 at
       * u = 1e8 for E1/E0 = 10, 100; E1/E0 = 1000 needs u = 1e10 */
      {
        const PetscReal u = ratios[r] < 500 ? 1e8 : 1e10;
        PetscCall(SnapTheoryGRatio(rh, meth, q0, u / q0, &G));
        SNAP_CHECK(RelErr(G, ratios[r]) < 1e-3, "E1/E0=%g: G/G0 at v q0 tau = %g is %.17g, plateau %g", (double)ratios[r], (double)u, (double)G,
                   (double)ratios[r]);
        const PetscReal asym = (1.0 - 1.0 / ratios[r]) * ratios[r] * ratios[r] / u;
        SNAP_CHECK(RelErr(1.0 - G / ratios[r], asym) < 0.05, "E1/E0=%g: plateau approach 1 - G/Gpl = %.3g, asymptote %.3g", (double)ratios[r],
                   (double)(1.0 - G / ratios[r]), (double)asym);
      }
      PetscCall(SnapRheologyDestroy(&rh));
    }
  printf("  q_c: worst residual of the self-consistent equation = %.3g\n", (double)worstres);
  PetscFunctionReturn(0);
}

/* 4. q0 fit recovers the q0 that generated synthetic data */
static PetscErrorCode TestFit(void)
{
  const PetscReal q0true = 2.0 * PETSC_PI / 0.019;
  const PetscReal v[]    = {1e-4, 2e-4, 5e-4, 1e-3};
  PetscReal       y[4], q0fit, q0lin;
  SnapRheology    rh;

  PetscFunctionBegin;
  PetscCall(CreateSLS("sls_maxwell", 100.0, 1.0, &rh));
  for (int m = 0; m < 2; m++) {
    /* synthetic data from the test's own bisection solver of the paper's equation */
    for (int i = 0; i < 4; i++) y[i] = pow(1.0 / PaperQcOverQ0(100.0, 1.0, q0true, v[i]), 2.0 / 3.0) - 1.0;
    PetscCall(SnapTheoryFitQ0(rh, m ? SNAP_THEORY_QUADRATURE : SNAP_THEORY_CLOSED_FORM, 4, v, y, &q0fit, &q0lin));
    SNAP_CHECK(RelErr(q0fit, q0true) < 1e-6, "fit (method %d): q0 = %.17g, true %.17g", m, (double)q0fit, (double)q0true);
    /* linear response: y = (2/3) c1 q0 v (1 + O(c1 q0 v)), c1 q0 v <= 0.17 here */
    SNAP_CHECK(q0lin < q0true && q0lin > 0.7 * q0true, "fit: linear-response q0 = %.17g, true %.17g", (double)q0lin, (double)q0true);
    printf("  fit (method %d): q0 = %.15g (true %.15g, rel. error %.2g), linear-response q0 = %.6g\n", m, (double)q0fit, (double)q0true,
           (double)RelErr(q0fit, q0true), (double)q0lin);
  }
  /* data above the plateau (E1/E0)^(2/3) cannot be fitted */
  {
    PetscErrorCode  ierr;
    const PetscReal ybad[1] = {100.0};
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapTheoryFitQ0(rh, SNAP_THEORY_CLOSED_FORM, 1, v, ybad, &q0fit, NULL);
    PetscCall(PetscPopErrorHandler());
    SNAP_CHECK(ierr == PETSC_ERR_ARG_OUTOFRANGE, "fit to data above the plateau: error %d, expected PETSC_ERR_ARG_OUTOFRANGE", (int)ierr);
  }
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

/* 5. static formulas (spec section 7) */
static PetscErrorCode TestStatic(void)
{
  const PetscReal R0[] = {1.0, 8.0, 64.0}, Fref[] = {0.08093, 0.16187, 0.32374};
  PetscReal       Fp, bc, a2, a1;

  PetscFunctionBegin;
  for (int i = 0; i < 3; i++) {
    PetscCall(SnapTheoryCylinderPulloff(1.0, 0.01, R0[i], &Fp, &bc));
    SNAP_CHECK(PetscAbsReal(Fp - Fref[i]) < 5e-6, "cylinder R0=%g: F_p(0) = %.8f, spec %.5f", (double)R0[i], (double)Fp, (double)Fref[i]);
    /* independent: F(b) = pi E b^2/(4R) - sqrt(2 pi E b dgamma) (Barquins) has
     * its minimum -F_p at b_c: F'(b_c) = 0 and -F(b_c) = F_p */
    {
      const PetscReal F  = PETSC_PI * bc * bc / (4.0 * R0[i]) - sqrt(2.0 * PETSC_PI * bc * 0.01);
      const PetscReal dF = PETSC_PI * bc / (2.0 * R0[i]) - 0.5 * sqrt(2.0 * PETSC_PI * 0.01 / bc);
      SNAP_CHECK(RelErr(-F, Fp) < 1e-13, "cylinder R0=%g: -F(b_c) = %.17g vs F_p %.17g", (double)R0[i], (double)-F, (double)Fp);
      SNAP_CHECK(PetscAbsReal(dF) < 1e-13, "cylinder R0=%g: F'(b_c) = %.3g, not 0", (double)R0[i], (double)dF);
    }
  }
  /* JKR sphere: (3/2) pi dgamma R0 = 0.0471238898 for dgamma = 0.01, R0 = 1 */
  PetscCall(SnapTheorySpherePulloff(0.01, 1.0, &Fp));
  SNAP_CHECK(PetscAbsReal(Fp - 0.0471238898038469) < 1e-15, "sphere: F_p = %.17g", (double)Fp);
  /* line punch a = 1: sqrt(2 pi 0.01) = 0.250662827463100; circular rho0 = 1: sqrt(8 pi 0.01) = 0.501325654926200 */
  PetscCall(SnapTheoryLinePunchPulloff(1.0, 0.01, 1.0, &Fp));
  SNAP_CHECK(PetscAbsReal(Fp - 0.250662827463100) < 1e-14, "line punch: F_p = %.17g", (double)Fp);
  PetscCall(SnapTheoryCircularPunchPulloff(1.0, 0.01, 1.0, &Fp));
  SNAP_CHECK(PetscAbsReal(Fp - 0.501325654926200) < 1e-14, "circular punch: F_p = %.17g", (double)Fp);
  /* cohesive bound: sigma_c = pi dgamma/(2 gc) = 0.8968 (spec section 1) times w = 0.1 */
  PetscCall(SnapTheoryCohesiveBound(PETSC_PI * 0.01 / (2.0 * 0.0175156), 0.1, &Fp));
  SNAP_CHECK(PetscAbsReal(Fp - 0.08968) < 1e-5, "cohesive bound: %.17g", (double)Fp);
  /* a0 conventions: q0 = 2 pi/0.019 gives a0 = 0.019 (2 pi/q0) and 0.0095 (pi/q0) */
  PetscCall(SnapTheoryA0FromQ0(2.0 * PETSC_PI / 0.019, &a2, &a1));
  SNAP_CHECK(RelErr(a2, 0.019) < 1e-15 && RelErr(a1, 0.0095) < 1e-15, "a0: %.17g, %.17g", (double)a2, (double)a1);
  PetscFunctionReturn(0);
}

/* 6. argument errors */
static PetscErrorCode TestErrors(void)
{
  SnapRheology   rh;
  PetscErrorCode e1, e2, e3;
  PetscReal      x = 0.0;

  PetscFunctionBegin;
  PetscCall(CreateSLS("sls_kelvin", 100.0, 1.0, &rh));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  e1 = SnapTheoryQc(rh, SNAP_THEORY_CLOSED_FORM, 1.0, -1.0, &x);
  e2 = SnapTheoryQc(rh, SNAP_THEORY_CLOSED_FORM, 0.0, 1.0, &x);
  e3 = SnapTheoryI(rh, -1.0, SNAP_THEORY_QUADRATURE, &x);
  PetscCall(PetscPopErrorHandler());
  SNAP_CHECK(e1 == PETSC_ERR_ARG_OUTOFRANGE && e2 == PETSC_ERR_ARG_OUTOFRANGE && e3 == PETSC_ERR_ARG_OUTOFRANGE, "argument errors: %d %d %d", (int)e1,
             (int)e2, (int)e3);
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestI());
  PetscCall(TestProny());
  PetscCall(TestQc());
  PetscCall(TestFit());
  PetscCall(TestStatic());
  PetscCall(TestErrors());
  {
    const int status = SnapTestFinish("test_theory");
    PetscCall(PetscFinalize());
    return status;
  }
}
