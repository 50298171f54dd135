#pragma once
/* Checks made before any output file is created (docs/robustness.md, "What
 * is checked before anything is written"): option values, unused options,
 * output paths. Each failure is a PETSC_ERR_USER error whose message is one
 * line naming the option. */
#include <snapoff/scene.h>

/* Every numeric value in the options database is finite, and no comma list
 * of numbers has an empty entry ("30,,69": PETSc would drop it silently).
 * Paths and PETSc's viewer options are not looked at. Called once, right
 * after PetscInitialize, so that -R0 inf is refused by name and not by a
 * solver's "Inf or NaN" long after -output was opened. */
PetscErrorCode SnapOptionsCheckValues(MPI_Comm comm);

/* Refuses options no component of this run has read (a misspelling, or an
 * option of another integrator or mode): one line naming the first such
 * option and the nearest known one ("did you mean -vp?"). Call it after every
 * component the run uses is set up and before the first output is opened.
 * Skipped with -snapoff_allow_unused (scene->allow_unused). PETSc options
 * that are read only later in a run or at PetscFinalize (-log_view,
 * -options_left, *_view, *_converged_reason, -malloc_*, ...) are never
 * refused. */
PetscErrorCode SnapOptionsCheckUnused(MPI_Comm comm, const SnapScene *scene);
/* The names of every option of every component, from a -help walk with the
 * help text captured (PETSc prints an option block's help only the first time
 * its title is seen, so this runs first, in main, before any component); the
 * options it reads are unmarked again, so SnapOptionsCheckUnused is not
 * fooled. The list is what "did you mean" chooses from. */
PetscErrorCode SnapOptionsCollectKnown(MPI_Comm comm);

/* The n output paths (empty ones ignored) name n different files: compared
 * by their real folder and name, and by device and inode when they exist.
 * Character devices (/dev/null) may be named more than once. */
PetscErrorCode SnapCheckDistinctOutputs(PetscInt n, const char *options[], const char *paths[]);
