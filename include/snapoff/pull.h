#pragma once
/* -mode pull: the viscoelastic pull-off (spec sections 5, 6) as the DAE of
 * include/snapoff/dae.h, integrated by a registered integrator
 * (-integrator NAME, include/snapoff/integrator.h) from the relaxed
 * force-free static state until complete separation. */
#include <snapoff/scene.h>

#define SNAP_SNAPSHOT_MAXFORMATS 4 /* snapshot formats of one run */

typedef struct {
  PetscReal eta;       /* snap-off regularisation: surface dashpot [stress*time/length]; < 0: automatic */
  PetscReal output_dd; /* CSV row interval in pulled distance [length]; 0: every accepted step */
  PetscReal dmax;      /* give up if not separated after this pulled distance [length]; 0: automatic */
  PetscInt  max_steps; /* accepted steps at most */
  PetscReal progress;  /* seconds between progress lines on stderr; 0: none */
  char      integrator[SNAP_NAME_LEN];
  PetscBool energy;                                         /* energies and their balance in the CSV and summary */
  char      snapshots[PETSC_MAX_PATH_LEN];                  /* prefix of the snapshot files; "" for none */
  char      snapshot_formats[SNAP_SNAPSHOT_MAXFORMATS][64]; /* their formats (registered snapshot writers, include/snapoff/snapshot.h) */
  PetscInt  nsnapshot_formats;
  PetscInt  snapshot_every;                 /* a snapshot every this many accepted steps (writers that hold a series); 0: none */
  char      checkpoint[PETSC_MAX_PATH_LEN]; /* checkpoint file; "" for none */
  PetscReal checkpoint_interval;            /* wall seconds between checkpoints [s] */
  char      restart[PETSC_MAX_PATH_LEN];    /* checkpoint to continue from; "" for none */
  PetscInt  stop_after;                     /* act as on SIGTERM after this many accepted steps of the run (0: never; tests of restarts) */
  PetscBool step_timing;                    /* CPU time of the stepping loop and of the observation in the summary */
  PetscReal accuracy;                       /* relative accuracy wanted in F_p and W; 0: the integrator's own tolerances */
  PetscBool error_estimate;                 /* estimate the errors of F_p and W by a second pull at accuracy/10 */
} SnapPullParams;

PetscErrorCode SnapPullParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapPullParams *p);
/* Reads the option blocks of the pull mode and of every integrator (for -help). */
PetscErrorCode SnapPullOptionsHelp(const SnapScene *scene);
