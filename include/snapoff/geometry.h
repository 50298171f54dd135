#pragma once
/* Indenter geometry: the rigid tip's profile h(x) [length] above its lowest
 * point, centred in the periodic cell (x in [-L/2, L/2)). The gap is
 * g = h(x) + z - u(x). Implementations are registered by name and chosen with
 * -geometry NAME. dim = 1: line contact, height() gets the signed coordinate
 * x; dim = 2: axisymmetric tip over the L x L cell (sphere, circular punch),
 * height() gets the distance r from the tip axis. Curved tips (cylinder,
 * sphere) have h''(0) = 1/R0; flat punches (line_punch, circular_punch,
 * src/geometry/punch.c) are h = 0 on the face and a high wall outside. */
#include <petscsys.h>

typedef struct _p_SnapGeometry *SnapGeometry;

typedef struct {
  PetscErrorCode (*height)(SnapGeometry geo, PetscInt n, const PetscReal *x, PetscReal *h);
  /* Continuum static pull-off force of this tip (spec section 7), or NAN;
   * per unit length for dim = 1, total for dim = 2; half_width: the contact
   * half-width (dim 1) or radius (dim 2) at pull-off. */
  PetscErrorCode (*pulloff_theory)(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *Fp, PetscReal *half_width);
  /* Continuum (JKR, short-range) contact half-width (dim 1) or radius
   * (dim 2) at zero load: the size of the force-free contact [length]. */
  PetscErrorCode (*zeroload_theory)(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *a0);
  /* Optional (NULL where no closed form; today the punches): the continuum
   * adiabatic pulled distance from the force-free state to F_p [length], and
   * the adiabatic work of separation W = int F dd (per length for dim 1)
   * [stress*length^dim], both in the periodic cell of length geo->L. */
  PetscErrorCode (*dmax_theory)(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *d);
  PetscErrorCode (*work_theory)(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *W);
  /* Optional: the smallest cell length that holds this tip [length]; NULL:
   * 3 a_0 (SnapSceneCheckRoom says why). */
  PetscErrorCode (*min_cell)(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *Lmin);
  PetscErrorCode (*destroy)(SnapGeometry geo);
} SnapGeometryOps;

struct _p_SnapGeometry {
  char            type[64];
  SnapGeometryOps ops;
  PetscInt        dim; /* interface dimension: 1 for line contacts, 2 for the sphere */
  PetscReal       R0;  /* radius of curvature [length] (curved tips) */
  PetscReal       L;   /* periodic cell length for the theory [length]; 0: isolated tip (SnapGeometrySetCell) */
  /* capabilities (asked by the modes, never the type name) */
  PetscBool line_jkr_state; /* h = x^2/(2 R0) in 1-D: the line-contact JKR state (-static_start near_max) applies */
  PetscBool flat_face;      /* rigid flat punch: the force-free state is exact (u = 0, z = 0: every face point at g = 0,
                               V'(0) = 0), the contact keeps its size up to the maximum, which is a fold (the snap-off),
                               not a saw-tooth of lattice hops */
  void *data;
};

/* What a type offers, without building more than the geometry itself. */
typedef struct {
  PetscInt  dim;
  PetscBool line_jkr_state;
  PetscBool flat_face;
} SnapGeometryCaps;

PetscErrorCode SnapGeometryRegisterAll(void);
PetscErrorCode SnapGeometryRegister(const char name[], PetscErrorCode (*create)(SnapGeometry));
PetscErrorCode SnapGeometryCreate(const char type[], PetscReal R0, SnapGeometry *geo);
PetscErrorCode SnapGeometryDestroy(SnapGeometry *geo);
/* The periodic cell the theory values refer to (the punches' compliance
 * depends on it); L = 0: an isolated tip. */
PetscErrorCode SnapGeometrySetCell(SnapGeometry geo, PetscReal L);
/* Length scale of the pulled distance to the maximum [length]: dmax_theory
 * where the type has it, else 2.3 b_c^2/R0 (the cylinder's, b_c from
 * pulloff_theory); sets the static continuation step and the pull's default
 * -pull_dmax. */
PetscErrorCode SnapGeometryDScale(SnapGeometry geo, PetscReal Estar, PetscReal dgamma, PetscReal *dscale);
PetscErrorCode SnapGeometryTypes(char *buf, size_t len);
PetscErrorCode SnapGeometryGetCaps(const char type[], SnapGeometryCaps *caps);
/* A type's own options block (read by its constructor; -help walks them all,
 * SnapGeometryOptionsHelp). cylinder and sphere have none (their only
 * parameter is the scene's -R0); the punches read -rho0. */
PetscErrorCode SnapGeometryRegisterOptions(const char name[], PetscErrorCode (*options)(MPI_Comm));
PetscErrorCode SnapGeometryOptionsHelp(MPI_Comm comm);

PetscErrorCode SnapGeometryCreate_Cylinder(SnapGeometry);
PetscErrorCode SnapGeometryCreate_Sphere(SnapGeometry);
PetscErrorCode SnapGeometryCreate_LinePunch(SnapGeometry);
PetscErrorCode SnapGeometryCreate_CircularPunch(SnapGeometry);
PetscErrorCode SnapGeometryOptions_LinePunch(MPI_Comm);
PetscErrorCode SnapGeometryOptions_CircularPunch(MPI_Comm);
/* A punch's -rho0 [length] (0 for the curved tips). */
PetscReal SnapGeometryPunchSize(SnapGeometry geo);
