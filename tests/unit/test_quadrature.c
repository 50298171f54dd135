/* The end-point quadrature of the pull's step integrals (SnapObsHermite,
 * include/snapoff/observer.h; -pull_quadrature hermite): the corrected
 * trapezoid rule h/2 (f0 + f1) + h^2/12 (f0' - f1').
 * Expected values are analytic: (1) exact for every cubic (checked on
 * t^0 .. t^3 and a mixed cubic on a shifted interval, 1e-14); (2) not exact
 * for t^4: the error of one interval is -h^5/720 f'''' (Euler-Maclaurin),
 * checked to 1e-12; (3) composite rule on int_0^1 sin(3t) dt: the error falls
 * by 2^4 = 16 per halving of h (between 15 and 17 over 8..64 intervals). */
#include <snapoff/observer.h>
#include "snaptest.h"

static PetscReal Composite(PetscInt n)
{
  const PetscReal h = 1.0 / (PetscReal)n;
  PetscReal       s = 0;
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal a = i * h, b = a + h;
    s += SnapObsHermite(h, PetscSinReal(3 * a), 3 * PetscCosReal(3 * a), PetscSinReal(3 * b), 3 * PetscCosReal(3 * b));
  }
  return s;
}

int main(int argc, char **argv)
{
  int status;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  {
    /* (1) monomials t^k on [0, 1]: integral 1/(k+1) */
    for (int k = 0; k <= 3; k++) {
      const PetscReal f1 = 1.0, df0 = k == 1 ? 1.0 : 0.0, df1 = (PetscReal)k, f0 = k == 0 ? 1.0 : 0.0;
      SNAP_CHECK_CLOSE(SnapObsHermite(1.0, f0, df0, f1, df1), 1.0 / (k + 1), 0, 1e-14, "t^%d on [0, 1]", k);
    }
    /* a cubic on [a, b] = [0.3, 1.7]: p = 2 - t + 0.5 t^2 - 0.25 t^3 */
    {
      const PetscReal a = 0.3, b = 1.7, h = b - a;
#define P(t) (2 - (t) + 0.5 * (t) * (t)-0.25 * (t) * (t) * (t))
#define DP(t) (-1 + (t)-0.75 * (t) * (t))
#define IP(t) (2 * (t)-0.5 * (t) * (t) + (t) * (t) * (t) / 6 - (t) * (t) * (t) * (t) / 16)
      SNAP_CHECK_CLOSE(SnapObsHermite(h, P(a), DP(a), P(b), DP(b)), IP(b) - IP(a), 0, 1e-14, "mixed cubic on [0.3, 1.7]");
    }
    /* (2) t^4 on [0, h]: rule h^5/2 - h^2/12 * 4 h^3 = h^5/6; exact h^5/5; error -h^5/30 = -h^5/720 * 24 */
    {
      const PetscReal h = 0.7, got = SnapObsHermite(h, 0, 0, PetscPowReal(h, 4), 4 * PetscPowReal(h, 3));
      SNAP_CHECK_CLOSE(got - PetscPowReal(h, 5) / 5, -PetscPowReal(h, 5) / 720 * 24, 0, 1e-12, "t^4: error -h^5/720 f''''");
    }
    /* (3) fourth-order convergence of the composite rule */
    {
      const PetscReal exact  = (1 - PetscCosReal(3.0)) / 3;
      PetscReal       e_prev = PetscAbsReal(Composite(8) - exact);
      for (PetscInt n = 16; n <= 64; n *= 2) {
        const PetscReal e = PetscAbsReal(Composite(n) - exact);
        SNAP_CHECK(e_prev / e > 15 && e_prev / e < 17, "composite rule on sin(3t): error ratio %g from %d to %d intervals (expected 16)",
                   (double)(e_prev / e), (int)(n / 2), (int)n);
        e_prev = e;
      }
    }
  }
  status = SnapTestFinish("test_quadrature");
  PetscCall(PetscFinalize());
  return status;
}
