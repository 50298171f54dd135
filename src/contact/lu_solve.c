/* One right-hand side through an LU factorisation from LAPACK's getrf: the
 * reference LAPACK getrs ("N", nrhs = 1) operation for operation — the row
 * interchanges in order (laswp), then the unit lower and the upper
 * triangular solves by columns (reference dtrsm: for each column k, skipped
 * where b_k = 0, b_i -= b_k a_ik below or above it, a product and a
 * subtraction per term) — so the numbers are the same bits, but the column
 * updates are vector loops (the AVX2 clone enables no FMA). The reference
 * BLAS's dtrsm ran them with its general strides and cost 13 % of a static
 * R0 = 1 solve with the nystrom surrogate. */
#include "contact_impl.h"
#include <snapoff/simd.h>

SNAP_SIMD_CLONES static void Solve(PetscInt n, const PetscReal *A, const PetscBLASInt *piv, PetscReal *b)
{
  for (PetscInt i = 0; i < n; i++) { /* laswp: rows i and piv_i (1-based) swapped, i ascending */
    const PetscInt p = (PetscInt)piv[i] - 1;
    if (p != i) {
      const PetscReal x = b[i];
      b[i]              = b[p];
      b[p]              = x;
    }
  }
  for (PetscInt k = 0; k < n; k++) { /* L y = b, L unit lower */
    const PetscReal  bk = b[k];
    const PetscReal *a  = A + (size_t)k * (size_t)n;
    if (bk == 0) continue;
    for (PetscInt i = k + 1; i < n; i++) b[i] = b[i] - bk * a[i];
  }
  for (PetscInt k = n - 1; k >= 0; k--) { /* U x = y */
    const PetscReal *a = A + (size_t)k * (size_t)n;
    PetscReal        bk;
    if (b[k] == 0) continue;
    bk   = b[k] / a[k];
    b[k] = bk;
    for (PetscInt i = 0; i < k; i++) b[i] = b[i] - bk * a[i];
  }
}

PetscErrorCode SnapLUSolve(PetscInt n, const PetscReal *LU, const PetscBLASInt *piv, PetscReal *b)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < n; k++)
    PetscCheck(LU[k + (size_t)k * (size_t)n] != 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "LU solve: zero pivot %" PetscInt_FMT " of %" PetscInt_FMT, k, n);
  Solve(n, LU, piv, b);
  PetscFunctionReturn(0);
}
