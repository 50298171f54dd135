#pragma once
/* Scene: the validated parameters of one run (spec section 1), in the units of
 * the spec: stress in E0*, time in tau (creep time of the Kelvin form), length
 * in the smallest tip radius. Every field is read from the PETSc options
 * database by SnapSceneFromOptions(), which also validates it: a bad value is a
 * PETSC_ERR_USER error whose message names the option, the value and what is
 * allowed, raised before any output file is opened. */
#include <petscsys.h>

#define SNAP_NAME_LEN 64

typedef struct {
  /* geometry and grid */
  PetscReal R0;  /* tip radius of curvature [length] */
  PetscReal L;   /* periodic cell length [length] */
  PetscReal dx;  /* grid spacing [length] */
  PetscInt  N;   /* number of grid points per side, L/dx (2-D interface: N^2 points in all) */
  PetscInt  dim; /* interface dimension of the geometry: 1 (line contact, line punch) or 2 (sphere, circular punch) */
  /* rheology (contact moduli, i.e. E/(1-nu^2)) */
  PetscReal E0;  /* relaxed modulus [stress] */
  PetscReal E1;  /* instantaneous modulus [stress] */
  PetscReal tau; /* creep (retardation) time of the Kelvin form [time] */
  /* cohesive zone (read and checked by the cohesive law: SnapCZMParamsFromOptions) */
  PetscReal dgamma; /* work of adhesion [stress*length] */
  PetscReal gc;     /* range of the cohesive law [length] */
  /* protocol */
  PetscReal vp; /* pull-off velocity [length/time] */
  /* component choices (names registered in each concept's PetscFunctionList) */
  char geometry[SNAP_NAME_LEN];
  char czm[SNAP_NAME_LEN];
  char rheology[SNAP_NAME_LEN];
  char integrator[SNAP_NAME_LEN];
  char mode[SNAP_NAME_LEN];
  /* output */
  char      summary[PETSC_MAX_PATH_LEN]; /* JSON summary file, "" for none */
  char      output[PETSC_MAX_PATH_LEN];  /* CSV series file, "" for none */
  PetscBool quiet;
  PetscBool allow_unused; /* -snapoff_allow_unused: options no component reads do not stop the run */
  PetscBool L_set;        /* -L was given (else L = 4 R0) */
} SnapScene;

/* Reads and validates every scene option (see -help). */
PetscErrorCode SnapSceneFromOptions(MPI_Comm comm, SnapScene *scene);
/* The cell holds the initial contact with room: L >= 3 a_0, a_0 the
 * continuum zero-load contact half-width (cylinder) or radius (sphere) at E0*
 * (flat punches: their own rule, L >= 24 rho0 line, 8 rho0 circular)
 * (src/scene.c says why). Called by the modes that compute a contact (static,
 * pull), not by SnapSceneFromOptions: -mode theory has no cell. */
PetscErrorCode SnapSceneCheckRoom(MPI_Comm comm, const SnapScene *scene);
/* Checks that a file can be created in the folder of path (does not create
 * it, but creates and removes a probe file there), that path is not a folder
 * and, if it exists, is writable. */
PetscErrorCode SnapCheckWritable(const char *option, const char *path);
