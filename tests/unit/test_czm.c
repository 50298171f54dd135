/* Unit test of the "wang" cohesive law (spec section 4), dgamma = 0.01,
 * gc = 0.0175156 (spec section 1).
 *
 * Expected values are derived here, independently of src/czm/wang.c:
 *  - V' and V'' against central finite differences of V and V'. For a step h
 *    the error of (f(g+h) - f(g-h))/(2h) is at most h^2/6 max|f'''| (Taylor)
 *    plus the rounding error eps max|f| / h. With k = pi/gc the law's
 *    derivatives are bounded by |V^(n)| <= (dgamma/2) k^n (n >= 1; on the
 *    g < 0 branch V''' = V'''' = 0), so
 *      |FD(V) - V'|   <= h^2/6 (dgamma/2) k^3 + eps dgamma / h,
 *      |FD(V') - V''| <= h^2/6 (dgamma/2) k^4 + eps sigma_c / h,
 *    and the tolerance is 10 times that bound. Points within 2h of the kink
 *    of V' at g = gc are skipped (V'' jumps there, the FD is not accurate).
 *  - continuity at g = 0: the limits from the left (g < 0 branch) and right
 *    (cosine branch) of V, V', V'' agree to within |next derivative| * 2 delta.
 *    With the paper's misprinted "/2" the left V'' would be twice the right one.
 *  - closed-form values: V(0) = -dgamma (cos 0 = 1), V = V' = V'' = 0 for
 *    g >= gc; V' = (dgamma/2) k sin(k g) is maximal at k g = pi/2, i.e. at
 *    g = gc/2, with sigma_c = pi dgamma/(2 gc) (spec: 0.8968); V''(0) =
 *    (dgamma/2) k^2 cos 0 = (pi/gc)^2 dgamma/2 = -V''(gc^-) (cos pi = -1);
 *    and by the construction of gc (spec section 1), kmax equals one tenth of
 *    the largest elastic stiffness q_max E0/2 = (pi/dx)/2 with dx = 1/1024. */
#include <snapoff/czm.h>
#include "snaptest.h"
#include <math.h>
#include <string.h>

static PetscErrorCode Eval1(SnapCZM czm, PetscReal g, PetscReal *V, PetscReal *dV, PetscReal *d2V)
{
  PetscFunctionBegin;
  SnapCZMEval(czm, 1, &g, V, dV, d2V);
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(void)
{
  const PetscReal dgamma = 0.01, gc = 0.0175156, k = PETSC_PI / gc;
  const PetscReal sigma_c = PETSC_PI * dgamma / (2.0 * gc), kmax = 0.5 * dgamma * k * k;
  const PetscReal eps = PETSC_MACHINE_EPSILON;
  SnapCZM         czm;
  PetscReal       V, dV, d2V, Vl, dVl, d2Vl, Vr, dVr, d2Vr;
  PetscErrorCode  ierr;

  PetscFunctionBegin;
  PetscCall(SnapCZMCreate("wang", dgamma, gc, &czm));

  /* ---- fields */
  SNAP_CHECK(!strcmp(czm->type, "wang"), "type is '%s'", czm->type);
  SNAP_CHECK_CLOSE(czm->dgamma, dgamma, 0, 0, "czm->dgamma");
  SNAP_CHECK_CLOSE(czm->gc, gc, 0, 0, "czm->gc");
  SNAP_CHECK_CLOSE(czm->sigma_c, sigma_c, 1e-14, 0, "czm->sigma_c = pi dgamma/(2 gc)");
  SNAP_CHECK_CLOSE(czm->sigma_c, 0.8968, 0, 5e-5, "czm->sigma_c against the spec's printed 0.8968");
  SNAP_CHECK_CLOSE(czm->g_peak, 0.5 * gc, 1e-15, 0, "czm->g_peak = gc/2");
  SNAP_CHECK_CLOSE(czm->kmax, kmax, 1e-14, 0, "czm->kmax = (pi/gc)^2 dgamma/2");
  /* gc = sqrt(10 pi dgamma dx/E0) rounded to 6 digits (relative 3e-6): kmax = 0.1 (pi/dx) E0/2 to 1e-5 */
  SNAP_CHECK_CLOSE(czm->kmax, 0.1 * 0.5 * PETSC_PI * 1024.0, 1e-5, 0, "czm->kmax = (1/10) q_max E0/2 (lattice rule of spec section 1)");

  /* ---- finite differences on (-gc, 1.5 gc) */
  {
    const PetscReal h        = 1e-5 * gc;
    const PetscReal tol1     = 10.0 * (h * h / 6.0 * 0.5 * dgamma * k * k * k + eps * dgamma / h);
    const PetscReal tol2     = 10.0 * (h * h / 6.0 * 0.5 * dgamma * k * k * k * k + eps * sigma_c / h);
    const PetscInt  n        = 1001;
    PetscInt        nchecked = 0;
    PetscReal       maxdV    = -1.0;
    for (PetscInt i = 1; i < n; i++) {
      const PetscReal g = -gc + 2.5 * gc * (PetscReal)i / (PetscReal)n; /* open interval (-gc, 1.5 gc) */
      PetscReal       Vp, Vm, dVp, dVm;
      if (PetscAbsReal(g - gc) < 2.0 * h) continue;
      PetscCall(Eval1(czm, g, &V, &dV, &d2V));
      PetscCall(Eval1(czm, g + h, &Vp, &dVp, NULL));
      PetscCall(Eval1(czm, g - h, &Vm, &dVm, NULL));
      SNAP_CHECK_CLOSE(dV, (Vp - Vm) / (2.0 * h), 0, tol1, "V'(%g) against the central difference of V", (double)g);
      SNAP_CHECK_CLOSE(d2V, (dVp - dVm) / (2.0 * h), 0, tol2, "V''(%g) against the central difference of V'", (double)g);
      SNAP_CHECK(dV <= sigma_c * (1.0 + 1e-14), "V'(%g) = %g exceeds sigma_c = %g", (double)g, (double)dV, (double)sigma_c);
      if (dV > maxdV) maxdV = dV;
      nchecked++;
    }
    SNAP_CHECK(nchecked > 990, "only %d FD points checked", (int)nchecked);
    /* the sampled maximum of V' is sigma_c up to the sampling (spacing 2.5 gc/n: 1 - cos(k spacing/2) ~ 1e-5) */
    SNAP_CHECK_CLOSE(maxdV, sigma_c, 1e-4, 0, "largest sampled V'");
  }

  /* ---- vector evaluation with NULL outputs gives the same values */
  {
    PetscReal g[3] = {-0.3 * gc, 0.4 * gc, 2.0 * gc}, dv[3], d2v[3], v1[3];
    SnapCZMEval(czm, 3, g, NULL, dv, NULL);
    SnapCZMEval(czm, 3, g, v1, NULL, d2v);
    for (int i = 0; i < 3; i++) {
      PetscCall(Eval1(czm, g[i], &V, &dV, &d2V));
      SNAP_CHECK(v1[i] == V && dv[i] == dV && d2v[i] == d2V, "vector/NULL-output evaluation differs at g = %g", (double)g[i]);
    }
  }

  /* ---- many points at once (the vector loop of four, src/czm/wang.c) give
   * the bits of one point at a time (the scalar form, checked above), every
   * output alone and together, at the branch edges (0, -0, gc, the last
   * double below gc), far outside and at NaN (zeros); n = 1003: the vector
   * part and a tail of 3 */
  {
    enum { NP = 1003 };
    PetscReal g[NP], v[NP], d1[NP], d2[NP], w[NP];
    for (int i = 0; i < NP; i++) g[i] = -1.5 * gc + 3.0 * gc * (PetscReal)i / (PetscReal)(NP - 1);
    g[5]      = 0.0;
    g[6]      = -0.0;
    g[7]      = gc;
    g[8]      = nextafter(gc, 0.0);
    g[9]      = 0.5 * gc;
    g[10]     = PETSC_SMALL * gc;
    g[11]     = -1e3;
    g[12]     = 1e3;
    g[13]     = NAN;
    g[NP - 1] = nextafter(0.0, 1.0); /* in the tail */
    SnapCZMEval(czm, NP, g, v, d1, d2);
    for (int i = 0; i < NP; i++) {
      PetscCall(Eval1(czm, g[i], &V, &dV, &d2V));
      SNAP_CHECK(!memcmp(&v[i], &V, sizeof(V)) && !memcmp(&d1[i], &dV, sizeof(dV)) && !memcmp(&d2[i], &d2V, sizeof(d2V)),
                 "g = %.17g: n = %d evaluation (%.17g, %.17g, %.17g) differs from one point's (%.17g, %.17g, %.17g)", (double)g[i], NP, (double)v[i],
                 (double)d1[i], (double)d2[i], (double)V, (double)dV, (double)d2V);
    }
    SNAP_CHECK(v[13] == 0 && d1[13] == 0 && d2[13] == 0, "a NaN gap gives %g %g %g, not zeros", (double)v[13], (double)d1[13], (double)d2[13]);
    SnapCZMEval(czm, NP, g, NULL, w, NULL);
    SNAP_CHECK(!memcmp(w, d1, sizeof(w)), "V' alone differs from V' with V and V''");
    SnapCZMEval(czm, NP, g, NULL, NULL, w);
    SNAP_CHECK(!memcmp(w, d2, sizeof(w)), "V'' alone differs");
    SnapCZMEval(czm, NP, g, w, NULL, NULL);
    SNAP_CHECK(!memcmp(w, v, sizeof(w)), "V alone differs");
  }

  /* ---- continuity at g = 0 (the "/4" branch); delta small, bounds: |V'| <= kmax delta, |V''| ~ kmax, |V'''| <= (dgamma/2) k^3 delta */
  {
    const PetscReal delta = 1e-9 * gc;
    PetscCall(Eval1(czm, -delta, &Vl, &dVl, &d2Vl));
    PetscCall(Eval1(czm, +delta, &Vr, &dVr, &d2Vr));
    SNAP_CHECK_CLOSE(Vl, Vr, 0, 2.0 * kmax * delta * delta + 4 * eps * dgamma, "V(0-) vs V(0+)");
    SNAP_CHECK_CLOSE(dVl, dVr, 0, 2.0 * kmax * delta + 4 * eps * sigma_c, "V'(0-) vs V'(0+)");
    SNAP_CHECK_CLOSE(d2Vl, d2Vr, 0, 2.0 * 0.5 * dgamma * k * k * k * delta * delta + 4 * eps * kmax,
                     "V''(0-) vs V''(0+) (fails with the misprinted /2)");
    SNAP_CHECK_CLOSE(d2Vl, kmax, 1e-12, 0, "V''(0-) = (pi/gc)^2 dgamma/2");
  }

  /* ---- closed-form values */
  PetscCall(Eval1(czm, 0.0, &V, &dV, &d2V));
  SNAP_CHECK_CLOSE(V, -dgamma, 1e-15, 0, "V(0) = -dgamma");
  SNAP_CHECK_CLOSE(dV, 0.0, 0, 1e-300, "V'(0) = 0");
  SNAP_CHECK_CLOSE(d2V, kmax, 1e-14, 0, "V''(0) = (pi/gc)^2 dgamma/2");
  PetscCall(Eval1(czm, 0.5 * gc, &V, &dV, &d2V));
  SNAP_CHECK_CLOSE(dV, sigma_c, 1e-14, 0, "V'(gc/2) = sigma_c = pi dgamma/(2 gc)");
  SNAP_CHECK_CLOSE(V, -0.5 * dgamma, 1e-14, 0, "V(gc/2) = -dgamma/2");
  SNAP_CHECK_CLOSE(d2V, 0.0, 0, 1e-13 * kmax, "V''(gc/2) = 0 (inflection of V, maximum of V')");
  {
    PetscReal dVa, dVb;
    PetscCall(Eval1(czm, 0.5 * gc * (1 - 1e-3), NULL, &dVa, NULL));
    PetscCall(Eval1(czm, 0.5 * gc * (1 + 1e-3), NULL, &dVb, NULL));
    SNAP_CHECK(dVa < sigma_c && dVb < sigma_c, "V' is not maximal at gc/2");
  }
  PetscCall(Eval1(czm, gc * (1.0 - 1e-9), &V, &dV, &d2V));
  SNAP_CHECK_CLOSE(d2V, -kmax, 1e-12, 0, "V''(gc^-) = -(pi/gc)^2 dgamma/2");
  SNAP_CHECK_CLOSE(V, 0.0, 0, 1e-15 * dgamma, "V(gc^-) -> 0 (V continuous at gc)");
  SNAP_CHECK_CLOSE(dV, 0.0, 0, 1e-8 * sigma_c, "V'(gc^-) -> 0 (V' continuous at gc)");
  {
    const PetscReal gs[] = {gc, gc * (1 + 1e-12), 1.0001 * gc, 1.5 * gc, 10 * gc, 1e3};
    for (size_t i = 0; i < sizeof(gs) / sizeof(gs[0]); i++) {
      PetscCall(Eval1(czm, gs[i], &V, &dV, &d2V));
      SNAP_CHECK(V == 0.0 && dV == 0.0 && d2V == 0.0, "V, V', V'' = %g, %g, %g at g = %.17g >= gc: all must be exactly 0", (double)V, (double)dV,
                 (double)d2V, (double)gs[i]);
    }
  }
  /* repulsive branch: V'' = kmax exactly, V' = kmax g (linear spring) */
  PetscCall(Eval1(czm, -0.7 * gc, &V, &dV, &d2V));
  SNAP_CHECK_CLOSE(d2V, kmax, 1e-14, 0, "V''(-0.7 gc)");
  SNAP_CHECK_CLOSE(dV, -0.7 * gc * kmax, 1e-14, 0, "V'(-0.7 gc) = kmax g");
  SNAP_CHECK_CLOSE(V, -dgamma * (1.0 - 0.25 * 0.49 * PETSC_PI * PETSC_PI), 1e-14, 0, "V(-0.7 gc) = -dgamma [1 - (0.7 pi)^2/4]");
  PetscCall(SnapCZMDestroy(&czm));
  SNAP_CHECK(czm == NULL, "SnapCZMDestroy leaves the handle non-NULL");

  /* ---- an unknown name is a user error naming the option */
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = SnapCZMCreate("nosuch", dgamma, gc, &czm);
  PetscCall(PetscPopErrorHandler());
  SNAP_CHECK(ierr == PETSC_ERR_USER, "SnapCZMCreate(\"nosuch\") returned %d, expected PETSC_ERR_USER", (int)ierr);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int rc;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(Run());
  rc = SnapTestFinish("test_czm");
  PetscCall(PetscFinalize());
  return rc;
}
