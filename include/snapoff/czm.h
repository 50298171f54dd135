#pragma once
/* Cohesive zone models V(g): interaction energy per unit area of the interface
 * as a function of the gap g [length]. Convention: sigma_int = V'(g) is the
 * tensile (attractive) stress on the surface, positive when it pulls the
 * surface toward the indenter. Implementations are registered by name in a
 * PetscFunctionList and chosen with -czm NAME. */
#include <petscsys.h>

typedef struct _p_SnapCZM *SnapCZM;

typedef struct {
  /* Fills V, dV = V', d2V = V'' for n gaps (any output may be NULL). */
  void (*eval)(SnapCZM czm, PetscInt n, const PetscReal *g, PetscReal *V, PetscReal *dV, PetscReal *d2V);
  /* The range gc [length] at which this law, with the czm's dgamma, meets
   * the lattice rule (below) on a grid of spacing dx at relaxed modulus E0:
   * max|V''| = pi E0/(20 dx). Called on a czm created with gc = 1. */
  PetscReal (*lattice_gc)(SnapCZM czm, PetscReal dx, PetscReal E0);
  PetscErrorCode (*destroy)(SnapCZM czm);
} SnapCZMOps;

struct _p_SnapCZM {
  char       type[64];
  SnapCZMOps ops;
  PetscReal  dgamma;  /* work of adhesion: -V(0) [stress*length] */
  PetscReal  gc;      /* range: V(g) = 0 for g >= gc [length] */
  PetscReal  sigma_c; /* max V' [stress] */
  PetscReal  g_peak;  /* gap at which V' = sigma_c: the crack-tip marker [length] */
  PetscReal  kmax;    /* max |V''| [stress/length] */
  void      *data;
};

/* The parameters every cohesive law has (-dgamma, -gc or -gc_lattice_rule). */
typedef struct {
  PetscReal dgamma;     /* work of adhesion [stress*length] */
  PetscReal gc;         /* range [length] */
  PetscBool gc_lattice; /* -gc_lattice_rule: gc from the grid (SnapCZMLatticeRuleGc) */
} SnapCZMParams;

PetscErrorCode SnapCZMRegisterAll(void);
PetscErrorCode SnapCZMRegister(const char name[], PetscErrorCode (*create)(SnapCZM));
PetscErrorCode SnapCZMCreate(const char type[], PetscReal dgamma, PetscReal gc, SnapCZM *czm);
PetscErrorCode SnapCZMDestroy(SnapCZM *czm);
PetscErrorCode SnapCZMTypes(char *buf, size_t len); /* comma-separated names */
/* Reads and validates the cohesive law's options (the block "Cohesive zone
 * model", then the type's own block if it registered one): -dgamma, -gc,
 * -gc_lattice_rule. dx [length] and E0 [stress] are the grid spacing and
 * relaxed modulus the lattice rule needs. Each bad value is a PETSC_ERR_USER
 * error naming the option. */
PetscErrorCode SnapCZMParamsFromOptions(MPI_Comm comm, const char type[], PetscReal dx, PetscReal E0, SnapCZMParams *p);
/* Registers the options block of a type (called with the comm; it reads the
 * type's own options, with -help it lists them). */
PetscErrorCode SnapCZMRegisterOptions(const char name[], PetscErrorCode (*options)(MPI_Comm));
/* -help: the generic block and every type's own block. */
PetscErrorCode SnapCZMOptionsHelp(MPI_Comm comm);
/* Lattice rule (spec section 1): the law's largest curvature kmax is one
 * tenth of the largest relaxed elastic stiffness of the grid, q_max E0/2 =
 * pi E0/(2 dx), i.e. kmax = pi E0/(20 dx).
 *   SnapCZMLatticeRuleGc: the range gc of law `type` (work of adhesion
 *     dgamma) that satisfies it on a grid of spacing dx;
 *   SnapCZMLatticeRuleDx: the coarsest spacing on which czm (its dgamma, gc)
 *     still satisfies kmax <= pi E0/(20 dx), i.e. dx <= pi E0/(20 kmax). */
PetscReal          SnapCZMLatticeRuleStiffness(PetscReal dx, PetscReal E0);
PetscErrorCode     SnapCZMLatticeRuleGc(const char type[], PetscReal dgamma, PetscReal dx, PetscReal E0, PetscReal *gc);
PetscReal          SnapCZMLatticeRuleDx(SnapCZM czm, PetscReal E0);
static inline void SnapCZMEval(SnapCZM c, PetscInt n, const PetscReal *g, PetscReal *V, PetscReal *dV, PetscReal *d2V)
{
  c->ops.eval(c, n, g, V, dV, d2V);
}

/* Implementations */
PetscErrorCode SnapCZMCreate_Wang(SnapCZM);
