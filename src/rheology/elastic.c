/* Purely elastic solid of modulus E0: no internal variables at all. */
#include <snapoff/rheology.h>

PetscErrorCode SnapRheologyCreate_Elastic(SnapRheology rh, const SnapRheologyParams *p)
{
  PetscFunctionBegin;
  rh->m = 0;
  rh->a = p->E0;
  PetscFunctionReturn(0);
}
