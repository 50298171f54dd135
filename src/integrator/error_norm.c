/* Weighted max norm for IDA (-ida_error_norm max; set by -pull_accuracy).
 *
 * IDA tests the local error e and the Newton corrections in the weighted RMS
 * norm sqrt(sum_i (e_i w_i)^2 / n), w_i = 1/(rtol |y_i| + atol), over all
 * n = (1 + m) N unknowns. In a pull-off almost all of the error sits in the
 * few cells at the two crack tips (the cohesive zones are ~10 cells of 4096):
 * the RMS of an error confined to k cells is sqrt(k/n) of its size there, so
 * the test lets the tips' error grow with the number of unknowns that do
 * nothing, and the more so the narrower the contact becomes during the peel.
 * At R0 = 1, v_p = 1e-3 this made the global error of W non-monotone in rtol
 * (docs/convergence.md section 3, issue 12 item 4). The max norm
 * max_i |e_i w_i| bounds the error at every grid point by the tolerance
 * itself. The maximum is exact in any order, so results do not depend on the
 * number of ranks. */
#include "error_norm.h"
#include <limits.h>
#include <nvector/nvector_petsc.h>
#include <snapoff/simd.h>

SNAP_SIMD_CLONES static realtype WMax(N_Vector x, N_Vector w, N_Vector id)
{
  Vec                xv = N_VGetVector_Petsc(x), wv = N_VGetVector_Petsc(w), iv = id ? N_VGetVector_Petsc(id) : NULL;
  const PetscScalar *a = NULL, *b = NULL, *c = NULL;
  PetscInt           n;
  PetscReal          s = 0, all = 0;
  MPI_Comm           comm = PetscObjectComm((PetscObject)xv);

  PetscCallAbort(comm, VecGetLocalSize(xv, &n));
  PetscCallAbort(comm, VecGetArrayRead(xv, &a));
  PetscCallAbort(comm, VecGetArrayRead(wv, &b));
  if (iv) PetscCallAbort(comm, VecGetArrayRead(iv, &c));
  /* four running maxima: one maximum is a chain of dependent compares (latency
   * bound, ~4 cycles per point: 5 % of a step at N = 262144); four chains
   * make the loop memory bound. The maximum is the same in any order, NaN
   * included (PetscMax(s, NaN) keeps s in every chain, as in one). The four
   * chains are the lanes of a vector (GCC's vector extensions: the scalar
   * form, with its conditional, was not vectorised, 5 instructions per
   * point): |a b| by clearing the sign bit, as fabs does, and m = x where
   * m < x (false for a NaN x: m is kept, as by PetscMax). */
  {
    const SnapV4i sign = {LLONG_MAX, LLONG_MAX, LLONG_MAX, LLONG_MAX};
    SnapV4        mv   = {0, 0, 0, 0};
    PetscReal     m[4];
    PetscInt      i = 0;
    for (; i + 4 <= n; i += 4) {
      SnapV4  x, y;
      SnapV4i take;
      SNAP_V4_LOAD(x, a + i);
      SNAP_V4_LOAD(y, b + i);
      x    = (SnapV4)((SnapV4i)(x * y) & sign);
      take = mv < x;
      if (c) {
        SnapV4 cv;
        SNAP_V4_LOAD(cv, c + i);
        take = take & (cv > 0);
      }
      mv = (SnapV4)(((SnapV4i)x & take) | ((SnapV4i)mv & ~take));
    }
    for (int k = 0; k < 4; k++) m[k] = mv[k];
    for (; i < n; i++)
      if (!c || PetscRealPart(c[i]) > 0) m[0] = PetscMax(m[0], PetscAbsScalar(a[i] * b[i]));
    s = PetscMax(PetscMax(m[0], m[1]), PetscMax(m[2], m[3]));
  }
  if (iv) PetscCallAbort(comm, VecRestoreArrayRead(iv, &c));
  PetscCallAbort(comm, VecRestoreArrayRead(wv, &b));
  PetscCallAbort(comm, VecRestoreArrayRead(xv, &a));
  PetscCallAbort(comm, MPIU_Allreduce(&s, &all, 1, MPIU_REAL, MPIU_MAX, comm));
  return all;
}

static realtype MaxNorm(N_Vector x, N_Vector w) { return WMax(x, w, NULL); }
static realtype MaxNormMask(N_Vector x, N_Vector w, N_Vector id) { return WMax(x, w, id); }

PetscErrorCode SnapNVecMaxNorm(N_Vector v)
{
  PetscFunctionBegin;
  PetscCheck(v && N_VGetVectorID(v) == SUNDIALS_NVEC_PETSC, PETSC_COMM_WORLD, PETSC_ERR_SUP, "max norm: not an nvecpetsc N_Vector");
  v->ops->nvwrmsnorm     = MaxNorm;
  v->ops->nvwrmsnormmask = MaxNormMask;
  PetscFunctionReturn(0);
}
