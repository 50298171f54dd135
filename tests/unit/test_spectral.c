/* Unit test of the spectral operator (src/spectral.c) and of the model's
 * elastic stress (src/model.c), on one or more ranks.
 *
 * Expected values: the grid modes cos(2 pi n j/N) and sin(2 pi n j/N) are
 * eigenvectors of every Fourier multiplier: y = F^-1[m F x] = m(n) x exactly
 * (for n = 0 and the Nyquist mode n = N/2 only the cosine exists on the grid;
 * sin(pi j) = 0). So with m(k) = |q_k| E/2, q_k = 2 pi k/L computed here (not
 * taken from the code), the result must be m(n) times the mode. The tolerance,
 * 1e-12 relative to m(n) max|x|, is ~100 times the O(eps log2 N) rounding of an
 * FFT pair. Linearity on a random combination of modes follows from the same
 * eigen-relation. The pair counter must count one per application.
 * SnapModelElasticStress: multiplier |q| E/2 for n != 0 and k0 = E0 q_1/2 =
 * pi E0/L for the mean mode (include/snapoff/model.h). */
#include <snapoff/spectral.h>
#include <snapoff/model.h>
#include "snaptest.h"
#include "snaptest_vec.h"

/* Fills the local part of v with f(2 pi n j/N), j global. */
static PetscErrorCode FillMode(Vec v, PetscInt N, PetscInt n, PetscBool sine, PetscReal amp)
{
  PetscScalar *a;
  PetscInt     lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  PetscCall(VecGetArray(v, &a));
  for (PetscInt j = lo; j < hi; j++) {
    const PetscReal t = 2.0 * PETSC_PI * (PetscReal)((n * j) % N) / (PetscReal)N; /* exact argument reduction */
    a[j - lo]         = amp * (sine ? PetscSinReal(t) : PetscCosReal(t));
  }
  PetscCall(VecRestoreArray(v, &a));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestSpectral(void)
{
  const PetscInt  N = 64;
  const PetscReal L = 3.0, E = 2.5, m0 = 0.7;
  SnapSpectral    sp;
  PetscReal       mult[N / 2 + 1], d, nx;
  Vec             x, y, acc;
  PetscReal       pairs = 0; /* SnapSpectralApply counts 1, SnapSpectralApply2 1.5 */
  const PetscInt  ns[]  = {0, 1, 2, 3, 7, 16, 31, 32};

  PetscFunctionBegin;
  PetscCall(SnapSpectralCreate(PETSC_COMM_WORLD, N, L, &sp));
  SNAP_CHECK(SnapSpectralN(sp) == N, "SnapSpectralN = %d", (int)SnapSpectralN(sp));
  SNAP_CHECK(SnapSpectralL(sp) == L, "SnapSpectralL = %g", (double)SnapSpectralL(sp));
  SNAP_CHECK(SnapSpectralNumModes(sp) == N / 2 + 1, "SnapSpectralNumModes = %d, expected N/2+1 = %d", (int)SnapSpectralNumModes(sp),
             (int)(N / 2 + 1));
  SNAP_CHECK(SnapSpectralPairs(sp) == 0, "pair counter starts at %g", (double)SnapSpectralPairs(sp));
  for (PetscInt k = 0; k <= N / 2; k++) SNAP_CHECK_CLOSE(SnapSpectralAbsQ(sp)[k], 2.0 * PETSC_PI * k / L, 1e-15, 0, "|q_%d| = 2 pi k/L", (int)k);
  mult[0] = m0; /* the mean mode gets mult[0], whatever it is */
  for (PetscInt k = 1; k <= N / 2; k++) mult[k] = 0.5 * E * (2.0 * PETSC_PI * (PetscReal)k / L);

  PetscCall(SnapSpectralCreateVec(sp, &x));
  PetscCall(VecDuplicate(x, &y));
  PetscCall(VecDuplicate(x, &acc));
  {
    PetscInt n;
    PetscCall(VecGetSize(x, &n));
    SNAP_CHECK(n == N, "SnapSpectralCreateVec: global size %d", (int)n);
  }

  /* ---- single modes */
  for (size_t i = 0; i < sizeof(ns) / sizeof(ns[0]); i++) {
    for (int s = 0; s < 2; s++) {
      const PetscInt n = ns[i];
      if (s && (n == 0 || n == N / 2)) continue; /* sin vanishes on the grid */
      PetscCall(FillMode(x, N, n, s ? PETSC_TRUE : PETSC_FALSE, 1.3));
      PetscCall(VecSet(y, -99.0));
      PetscCall(SnapSpectralApply(sp, mult, x, y));
      pairs++;
      PetscCall(VecNorm(x, NORM_INFINITY, &nx));
      PetscCall(SnapTestMaxDiffScaled(y, mult[n], x, &d));
      SNAP_CHECK(d <= 1e-12 * mult[n] * nx, "%s(2 pi %d x/L): max |y - m(n) x| = %.3g > 1e-12 m(n) max|x| = %.3g", s ? "sin" : "cos", (int)n,
                 (double)d, (double)(1e-12 * mult[n] * nx));
      SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g pairs", (double)SnapSpectralPairs(sp), (double)pairs);
    }
  }

  /* ---- linearity on a sum of modes, in place (x and y the same Vec) */
  {
    const PetscInt  nm    = 6;
    const PetscInt  mn[6] = {0, 1, 5, 12, 31, 32};
    const PetscReal ca[6] = {0.4, -1.1, 0.25, 2.0, -0.6, 0.9}, sa[6] = {0, 0.3, -0.8, 0.05, 1.7, 0};
    Vec             mode, want;
    PetscReal       nw;
    PetscCall(VecDuplicate(x, &mode));
    PetscCall(VecDuplicate(x, &want));
    PetscCall(VecSet(acc, 0.0));
    PetscCall(VecSet(want, 0.0));
    for (PetscInt i = 0; i < nm; i++) {
      PetscCall(FillMode(mode, N, mn[i], PETSC_FALSE, ca[i]));
      PetscCall(VecAXPY(acc, 1.0, mode));
      PetscCall(VecAXPY(want, mult[mn[i]], mode));
      if (sa[i] != 0) {
        PetscCall(FillMode(mode, N, mn[i], PETSC_TRUE, sa[i]));
        PetscCall(VecAXPY(acc, 1.0, mode));
        PetscCall(VecAXPY(want, mult[mn[i]], mode));
      }
    }
    PetscCall(SnapSpectralApply(sp, mult, acc, acc)); /* in place */
    pairs++;
    PetscCall(VecNorm(want, NORM_INFINITY, &nw));
    PetscCall(SnapTestMaxDiffScaled(acc, 1.0, want, &d));
    SNAP_CHECK(d <= 1e-12 * nw, "sum of modes: max |y - sum m(n) x_n| = %.3g > 1e-12 max|want| = %.3g", (double)d, (double)(1e-12 * nw));
    SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g pairs", (double)SnapSpectralPairs(sp), (double)pairs);
    PetscCall(VecDestroy(&mode));
    PetscCall(VecDestroy(&want));
  }

  /* ---- fused y = F^-1[m1 F x1 + m2 F x2] on single modes, also in place
   * (y = x1, y = x2): expected m1(n1) x1 + m2(n2) x2 exactly (analytic) */
  {
    PetscReal m2[N / 2 + 1];
    Vec       x2, want;
    PetscReal nw;
    for (PetscInt k = 0; k <= N / 2; k++) m2[k] = -0.7 * mult[k] + 0.3;
    PetscCall(VecDuplicate(x, &x2));
    PetscCall(VecDuplicate(x, &want));
    for (int place = 0; place < 3; place++) {
      const PetscInt n1 = 5, n2 = place == 1 ? 5 : 12;
      PetscCall(FillMode(x, N, n1, PETSC_FALSE, 1.1));
      PetscCall(FillMode(x2, N, n2, PETSC_TRUE, -0.4));
      PetscCall(VecCopy(x, want));
      PetscCall(VecScale(want, mult[n1]));
      PetscCall(VecAXPY(want, m2[n2], x2));
      PetscCall(SnapSpectralApply2(sp, mult, x, m2, x2, place == 0 ? y : (place == 1 ? x : x2)));
      pairs += 1.5;
      PetscCall(VecNorm(want, NORM_INFINITY, &nw));
      PetscCall(SnapTestMaxDiffScaled(place == 0 ? y : (place == 1 ? x : x2), 1.0, want, &d));
      SNAP_CHECK(d <= 1e-12 * nw, "SnapSpectralApply2 (output %s): max |y - m1 x1 - m2 x2| = %.3g > 1e-12 max|want|",
                 place == 0 ? "separate" : (place == 1 ? "= x1" : "= x2"), (double)d);
      SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g pairs (Apply2 counts 1.5)", (double)SnapSpectralPairs(sp), (double)pairs);
    }
    PetscCall(VecDestroy(&x2));
    PetscCall(VecDestroy(&want));
  }

  /* ---- gather: every rank gets the whole field in grid order */
  {
    PetscReal full[N];
    PetscCall(FillMode(x, N, 3, PETSC_TRUE, 1.0));
    PetscCall(SnapSpectralGather(sp, x, full));
    for (PetscInt j = 0; j < N; j++) SNAP_CHECK(full[j] == PetscSinReal(2.0 * PETSC_PI * (PetscReal)((3 * j) % N) / N), "gathered value %d", (int)j);
    SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "gather changed the pair counter");
  }

  /* ---- quadratic form <x, F^-1[m F x]> by Parseval: on a single mode A cos or
   * A sin(2 pi n x/L) it is m(n) sum_i x_i^2 = m(n) A^2 N/2 (0 < n < N/2),
   * m(0) A^2 N (n = 0, cos), m(N/2) A^2 N (n = N/2, cos; sin is 0 on the grid);
   * on a sum of modes it equals VecDot(x, SnapSpectralApply(m, x)); half a pair */
  for (PetscInt k = 0; k < (PetscInt)(sizeof(ns) / sizeof(ns[0])); k++) {
    const PetscInt n = ns[k];
    for (int sn = 0; sn < 2; sn++) {
      const PetscReal A = 1.3;
      PetscReal       q, want;
      if (sn && (n == 0 || n == N / 2)) continue;
      PetscCall(FillMode(x, N, n, sn ? PETSC_TRUE : PETSC_FALSE, A));
      want = mult[n] * A * A * ((n == 0 || n == N / 2) ? (PetscReal)N : 0.5 * (PetscReal)N);
      PetscCall(SnapSpectralQuadForm(sp, mult, x, &q));
      pairs += 0.5;
      SNAP_CHECK_CLOSE(q, want, 1e-12, 1e-12 * mult[n] * N, "SnapSpectralQuadForm on %s(2 pi %d x/L)", sn ? "sin" : "cos", (int)n);
      SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g pairs (QuadForm counts 0.5)", (double)SnapSpectralPairs(sp),
                 (double)pairs);
    }
  }
  {
    PetscScalar dot;
    PetscReal   q;
    PetscCall(VecSet(x, 0.0));
    for (PetscInt k = 0; k < (PetscInt)(sizeof(ns) / sizeof(ns[0])); k++) {
      PetscCall(FillMode(y, N, ns[k], k % 2 ? PETSC_TRUE : PETSC_FALSE, 1.0 + 0.1 * k));
      PetscCall(VecAXPY(x, 1.0, y));
    }
    PetscCall(SnapSpectralApply(sp, mult, x, y));
    PetscCall(VecDot(x, y, &dot));
    PetscCall(SnapSpectralQuadForm(sp, mult, x, &q));
    pairs += 1.5;
    SNAP_CHECK_CLOSE(q, PetscRealPart(dot), 1e-12, 0, "SnapSpectralQuadForm on a sum of modes against VecDot(x, SnapSpectralApply(x))");
    SNAP_CHECK(SnapSpectralPairs(sp) == pairs, "pair counter %g after %g pairs", (double)SnapSpectralPairs(sp), (double)pairs);
  }
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&acc));
  PetscCall(SnapSpectralDestroy(&sp));
  SNAP_CHECK(sp == NULL, "SnapSpectralDestroy leaves the handle non-NULL");
  PetscFunctionReturn(0);
}

static PetscErrorCode TestModelElasticStress(void)
{
  SnapScene       scene;
  SnapModel       m;
  Vec             u, sigma, x;
  PetscReal       d, nu;
  const PetscReal L = 4.0, dx = 0.0625, E0 = 1.5, E = 40.0; /* N = 64 */
  const PetscInt  N = 64;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.0625"));
  PetscCall(PetscOptionsSetValue(NULL, "-E0", "1.5"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &scene));
  SNAP_CHECK(scene.N == N && scene.L == L && scene.dx == dx && scene.E0 == E0, "scene N = %d, L = %g, dx = %g, E0 = %g", (int)scene.N,
             (double)scene.L, (double)scene.dx, (double)scene.E0);
  PetscCall(SnapModelCreate(&scene, &m));
  SNAP_CHECK_CLOSE(m->k0, PETSC_PI * E0 / L, 1e-15, 0, "k0 = E0 q_1/2 = pi E0/L");
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(SnapModelCreateVec(m, &sigma));
  x = m->x;
  { /* grid x_i = -L/2 + i dx */
    const PetscScalar *xa;
    PetscInt           lo, hi;
    PetscCall(VecGetOwnershipRange(x, &lo, &hi));
    PetscCall(VecGetArrayRead(x, &xa));
    for (PetscInt i = lo; i < hi; i++) SNAP_CHECK_CLOSE(xa[i - lo], -0.5 * L + i * dx, 0, 1e-15, "grid point %d", (int)i);
    PetscCall(VecRestoreArrayRead(x, &xa));
  }
  for (PetscInt n = 0; n <= N / 2; n += (n < 4 ? 1 : 7)) {
    const PetscReal want = n ? 0.5 * E * 2.0 * PETSC_PI * n / L : PETSC_PI * E0 / L; /* the mean-mode row uses E0, not E */
    PetscCall(FillMode(u, N, n, PETSC_FALSE, 0.01));
    PetscCall(SnapModelElasticStress(m, E, u, sigma));
    PetscCall(VecNorm(u, NORM_INFINITY, &nu));
    PetscCall(SnapTestMaxDiffScaled(sigma, want, u, &d));
    SNAP_CHECK(d <= 1e-12 * want * nu, "SnapModelElasticStress on cos mode %d: max |sigma - m u| = %.3g", (int)n, (double)d);
  }
  PetscCall(VecDestroy(&u));
  PetscCall(VecDestroy(&sigma));
  PetscCall(SnapModelDestroy(&m));
  PetscCall(PetscOptionsClearValue(NULL, "-L"));
  PetscCall(PetscOptionsClearValue(NULL, "-dx"));
  PetscCall(PetscOptionsClearValue(NULL, "-E0"));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int rc;
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestSpectral());
  PetscCall(TestModelElasticStress());
  rc = SnapTestFinish("test_spectral");
  PetscCall(PetscFinalize());
  return rc;
}
