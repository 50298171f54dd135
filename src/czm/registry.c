/* Registry of cohesive zone models (-czm NAME). */
#include <snapoff/czm.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapCZMList       = NULL;
static PetscBool         SnapCZMRegistered = PETSC_FALSE;

PetscErrorCode SnapCZMRegister(const char name[], PetscErrorCode (*create)(SnapCZM))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapCZMList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapCZMRegistered) PetscFunctionReturn(0);
  SnapCZMRegistered = PETSC_TRUE;
  PetscCall(SnapCZMRegister("wang", SnapCZMCreate_Wang));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(SnapRegistryNames(SnapCZMList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMCreate(const char type[], PetscReal dgamma, PetscReal gc, SnapCZM *czm)
{
  PetscErrorCode (*create)(SnapCZM) = NULL;
  SnapCZM c;

  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(SnapRegistryFind(SnapCZMList, "-czm", type, &create));
  PetscCall(PetscNew(&c));
  PetscCall(PetscStrncpy(c->type, type, sizeof(c->type)));
  c->dgamma = dgamma;
  c->gc     = gc;
  PetscCall((*create)(c));
  *czm = c;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMDestroy(SnapCZM *czm)
{
  PetscFunctionBegin;
  if (!*czm) PetscFunctionReturn(0);
  if ((*czm)->ops.destroy) PetscCall((*czm)->ops.destroy(*czm));
  PetscCall(PetscFree(*czm));
  PetscFunctionReturn(0);
}
