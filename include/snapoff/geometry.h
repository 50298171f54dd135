#pragma once
/* Indenter geometry: the rigid tip's profile h(x) [length] above its lowest
 * point, centred in the periodic cell (x in [-L/2, L/2)). The gap is
 * g = h(x) + z - u(x). Implementations are registered by name and chosen with
 * -geometry NAME. dim = 1: line contact, height() gets the signed coordinate
 * x; dim = 2: axisymmetric tip over the L x L cell (sphere), height() gets the
 * distance r from the tip axis. */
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
  PetscErrorCode (*destroy)(SnapGeometry geo);
} SnapGeometryOps;

struct _p_SnapGeometry {
  char            type[64];
  SnapGeometryOps ops;
  PetscInt        dim; /* interface dimension: 1 for line contacts, 2 for the sphere */
  PetscReal       R0;  /* radius of curvature [length] */
  /* capabilities (asked by the modes, never the type name) */
  PetscBool line_jkr_state; /* h = x^2/(2 R0) in 1-D: the line-contact JKR state (-static_start near_max) applies */
  void     *data;
};

/* What a type offers, without building more than the geometry itself. */
typedef struct {
  PetscInt  dim;
  PetscBool line_jkr_state;
} SnapGeometryCaps;

PetscErrorCode SnapGeometryRegisterAll(void);
PetscErrorCode SnapGeometryRegister(const char name[], PetscErrorCode (*create)(SnapGeometry));
PetscErrorCode SnapGeometryCreate(const char type[], PetscReal R0, SnapGeometry *geo);
PetscErrorCode SnapGeometryDestroy(SnapGeometry *geo);
PetscErrorCode SnapGeometryTypes(char *buf, size_t len);
PetscErrorCode SnapGeometryGetCaps(const char type[], SnapGeometryCaps *caps);
/* A type's own options block (read by its constructor; -help walks them all,
 * SnapGeometryOptionsHelp). Today's types, cylinder and sphere, have none:
 * their only parameter is the scene's -R0. */
PetscErrorCode SnapGeometryRegisterOptions(const char name[], PetscErrorCode (*options)(MPI_Comm));
PetscErrorCode SnapGeometryOptionsHelp(MPI_Comm comm);

PetscErrorCode SnapGeometryCreate_Cylinder(SnapGeometry);
PetscErrorCode SnapGeometryCreate_Sphere(SnapGeometry);
