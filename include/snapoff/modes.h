#pragma once
/* What the program runs (-mode NAME): each mode is a function registered by
 * name. A mode receives the validated scene, builds what it needs, and writes
 * its own summary and series. */
#include <snapoff/scene.h>

typedef PetscErrorCode (*SnapModeFn)(const SnapScene *scene);

PetscErrorCode SnapModesRegisterAll(void);
PetscErrorCode SnapModeFind(const char name[], SnapModeFn *fn);
PetscErrorCode SnapModeTypes(char *buf, size_t len);
/* Reads the option blocks of every component, for -help; then creates the
 * PETSc solver objects that scene->mode uses (and, for pull, -integrator)
 * with their prefixes and calls their SetFromOptions, so that PETSc lists
 * their options (-static_snes_*, -static_ksp_*, -static_tao_*, -dae_ic_ksp_*,
 * -ts_*, -snes_*, -ksp_*), and destroys them without a solve. */
PetscErrorCode SnapAllOptionsHelp(const SnapScene *scene);
/* The PETSc solvers of one mode (registered beside the mode). */
PetscErrorCode SnapModeSolverHelp(const SnapScene *scene);
PetscErrorCode SnapStaticSolverOptionsHelp(MPI_Comm comm); /* src/static/solver_help.c */

PetscErrorCode SnapModeRun_Static(const SnapScene *scene);
PetscErrorCode SnapModeRun_Pull(const SnapScene *scene);
PetscErrorCode SnapModeRun_Theory(const SnapScene *scene);
