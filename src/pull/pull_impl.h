#pragma once
/* Shared by the driver of -mode pull (src/pull/pull.c) and its error
 * estimate (src/pull/error_estimate.c). */
#include <snapoff/pull.h>
#include <snapoff/observer.h>

/* CPU seconds of this process (user and system, all threads), cheap enough
 * to read twice per step (~0.3 us). */
PetscReal SnapPullProcessCPU(void);

/* The scratch of an observer context (ctx->m, ctx->Y0 set before), and its release. */
PetscErrorCode SnapPullObsCtxAlloc(SnapObsCtx c);
PetscErrorCode SnapPullObsCtxFree(SnapObsCtx c);
/* One accepted step [t_prev, si.t] through the observers (the end point, the
 * separation time if it separated in the step, the Gauss nodes, the step calls). */
PetscErrorCode SnapPullObserveStep(SnapObsCtx c);

/* CPU time of the stepping loop and of the observation in it (-pull_step_timing). */
typedef struct {
  PetscReal loop_cpu, obs_cpu;
  PetscReal first_cpu; /* the process's first step: IDA allocates and touches its Krylov basis there (maxl vectors) */
  PetscInt  steps;
} SnapPullTimes;

/* Called after every observed step that neither separated nor failed; sets
 * *stop to end the loop (the driver: a signal, -pull_stop_after_steps; it
 * writes checkpoints here). */
typedef PetscErrorCode (*SnapPullAfterStep)(SnapObsCtx c, void *ctx, PetscBool *stop);

/* The stepping loop of the driver and of the error estimate: from the state
 * of c (c->n steps taken) one accepted step at a time through the observers
 * until separation (c->separated), -pull_max_steps, d >= dmax or an
 * integrator failure (then *failed and the reason in failure[len]), or until
 * the hook stops it. pt (may be NULL) accumulates the timings. */
PetscErrorCode SnapPullStepLoop(SnapObsCtx c, PetscInt max_steps, PetscReal dmax, SnapPullTimes *pt, SnapPullAfterStep hook, void *hctx,
                                char failure[], size_t len, PetscBool *failed);

/* -pull_error_estimate: the second pull and what it gives. */
typedef struct {
  PetscBool done;          /* the second pull separated */
  char      failure[2048]; /* else why not */
  PetscReal accuracy;      /* its -pull_accuracy (EPS/10) */
  PetscReal rtol;          /* the tolerance it ran at */
  PetscReal Fp, W;         /* its F_p and W */
  PetscInt  steps;
  PetscReal pairs; /* its transform pairs */
  PetscReal cpu;   /* its CPU time on this rank [s] */
} SnapPullEstimate;

/* Runs the pull again at accuracy pp->accuracy/10 from the same consistent
 * initial state (Y0, Yd0), with a DAE and integrator of its own and only the
 * observers that need no output (no rows, energies, snapshots, progress). */
PetscErrorCode SnapPullErrorEstimate(const SnapScene *scene, const SnapPullParams *pp, SnapModel m, PetscReal z0, PetscReal eta, Vec Y0, Vec Yd0,
                                     PetscReal dmax, SnapPullEstimate *est);
/* Its summary keys, for the run's F_p and W. */
PetscErrorCode SnapPullEstimateSummary(const SnapPullEstimate *est, PetscReal Fp, PetscReal W, SnapSummary s);
