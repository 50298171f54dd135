/* Unit test of the rheologies (src/rheology), E0 = 1, E1 = 100, tau = 1.
 *
 * Expected values, derived here:
 *  - complex modulus: the spec's closed form (section 3), time dependence
 *    exp(-i w t),  E0/E(w) = E0/E1 + (1 - E0/E1)/(1 - i w tau),  evaluated with
 *    C99 complex arithmetic; both sls forms must equal it to 1e-12 relative
 *    for w in 1e-4 .. 1e4 (the closed form is itself rounded to a few eps).
 *  - relaxed / instantaneous moduli: E(0) = E0, E(inf) = E1 (limits of the
 *    closed form).
 *  - effective modulus of an implicit step d/dt -> alpha: the closed form
 *    continued to -i w = alpha (Laplace domain),
 *      E0/E_eff(alpha) = E0/E1 + (1 - E0/E1)/(1 + alpha tau),
 *    which is also what backward Euler of either form gives by hand:
 *    Maxwell  v = u/(1 + alpha tau_R):  E_eff = E1 - (E1-E0)/(1 + alpha tau E0/E1);
 *    Kelvin   u2 = r u/(1 + r + alpha tau), r = E1/E0 - 1: E_eff = E1 (1 - r/(1 + r + alpha tau)).
 *    E_eff(0) = E0, E_eff(alpha -> inf) = E1.
 *  - elastic: no internal variables, E(w) = E0 (real) for all w.
 *  - prony with one arm E_1 = 99 = E1 - E0, tau_1 = 0.01 = tau E0/E1 is the
 *    Maxwell form of the same solid: it must equal sls_maxwell. */
#include <snapoff/rheology.h>
#include <complex.h>
#include "snaptest.h"

static double complex ClosedForm(PetscReal E0, PetscReal E1, PetscReal tau, PetscReal w)
{
  return E0 / (E0 / E1 + (1.0 - E0 / E1) / (1.0 - I * w * tau));
}

static PetscReal ClosedFormLaplace(PetscReal E0, PetscReal E1, PetscReal tau, PetscReal alpha)
{
  return E0 / (E0 / E1 + (1.0 - E0 / E1) / (1.0 + alpha * tau));
}

static PetscErrorCode CheckSLS(const char *type, const SnapRheologyParams *p)
{
  SnapRheology rh;

  PetscFunctionBegin;
  PetscCall(SnapRheologyCreate(type, p, &rh));
  SNAP_CHECK(!strcmp(rh->type, type), "type '%s'", rh->type);
  SNAP_CHECK(rh->m == 1, "%s: m = %d, expected 1 internal variable", type, (int)rh->m);
  SNAP_CHECK_CLOSE(rh->E_relaxed, p->E0, 1e-14, 0, "%s: E_relaxed = E0", type);
  SNAP_CHECK_CLOSE(rh->E_instant, p->E1, 1e-14, 0, "%s: E_instant = E1", type);
  SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, 0.0), p->E0, 1e-14, 0, "%s: E_eff(0) = E0", type);
  SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, 1e14), p->E1, 1e-9, 0, "%s: E_eff(1e14) -> E1", type);
  for (int i = 0; i <= 80; i++) {
    const PetscReal      w = PetscPowReal(10.0, -4.0 + 0.1 * i);
    const double complex E = ClosedForm(p->E0, p->E1, p->tau, w);
    PetscReal            re, im;
    SnapRheologyComplexModulus(rh, w, &re, &im);
    SNAP_CHECK(cabs((re + I * im) - E) <= 1e-12 * cabs(E), "%s: E(w = %g) = %.15g %+.15g i, closed form %.15g %+.15g i", type, (double)w, (double)re,
               (double)im, creal(E), cimag(E));
    {
      const PetscReal alpha = w, want = ClosedFormLaplace(p->E0, p->E1, p->tau, alpha);
      SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, alpha), want, 1e-12, 0, "%s: E_eff(alpha = %g)", type, (double)alpha);
    }
  }
  { /* the limits of the complex modulus */
    PetscReal re, im;
    SnapRheologyComplexModulus(rh, 0.0, &re, &im);
    SNAP_CHECK_CLOSE(re, p->E0, 1e-14, 0, "%s: E'(0) = E0", type);
    SNAP_CHECK_CLOSE(im, 0.0, 0, 1e-14, "%s: E''(0) = 0", type);
    SnapRheologyComplexModulus(rh, 1e12, &re, &im);
    SNAP_CHECK_CLOSE(re, p->E1, 1e-9, 0, "%s: E'(1e12) -> E1", type);
  }
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckElastic(const SnapRheologyParams *p)
{
  SnapRheology rh;

  PetscFunctionBegin;
  PetscCall(SnapRheologyCreate("elastic", p, &rh));
  SNAP_CHECK(rh->m == 0, "elastic: m = %d, expected 0", (int)rh->m);
  SNAP_CHECK_CLOSE(rh->E_relaxed, p->E0, 1e-15, 0, "elastic: E_relaxed = E0");
  SNAP_CHECK_CLOSE(rh->E_instant, p->E0, 1e-15, 0, "elastic: E_instant = E0 (not E1 = %g)", (double)p->E1);
  for (int i = 0; i <= 16; i++) {
    const PetscReal w = PetscPowReal(10.0, -4.0 + 0.5 * i);
    PetscReal       re, im;
    SnapRheologyComplexModulus(rh, w, &re, &im);
    SNAP_CHECK(re == p->E0 && im == 0.0, "elastic: E(w = %g) = %g %+g i, expected %g", (double)w, (double)re, (double)im, (double)p->E0);
    SNAP_CHECK(SnapRheologyEffectiveModulus(rh, w) == p->E0, "elastic: E_eff(%g) != E0", (double)w);
  }
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckPronyOneArm(const SnapRheologyParams *p)
{
  SnapRheology rh, mx;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "99"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.01"));
  PetscCall(SnapRheologyCreate("prony", p, &rh));
  PetscCall(SnapRheologyCreate("sls_maxwell", p, &mx));
  SNAP_CHECK(rh->m == 1, "prony: m = %d, expected 1", (int)rh->m);
  SNAP_CHECK_CLOSE(rh->E_relaxed, p->E0, 1e-14, 0, "prony: E_relaxed = E0");
  SNAP_CHECK_CLOSE(rh->E_instant, p->E0 + 99.0, 1e-14, 0, "prony: E_instant = E0 + 99");
  for (int i = 0; i <= 80; i++) {
    const PetscReal w = PetscPowReal(10.0, -4.0 + 0.1 * i);
    PetscReal       re, im, rem, imm;
    SnapRheologyComplexModulus(rh, w, &re, &im);
    SnapRheologyComplexModulus(mx, w, &rem, &imm);
    SNAP_CHECK(cabs((re + I * im) - (rem + I * imm)) <= 1e-12 * cabs(rem + I * imm),
               "prony vs sls_maxwell at w = %g: %.15g %+.15g i vs %.15g %+.15g i", (double)w, (double)re, (double)im, (double)rem, (double)imm);
    SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, w), SnapRheologyEffectiveModulus(mx, w), 1e-12, 0, "prony vs sls_maxwell: E_eff(%g)",
                     (double)w);
  }
  PetscCall(SnapRheologyDestroy(&rh));
  PetscCall(SnapRheologyDestroy(&mx));
  PetscCall(PetscOptionsClearValue(NULL, "-prony_E"));
  PetscCall(PetscOptionsClearValue(NULL, "-prony_tau"));
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckErrors(const SnapRheologyParams *p)
{
  SnapRheology   rh = NULL;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = SnapRheologyCreate("nosuch", p, &rh);
  SNAP_CHECK(ierr == PETSC_ERR_USER, "SnapRheologyCreate(\"nosuch\") returned %d, expected PETSC_ERR_USER", (int)ierr);
  /* prony without -prony_tau, and with arrays of different length */
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "99"));
  ierr = SnapRheologyCreate("prony", p, &rh);
  SNAP_CHECK(ierr == PETSC_ERR_USER, "prony without -prony_tau returned %d, expected PETSC_ERR_USER", (int)ierr);
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.01,0.1"));
  ierr = SnapRheologyCreate("prony", p, &rh);
  SNAP_CHECK(ierr == PETSC_ERR_USER, "prony with 1 modulus and 2 times returned %d, expected PETSC_ERR_USER", (int)ierr);
  PetscCall(PetscPopErrorHandler());
  PetscCall(PetscOptionsClearValue(NULL, "-prony_E"));
  PetscCall(PetscOptionsClearValue(NULL, "-prony_tau"));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const SnapRheologyParams p  = {1.0, 100.0, 1.0};
  const SnapRheologyParams p2 = {2.5, 100.0, 3.0}; /* elastic must use E0, not E1 */
  int                      rc;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(CheckSLS("sls_maxwell", &p));
  PetscCall(CheckSLS("sls_kelvin", &p));
  PetscCall(CheckSLS("sls_maxwell", &p2));
  PetscCall(CheckSLS("sls_kelvin", &p2));
  PetscCall(CheckElastic(&p));
  PetscCall(CheckElastic(&p2));
  PetscCall(CheckPronyOneArm(&p));
  PetscCall(CheckErrors(&p));
  rc = SnapTestFinish("test_rheology");
  PetscCall(PetscFinalize());
  return rc;
}
