/* Registry of indenter geometries (-geometry NAME). */
#include <snapoff/geometry.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapGeometryList       = NULL;
static PetscBool         SnapGeometryRegistered = PETSC_FALSE;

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
