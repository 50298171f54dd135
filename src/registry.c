/* Shared helpers for the per-concept PetscFunctionList registries. */
#include <snapoff/registry.h>

PetscErrorCode SnapRegistryNames(PetscFunctionList list, char *buf, size_t len)
{
  const char **names = NULL;
  int          n     = 0;

  PetscFunctionBegin;
  PetscCheck(len > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "empty buffer");
  buf[0] = 0;
  PetscCall(PetscFunctionListGet(list, &names, &n));
  /* PETSc 3.18's PetscFunctionListGet() may report a trailing NULL entry */
  for (int i = 0, k = 0; i < n; i++) {
    if (!names[i]) continue;
    if (k++) PetscCall(PetscStrlcat(buf, ", ", len));
    PetscCall(PetscStrlcat(buf, names[i], len));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRegistryFind_Private(PetscFunctionList list, const char option[], const char name[], void (**fptr)(void))
{
  char allowed[1024];

  PetscFunctionBegin;
  PetscCall(PetscFunctionListFind(list, name, fptr));
  if (!*fptr) {
    PetscCall(SnapRegistryNames(list, allowed, sizeof(allowed)));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: unknown type '%s'; allowed: %s", option, name, allowed);
  }
  PetscFunctionReturn(0);
}
