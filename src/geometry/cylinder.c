/* Line contact of a rigid cylinder, approximated by the parabola
 * h(x) = x^2 / (2 R0) (spec section 2). Its continuum, short-range static
 * pull-off (spec section 7, Barquins 1988): F(b) = pi E* b^2/(4 R0)
 * - sqrt(2 pi E* b dgamma), maximal at b_c = (2 dgamma R0^2/(pi E*))^(1/3),
 * F_p(0) = (27 pi dgamma^2 E* R0 / 16)^(1/3) (force per unit length). */
#include <snapoff/geometry.h>

static PetscErrorCode CylinderHeight(SnapGeometry geo, PetscInt n, const PetscReal *x, PetscReal *h)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < n; i++) h[i] = 0.5 * x[i] * x[i] / geo->R0;
  PetscFunctionReturn(0);
}

static PetscErrorCode CylinderPulloff(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *Fp, PetscReal *b)
{
  PetscFunctionBegin;
  *Fp = PetscCbrtReal(27.0 * PETSC_PI * dgamma * dgamma * E * geo->R0 / 16.0);
  *b  = PetscCbrtReal(2.0 * dgamma * geo->R0 * geo->R0 / (PETSC_PI * E));
  PetscFunctionReturn(0);
}

/* Zero load: F(a_0) = 0, a_0^3 = 32 dgamma R0^2/(pi E*) = 16 b_c^3. */
static PetscErrorCode CylinderZeroLoad(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *a0)
{
  PetscReal Fp, b;

  PetscFunctionBegin;
  PetscCall(CylinderPulloff(geo, E, dgamma, &Fp, &b));
  *a0 = PetscCbrtReal(16.0) * b;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryCreate_Cylinder(SnapGeometry geo)
{
  PetscFunctionBegin;
  geo->dim                 = 1;
  geo->line_jkr_state      = PETSC_TRUE;
  geo->ops.height          = CylinderHeight;
  geo->ops.pulloff_theory  = CylinderPulloff;
  geo->ops.zeroload_theory = CylinderZeroLoad;
  PetscFunctionReturn(0);
}
