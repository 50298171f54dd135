#pragma once
/* Helpers shared by the per-concept registries (geometry, cohesive law,
 * rheology, integrator): every implementation is a constructor registered by
 * name in a PetscFunctionList. */
#include <petscsys.h>

/* Comma-separated list of the names in list, into buf. */
PetscErrorCode SnapRegistryNames(PetscFunctionList list, char *buf, size_t len);
/* Looks up name; if absent, a PETSC_ERR_USER error naming the option, the
 * value and the allowed names. */
PetscErrorCode SnapRegistryFind_Private(PetscFunctionList list, const char option[], const char name[], void (**fptr)(void));
#define SnapRegistryFind(list, option, name, fptr) SnapRegistryFind_Private((list), (option), (name), (void (**)(void))(fptr))
