/* -contact_pc_type deflation: a symmetric two-level cycle, coarse hats on the
 * interacting zone (include/snapoff/deflation.h) around the fourier type:
 *   y1 = Q r,  y = y1 + M^-1 (r - A y1),  y += Q (r - A y),
 * Q = Z (Z^T A Z)^-1 Z^T, M the fourier preconditioner. Three FFT pairs per
 * apply (two A products, one M), one per set-up. 1-D interfaces only. The
 * SPD surrogate (trust-region minimiser) gets the fourier preconditioner. */
#include "contact_impl.h"
#include <snapoff/deflation.h>

typedef struct {
  SnapDeflation dfl;
  Vec           y1, r1;
} Deflation;

/* y = A x with the preconditioner's curvature cpc */
static PetscErrorCode ApplyA(SnapContact ct, Vec x, Vec y)
{
  PetscScalar sum;

  PetscFunctionBegin;
  PetscCall(SnapSpectralApply(ct->m->sp, ct->a, x, y));
  PetscCall(VecPointwiseMult(ct->tmp, ct->cpc, x));
  PetscCall(VecSum(ct->tmp, &sum));
  PetscCall(VecAXPY(y, 1.0, ct->tmp));
  PetscCall(VecShift(y, -PetscRealPart(sum) / (PetscReal)ct->m->N));
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp_Deflation(SnapContact ct)
{
  Deflation *d = (Deflation *)ct->data;

  PetscFunctionBegin;
  PetscCall(SnapContactFourierSetUp(ct, NULL));
  PetscCall(SnapDeflationSetup(d->dfl, ct->cpc, ct->a, 0.0));
  ct->st.zone_last = SnapDeflationSize(d->dfl);
  ct->st.zone_max  = PetscMax(ct->st.zone_max, ct->st.zone_last);
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply_Deflation(SnapContact ct, Vec r, Vec y)
{
  Deflation *d = (Deflation *)ct->data;

  PetscFunctionBegin;
  if (SnapDeflationSize(d->dfl) == 0 || ct->spd) { /* the two-level cycle is not symmetric: the SPD surrogate is fourier's */
    PetscCall(SnapSpectralApply(ct->m->sp, ct->finv, r, y));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapDeflationApply(d->dfl, r, d->y1));
  PetscCall(ApplyA(ct, d->y1, d->r1));
  PetscCall(VecAYPX(d->r1, -1.0, r));
  PetscCall(SnapSpectralApply(ct->m->sp, ct->finv, d->r1, y));
  PetscCall(VecAXPY(y, 1.0, d->y1));
  PetscCall(ApplyA(ct, y, d->r1));
  PetscCall(VecAYPX(d->r1, -1.0, r));
  PetscCall(SnapDeflationApply(d->dfl, d->r1, d->y1));
  PetscCall(VecAXPY(y, 1.0, d->y1));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Deflation(SnapContact ct)
{
  Deflation *d = (Deflation *)ct->data;

  PetscFunctionBegin;
  PetscCall(SnapDeflationDestroy(&d->dfl));
  PetscCall(VecDestroy(&d->y1));
  PetscCall(VecDestroy(&d->r1));
  PetscCall(PetscFree(ct->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCCreate_Deflation(SnapContact ct)
{
  Deflation *d;

  PetscFunctionBegin;
  PetscCheck(ct->m->dim == 1, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -contact_pc_type: value deflation is not allowed with the %" PetscInt_FMT
             "-D interface of -geometry %s; the coarse hats are 1-D only (use woodbury or fourier)",
             ct->m->dim, ct->m->scene.geometry);
  PetscCall(PetscNew(&d));
  PetscCall(SnapDeflationCreate(ct->m, ct->par.coarse_p, &d->dfl));
  PetscCall(SnapModelCreateVec(ct->m, &d->y1));
  PetscCall(SnapModelCreateVec(ct->m, &d->r1));
  ct->data        = d;
  ct->ops.setup   = SetUp_Deflation;
  ct->ops.apply   = Apply_Deflation;
  ct->ops.destroy = Destroy_Deflation;
  PetscFunctionReturn(0);
}
