/* Unit test of the mode space of the spectral operator (SnapSpectralToModes,
 * FromModes, ModeScale, ModeZeroMean; include/snapoff/spectral.h), which the
 * static solver's trust-region minimiser works in (-static_tao_modes).
 *
 * Expected values: (1) analytic: a single mode A cos(2 pi (a ix + b iy)/n)
 * has sum_i x_i^2 = N A^2/2 for an interior mode and N A^2 on a
 * self-conjugate one (the mean, the Nyquist column and corner), and the
 * mode Vec's Euclidean norm must be exactly that (orthonormal scaling);
 * tolerance 1e-13 relative (rounding of one transform). (2) a second method:
 * the Euclidean dot product of two mode Vecs against VecDot of the fields
 * (Parseval), FromModes(mult .* ToModes(x)) against SnapSpectralApply(mult,
 * x), FromModes(ToModes(x)) against x, and FromModes(ZeroMean(ToModes(x)))
 * against x - <x>, all to 1e-13 (two exact algorithms, rounding only), and
 * FromModesNoMean(ToModes(x)) bit for bit equal to the latter.
 * (3) rank independence: on P ranks the mode-space dot product and the
 * field FromModes returns are bit for bit those of the same operator made on
 * one rank (the reproducibility rule of docs/robustness.md section 10).
 * Operators: 1-D (N = 16, 30: N/2 odd), 2-D replicated and distributed
 * (n = 4, 6, 16, 30), on 1, 2 or 3 ranks (ranks without rows or columns at
 * n = 4, 6). Also the sizes (2 reals per mode of the half spectrum) and the
 * pair counter (ToModes + FromModes = one pair). */
#include <snapoff/spectral.h>
#include "snaptest.h"
#include "snaptest_vec.h"

static PetscErrorCode Create(MPI_Comm comm, PetscInt dim, const char *dist, PetscInt n, PetscReal L, SnapSpectral *sp)
{
  PetscFunctionBegin;
  if (dim == 2) PetscCall(PetscOptionsSetValue(NULL, "-spectral_distributed", dist));
  PetscCall(SnapSpectralCreateDim(comm, dim, n, L, sp));
  if (dim == 2) PetscCall(PetscOptionsClearValue(NULL, "-spectral_distributed"));
  PetscFunctionReturn(0);
}

/* point p of the grid (1-D: ix = p, iy = 0) */
static PetscErrorCode Fill(Vec v, PetscInt dim, PetscInt n, PetscInt kind, PetscInt a, PetscInt b, PetscReal amp)
{
  PetscScalar *x;
  PetscInt     lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  PetscCall(VecGetArray(v, &x));
  for (PetscInt p = lo; p < hi; p++) {
    const PetscInt ix = dim == 1 ? p : p % n, iy = dim == 1 ? 0 : p / n, ph = (((a * ix + b * iy) % n) + n) % n;
    if (kind == 0) x[p - lo] = amp * PetscCosReal(2.0 * PETSC_PI * (PetscReal)ph / (PetscReal)n);
    else /* mixed: every kind of mode and a pseudo-random part */
      x[p - lo] = 0.3 + PetscCosReal(PETSC_PI * ix) + 0.5 * PetscSinReal(2 * PETSC_PI * (3 * ix + 5 * iy) / n) + 0.25 * PetscCosReal(PETSC_PI * iy) +
                  0.01 * (PetscReal)(((p + 13 * kind) * 7919) % 101);
  }
  PetscCall(VecRestoreArray(v, &x));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestOperator(PetscInt dim, const char *dist, PetscInt n)
{
  const PetscReal L = 0.75, E = 2.5, m0 = 0.7;
  const PetscInt  N = dim == 1 ? n : n * n, nall = dim == 1 ? n / 2 + 1 : n * (n / 2 + 1);
  SnapSpectral    sp, s1;
  Vec             x, y, z, w, xh, yh, x1, y1, xh1, yh1, z1;
  PetscReal      *mult, d, nx, pairs;
  PetscScalar     dot, doth, doth1;
  PetscInt        M, nm, ms, mc, msum;
  char            what[64];

  PetscFunctionBegin;
  PetscCall(PetscSNPrintf(what, sizeof(what), "%dD %s n = %d", (int)dim, dim == 1 ? "replicated" : dist, (int)n));
  PetscCall(Create(PETSC_COMM_WORLD, dim, dist, n, L, &sp));
  PetscCall(Create(PETSC_COMM_SELF, dim, dist, n, L, &s1));
  PetscCall(SnapSpectralCreateVec(sp, &x));
  PetscCall(VecDuplicate(x, &y));
  PetscCall(VecDuplicate(x, &z));
  PetscCall(VecDuplicate(x, &w));
  PetscCall(SnapSpectralCreateModeVec(sp, &xh));
  PetscCall(VecDuplicate(xh, &yh));
  PetscCall(VecGetSize(xh, &M));
  SNAP_CHECK(M == 2 * nall, "%s: mode Vec of %d reals (expected 2 x %d modes)", what, (int)M, (int)nall);
  PetscCall(SnapSpectralModeRange(sp, &ms, &mc));
  msum = mc;
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &msum, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
  SNAP_CHECK(msum == nall && ms >= 0 && ms + mc <= SnapSpectralNumModes(sp), "%s: mode slices cover the half spectrum once", what);

  /* multiplier |q| E/2, m0 at the mean mode */
  nm = SnapSpectralNumModes(sp);
  PetscCall(PetscMalloc1(PetscMax(nm, 1), &mult));
  for (PetscInt k = 0; k < nm; k++) mult[k] = 0.5 * E * SnapSpectralAbsQ(sp)[k];
  if (SnapSpectralMeanMode(sp) >= 0) mult[SnapSpectralMeanMode(sp)] = m0;

  /* (1) single modes: the norm of the coefficients, analytic */
  {
    /* (a, b, self-conjugate): interior modes, the mean, the Nyquist mode
     * (1-D) or column and corner (2-D), an interior column at b = n/2 */
    const PetscInt m1[][3] = {{1, 0, 0}, {2, 0, 0}, {0, 0, 1}, {n / 2, 0, 1}};
    const PetscInt m2[][3] = {{1, 0, 0}, {2, 1, 0}, {3, 2, 0}, {0, 0, 1}, {n / 2, 0, 1}, {n / 2, n / 2, 1}, {1, n / 2, 0}};
    const PetscInt nt      = dim == 1 ? 4 : 7;
    for (PetscInt t = 0; t < nt; t++) {
      const PetscInt *ab = dim == 1 ? m1[t] : m2[t];
      const PetscReal A = 1.7, want = (ab[2] ? 1.0 : 0.5) * (PetscReal)N * A * A;
      PetscCall(Fill(x, dim, n, 0, ab[0], ab[1], A));
      PetscCall(SnapSpectralToModes(sp, x, xh));
      PetscCall(VecDot(xh, xh, &doth));
      SNAP_CHECK_CLOSE(PetscRealPart(doth), want, 1e-13, 0, "%s: |F x|^2 of the mode (%d, %d)", what, (int)ab[0], (int)ab[1]);
    }
  }
  /* (2) against the field: Parseval, the round trip, a diagonal operator, the projection */
  PetscCall(Fill(x, dim, n, 1, 0, 0, 1.0));
  PetscCall(Fill(y, dim, n, 2, 0, 0, 1.0));
  PetscCall(VecNorm(x, NORM_INFINITY, &nx));
  pairs = SnapSpectralPairs(sp);
  PetscCall(SnapSpectralToModes(sp, x, xh));
  PetscCall(SnapSpectralFromModes(sp, xh, z));
  SNAP_CHECK(SnapSpectralPairs(sp) == pairs + 1, "%s: ToModes + FromModes count one pair (%g)", what, (double)(SnapSpectralPairs(sp) - pairs));
  PetscCall(SnapTestMaxDiffScaled(z, 1.0, x, &d));
  SNAP_CHECK(d <= 1e-13 * nx, "%s: FromModes(ToModes(x)) - x: max %.3g > 1e-13 max|x|", what, (double)d);
  PetscCall(SnapSpectralToModes(sp, y, yh));
  PetscCall(VecDot(x, y, &dot));
  PetscCall(VecDot(xh, yh, &doth));
  SNAP_CHECK_CLOSE(PetscRealPart(doth), PetscRealPart(dot), 1e-13, 0, "%s: dot of the coefficients against the fields' (Parseval)", what);
  PetscCall(SnapSpectralModeScale(sp, mult, PETSC_FALSE, xh, yh));
  PetscCall(SnapSpectralFromModes(sp, yh, z));
  PetscCall(SnapSpectralApply(sp, mult, x, w));
  PetscCall(VecNorm(w, NORM_INFINITY, &nx));
  PetscCall(SnapTestMaxDiffScaled(z, 1.0, w, &d));
  SNAP_CHECK(d <= 1e-13 * nx, "%s: FromModes(m .* ToModes(x)) against Apply(m, x): max %.3g > 1e-13 max|y|", what, (double)d);
  PetscCall(SnapSpectralModeScale(sp, mult, PETSC_TRUE, xh, yh)); /* y += m x: 2 m x */
  PetscCall(SnapSpectralFromModes(sp, yh, z));
  PetscCall(VecScale(w, 2.0));
  PetscCall(SnapTestMaxDiffScaled(z, 1.0, w, &d));
  SNAP_CHECK(d <= 2e-13 * nx, "%s: ModeScale with add: max %.3g", what, (double)d);
  PetscCall(VecCopy(xh, yh));
  PetscCall(SnapSpectralModeScale(sp, mult, PETSC_FALSE, yh, yh)); /* in place */
  PetscCall(SnapSpectralFromModes(sp, yh, z));
  PetscCall(VecScale(w, 0.5));
  PetscCall(SnapTestMaxDiffScaled(z, 1.0, w, &d));
  SNAP_CHECK(d <= 1e-13 * nx, "%s: ModeScale in place: max %.3g", what, (double)d);
  {
    PetscScalar sum;
    PetscCall(VecCopy(xh, yh));
    PetscCall(SnapSpectralModeZeroMean(sp, yh));
    PetscCall(SnapSpectralFromModes(sp, yh, z));
    PetscCall(VecSum(x, &sum));
    PetscCall(VecCopy(x, w));
    PetscCall(VecShift(w, -PetscRealPart(sum) / (PetscReal)N));
    PetscCall(VecNorm(x, NORM_INFINITY, &nx));
    PetscCall(SnapTestMaxDiffScaled(z, 1.0, w, &d));
    SNAP_CHECK(d <= 1e-13 * nx, "%s: FromModes(ZeroMean(ToModes(x))) against x - <x>: max %.3g", what, (double)d);
    PetscCall(SnapSpectralFromModesNoMean(sp, xh, w)); /* the same without the copy: bit for bit */
    PetscCall(SnapTestMaxDiffScaled(z, 1.0, w, &d));
    SNAP_CHECK(d == 0.0, "%s: FromModesNoMean(x) against FromModes(ZeroMean(x)): max diff %.3g (must be bit-identical)", what, (double)d);
  }
  /* (3) the same on one rank: bit for bit */
  PetscCall(SnapSpectralCreateVec(s1, &x1));
  PetscCall(VecDuplicate(x1, &y1));
  PetscCall(VecDuplicate(x1, &z1));
  PetscCall(SnapSpectralCreateModeVec(s1, &xh1));
  PetscCall(VecDuplicate(xh1, &yh1));
  PetscCall(Fill(x1, dim, n, 1, 0, 0, 1.0));
  PetscCall(Fill(y1, dim, n, 2, 0, 0, 1.0));
  PetscCall(SnapSpectralToModes(s1, x1, xh1));
  PetscCall(SnapSpectralToModes(s1, y1, yh1));
  PetscCall(VecDot(xh1, yh1, &doth1));
  PetscCall(SnapSpectralToModes(sp, y, yh));
  PetscCall(VecDot(xh, yh, &doth));
  SNAP_CHECK(PetscRealPart(doth) == PetscRealPart(doth1), "%s: mode-space dot %.17g against one rank %.17g (must be bit-identical)", what,
             (double)PetscRealPart(doth), (double)PetscRealPart(doth1));
  PetscCall(SnapSpectralFromModes(sp, xh, z));
  PetscCall(SnapSpectralFromModes(s1, xh1, z1));
  PetscCall(SnapTestDiffToSelf(z, z1, &d));
  SNAP_CHECK(d == 0.0, "%s: FromModes against one rank: max diff %.3g (must be bit-identical)", what, (double)d);

  PetscCall(PetscFree(mult));
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&z));
  PetscCall(VecDestroy(&w));
  PetscCall(VecDestroy(&xh));
  PetscCall(VecDestroy(&yh));
  PetscCall(VecDestroy(&x1));
  PetscCall(VecDestroy(&y1));
  PetscCall(VecDestroy(&z1));
  PetscCall(VecDestroy(&xh1));
  PetscCall(VecDestroy(&yh1));
  PetscCall(SnapSpectralDestroy(&sp));
  PetscCall(SnapSpectralDestroy(&s1));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int            rc;
  const PetscInt n1[] = {16, 30}, n2[] = {4, 6, 16, 30};
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsSetValue(NULL, "-fftw_measure", "false")); /* ESTIMATE: no wisdom file touched */
  for (size_t i = 0; i < sizeof(n1) / sizeof(n1[0]); i++) PetscCall(TestOperator(1, "no", n1[i]));
  for (size_t i = 0; i < sizeof(n2) / sizeof(n2[0]); i++) {
    PetscCall(TestOperator(2, "no", n2[i]));
    PetscCall(TestOperator(2, "yes", n2[i]));
  }
  PetscCall(PetscOptionsClearValue(NULL, "-fftw_measure"));
  rc = SnapTestFinish("test_spectral_modes");
  PetscCall(PetscFinalize());
  return rc;
}
