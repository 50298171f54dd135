/* Dense kernels of the zone solves (src/contact/contact_impl.h): the LU solve
 * of a getrf factorisation and the Gram product A^T B, each the reference
 * LAPACK/BLAS operation order for order, with vector loops. */
/* SnapLUSolve: one right-hand side through an LU factorisation from LAPACK's getrf: the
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

/* M = A^T B for A (k x m) given row major (Ar: row l the m entries
 * A(l, 0..m-1)) and B (k x n) column major, M (m x n, leading dimension m):
 * the reference BLAS's dgemm("T", "N") of the column-major A with alpha = 1,
 * beta = 0, bit for bit (each M_ij summed from 0 over l = 0 .. k-1 in that
 * order, a product and an add per term: no FMA on the baseline or in the
 * AVX2 clone). Sixteen M_ij of a column at a time, in four vector registers
 * over the rows of Ar, then four, then one; session 13's kernel ran four scalar chains along the
 * columns of the column-major A (3.3 instructions per term, the reduced
 * matrix's blocks: 8 % of an R0 = 64 pull, most of a per-iterate refresh at
 * R0 = 8, 12 % of a static R0 = 1 solve with the nystrom surrogate). */

SNAP_SIMD_CLONES void SnapGramTNRows(PetscInt k, PetscInt m, PetscInt n, const PetscReal *Ar, const PetscReal *B, PetscReal *M)
{
  for (PetscInt j = 0; j < n; j++) {
    const PetscReal *b = B + (size_t)j * (size_t)k;
    PetscInt         i = 0;
    for (; i + 16 <= m; i += 16) {
      SnapV4 a0 = {0, 0, 0, 0}, a1 = a0, a2 = a0, a3 = a0;
      for (PetscInt l = 0; l < k; l++) {
        const PetscReal *u  = Ar + (size_t)l * (size_t)m + i;
        const PetscReal  bl = b[l];
        SnapV4           u0, u1, u2, u3;
        SNAP_V4_LOAD(u0, u);
        SNAP_V4_LOAD(u1, u + 4);
        SNAP_V4_LOAD(u2, u + 8);
        SNAP_V4_LOAD(u3, u + 12);
        a0 = a0 + u0 * bl;
        a1 = a1 + u1 * bl;
        a2 = a2 + u2 * bl;
        a3 = a3 + u3 * bl;
      }
      SNAP_V4_STORE(M + i + (size_t)j * (size_t)m, a0);
      SNAP_V4_STORE(M + i + 4 + (size_t)j * (size_t)m, a1);
      SNAP_V4_STORE(M + i + 8 + (size_t)j * (size_t)m, a2);
      SNAP_V4_STORE(M + i + 12 + (size_t)j * (size_t)m, a3);
    }
    for (; i + 4 <= m; i += 4) {
      SnapV4 a0 = {0, 0, 0, 0};
      for (PetscInt l = 0; l < k; l++) {
        SnapV4 u0;
        SNAP_V4_LOAD(u0, Ar + (size_t)l * (size_t)m + i);
        a0 = a0 + u0 * b[l];
      }
      SNAP_V4_STORE(M + i + (size_t)j * (size_t)m, a0);
    }
    for (; i < m; i++) {
      PetscReal s0 = 0;
      for (PetscInt l = 0; l < k; l++) s0 = s0 + Ar[(size_t)l * (size_t)m + i] * b[l];
      M[i + (size_t)j * (size_t)m] = s0;
    }
  }
}
