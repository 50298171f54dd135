/* Standard three-element model, Maxwell (relaxation) form (spec section 3):
 * a spring E0 in parallel with a Maxwell arm (spring E1-E0, dashpot),
 *   sigma~ = (|q|/2) [E0 u~ + (E1-E0)(u~ - v~)],  tau_R dv~/dt = u~ - v~,
 * tau_R = tau E0/E1. In the generic form: a = E1, b = -(E1-E0), c = 1, d = -1.
 * Relaxed equilibrium: v = u. */
#include <snapoff/rheology.h>

PetscErrorCode SnapRheologyCreate_SLSMaxwell(SnapRheology rh, const SnapRheologyParams *p)
{
  PetscFunctionBegin;
  rh->m       = 1;
  rh->a       = p->E1;
  rh->b[0]    = -(p->E1 - p->E0);
  rh->c[0]    = 1.0;
  rh->d[0]    = -1.0;
  rh->tau[0]  = p->tau * p->E0 / p->E1;
  rh->w_eq[0] = 1.0;
  PetscCall(PetscStrncpy(rh->time_option, "-tau", sizeof(rh->time_option)));
  rh->time_value[0] = p->tau;
  PetscFunctionReturn(0);
}
