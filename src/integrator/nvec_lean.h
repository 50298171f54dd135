#pragma once
/* Lean vector operations for nvecpetsc N_Vectors (src/integrator/nvec_lean.c):
 * replaces the hot operations of v's ops table by single-pass loops over the
 * local arrays and enables the fused operations. Clones inherit them. */
#include <sundials/sundials_nvector.h>
#include <petscsys.h>

#define LEAN_MAXVEC 16 /* vectors per pass of the fused operations (longer lists go in chunks) */

PetscErrorCode SnapNVecLean(N_Vector v);
