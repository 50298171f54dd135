/* -contact_pc_type fourier: the Fourier-diagonal preconditioner with the
 * cohesive curvature replaced by its nonnegative grid mean,
 *   (a(q) + cbar)^-1,  q = 0: a(0)^-1,  cbar = max(<c>, 0):
 * exact when c is uniform (include/snapoff/contact.h). */
#include "contact_impl.h"

PetscErrorCode SnapContactFourierSetUp(SnapContact ct, PetscReal *cbar)
{
  PetscFunctionBegin;
  /* ct->cbar: the mean of V'' itself at the set-up's linearisation (also
   * for the SPD surrogate, and kept when only the multiplier changes) */
  const PetscInt mean = SnapSpectralMeanMode(ct->m->sp);

  for (PetscInt k = 0; k < ct->nm; k++) ct->finv[k] = 1.0 / (ct->a[k] + ct->cbar);
  if (mean >= 0) ct->finv[mean] = 1.0 / (ct->a[mean] + (ct->unprojected ? ct->cbar : 0.0)); /* unprojected: the mean row holds <C v> too */
  if (cbar) *cbar = ct->cbar;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp_Fourier(SnapContact ct)
{
  PetscFunctionBegin;
  PetscCall(SnapContactFourierSetUp(ct, NULL));
  ct->st.zone_last = 0;
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply_Fourier(SnapContact ct, Vec r, Vec y)
{
  PetscFunctionBegin;
  PetscCall(SnapSpectralApply(ct->m->sp, ct->finv, r, y));
  PetscFunctionReturn(0);
}

/* on the mode-space coefficients the preconditioner is diagonal: no transform */
static PetscErrorCode ApplyModes_Fourier(SnapContact ct, Vec rh, Vec yh)
{
  PetscFunctionBegin;
  PetscCall(SnapSpectralModeScale(ct->m->sp, ct->finv, PETSC_FALSE, rh, yh));
  PetscFunctionReturn(0);
}

/* y = F^-1[finv F r - finv m2 F x2]: 1.5 pairs */
static PetscErrorCode Apply2_Fourier(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < ct->nm; k++) ct->mbuf[k] = -ct->finv[k] * m2[k];
  PetscCall(SnapSpectralApply2(ct->m->sp, ct->finv, r, ct->mbuf, x2, y));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCCreate_Fourier(SnapContact ct)
{
  PetscFunctionBegin;
  ct->ops.setup       = SetUp_Fourier;
  ct->ops.apply       = Apply_Fourier;
  ct->ops.apply2      = Apply2_Fourier;
  ct->ops.apply_modes = ApplyModes_Fourier;
  PetscFunctionReturn(0);
}
