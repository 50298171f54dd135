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

PetscErrorCode     SnapCZMRegisterAll(void);
PetscErrorCode     SnapCZMRegister(const char name[], PetscErrorCode (*create)(SnapCZM));
PetscErrorCode     SnapCZMCreate(const char type[], PetscReal dgamma, PetscReal gc, SnapCZM *czm);
PetscErrorCode     SnapCZMDestroy(SnapCZM *czm);
PetscErrorCode     SnapCZMTypes(char *buf, size_t len); /* comma-separated names */
static inline void SnapCZMEval(SnapCZM c, PetscInt n, const PetscReal *g, PetscReal *V, PetscReal *dV, PetscReal *d2V)
{
  c->ops.eval(c, n, g, V, dV, d2V);
}

/* Implementations */
PetscErrorCode SnapCZMCreate_Wang(SnapCZM);
