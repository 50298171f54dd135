/* The cohesive zone model of Wang & Mueser (spec section 4):
 *   V(g) = -dgamma [1 - (pi g/gc)^2 / 4]      g < 0   (repulsive: linear spring)
 *   V(g) = -dgamma [1 + cos(pi g/gc)] / 2     0 <= g < gc
 *   V(g) = 0                                  g >= gc
 * The "/4" of the repulsive branch (the paper prints "/2") makes V, V', V''
 * continuous at g = 0; V'' jumps only at g = gc (from -kmax to 0), where
 * kmax = (pi/gc)^2 dgamma/2. The tensile stress V' peaks at g = gc/2 with
 * sigma_c = pi dgamma/(2 gc). */
#include <snapoff/czm.h>
#include <snapoff/simd.h>

/* One point of the law, as written above (the reference for the vector loop
 * below, and its tail). */
static inline void WangPoint(PetscReal dg, PetscReal k, PetscReal gc, PetscReal gi, PetscReal *v, PetscReal *v1, PetscReal *v2)
{
  if (gi < 0) {
    *v  = -dg * (1.0 - 0.25 * k * k * gi * gi);
    *v1 = 0.5 * dg * k * k * gi;
    *v2 = 0.5 * dg * k * k;
  } else if (gi < gc) {
    const PetscReal s = PetscSinReal(k * gi), co = PetscCosReal(k * gi);
    *v  = -0.5 * dg * (1.0 + co);
    *v1 = 0.5 * dg * k * s;
    *v2 = 0.5 * dg * k * k * co;
  } else {
    *v = *v1 = *v2 = 0.0;
  }
}

/* Four points at a time: the repulsive branch and the zeros beyond gc by
 * vector selects (GCC's vector extensions; the same expressions in the same
 * order, so the same numbers: the scalar loop with its branches cost ~15
 * instructions per point, 5 % of a step at R0 = 1), then, in a second pass,
 * the cohesive branch (0 <= g < gc, the cells of the two cohesive zones)
 * point by point with libm's sin and cos, as before. A NaN gap falls in neither test: zeros, as
 * in the scalar form. */

SNAP_SIMD_CLONES static void WangEval(SnapCZM c, PetscInt n, const PetscReal *g, PetscReal *V, PetscReal *dV, PetscReal *d2V)
{
  const PetscReal dg = c->dgamma, k = PETSC_PI / c->gc, gc = c->gc, k2 = 0.5 * dg * k * k; /* V'' of the repulsive branch */
  const SnapV4    k2v = {k2, k2, k2, k2};
  PetscInt        i   = 0;
  for (; i + 4 <= n; i += 4) {
    SnapV4  gv, v, v1, v2;
    SnapV4i neg;
    SNAP_V4_LOAD(gv, g + i);
    neg = gv < 0;
    v   = -dg * (1.0 - 0.25 * k * k * gv * gv);
    v1  = 0.5 * dg * k * k * gv;
    v2  = k2v;
    v   = (SnapV4)((SnapV4i)v & neg);
    v1  = (SnapV4)((SnapV4i)v1 & neg);
    v2  = (SnapV4)((SnapV4i)v2 & neg);
    if (V) SNAP_V4_STORE(V + i, v);
    if (dV) SNAP_V4_STORE(dV + i, v1);
    if (d2V) SNAP_V4_STORE(d2V + i, v2);
  }
  for (; i < n; i++) {
    PetscReal v, v1, v2;
    WangPoint(dg, k, gc, g[i], &v, &v1, &v2);
    if (V) V[i] = v;
    if (dV) dV[i] = v1;
    if (d2V) d2V[i] = v2;
  }
  /* the cohesive points of the vector part, in a second pass */
  for (PetscInt j = 0; j < n - n % 4; j++)
    if (!(g[j] < 0) && g[j] < gc) {
      PetscReal v, v1, v2;
      WangPoint(dg, k, gc, g[j], &v, &v1, &v2);
      if (V) V[j] = v;
      if (dV) dV[j] = v1;
      if (d2V) d2V[j] = v2;
    }
}

/* Lattice rule: kmax = (pi/gc)^2 dgamma/2 = pi E0/(20 dx) gives
 * gc^2 = 10 pi dgamma dx/E0 (spec section 1). */
static PetscReal WangLatticeGc(SnapCZM c, PetscReal dx, PetscReal E0) { return PetscSqrtReal(10.0 * PETSC_PI * c->dgamma * dx / E0); }

PetscErrorCode SnapCZMCreate_Wang(SnapCZM c)
{
  PetscFunctionBegin;
  c->ops.eval       = WangEval;
  c->ops.lattice_gc = WangLatticeGc;
  c->sigma_c        = PETSC_PI * c->dgamma / (2.0 * c->gc);
  c->g_peak         = 0.5 * c->gc;
  c->kmax           = 0.5 * c->dgamma * (PETSC_PI / c->gc) * (PETSC_PI / c->gc);
  PetscFunctionReturn(0);
}
