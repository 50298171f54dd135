/* Sphere (Hertzian tip): a rigid paraboloid h(r) = r^2 / (2 R0) centred in
 * the periodic L x L cell (spec section 2, "Later scenes"): a 2-D interface
 * (dim = 2), r the distance from the tip axis. Continuum static pull-off
 * (spec section 7, JKR, short-range limit): F_p = (3/2) pi dgamma R0, total
 * force (not per length), independent of E*; under force control the contact
 * radius at pull-off is a_c = (9 pi dgamma R0^2 / (8 E*))^(1/3), which this
 * returns as "half_width" (the only use of that number is the default
 * -pull_dmax and the static solver's length scale). Equal to
 * SnapTheorySpherePulloff (src/theory/theory.c); the JKR zero-load radius is
 * a_0 = 4^(1/3) a_c = (9 pi dgamma R0^2 / (2 E*))^(1/3). */
#include <snapoff/geometry.h>

static PetscErrorCode SphereHeight(SnapGeometry geo, PetscInt n, const PetscReal *r, PetscReal *h)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < n; i++) h[i] = 0.5 * r[i] * r[i] / geo->R0;
  PetscFunctionReturn(0);
}

static PetscErrorCode SpherePulloff(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *Fp, PetscReal *a)
{
  PetscFunctionBegin;
  *Fp = 1.5 * PETSC_PI * dgamma * geo->R0;
  *a  = PetscCbrtReal(9.0 * PETSC_PI * dgamma * geo->R0 * geo->R0 / (8.0 * E));
  PetscFunctionReturn(0);
}

/* JKR zero-load radius a_0 = 4^(1/3) a_c (see above). */
static PetscErrorCode SphereZeroLoad(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *a0)
{
  PetscReal Fp, a;

  PetscFunctionBegin;
  PetscCall(SpherePulloff(geo, E, dgamma, &Fp, &a));
  *a0 = PetscCbrtReal(4.0) * a;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryCreate_Sphere(SnapGeometry geo)
{
  PetscFunctionBegin;
  geo->dim                 = 2;
  geo->ops.height          = SphereHeight;
  geo->ops.pulloff_theory  = SpherePulloff;
  geo->ops.zeroload_theory = SphereZeroLoad;
  PetscFunctionReturn(0);
}
