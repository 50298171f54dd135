/* Registry of indenter geometries (-geometry NAME). */
#include <snapoff/geometry.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapGeometryList        = NULL;
static PetscFunctionList SnapGeometryOptionsList = NULL; /* type name -> its own options block */
static PetscBool         SnapGeometryRegistered  = PETSC_FALSE;

PetscErrorCode SnapGeometryRegisterOptions(const char name[], PetscErrorCode (*options)(MPI_Comm))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapGeometryOptionsList, name, options));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryOptionsHelp(MPI_Comm comm)
{
  const char **names = NULL;
  int          n     = 0;

  PetscFunctionBegin;
  PetscCall(SnapGeometryRegisterAll());
  PetscCall(PetscFunctionListGet(SnapGeometryOptionsList, &names, &n));
  for (int i = 0; i < n; i++) {
    PetscErrorCode (*options)(MPI_Comm) = NULL;
    if (!names[i]) continue; /* PETSc 3.18 may report a trailing NULL */
    PetscCall(PetscFunctionListFind(SnapGeometryOptionsList, names[i], &options));
    if (options) PetscCall((*options)(comm));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryGetCaps(const char type[], SnapGeometryCaps *caps)
{
  SnapGeometry g;

  PetscFunctionBegin;
  PetscCall(SnapGeometryCreate(type, 1.0, &g));
  caps->dim            = g->dim;
  caps->line_jkr_state = g->line_jkr_state;
  caps->flat_face      = g->flat_face;
  PetscCall(SnapGeometryDestroy(&g));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryRegister(const char name[], PetscErrorCode (*create)(SnapGeometry))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapGeometryList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapGeometryRegistered) PetscFunctionReturn(0);
  SnapGeometryRegistered = PETSC_TRUE;
  PetscCall(SnapGeometryRegister("cylinder", SnapGeometryCreate_Cylinder));
  PetscCall(SnapGeometryRegister("sphere", SnapGeometryCreate_Sphere));
  PetscCall(SnapGeometryRegister("line_punch", SnapGeometryCreate_LinePunch));
  PetscCall(SnapGeometryRegister("circular_punch", SnapGeometryCreate_CircularPunch));
  /* the types with options of their own (cylinder and sphere have none) */
  PetscCall(SnapGeometryRegisterOptions("line_punch", SnapGeometryOptions_LinePunch));
  PetscCall(SnapGeometryRegisterOptions("circular_punch", SnapGeometryOptions_CircularPunch));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapGeometryRegisterAll());
  PetscCall(SnapRegistryNames(SnapGeometryList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryCreate(const char type[], PetscReal R0, SnapGeometry *geo)
{
  PetscErrorCode (*create)(SnapGeometry) = NULL;
  SnapGeometry g;

  PetscFunctionBegin;
  PetscCall(SnapGeometryRegisterAll());
  PetscCall(SnapRegistryFind(SnapGeometryList, "-geometry", type, &create));
  PetscCall(PetscNew(&g));
  PetscCall(PetscStrncpy(g->type, type, sizeof(g->type)));
  g->R0  = R0;
  g->dim = 1;
  PetscCall((*create)(g));
  *geo = g;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryDestroy(SnapGeometry *geo)
{
  PetscFunctionBegin;
  if (!*geo) PetscFunctionReturn(0);
  if ((*geo)->ops.destroy) PetscCall((*geo)->ops.destroy(*geo));
  PetscCall(PetscFree(*geo));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometrySetCell(SnapGeometry geo, PetscReal L)
{
  PetscFunctionBegin;
  geo->L = L;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryDScale(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *dscale)
{
  PetscReal Fb, bb;

  PetscFunctionBegin;
  if (geo->ops.dmax_theory) {
    PetscCall(geo->ops.dmax_theory(geo, E, dgamma, dscale));
    if (!PetscIsInfOrNanReal(*dscale) && *dscale > 0) PetscFunctionReturn(0);
  }
  PetscCall(geo->ops.pulloff_theory(geo, E, dgamma, &Fb, &bb));
  *dscale = 2.3 * bb * bb / geo->R0;
  PetscFunctionReturn(0);
}
