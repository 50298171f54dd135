#pragma once
/* What the program runs (-mode NAME): each mode is a function registered by
 * name. A mode receives the validated scene, builds what it needs, and writes
 * its own summary and series. */
#include <snapoff/scene.h>

typedef PetscErrorCode (*SnapModeFn)(const SnapScene *scene);

PetscErrorCode SnapModesRegisterAll(void);
PetscErrorCode SnapModeFind(const char name[], SnapModeFn *fn);
PetscErrorCode SnapModeTypes(char *buf, size_t len);
/* Reads the option blocks of every component, for -help. */
PetscErrorCode SnapAllOptionsHelp(const SnapScene *scene);

PetscErrorCode SnapModeRun_Static(const SnapScene *scene);
PetscErrorCode SnapModeRun_Pull(const SnapScene *scene);
PetscErrorCode SnapModeRun_Theory(const SnapScene *scene);
