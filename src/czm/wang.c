/* The cohesive zone model of Wang & Mueser (spec section 4):
 *   V(g) = -dgamma [1 - (pi g/gc)^2 / 4]      g < 0   (repulsive: linear spring)
 *   V(g) = -dgamma [1 + cos(pi g/gc)] / 2     0 <= g < gc
 *   V(g) = 0                                  g >= gc
 * The "/4" of the repulsive branch (the paper prints "/2") makes V, V', V''
 * continuous at g = 0; V'' jumps only at g = gc (from -kmax to 0), where
 * kmax = (pi/gc)^2 dgamma/2. The tensile stress V' peaks at g = gc/2 with
 * sigma_c = pi dgamma/(2 gc). */
#include <snapoff/czm.h>

static void WangEval(SnapCZM c, PetscInt n, const PetscReal *g, PetscReal *V, PetscReal *dV, PetscReal *d2V)
{
  const PetscReal dg = c->dgamma, k = PETSC_PI / c->gc, gc = c->gc;
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal gi = g[i];
    PetscReal       v, v1, v2;
    if (gi < 0) {
      v  = -dg * (1.0 - 0.25 * k * k * gi * gi);
      v1 = 0.5 * dg * k * k * gi;
      v2 = 0.5 * dg * k * k;
    } else if (gi < gc) {
      const PetscReal s = PetscSinReal(k * gi), co = PetscCosReal(k * gi);
      v  = -0.5 * dg * (1.0 + co);
      v1 = 0.5 * dg * k * s;
      v2 = 0.5 * dg * k * k * co;
    } else {
      v = v1 = v2 = 0.0;
    }
    if (V) V[i] = v;
    if (dV) dV[i] = v1;
    if (d2V) d2V[i] = v2;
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
