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
  PetscInt  quadrature;                     /* SNAP_PULL_QUAD_*: the rule of the integrals over a step (W, E_diss) */
} SnapPullParams;

/* -pull_quadrature: auto (hermite where the integrator's dense output has a
 * second derivative, else gauss3), hermite (corrected trapezoid rule on the
 * step ends), gauss3 (3-point Gauss-Legendre on the dense output). */
enum { SNAP_PULL_QUAD_AUTO = 0, SNAP_PULL_QUAD_HERMITE = 1, SNAP_PULL_QUAD_GAUSS3 = 2 };
struct _p_SnapIntegrator;
/* Whether the run integrates by the hermite rule (refuses hermite with the
 * energies where the integrator has no second derivative). */
PetscErrorCode SnapPullQuadratureHermite(const SnapPullParams *p, struct _p_SnapIntegrator *in, PetscBool *hermite);

PetscErrorCode SnapPullParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapPullParams *p);
/* Reads the option blocks of the pull mode and of every integrator (for -help). */
PetscErrorCode SnapPullOptionsHelp(const SnapScene *scene);
