/* Unit test of the dense kernels of the zone solves (src/contact/dense.c).
 *
 * Expected values come from second methods written out here:
 *  - SnapGramTNRows (M = A^T B, A given row major): against a plain triple
 *    loop in the documented order (each M_ij = sum_l A_li B_lj added from 0
 *    in l order, a product and an add per term), bit for bit, and against
 *    the BLAS dgemm("T", "N") PETSc links within 1e-14 relative of the sum
 *    of |A_li B_lj| (the reference BLAS gives the same bits; an optimised one
 *    may reorder). Shapes with m = 16 q + 4 p + s for every remainder, k
 *    from 1 up.
 *  - SnapLUSolve: x = A^-1 b for LAPACK's getrf factors of a random,
 *    diagonally weighted A with pivoting, against LAPACK getrs within 1e-13
 *    relative, and the residual |A x - b| / (|A| |x|) below 1e-13; a
 *    right-hand side with zeros (the skipped columns) as well; a zero pivot
 *    is an error, not a division. */
#include "../../src/contact/contact_impl.h"
#include <petscblaslapack.h>
#include "snaptest.h"

static PetscReal Rnd(PetscInt i) /* deterministic values of mixed sign and magnitude */
{
  return PetscSinReal(0.731 * (PetscReal)i + 0.3) * PetscPowReal(10.0, (PetscReal)((i * 5) % 7) - 3.0);
}

static PetscErrorCode TestGram(PetscInt k, PetscInt m, PetscInt n)
{
  PetscReal   *A, *Ar, *B, *M, *Mb, *Mabs;
  PetscBLASInt bk, bm, bn;
  PetscInt     nsame = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc6(k * m, &A, k * m, &Ar, k * n, &B, m * n, &M, m * n, &Mb, m * n, &Mabs));
  for (PetscInt l = 0; l < k; l++)
    for (PetscInt i = 0; i < m; i++) {
      A[l + i * k]  = Rnd(l * 31 + i * 7 + 1); /* column major, leading dimension k */
      Ar[l * m + i] = A[l + i * k];
    }
  for (PetscInt q = 0; q < k * n; q++) B[q] = Rnd(3 * q + 11);
  SnapGramTNRows(k, m, n, Ar, B, M);
  for (PetscInt j = 0; j < n; j++)
    for (PetscInt i = 0; i < m; i++) {
      PetscReal s = 0, sa = 0;
      for (PetscInt l = 0; l < k; l++) {
        s  = s + A[l + i * k] * B[l + j * k];
        sa = sa + PetscAbsReal(A[l + i * k] * B[l + j * k]);
      }
      Mabs[i + j * m] = sa;
      if (M[i + j * m] == s) nsame++;
      else
        SNAP_CHECK(0, "k %d m %d n %d: M(%d, %d) = %.17g, the documented order %.17g", (int)k, (int)m, (int)n, (int)i, (int)j, (double)M[i + j * m],
                   (double)s);
    }
  SNAP_CHECK(nsame == m * n, "k %d m %d n %d: %d of %d entries in the documented order", (int)k, (int)m, (int)n, (int)nsame, (int)(m * n));
  PetscCall(PetscBLASIntCast(k, &bk));
  PetscCall(PetscBLASIntCast(m, &bm));
  PetscCall(PetscBLASIntCast(n, &bn));
  {
    const PetscScalar one = 1.0, zero = 0.0;
    PetscCallBLAS("BLASgemm", BLASgemm_("T", "N", &bm, &bn, &bk, &one, A, &bk, B, &bk, &zero, Mb, &bm));
  }
  for (PetscInt q = 0; q < m * n; q++)
    SNAP_CHECK(PetscAbsReal(M[q] - Mb[q]) <= 1e-14 * Mabs[q], "k %d m %d n %d: entry %d %.17g, BLAS dgemm %.17g", (int)k, (int)m, (int)n, (int)q,
               (double)M[q], (double)Mb[q]);
  PetscCall(PetscFree6(A, Ar, B, M, Mb, Mabs));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestLU(PetscInt n)
{
  PetscReal    *A, *LU, *b, *x, *y;
  PetscBLASInt *piv, bn, one = 1, info;
  PetscReal     anorm = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc5(n * n, &A, n * n, &LU, n, &b, n, &x, n, &y));
  PetscCall(PetscMalloc1(n, &piv));
  for (PetscInt c = 0; c < n; c++)
    for (PetscInt r = 0; r < n; r++) A[r + c * n] = Rnd(r * 13 + c * 29 + 5) + (r == c ? 0.5 : 0.0);
  for (PetscInt q = 0; q < n * n; q++) anorm = PetscMax(anorm, PetscAbsReal(A[q]));
  for (PetscInt q = 0; q < n * n; q++) LU[q] = A[q];
  PetscCall(PetscBLASIntCast(n, &bn));
  PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&bn, &bn, LU, &bn, piv, &info));
  PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "getrf info %d", (int)info);
  for (int zeros = 0; zeros < 2; zeros++) {
    PetscReal xn = 0, rn = 0, dn = 0;
    for (PetscInt i = 0; i < n; i++) b[i] = (zeros && i % 3) ? 0.0 : Rnd(i + 100);
    for (PetscInt i = 0; i < n; i++) x[i] = y[i] = b[i];
    PetscCall(SnapLUSolve(n, LU, piv, x));
    PetscCallBLAS("LAPACKgetrs", LAPACKgetrs_("N", &bn, &one, LU, &bn, piv, y, &bn, &info));
    PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "getrs info %d", (int)info);
    for (PetscInt i = 0; i < n; i++) {
      PetscReal ax = 0;
      for (PetscInt c = 0; c < n; c++) ax += A[i + c * n] * x[c];
      rn = PetscMax(rn, PetscAbsReal(ax - b[i]));
      xn = PetscMax(xn, PetscAbsReal(x[i]));
      dn = PetscMax(dn, PetscAbsReal(x[i] - y[i]));
    }
    SNAP_CHECK(rn <= 1e-13 * n * anorm * xn, "n %d (zeros %d): residual %g of |A| |x| = %g", (int)n, zeros, (double)rn, (double)(anorm * xn));
    SNAP_CHECK(dn <= 1e-13 * xn, "n %d (zeros %d): |x - getrs| = %g of |x| = %g", (int)n, zeros, (double)dn, (double)xn);
  }
  { /* a zero pivot: an error */
    PetscErrorCode  ierr;
    const PetscReal keep      = LU[(n - 1) + (n - 1) * n];
    LU[(n - 1) + (n - 1) * n] = 0;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapLUSolve(n, LU, piv, x);
    PetscCall(PetscPopErrorHandler());
    SNAP_CHECK(ierr != 0, "n %d: a zero pivot was not refused", (int)n);
    LU[(n - 1) + (n - 1) * n] = keep;
  }
  PetscCall(PetscFree5(A, LU, b, x, y));
  PetscCall(PetscFree(piv));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int status;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  {
    const PetscInt ms[] = {1, 3, 4, 7, 16, 21, 28, 37, 64, 159}, ks[] = {1, 2, 9, 64, 130};
    for (size_t a = 0; a < sizeof(ms) / sizeof(ms[0]); a++)
      for (size_t c = 0; c < sizeof(ks) / sizeof(ks[0]); c++) PetscCall(TestGram(ks[c], ms[a], ms[a]));
    PetscCall(TestGram(50, 37, 5)); /* m != n */
  }
  PetscCall(TestLU(1));
  PetscCall(TestLU(7));
  PetscCall(TestLU(60));
  PetscCall(TestLU(159));
  status = SnapTestFinish("test_dense");
  PetscCall(PetscFinalize());
  return status;
}
