/* Unit test of the 2-D spectral operator (src/spectral.c, dim = 2) and of the
 * sphere model (src/model.c, src/geometry/sphere.c), on one or more ranks.
 *
 * Expected values (analytic): on the n x n periodic grid of side L the modes
 * cos(2 pi (a ix + b iy)/n) and sin(...) are eigenvectors of every real,
 * even Fourier multiplier, so y = F^-1[m(|q|) F x] = m(|q|) x exactly with
 * |q| = (2 pi/L) sqrt(a^2 + b^2) computed here, not taken from the code.
 * For the elastic multiplier m = |q| E/2 this is sigma = |q| E u/2 for a single
 * 2-D mode cos(q.r), the spec's stiffness with |q| the norm of the wave
 * vector. Mode (a, b) with negative b, the Nyquist lines a = n/2 or b = n/2
 * and oblique modes are included (they exercise the wrap-around j - n of q_y
 * and the half-spectrum's redundant columns). Tolerance 1e-12 relative, ~100x
 * the rounding of a 2-D FFT pair. Also: NumModes = n (n/2+1), the |q| array
 * against its definition on every entry, the cell measure (L/n)^2, the fused
 * Apply2, the pair counter; the sphere model: N = n^2 points, x = r =
 * |(x, y)|, h = r^2/(2 R0) at every point, k0 = pi E0/L, the total force
 * F = dx^2 sum V'(g) of a uniform gap g0 (u = h + z - g0) equal to
 * L^2 V'(g0) with V'(g0) = pi dgamma sin(pi g0/gc)/(2 gc) (spec section 4),
 * and SnapModelElasticStress on 2-D modes. */
#include <snapoff/spectral.h>
#include <snapoff/model.h>
#include "snaptest.h"
#include "snaptest_vec.h"

/* Fills the local part of v with amp f(2 pi (a ix + b iy)/n), point k = iy n + ix. */
static PetscErrorCode FillMode2(Vec v, PetscInt n, PetscInt a, PetscInt b, PetscBool sine, PetscReal amp)
{
  PetscScalar *va;
  PetscInt     lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  PetscCall(VecGetArray(v, &va));
  for (PetscInt k = lo; k < hi; k++) {
    const PetscInt  ix = k % n, iy = k / n;
    const PetscInt  ph = (((a * ix + b * iy) % n) + n) % n; /* exact argument reduction */
    const PetscReal t  = 2.0 * PETSC_PI * (PetscReal)ph / (PetscReal)n;
    va[k - lo]         = amp * (sine ? PetscSinReal(t) : PetscCosReal(t));
  }
  PetscCall(VecRestoreArray(v, &va));
  PetscFunctionReturn(0);
}

/* |q| of mode (a, b) [1/length] */
static PetscReal AbsQ(PetscInt a, PetscInt b, PetscReal L) { return 2.0 * PETSC_PI * PetscSqrtReal((PetscReal)(a * a + b * b)) / L; }

/* dist: "yes" (FFTW-MPI slabs, local modes) or "no" (replicated r2c_2d, every mode on every rank) */
static PetscErrorCode TestSpectral2D(const char *dist)
{
  const PetscInt  n = 32, nh = n / 2 + 1, N = n * n;
  const PetscReal L = 0.75, E = 2.5, m0 = 0.7;
  SnapSpectral    sp;
  PetscReal      *mult, *m2, d, nx, pairs = 0;
  PetscInt        nm;
  Vec             x, y, x2, want;
  const PetscInt  modes[][2] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}, {3, -2}, {-5, 7}, {16, 0}, {0, 16}, {16, 16}, {16, 5}, {7, 16}, {11, -13}, {15, 15}};
  const PetscInt  nmodes     = (PetscInt)(sizeof(modes) / sizeof(modes[0]));

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-spectral_distributed", dist));
  PetscCall(SnapSpectralCreateDim(PETSC_COMM_WORLD, 2, n, L, &sp));
  PetscCall(PetscOptionsClearValue(NULL, "-spectral_distributed"));
  nm = SnapSpectralNumModes(sp);
  SNAP_CHECK(SnapSpectralDim(sp) == 2 && SnapSpectralNSide(sp) == n && SnapSpectralN(sp) == N, "dim %d, NSide %d, N %d", (int)SnapSpectralDim(sp),
             (int)SnapSpectralNSide(sp), (int)SnapSpectralN(sp));
  {
    PetscInt all = nm;
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &all, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    if (SnapSpectralDistributed(sp))
      SNAP_CHECK(all == n * nh, "%s: NumModes summed over ranks = %d, expected n (n/2+1) = %d", dist, (int)all, (int)(n * nh));
    else SNAP_CHECK(nm == n * nh, "%s: NumModes = %d, expected n (n/2+1) = %d", dist, (int)nm, (int)(n * nh));
  }
  SNAP_CHECK_CLOSE(SnapSpectralCellMeasure(sp), (L / n) * (L / n), 1e-15, 0, "cell measure (L/n)^2");
  if (!SnapSpectralDistributed(sp)) /* the r2c_2d layout, every mode on every rank (the distributed layout: test_spectral_dist) */
    for (PetscInt j = 0; j < n; j++)
      for (PetscInt i = 0; i < nh; i++) {
        const PetscInt jj = j <= n / 2 ? j : j - n;
        SNAP_CHECK_CLOSE(SnapSpectralAbsQ(sp)[j * nh + i], AbsQ(i, jj, L), 1e-14, 0, "|q| of mode (i %d, j %d)", (int)i, (int)j);
      }
  PetscCall(PetscMalloc2(PetscMax(nm, 1), &mult, PetscMax(nm, 1), &m2));
  for (PetscInt k = 0; k < nm; k++) mult[k] = 0.5 * E * SnapSpectralAbsQ(sp)[k];
  if (SnapSpectralMeanMode(sp) >= 0) mult[SnapSpectralMeanMode(sp)] = m0;
  for (PetscInt k = 0; k < nm; k++) m2[k] = -0.7 * mult[k] + 0.3;
  PetscCall(SnapSpectralCreateVec(sp, &x));
  PetscCall(VecDuplicate(x, &y));
  PetscCall(VecDuplicate(x, &x2));
  PetscCall(VecDuplicate(x, &want));
  for (PetscInt im = 0; im < nmodes; im++) {
    const PetscInt  a = modes[im][0], b = modes[im][1];
    const PetscReal q = AbsQ(a, b, L), mq = (a == 0 && b == 0) ? m0 : 0.5 * E * q;
    for (int s = 0; s < 2; s++) {
      /* sin vanishes on the grid when (a, b) = -(a, b) mod n */
      if (s && ((2 * a) % n == 0 && (2 * b) % n == 0)) continue;
      PetscCall(FillMode2(x, n, a, b, s ? PETSC_TRUE : PETSC_FALSE, 1.3));
      PetscCall(VecSet(y, -99.0));
      PetscCall(SnapSpectralApply(sp, mult, x, y));
      pairs++;
      PetscCall(VecNorm(x, NORM_INFINITY, &nx));
      PetscCall(SnapTestMaxDiffScaled(y, mq, x, &d));
      SNAP_CHECK(d <= 1e-12 * mq * nx, "%s mode (%d, %d): max |y - |q| E/2 x| = %.3g > 1e-12 m max|x|", s ? "sin" : "cos", (int)a, (int)b, (double)d);
      SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g", (double)SnapSpectralPairs(sp), (double)pairs);
    }
  }
  /* fused Apply2 on two modes, in place on x1 */
  {
    PetscReal nw;
    PetscCall(FillMode2(x, n, 3, -2, PETSC_FALSE, 1.1));
    PetscCall(FillMode2(x2, n, 5, 9, PETSC_TRUE, -0.4));
    PetscCall(VecCopy(x, want));
    PetscCall(VecScale(want, 0.5 * E * AbsQ(3, -2, L)));
    PetscCall(VecAXPY(want, -0.7 * 0.5 * E * AbsQ(5, 9, L) + 0.3, x2));
    PetscCall(SnapSpectralApply2(sp, mult, x, m2, x2, x));
    pairs += 1.5;
    PetscCall(VecNorm(want, NORM_INFINITY, &nw));
    PetscCall(SnapTestMaxDiffScaled(x, 1.0, want, &d));
    SNAP_CHECK(d <= 1e-12 * nw, "Apply2 2-D: max |y - m1 x1 - m2 x2| = %.3g", (double)d);
    SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter after Apply2");
  }
  {
    /* quadratic form <x, F^-1[m F x]> by Parseval over the half spectrum (the
     * rows' modes 0 < i < n/2 stand for their conjugates): against VecDot of x
     * and SnapSpectralApply on a field with components on every kind of mode
     * (edges i = 0, n/2 and j = 0, n/2, interior) */
    PetscScalar  dot;
    PetscReal    q;
    PetscScalar *a;
    PetscInt     lo, hi;
    PetscCall(VecGetOwnershipRange(x, &lo, &hi));
    PetscCall(VecGetArray(x, &a));
    for (PetscInt p = lo; p < hi; p++) {
      const PetscInt ix = p % n, iy = p / n;
      a[p - lo] = 0.3 + PetscCosReal(PETSC_PI * ix) + 0.5 * PetscSinReal(2 * PETSC_PI * (3 * ix + 5 * iy) / n) + 0.25 * PetscCosReal(PETSC_PI * iy) +
                  0.1 * PetscCosReal(2 * PETSC_PI * (7 * ix - 2 * iy) / n) + 0.01 * (PetscReal)((p * 7919) % 101);
    }
    PetscCall(VecRestoreArray(x, &a));
    PetscCall(SnapSpectralApply(sp, mult, x, y));
    PetscCall(VecDot(x, y, &dot));
    PetscCall(SnapSpectralQuadForm(sp, mult, x, &q));
    pairs += 1.5;
    SNAP_CHECK_CLOSE(q, PetscRealPart(dot), 1e-12, 0, "SnapSpectralQuadForm 2-D against VecDot(x, SnapSpectralApply(x))");
    SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter after QuadForm");
  }
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&x2));
  PetscCall(VecDestroy(&want));
  PetscCall(PetscFree2(mult, m2));
  PetscCall(SnapSpectralDestroy(&sp));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestSphereModel(void)
{
  SnapScene       scene;
  SnapModel       m;
  Vec             u, sigma;
  const PetscInt  n = 64;
  const PetscReal L = 0.5, dx = L / n, R0 = 2.0, E0 = 1.5, E = 40.0;
  PetscReal       d, nu, F;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-geometry", "sphere"));
  PetscCall(PetscOptionsSetValue(NULL, "-L", "0.5"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.0078125"));
  PetscCall(PetscOptionsSetValue(NULL, "-R0", "2"));
  PetscCall(PetscOptionsSetValue(NULL, "-E0", "1.5"));
  PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "2e-4"));
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "1.473e-3"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &scene));
  SNAP_CHECK(scene.N == n && scene.dim == 2, "scene N = %d (per side), dim = %d", (int)scene.N, (int)scene.dim);
  PetscCall(SnapModelCreate(&scene, &m));
  SNAP_CHECK(m->N == n * n && m->Nside == n && m->dim == 2, "model N = %d, Nside = %d, dim %d", (int)m->N, (int)m->Nside, (int)m->dim);
  SNAP_CHECK_CLOSE(m->dA, dx * dx, 1e-15, 0, "cell measure dx^2");
  SNAP_CHECK_CLOSE(m->k0, PETSC_PI * E0 / L, 1e-15, 0, "k0 = E0 q_1/2 = pi E0/L");
  SNAP_CHECK(SnapModelCutOffset(m) == (n / 2) * n, "cut offset %d", (int)SnapModelCutOffset(m));
  {
    const PetscScalar *xa, *ha;
    PetscInt           lo, hi;
    PetscCall(VecGetOwnershipRange(m->x, &lo, &hi));
    PetscCall(VecGetArrayRead(m->x, &xa));
    PetscCall(VecGetArrayRead(m->h, &ha));
    for (PetscInt k = lo; k < hi; k++) {
      const PetscReal x = -0.5 * L + (k % n) * dx, y = -0.5 * L + (k / n) * dx, r2 = x * x + y * y;
      SNAP_CHECK_CLOSE(xa[k - lo], PetscSqrtReal(r2), 1e-15, 1e-16, "r at point %d", (int)k);
      SNAP_CHECK_CLOSE(ha[k - lo], 0.5 * r2 / R0, 1e-14, 1e-17, "h = r^2/(2 R0) at point %d", (int)k);
    }
    PetscCall(VecRestoreArrayRead(m->h, &ha));
    PetscCall(VecRestoreArrayRead(m->x, &xa));
  }
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(SnapModelCreateVec(m, &sigma));
  /* total force of a uniform gap g0 = gc/2 - h... use u = h + z - g0 so g = g0
   * everywhere: F = L^2 V'(g0), V'(g0) = pi dgamma sin(pi g0/gc)/(2 gc) */
  {
    const PetscReal gc = 1.473e-3, g0 = 0.3 * gc, z = 0.01, Vp = PETSC_PI * 2e-4 * PetscSinReal(PETSC_PI * 0.3) / (2.0 * gc);
    PetscCall(VecCopy(m->h, u));
    PetscCall(VecShift(u, z - g0));
    PetscCall(SnapModelForce(m, z, u, &F));
    SNAP_CHECK_CLOSE(F, L * L * Vp, 1e-12, 0, "total force of a uniform gap: L^2 V'(g0)");
  }
  for (PetscInt a = 0; a <= n / 2; a += (a < 3 ? 1 : 9)) {
    const PetscInt  b    = (a * 7) % 5 - 2;
    const PetscReal want = (a == 0 && b == 0) ? PETSC_PI * E0 / L : 0.5 * E * AbsQ(a, b, L);
    PetscCall(FillMode2(u, n, a, b, PETSC_FALSE, 0.01));
    PetscCall(SnapModelElasticStress(m, E, u, sigma));
    PetscCall(VecNorm(u, NORM_INFINITY, &nu));
    PetscCall(SnapTestMaxDiffScaled(sigma, want, u, &d));
    SNAP_CHECK(d <= 1e-12 * want * nu, "sphere model: SnapModelElasticStress on cos mode (%d, %d): max |sigma - |q| E/2 u| = %.3g", (int)a, (int)b,
               (double)d);
  }
  PetscCall(VecDestroy(&u));
  PetscCall(VecDestroy(&sigma));
  PetscCall(SnapModelDestroy(&m));
  {
    const char *opts[] = {"-geometry", "-L", "-dx", "-R0", "-E0", "-dgamma", "-gc"};
    for (size_t i = 0; i < sizeof(opts) / sizeof(opts[0]); i++) PetscCall(PetscOptionsClearValue(NULL, opts[i]));
  }
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int rc;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestSpectral2D("no"));
  PetscCall(TestSpectral2D("yes"));
  PetscCall(TestSphereModel());
  rc = SnapTestFinish("test_spectral2d");
  PetscCall(PetscFinalize());
  return rc;
}
