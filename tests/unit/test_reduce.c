/* Unit test of the rank-independent reductions (src/reduce.c), on 1, 2 or 3
 * ranks: every reduction of a distributed grid Vec must equal, bit for bit,
 * the same reduction of a one-rank copy of it (the same grid registered on
 * PETSC_COMM_SELF, the whole field on every rank) - which is what makes 1 and
 * n ranks take the same steps. Also correct: within 1e-13 relative of a long
 * double sum. Fields of mixed magnitudes (1e-3 .. 1e3, both signs), so that
 * another summation order would change the last bits. Grids N = 1000 (a short
 * last chunk) and 4096; Vecs of one grid block and of two (the DAE state: each
 * rank holds its u block, then its w block); VecDuplicate keeps the
 * reductions; the split-phase forms; nvecpetsc's WRMS and weighted L2 norms. */
#include <snapoff/reduce.h>
#include <nvector/nvector_petsc.h>
#include <sundials/sundials_context.h>
#include "snaptest.h"

static PetscReal Value(PetscInt j, PetscInt k)
{
  return PetscSinReal(0.37 * (PetscReal)j + (PetscReal)k) * PetscPowReal(10.0, (PetscReal)((j * 7 + k) % 7) - 3.0);
}

/* nb blocks of an N-point grid on comm: local [block 0 | block 1 ...] */
static PetscErrorCode MakeVec(MPI_Comm comm, PetscInt N, PetscInt nb, PetscInt k, Vec *v)
{
  PetscInt     nl, lo;
  PetscScalar *a;

  PetscFunctionBegin;
  PetscCall(SnapReduceLocalSize(comm, N, &nl));
  PetscCall(VecCreateMPI(comm, nb * nl, nb * N, v));
  PetscCall(SnapReduceAttach(*v));
  PetscCall(VecGetOwnershipRange(*v, &lo, NULL));
  lo /= nb; /* first grid point of this rank */
  PetscCall(VecGetArray(*v, &a));
  for (PetscInt b = 0; b < nb; b++)
    for (PetscInt i = 0; i < nl; i++) a[b * nl + i] = Value(b * N + lo + i, k);
  PetscCall(VecRestoreArray(*v, &a));
  PetscFunctionReturn(0);
}

static long double SumRef(PetscInt n, PetscInt k, int kind) /* 0: sum, 1: |.|, 2: square */
{
  long double s = 0;
  for (PetscInt j = 0; j < n; j++) {
    const long double x = Value(j, k);
    s += kind == 0 ? x : kind == 1 ? fabsl(x) : x * x;
  }
  return s;
}

static PetscErrorCode TestGrid(PetscInt N)
{
  Vec         lw, ls, x[2], y[2][3], z[2], b[2];
  PetscScalar d[2], md[2][3], s[2], t[2], td[2], dn[2][2], sb[2];
  PetscReal   n1[2], n2[2], n12[2][2], ninf[2], sd[2], sn[2], nb2[2];
  PetscInt    nl;

  PetscFunctionBegin;
  /* the two layouts, as the spectral operator registers its own */
  PetscCall(SnapReduceLocalSize(PETSC_COMM_WORLD, N, &nl));
  PetscCall(VecCreateMPI(PETSC_COMM_WORLD, nl, N, &lw));
  PetscCall(SnapReduceRegister(lw));
  PetscCall(VecCreateMPI(PETSC_COMM_SELF, N, N, &ls));
  PetscCall(SnapReduceRegister(ls));
  for (int c = 0; c < 2; c++) {
    MPI_Comm comm = c ? PETSC_COMM_SELF : PETSC_COMM_WORLD;
    PetscCall(MakeVec(comm, N, 1, 0, &x[c]));
    for (int k = 0; k < 3; k++) PetscCall(MakeVec(comm, N, 1, k + 1, &y[c][k]));
    PetscCall(MakeVec(comm, N, 2, 5, &b[c]));
    PetscCall(VecDot(x[c], y[c][0], &d[c]));
    PetscCall(VecMDot(x[c], 3, y[c], md[c]));
    PetscCall(VecSum(x[c], &s[c]));
    PetscCall(VecTDot(x[c], y[c][1], &td[c]));
    PetscCall(VecNorm(x[c], NORM_1, &n1[c]));
    PetscCall(VecNorm(x[c], NORM_2, &n2[c]));
    PetscCall(VecNorm(x[c], NORM_1_AND_2, n12[c]));
    PetscCall(VecNorm(x[c], NORM_INFINITY, &ninf[c]));
    PetscCall(VecDotNorm2(x[c], y[c][2], &dn[c][0], &dn[c][1]));
    PetscCall(VecDotBegin(x[c], y[c][1], &sd[c]));
    PetscCall(VecNormBegin(y[c][2], NORM_2, &sn[c]));
    PetscCall(VecDotEnd(x[c], y[c][1], &sd[c]));
    PetscCall(VecNormEnd(y[c][2], NORM_2, &sn[c]));
    PetscCall(VecDuplicate(x[c], &z[c])); /* the duplicate keeps the reductions */
    PetscCall(VecCopy(x[c], z[c]));
    PetscCall(VecSum(b[c], &sb[c]));
    PetscCall(VecNorm(b[c], NORM_2, &nb2[c]));
    PetscCall(VecSum(z[c], &t[c]));
    SNAP_CHECK(PetscRealPart(t[c]) == PetscRealPart(s[c]), "N = %d: VecSum of a duplicate %.17g != %.17g", (int)N, (double)PetscRealPart(t[c]),
               (double)PetscRealPart(s[c]));
  }
#define SAME(a, what) SNAP_CHECK((a)[0] == (a)[1], "N = %d: %s on the ranks %.17g, on one rank %.17g", (int)N, what, (double)(a)[0], (double)(a)[1])
  {
    PetscReal r[2];
    for (int c = 0; c < 2; c++) r[c] = PetscRealPart(d[c]);
    SAME(r, "VecDot");
    for (int k = 0; k < 3; k++) {
      for (int c = 0; c < 2; c++) r[c] = PetscRealPart(md[c][k]);
      SAME(r, "VecMDot");
    }
    for (int c = 0; c < 2; c++) r[c] = PetscRealPart(s[c]);
    SAME(r, "VecSum");
    SAME(n1, "NORM_1");
    SAME(n2, "NORM_2");
    for (int c = 0; c < 2; c++) r[c] = n12[c][0];
    SAME(r, "NORM_1_AND_2 (1)");
    for (int c = 0; c < 2; c++) r[c] = n12[c][1];
    SAME(r, "NORM_1_AND_2 (2)");
    SAME(ninf, "NORM_INFINITY");
    for (int c = 0; c < 2; c++) r[c] = PetscRealPart(dn[c][0]);
    SAME(r, "VecDotNorm2 (dot)");
    for (int c = 0; c < 2; c++) r[c] = PetscRealPart(dn[c][1]);
    SAME(r, "VecDotNorm2 (norm)");
    SAME(sd, "VecDotBegin/End");
    SAME(sn, "VecNormBegin/End");
    for (int c = 0; c < 2; c++) r[c] = PetscRealPart(sb[c]);
    SAME(r, "VecSum of a 2-block Vec");
    SAME(nb2, "NORM_2 of a 2-block Vec");
  }
  /* correct, not only reproducible */
  SNAP_CHECK_CLOSE(PetscRealPart(s[0]), (double)SumRef(N, 0, 0), 1e-13, 1e-13 * (double)SumRef(N, 0, 1), "N = %d: VecSum", (int)N);
  SNAP_CHECK_CLOSE(n1[0], (double)SumRef(N, 0, 1), 1e-13, 0, "N = %d: NORM_1", (int)N);
  SNAP_CHECK_CLOSE(n2[0], (double)sqrtl(SumRef(N, 0, 2)), 1e-13, 0, "N = %d: NORM_2", (int)N);
  SNAP_CHECK_CLOSE(PetscRealPart(sb[0]), (double)SumRef(2 * N, 5, 0), 1e-13, 1e-13 * (double)SumRef(2 * N, 5, 1), "N = %d: VecSum, 2 blocks", (int)N);
  SNAP_CHECK_CLOSE(sn[0], PetscSqrtReal(PetscRealPart(dn[0][1])), 1e-14, 0, "N = %d: split-phase NORM_2 = sqrt(VecDotNorm2's norm)", (int)N);
  SNAP_CHECK_CLOSE(PetscRealPart(td[0]), PetscRealPart(sd[0]), 0, 0, "N = %d: VecTDot = split-phase VecDot", (int)N);
  /* nvecpetsc's own norms: x weighted by |y0|, masked by y1 > 0 */
  {
    SUNContext ctx;
    MPI_Comm   comm = PETSC_COMM_WORLD;
    PetscReal  wr[2], wm[2], wl[2];
    PetscCheck(SUNContext_Create((void *)&comm, &ctx) == 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNContext_Create");
    for (int c = 0; c < 2; c++) {
      N_Vector nx = N_VMake_Petsc(x[c], ctx), nw = N_VMake_Petsc(y[c][0], ctx), ni = N_VMake_Petsc(y[c][1], ctx);
      PetscCall(SnapReduceNVector(nx));
      wr[c] = N_VWrmsNorm(nx, nw);
      wm[c] = N_VWrmsNormMask(nx, nw, ni);
      wl[c] = N_VWL2Norm(nx, nw);
      N_VDestroy(nx);
      N_VDestroy(nw);
      N_VDestroy(ni);
    }
    SAME(wr, "N_VWrmsNorm");
    SAME(wm, "N_VWrmsNormMask");
    SAME(wl, "N_VWL2Norm");
    {
      long double ss = 0;
      for (PetscInt j = 0; j < N; j++) ss += (long double)Value(j, 0) * Value(j, 0) * Value(j, 1) * Value(j, 1);
      SNAP_CHECK_CLOSE(wl[0], (double)sqrtl(ss), 1e-13, 0, "N = %d: N_VWL2Norm", (int)N);
      SNAP_CHECK_CLOSE(wr[0], (double)sqrtl(ss / N), 1e-13, 0, "N = %d: N_VWrmsNorm", (int)N);
    }
    SUNContext_Free(&ctx);
  }
#undef SAME
  for (int c = 0; c < 2; c++) {
    PetscCall(VecDestroy(&x[c]));
    PetscCall(VecDestroy(&z[c]));
    PetscCall(VecDestroy(&b[c]));
    for (int k = 0; k < 3; k++) PetscCall(VecDestroy(&y[c][k]));
  }
  PetscCall(SnapReduceUnregister(lw));
  PetscCall(SnapReduceUnregister(ls));
  PetscCall(VecDestroy(&lw));
  PetscCall(VecDestroy(&ls));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int rc;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestGrid(1000));
  PetscCall(TestGrid(4096));
  rc = SnapTestFinish("test_reduce");
  PetscCall(PetscFinalize());
  return rc;
}
