/* Unit test of the distributed 2-D transform (src/spectral.c,
 * -spectral_distributed yes) against the serial one (-spectral_distributed no,
 * FFTW's r2c_2d on the gathered field) and against the closed form, on 1, 2
 * or 3 ranks.
 *
 * Expected values: (1) analytic: on the n x n periodic grid of side L the
 * modes cos(2 pi (a ix + b iy)/n) and sin(...) are eigenvectors of every real
 * even multiplier, y = m(|q|) x with |q| = (2 pi/L) sqrt(a^2 + b^2) computed
 * here; the elastic multiplier m = |q| E/2 (spec section 2), the mean mode
 * its own value m0. Tolerance 1e-12 relative to m max|x| (~100x the rounding
 * of a 2-D FFT pair). (2) a second method: the replicated serial transform
 * of the same field, agreeing to 1e-13 max|y| (two algorithms, both exact
 * up to rounding). (3) rank independence: the same operator made on
 * PETSC_COMM_SELF (one rank, the whole field) gives bit for bit the same
 * values on this rank's rows, the same quadratic form and the same |q| set
 * (the reproducibility rule of docs/robustness.md section 10). Grids n = 4
 * (on 3 ranks one rank owns no row), 6 (one rank owns no mode column), 16, 30
 * (n/2 odd) and 64; modes include the mean, negative b, the Nyquist row and
 * column a = n/2, b = n/2, their corner, and oblique modes. Also the mode
 * bookkeeping (local counts sum to n (n/2+1), the mean mode on one rank,
 * sum of |q|^2 over the half spectrum), the fused Apply2, the quadratic form
 * against VecDot, the pair counter, the row/index/support gathers against
 * the values filled, and SnapSpectralGather refused for a distributed field. */
#include <snapoff/spectral.h>
#include "snaptest.h"
#include "snaptest_vec.h"

static PetscReal ModeValue(PetscInt n, PetscInt a, PetscInt b, PetscBool sine, PetscReal amp, PetscInt k)
{
  const PetscInt  ix = k % n, iy = k / n, ph = (((a * ix + b * iy) % n) + n) % n; /* exact argument reduction */
  const PetscReal t = 2.0 * PETSC_PI * (PetscReal)ph / (PetscReal)n;
  return amp * (sine ? PetscSinReal(t) : PetscCosReal(t));
}

static PetscErrorCode FillMode(Vec v, PetscInt n, PetscInt a, PetscInt b, PetscBool sine, PetscReal amp)
{
  PetscScalar *va;
  PetscInt     lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  PetscCall(VecGetArray(v, &va));
  for (PetscInt k = lo; k < hi; k++) va[k - lo] = ModeValue(n, a, b, sine, amp, k);
  PetscCall(VecRestoreArray(v, &va));
  PetscFunctionReturn(0);
}

/* A field with components on every kind of mode (edges, Nyquist, interior) plus a pseudo-random part */
static PetscErrorCode FillMixed(Vec v, PetscInt n)
{
  PetscScalar *a;
  PetscInt     lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  PetscCall(VecGetArray(v, &a));
  for (PetscInt p = lo; p < hi; p++) {
    const PetscInt ix = p % n, iy = p / n;
    a[p - lo] = 0.3 + PetscCosReal(PETSC_PI * ix) + 0.5 * PetscSinReal(2 * PETSC_PI * (3 * ix + 5 * iy) / n) + 0.25 * PetscCosReal(PETSC_PI * iy) +
                0.01 * (PetscReal)((p * 7919) % 101);
  }
  PetscCall(VecRestoreArray(v, &a));
  PetscFunctionReturn(0);
}

static PetscReal AbsQ(PetscInt a, PetscInt b, PetscReal L) { return 2.0 * PETSC_PI * PetscSqrtReal((PetscReal)(a * a + b * b)) / L; }

/* |q| of the grid mode (a, b) on n points per side: its alias in -n/2 < a, b <= n/2 */
static PetscReal AbsQGrid(PetscInt a, PetscInt b, PetscInt n, PetscReal L)
{
  a = ((a % n) + n) % n;
  b = ((b % n) + n) % n;
  return AbsQ(a > n / 2 ? a - n : a, b > n / 2 ? b - n : b, L);
}

static PetscErrorCode Create(MPI_Comm comm, const char *dist, PetscInt n, PetscReal L, SnapSpectral *sp)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-spectral_distributed", dist));
  PetscCall(SnapSpectralCreateDim(comm, 2, n, L, sp));
  PetscCall(PetscOptionsClearValue(NULL, "-spectral_distributed"));
  PetscFunctionReturn(0);
}

/* mult = |q| E/2, mean mode m0; m2 = -0.7 mult + 0.3 (local modes) */
static PetscErrorCode Multipliers(SnapSpectral sp, PetscReal E, PetscReal m0, PetscReal **mult, PetscReal **m2)
{
  const PetscInt nm = SnapSpectralNumModes(sp);

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(PetscMax(nm, 1), mult, PetscMax(nm, 1), m2));
  for (PetscInt k = 0; k < nm; k++) (*mult)[k] = 0.5 * E * SnapSpectralAbsQ(sp)[k];
  if (SnapSpectralMeanMode(sp) >= 0) (*mult)[SnapSpectralMeanMode(sp)] = m0;
  for (PetscInt k = 0; k < nm; k++) (*m2)[k] = -0.7 * (*mult)[k] + 0.3;
  PetscFunctionReturn(0);
}

static PetscErrorCode TestGrid(PetscInt n)
{
  const PetscInt  nh = n / 2 + 1, h = n / 2;
  const PetscReal L = 0.75, E = 2.5, m0 = 0.7;
  SnapSpectral    sd, sr, s1; /* distributed, replicated (both on PETSC_COMM_WORLD), distributed on one rank */
  PetscReal      *md, *m2d, *mr, *m2r, *m1, *m21, d, nx, ny, pairs = 0;
  Vec             x, y, yr, x2, x1, y1, x21;
  const PetscInt  modes[][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {3, -2}, {-5, 7}, {h, 0}, {0, h}, {h, h}, {h, 1}, {1, h}, {2, -h}, {h - 1, h - 1}};
  const PetscInt  nmodes     = (PetscInt)(sizeof(modes) / sizeof(modes[0]));

  PetscFunctionBegin;
  PetscCall(Create(PETSC_COMM_WORLD, "yes", n, L, &sd));
  PetscCall(Create(PETSC_COMM_WORLD, "no", n, L, &sr));
  PetscCall(Create(PETSC_COMM_SELF, "yes", n, L, &s1));
  SNAP_CHECK(SnapSpectralDistributed(sd) && !SnapSpectralDistributed(sr) && SnapSpectralDistributed(s1), "n = %d: -spectral_distributed yes/no taken",
             (int)n);
  { /* mode bookkeeping */
    PetscInt  cnt = SnapSpectralNumModes(sd), nmean = SnapSpectralMeanMode(sd) >= 0 ? 1 : 0;
    PetscReal q2 = 0, want = 0, q2r = 0;
    for (PetscInt k = 0; k < SnapSpectralNumModes(sd); k++) q2 += PetscSqr(SnapSpectralAbsQ(sd)[k]);
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &cnt, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &nmean, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &q2, 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
    for (PetscInt j = 0; j < n; j++)
      for (PetscInt i = 0; i < nh; i++) want += PetscSqr(AbsQ(i, j <= h ? j : j - n, L));
    for (PetscInt k = 0; k < SnapSpectralNumModes(sr); k++) q2r += PetscSqr(SnapSpectralAbsQ(sr)[k]);
    SNAP_CHECK(cnt == n * nh && SnapSpectralNumModes(sr) == n * nh && SnapSpectralNumModes(s1) == n * nh,
               "n = %d: local mode counts sum to %d, replicated %d, one rank %d; expected n (n/2+1) = %d", (int)n, (int)cnt,
               (int)SnapSpectralNumModes(sr), (int)SnapSpectralNumModes(s1), (int)(n * nh));
    SNAP_CHECK(nmean == 1 && SnapSpectralMeanMode(sr) == 0, "n = %d: mean mode on %d ranks (distributed), at %d (replicated)", (int)n, (int)nmean,
               (int)SnapSpectralMeanMode(sr));
    if (SnapSpectralMeanMode(sd) >= 0) SNAP_CHECK(SnapSpectralAbsQ(sd)[SnapSpectralMeanMode(sd)] == 0.0, "|q| = 0 at the mean mode");
    SNAP_CHECK_CLOSE(q2, want, 1e-13, 0, "n = %d: sum of |q|^2 over the distributed half spectrum", (int)n);
    SNAP_CHECK_CLOSE(q2r, want, 1e-13, 0, "n = %d: sum of |q|^2 over the replicated half spectrum", (int)n);
    SNAP_CHECK_CLOSE(SnapSpectralQ1(sd), 2 * PETSC_PI / L, 1e-15, 0, "q_1 = 2 pi/L");
  }
  PetscCall(Multipliers(sd, E, m0, &md, &m2d));
  PetscCall(Multipliers(sr, E, m0, &mr, &m2r));
  PetscCall(Multipliers(s1, E, m0, &m1, &m21));
  {
    PetscReal a0;
    PetscCall(SnapSpectralMeanValue(sd, md, &a0));
    SNAP_CHECK(a0 == m0, "n = %d: multiplier at the mean mode on every rank: %g", (int)n, (double)a0);
  }
  PetscCall(SnapSpectralCreateVec(sd, &x));
  PetscCall(VecDuplicate(x, &y));
  PetscCall(VecDuplicate(x, &yr));
  PetscCall(VecDuplicate(x, &x2));
  PetscCall(SnapSpectralCreateVec(s1, &x1));
  PetscCall(VecDuplicate(x1, &y1));
  PetscCall(VecDuplicate(x1, &x21));
  { /* the layout: whole rows, the same in both paths (so the replicated operator applies to the same Vecs) */
    PetscInt lo, hi, lor, hir;
    Vec      vr;
    PetscCall(SnapSpectralCreateVec(sr, &vr));
    PetscCall(VecGetOwnershipRange(x, &lo, &hi));
    PetscCall(VecGetOwnershipRange(vr, &lor, &hir));
    SNAP_CHECK(lo % n == 0 && hi % n == 0 && lo == lor && hi == hir, "n = %d: rank owns rows %d .. %d (whole rows; replicated %d .. %d)", (int)n,
               (int)(lo / n), (int)(hi / n), (int)(lor / n), (int)(hir / n));
    PetscCall(VecDestroy(&vr));
  }
  for (PetscInt im = 0; im < nmodes; im++) {
    const PetscInt  a = modes[im][0], b = modes[im][1];
    const PetscReal mq = (a == 0 && b == 0) ? m0 : 0.5 * E * AbsQGrid(a, b, n, L);
    for (int s = 0; s < 2; s++) {
      /* sin vanishes on the grid when (a, b) = -(a, b) mod n */
      if (s && ((2 * a) % n == 0 && (2 * b) % n == 0)) continue;
      PetscCall(FillMode(x, n, a, b, s ? PETSC_TRUE : PETSC_FALSE, 1.3));
      PetscCall(FillMode(x1, n, a, b, s ? PETSC_TRUE : PETSC_FALSE, 1.3));
      PetscCall(VecSet(y, -99.0));
      PetscCall(SnapSpectralApply(sd, md, x, y));
      PetscCall(SnapSpectralApply(sr, mr, x, yr));
      PetscCall(SnapSpectralApply(s1, m1, x1, y1));
      pairs++;
      PetscCall(VecNorm(x, NORM_INFINITY, &nx));
      PetscCall(SnapTestMaxDiffScaled(y, mq, x, &d));
      SNAP_CHECK(d <= 1e-12 * mq * nx, "n = %d, %s mode (%d, %d): distributed max |y - m(q) x| = %.3g > 1e-12 m max|x|", (int)n, s ? "sin" : "cos",
                 (int)a, (int)b, (double)d);
      PetscCall(VecNorm(yr, NORM_INFINITY, &ny));
      PetscCall(SnapTestMaxDiffScaled(y, 1.0, yr, &d));
      SNAP_CHECK(d <= 1e-13 * ny, "n = %d, %s mode (%d, %d): distributed against serial r2c_2d: max diff %.3g > 1e-13 max|y|", (int)n,
                 s ? "sin" : "cos", (int)a, (int)b, (double)d);
      PetscCall(SnapTestDiffToSelf(y, y1, &d));
      SNAP_CHECK(d == 0.0, "n = %d, %s mode (%d, %d): distributed on this many ranks against one rank: max diff %.3g (must be bit-identical)", (int)n,
                 s ? "sin" : "cos", (int)a, (int)b, (double)d);
      SNAP_CHECK(SnapSpectralPairs(sd) == pairs, "pair counter %g after %g", (double)SnapSpectralPairs(sd), (double)pairs);
    }
  }
  { /* fused Apply2 on two modes, in place on x1: closed form and bit-identical to one rank */
    PetscReal nw;
    Vec       want;
    PetscCall(VecDuplicate(x, &want));
    PetscCall(FillMode(x, n, 3, -2, PETSC_FALSE, 1.1));
    PetscCall(FillMode(x2, n, h, 1, PETSC_TRUE, -0.4));
    PetscCall(FillMode(x1, n, 3, -2, PETSC_FALSE, 1.1));
    PetscCall(FillMode(x21, n, h, 1, PETSC_TRUE, -0.4));
    PetscCall(VecCopy(x, want));
    PetscCall(VecScale(want, 0.5 * E * AbsQGrid(3, -2, n, L)));
    PetscCall(VecAXPY(want, -0.7 * 0.5 * E * AbsQGrid(h, 1, n, L) + 0.3, x2));
    PetscCall(SnapSpectralApply2(sd, md, x, m2d, x2, x));
    PetscCall(SnapSpectralApply2(s1, m1, x1, m21, x21, x1));
    pairs += 1.5;
    PetscCall(VecNorm(want, NORM_INFINITY, &nw));
    PetscCall(SnapTestMaxDiffScaled(x, 1.0, want, &d));
    SNAP_CHECK(d <= 1e-12 * nw, "n = %d: distributed Apply2: max |y - m1 x1 - m2 x2| = %.3g", (int)n, (double)d);
    PetscCall(SnapTestDiffToSelf(x, x1, &d));
    SNAP_CHECK(d == 0.0, "n = %d: distributed Apply2 against one rank: max diff %.3g (must be bit-identical)", (int)n, (double)d);
    SNAP_CHECK(SnapSpectralPairs(sd) == pairs, "pair counter after Apply2");
    PetscCall(VecDestroy(&want));
  }
  { /* quadratic form by Parseval: against VecDot, the serial one, and one rank (bit for bit) */
    PetscScalar dot;
    PetscReal   qd, qr, q1;
    PetscCall(FillMixed(x, n));
    PetscCall(FillMixed(x1, n));
    PetscCall(SnapSpectralApply(sd, md, x, y));
    PetscCall(VecDot(x, y, &dot));
    PetscCall(SnapSpectralQuadForm(sd, md, x, &qd));
    PetscCall(SnapSpectralQuadForm(sr, mr, x, &qr));
    PetscCall(SnapSpectralQuadForm(s1, m1, x1, &q1));
    pairs += 1.5;
    SNAP_CHECK_CLOSE(qd, PetscRealPart(dot), 1e-12, 0, "n = %d: distributed QuadForm against VecDot(x, Apply(x))", (int)n);
    SNAP_CHECK_CLOSE(qd, qr, 1e-13, 0, "n = %d: distributed QuadForm against the serial one", (int)n);
    SNAP_CHECK(qd == q1, "n = %d: distributed QuadForm %.17g against one rank %.17g (must be bit-identical)", (int)n, (double)qd, (double)q1);
    SNAP_CHECK(SnapSpectralPairs(sd) == pairs, "pair counter after QuadForm");
  }
  { /* gathers: a row, an index list, the support of a field */
    PetscReal *row, vals[5], *val;
    PetscInt   idx[5] = {0, 1, n + 1, (n * n) / 2 + 3, n * n - 1}, nz, *sidx, lo, hi, want = 0;
    PetscBool  ok = PETSC_TRUE;
    PetscCall(PetscMalloc1(n, &row));
    PetscCall(FillMode(x, n, 1, 2, PETSC_FALSE, 1.0));
    PetscCall(SnapSpectralGatherRow(sd, x, n / 2, row));
    for (PetscInt i = 0; i < n; i++) ok = ok && row[i] == ModeValue(n, 1, 2, PETSC_FALSE, 1.0, (n / 2) * n + i);
    SNAP_CHECK(ok, "n = %d: SnapSpectralGatherRow(n/2) returns the row's values", (int)n);
    PetscCall(SnapSpectralGatherIndices(sd, x, 5, idx, vals));
    ok = PETSC_TRUE;
    for (PetscInt t = 0; t < 5; t++) ok = ok && vals[t] == ModeValue(n, 1, 2, PETSC_FALSE, 1.0, idx[t]);
    SNAP_CHECK(ok, "n = %d: SnapSpectralGatherIndices returns the values at the indices", (int)n);
    /* support: x = 0 except on the points k % 7 == 3 */
    PetscCall(VecGetOwnershipRange(x, &lo, &hi));
    {
      PetscScalar *a;
      PetscCall(VecGetArray(x, &a));
      for (PetscInt k = lo; k < hi; k++) a[k - lo] = k % 7 == 3 ? 1.0 + (PetscReal)k : 0.0;
      PetscCall(VecRestoreArray(x, &a));
    }
    PetscCall(SnapSpectralGatherSupport(sd, x, &nz, &sidx, &val));
    for (PetscInt k = 0; k < n * n; k++)
      if (k % 7 == 3) want++;
    ok = nz == want;
    for (PetscInt t = 0; t < nz && ok; t++) ok = sidx[t] % 7 == 3 && val[t] == 1.0 + (PetscReal)sidx[t] && (t == 0 || sidx[t] > sidx[t - 1]);
    SNAP_CHECK(ok, "n = %d: SnapSpectralGatherSupport: %d points (expected %d), ascending, with their values", (int)n, (int)nz, (int)want);
    PetscCall(PetscFree2(sidx, val));
    PetscCall(PetscFree(row));
  }
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&yr));
  PetscCall(VecDestroy(&x2));
  PetscCall(VecDestroy(&x1));
  PetscCall(VecDestroy(&y1));
  PetscCall(VecDestroy(&x21));
  PetscCall(PetscFree2(md, m2d));
  PetscCall(PetscFree2(mr, m2r));
  PetscCall(PetscFree2(m1, m21));
  PetscCall(SnapSpectralDestroy(&sd));
  PetscCall(SnapSpectralDestroy(&sr));
  PetscCall(SnapSpectralDestroy(&s1));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int            rc;
  const PetscInt ns[] = {4, 6, 16, 30, 64};
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsSetValue(NULL, "-fftw_measure", "false")); /* ESTIMATE: no wisdom file touched */
  for (size_t i = 0; i < sizeof(ns) / sizeof(ns[0]); i++) PetscCall(TestGrid(ns[i]));
  { /* a distributed field is never gathered whole; a line contact is never distributed */
    SnapSpectral   sp;
    PetscErrorCode ierr;
    Vec            x;
    PetscReal     *full;
    PetscCall(Create(PETSC_COMM_WORLD, "yes", 8, 1.0, &sp));
    PetscCall(SnapSpectralCreateVec(sp, &x));
    PetscCall(PetscMalloc1(64, &full));
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapSpectralGather(sp, x, full);
    PetscCall(PetscPopErrorHandler());
    SNAP_CHECK(ierr == PETSC_ERR_SUP, "SnapSpectralGather of a distributed field refused (error %d)", (int)ierr);
    PetscCall(PetscFree(full));
    PetscCall(VecDestroy(&x));
    PetscCall(SnapSpectralDestroy(&sp));
    PetscCall(PetscOptionsSetValue(NULL, "-spectral_distributed", "yes"));
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapSpectralCreateDim(PETSC_COMM_WORLD, 1, 64, 1.0, &sp);
    PetscCall(PetscPopErrorHandler());
    PetscCall(PetscOptionsClearValue(NULL, "-spectral_distributed"));
    SNAP_CHECK(ierr == PETSC_ERR_USER, "-spectral_distributed yes with a 1-D operator refused (error %d)", (int)ierr);
  }
  PetscCall(PetscOptionsClearValue(NULL, "-fftw_measure"));
  rc = SnapTestFinish("test_spectral_dist");
  PetscCall(PetscFinalize());
  return rc;
}
