/* Unit test of the rank-independent reductions (src/reduce.c), on 1, 2 or 3
 * ranks: every reduction of a distributed grid Vec must equal, bit for bit,
 * the same reduction of a one-rank copy of it (the same grid registered on
 * PETSC_COMM_SELF, the whole field on every rank) - which is what makes 1 and
 * n ranks take the same steps. Also correct: within 1e-13 relative of a long
 * double sum. Fields of magnitudes 1e-3 .. 1e3 with both signs (Value's
 * magnitude depends on the field k, not on the point; CheckOrder's fields
 * vary from point to point, so that another summation order would change the
 * last bits: checked by reordering the kernel's lane sum). Grids N = 1000 (a short
 * last chunk) and 4096; Vecs of one grid block and of two (the DAE state: each
 * rank holds its u block, then its w block); VecDuplicate keeps the
 * reductions; the split-phase forms; nvecpetsc's WRMS and weighted L2 norms;
 * VecDot and NORM_2 against the documented summation order written out as
 * scalar code (RefChunkDot: the vectorised kernel must keep it); the weighted
 * max norm of -ida_error_norm max against a plain loop (CheckMaxNorm). */
#include <snapoff/reduce.h>
#include <nvector/nvector_petsc.h>
#include <sundials/sundials_context.h>
#include "snaptest.h"
#include <math.h>
#include "../../src/integrator/error_norm.h"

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

/* The documented order (src/reduce.c), written out here as plain scalar
 * code: chunks of B points; in each, eight lanes, lane k taking the points
 * i0 + 8m + k of block 0 in order, then those of block 1, ... (the tail's
 * points lanes 0, 1, ...), the lanes added as ((0+1)+(2+3))+((4+5)+(6+7));
 * the chunk sums added in order from 0. b == NULL: the squares of a. The
 * grid Vecs' VecDot and NORM_2 (the vectorised ChunkDots) must give these
 * bits; another order would change the last ones on these fields. */
static PetscReal RefChunkDot(PetscInt N, PetscInt nb, const PetscScalar *a, const PetscScalar *b)
{
  const PetscInt B   = SnapReduceChunkSize(N, 0);
  PetscReal      tot = 0;
  for (PetscInt i0 = 0; i0 < N; i0 += B) {
    const PetscInt i1   = PetscMin(i0 + B, N);
    PetscReal      l[8] = {0, 0, 0, 0, 0, 0, 0, 0};
    for (PetscInt j = 0; j < nb; j++)
      for (PetscInt i = i0; i < i1; i++) {
        const PetscInt q = j * N + i;
        l[(i - i0) % 8] += PetscRealPart(a[q] * (b ? b[q] : a[q]));
      }
    tot += ((l[0] + l[1]) + (l[2] + l[3])) + ((l[4] + l[5]) + (l[6] + l[7]));
  }
  return tot;
}

static PetscErrorCode CheckOrder(PetscInt N)
{
  Vec                ls, x, y, b2, c2;
  const PetscScalar *xa, *ya, *ba, *ca;
  PetscScalar        d, d2;
  PetscReal          n2;

  PetscFunctionBegin;
  PetscCall(VecCreateMPI(PETSC_COMM_SELF, N, N, &ls));
  PetscCall(SnapReduceRegister(ls));
  PetscCall(MakeVec(PETSC_COMM_SELF, N, 1, 0, &x));
  PetscCall(MakeVec(PETSC_COMM_SELF, N, 1, 1, &y));
  PetscCall(MakeVec(PETSC_COMM_SELF, N, 2, 5, &b2));
  PetscCall(MakeVec(PETSC_COMM_SELF, N, 2, 6, &c2));
  { /* magnitudes that vary from point to point (Value's depend on k only), so that the order shows in the last bits */
    Vec          v[4] = {x, y, b2, c2};
    PetscScalar *a;
    PetscInt     n;
    for (int k = 0; k < 4; k++) {
      PetscCall(VecGetLocalSize(v[k], &n));
      PetscCall(VecGetArray(v[k], &a));
      for (PetscInt i = 0; i < n; i++) a[i] = PetscSinReal(0.37 * (PetscReal)i + k) * PetscPowReal(10.0, (PetscReal)((3 * i + k) % 7) - 3.0);
      PetscCall(VecRestoreArray(v[k], &a));
    }
  }
  PetscCall(VecDot(x, y, &d));
  PetscCall(VecNorm(x, NORM_2, &n2));
  PetscCall(VecDot(b2, c2, &d2));
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArrayRead(y, &ya));
  PetscCall(VecGetArrayRead(b2, &ba));
  PetscCall(VecGetArrayRead(c2, &ca));
  {
    const PetscReal rd = RefChunkDot(N, 1, ya, xa), rn = PetscSqrtReal(RefChunkDot(N, 1, xa, NULL)), rd2 = RefChunkDot(N, 2, ca, ba);
    SNAP_CHECK(PetscRealPart(d) == rd, "N = %d: VecDot %.17g, the documented order %.17g", (int)N, (double)PetscRealPart(d), (double)rd);
    SNAP_CHECK(n2 == rn, "N = %d: NORM_2 %.17g, the documented order %.17g", (int)N, (double)n2, (double)rn);
    SNAP_CHECK(PetscRealPart(d2) == rd2, "N = %d: VecDot of 2-block Vecs %.17g, the documented order %.17g", (int)N, (double)PetscRealPart(d2),
               (double)rd2);
  }
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(VecRestoreArrayRead(y, &ya));
  PetscCall(VecRestoreArrayRead(b2, &ba));
  PetscCall(VecRestoreArrayRead(c2, &ca));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&b2));
  PetscCall(VecDestroy(&c2));
  PetscCall(SnapReduceUnregister(ls));
  PetscCall(VecDestroy(&ls));
  PetscFunctionReturn(0);
}

/* The weighted max norm of -ida_error_norm max (src/integrator/error_norm.c,
 * a vector loop of four lanes and a scalar tail): max_i |x_i w_i| over the
 * points (masked: where id_i > 0), against a plain loop, on every rank's
 * share; a NaN in x is skipped as PetscMax skips it (the norm of the other
 * points), wherever it falls (in a lane, in the tail). n = 1003 points. */
static PetscErrorCode CheckMaxNorm(void)
{
  const PetscInt N = 1003;
  SUNContext     ctx;
  MPI_Comm       comm = PETSC_COMM_WORLD;
  Vec            x, w, id;
  PetscScalar   *xa, *wa, *ia;
  PetscInt       n, lo;

  PetscFunctionBegin;
  PetscCheck(SUNContext_Create((void *)&comm, &ctx) == 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNContext_Create");
  PetscCall(VecCreateMPI(comm, PETSC_DECIDE, N, &x));
  PetscCall(VecDuplicate(x, &w));
  PetscCall(VecDuplicate(x, &id));
  PetscCall(VecGetLocalSize(x, &n));
  PetscCall(VecGetOwnershipRange(x, &lo, NULL));
  for (int nan_at = -1; nan_at < 3; nan_at++) { /* no NaN; at the maximum's point; later in the maximum's lane; in the tail */
    const PetscInt imax = 1, inan = nan_at == 0 ? imax : nan_at == 1 ? 5 : N - 2;
    PetscReal      ref = 0, refm = 0, got, gotm;
    PetscCall(VecGetArray(x, &xa));
    PetscCall(VecGetArray(w, &wa));
    PetscCall(VecGetArray(id, &ia));
    for (PetscInt i = 0; i < n; i++) {
      const PetscInt g = lo + i;
      xa[i]            = PetscSinReal(0.37 * g) * (g == imax ? 50.0 : 1.0);
      wa[i]            = 1.0 + 0.5 * PetscCosReal(0.11 * g);
      ia[i]            = (g % 3) ? 1.0 : 0.0;
      if (nan_at >= 0 && g == inan) xa[i] = NAN;
    }
    for (PetscInt i = 0; i < n; i++) {
      const PetscReal t = PetscAbsScalar(xa[i] * wa[i]);
      if (t == t) {
        ref = PetscMax(ref, t);
        if (PetscRealPart(ia[i]) > 0) refm = PetscMax(refm, t);
      }
    }
    PetscCall(VecRestoreArray(x, &xa));
    PetscCall(VecRestoreArray(w, &wa));
    PetscCall(VecRestoreArray(id, &ia));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &ref, 1, MPIU_REAL, MPIU_MAX, comm));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &refm, 1, MPIU_REAL, MPIU_MAX, comm));
    {
      N_Vector nx = N_VMake_Petsc(x, ctx), nw = N_VMake_Petsc(w, ctx), ni = N_VMake_Petsc(id, ctx);
      PetscCall(SnapNVecMaxNorm(nx));
      got  = N_VWrmsNorm(nx, nw);
      gotm = N_VWrmsNormMask(nx, nw, ni);
      N_VDestroy(nx);
      N_VDestroy(nw);
      N_VDestroy(ni);
    }
    SNAP_CHECK(got == ref, "max norm (NaN case %d) %.17g, a plain loop %.17g", nan_at, (double)got, (double)ref);
    SNAP_CHECK(gotm == refm, "masked max norm (NaN case %d) %.17g, a plain loop %.17g", nan_at, (double)gotm, (double)refm);
  }
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&w));
  PetscCall(VecDestroy(&id));
  SUNContext_Free(&ctx);
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int rc;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestGrid(1000));
  PetscCall(TestGrid(4096));
  PetscCall(CheckOrder(1000)); /* chunks of 64, a short last one (40) */
  PetscCall(CheckOrder(4096));
  PetscCall(CheckOrder(1003)); /* a last chunk of 43: a tail of 3 points in each block */
  PetscCall(CheckMaxNorm());
  rc = SnapTestFinish("test_reduce");
  PetscCall(PetscFinalize());
  return rc;
}
