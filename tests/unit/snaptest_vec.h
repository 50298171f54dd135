#pragma once
/* Vec comparisons shared by the unit tests of the spectral layouts
 * (test_spectral_dist.c, test_spectral_modes.c). */
#include <petscvec.h>

/* d = max |y - s x| over the whole Vec */
static inline PetscErrorCode SnapTestMaxDiffScaled(Vec y, PetscReal s, Vec x, PetscReal *d)
{
  Vec w;

  PetscFunctionBegin;
  PetscCall(VecDuplicate(x, &w));
  PetscCall(VecWAXPY(w, -s, x, y));
  PetscCall(VecNorm(w, NORM_INFINITY, d));
  PetscCall(VecDestroy(&w));
  PetscFunctionReturn(0);
}

/* d = max over the ranks' entries of |y - y1[rstart + i]| (y1: the one-rank
 * Vec holding the whole field on every rank) */
static inline PetscErrorCode SnapTestDiffToSelf(Vec y, Vec y1, PetscReal *d)
{
  const PetscScalar *a, *b;
  PetscInt           lo, hi;

  PetscFunctionBegin;
  *d = 0;
  PetscCall(VecGetOwnershipRange(y, &lo, &hi));
  PetscCall(VecGetArrayRead(y, &a));
  PetscCall(VecGetArrayRead(y1, &b));
  for (PetscInt k = lo; k < hi; k++) *d = PetscMax(*d, PetscAbsReal(PetscRealPart(a[k - lo]) - PetscRealPart(b[k])));
  PetscCall(VecRestoreArrayRead(y1, &b));
  PetscCall(VecRestoreArrayRead(y, &a));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, d, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}
