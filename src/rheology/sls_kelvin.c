/* Standard three-element model, Kelvin (creep) form (spec section 3): a spring
 * E1 in series with a Kelvin-Voigt element (spring E2, dashpot),
 * 1/E2 = 1/E0 - 1/E1:
 *   u~ = u1~ + u2~,  sigma~ = (|q|/2) E1 u1~,  tau du2~/dt = 2 sigma~/(|q| E2) - u2~.
 * Since 2 sigma~/(|q| E2) = (E1/E2)(u~ - u2~) is mode independent, w = u2 obeys
 *   tau dw/dt = (E1/E2) u - (1 + E1/E2) w,
 * i.e. a = E1, b = -E1, c = E1/E2, d = -(1 + E1/E2). Relaxed equilibrium:
 * sigma = K E0 u, hence w = (1 - E0/E1) u. For E1 = E0 (E2 infinite) the
 * internal variable decouples and stays zero. */
#include <snapoff/rheology.h>

PetscErrorCode SnapRheologyCreate_SLSKelvin(SnapRheology rh, const SnapRheologyParams *p)
{
  const PetscReal r = p->E1 / p->E0 - 1.0; /* E1/E2 = E1 (1/E0 - 1/E1) */

  PetscFunctionBegin;
  rh->m       = 1;
  rh->a       = p->E1;
  rh->b[0]    = -p->E1;
  rh->c[0]    = r;
  rh->d[0]    = -(1.0 + r);
  rh->tau[0]  = p->tau;
  rh->w_eq[0] = 1.0 - p->E0 / p->E1;
  PetscCall(PetscStrncpy(rh->time_option, "-tau", sizeof(rh->time_option)));
  rh->time_value[0] = p->tau;
  PetscFunctionReturn(0);
}
