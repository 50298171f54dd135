#pragma once
/* Time integrators of the pull-off DAE (include/snapoff/dae.h), registered by
 * name in a PetscFunctionList and chosen with -integrator NAME (ida; later ts,
 * gfmd). An integrator sees only the SnapDAE interface (residual, shifted
 * Jacobian action, preconditioner, differential ids): it never knows which
 * rheology or cohesive law it integrates.
 *
 * Life cycle: SnapIntegratorCreate (reads the integrator's own options, needs
 * no DAE, so -help can list them) -> SnapIntegratorSetUp (consistent initial
 * values, far stop time) -> SnapIntegratorStep repeatedly (one accepted step
 * each; the caller observes the state and decides when to stop; dense output
 * on the last step by SnapIntegratorInterpolate) -> SnapIntegratorDestroy. */
#include <snapoff/dae.h>

typedef struct _p_SnapIntegrator *SnapIntegrator;
struct _p_SnapCheckpoint; /* include/snapoff/checkpoint.h */

/* Result of one call of SnapIntegratorStep. */
typedef struct {
  PetscReal t_prev, t; /* the accepted step covers [t_prev, t] [time] */
  PetscReal h;         /* its size [time] */
  PetscInt  order;     /* method order used on it */
  PetscBool failed;    /* the integrator cannot proceed; reason says why */
  char      reason[1024];
} SnapStepInfo;

typedef struct {
  PetscInt64 steps;          /* accepted steps */
  PetscInt64 err_test_fails; /* rejected by the local error test */
  PetscInt64 conv_fails;     /* rejected because the nonlinear solve failed */
  PetscInt64 newton_iters;
  PetscInt64 krylov_iters;
  PetscInt64 lin_conv_fails;
  PetscInt64 res_evals; /* residual evaluations made by the integrator */
  PetscInt64 jac_vecs;
  PetscInt64 pc_setups, pc_solves;
} SnapIntegratorStats;

typedef struct {
  PetscErrorCode (*setup)(SnapIntegrator, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop);
  PetscErrorCode (*step)(SnapIntegrator, SnapStepInfo *info);
  /* out = d^k Y/dt^k at t in the last accepted step (k = 0, 1) */
  PetscErrorCode (*interpolate)(SnapIntegrator, PetscReal t, PetscInt k, Vec out);
  /* the u block of out (each rank's first local block, layout [u | w_1 .. w_m])
   * = u(t), the rest of out left as it was; NULL: interpolate(t, 0) fills all.
   * For evaluations that need u only (the observers' light evaluations):
   * half the history vectors' length streamed */
  PetscErrorCode (*interpolate_u)(SnapIntegrator, PetscReal t, Vec out);
  PetscErrorCode (*getstats)(SnapIntegrator, SnapIntegratorStats *);
  /* saves or restores (SnapCheckpointLoading) the state reached after the
   * last accepted step, after a set-up with the initial state; NULL: the
   * integrator cannot be checkpointed */
  PetscErrorCode (*checkpoint)(SnapIntegrator, struct _p_SnapCheckpoint *);
  PetscErrorCode (*destroy)(SnapIntegrator);
  /* chooses the integrator's tolerances for a relative accuracy eps wanted
   * in F_p and W (-pull_accuracy; the type's calibrated rule, before the
   * set-up); NULL: the type has no rule */
  PetscErrorCode (*accuracy)(SnapIntegrator, PetscReal eps);
  /* -help: create the PETSc solver objects the integrator would use, with
   * their prefixes, and call their SetFromOptions so that PETSc lists their
   * options; NULL if it uses none (ida: SUNDIALS; gfmd: explicit) */
  PetscErrorCode (*solver_help)(SnapIntegrator);
} SnapIntegratorOps;

/* What a type offers (set by its constructor; asked, never the type name). */
typedef struct {
  PetscBool adaptive;      /* step size chosen by a local error test (else a fixed -X_dt) */
  PetscInt  max_internal;  /* most internal variables of the rheology it integrates; -1: any */
  PetscBool petsc_solvers; /* uses PETSc solver objects (then ops.solver_help lists their options) */
  PetscInt  dense_order;   /* highest time derivative ops.interpolate gives (ida: 2, zero where the step's
                              polynomial has a lower degree; gfmd, ts: 1); the pull's end-point quadrature
                              of the dissipation needs 2 (-pull_quadrature) */
} SnapIntegratorCaps;

struct _p_SnapIntegrator {
  char                type[64];
  SnapIntegratorOps   ops;
  SnapDAE             dae;
  PetscReal           rtol;              /* relative tolerance in use (for the summary) */
  SnapIntegratorStats stats0;            /* counts of the run before a restart (added by SnapIntegratorGetStats) */
  PetscBool           counters_restored; /* set by ops.checkpoint when it restored the type's own counters (then stats0 stays 0) */
  SnapIntegratorCaps  caps;
  void               *data;
};

PetscErrorCode SnapIntegratorRegisterAll(void);
PetscErrorCode SnapIntegratorRegister(const char name[], PetscErrorCode (*create)(SnapIntegrator));
PetscErrorCode SnapIntegratorTypes(char *buf, size_t len);
/* Creates the integrator and reads its options (a bad value is a PETSC_ERR_USER error). */
PetscErrorCode SnapIntegratorCreate(const char type[], SnapIntegrator *intg);
PetscErrorCode SnapIntegratorSetUp(SnapIntegrator intg, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop);
PetscErrorCode SnapIntegratorStep(SnapIntegrator intg, SnapStepInfo *info);
PetscErrorCode SnapIntegratorInterpolate(SnapIntegrator intg, PetscReal t, PetscInt k, Vec out);
PetscErrorCode SnapIntegratorInterpolateU(SnapIntegrator intg, PetscReal t, Vec out); /* u block only where the type can (else all) */
PetscErrorCode SnapIntegratorGetStats(SnapIntegrator intg, SnapIntegratorStats *stats);
PetscErrorCode SnapIntegratorDestroy(SnapIntegrator *intg);
/* Checkpoint of the integrator after an accepted step (its counters too):
 * saved, or restored after SnapIntegratorSetUp with the run's initial state.
 * SnapIntegratorCanCheckpoint: whether the type supports it. */
PetscErrorCode SnapIntegratorCheckpoint(SnapIntegrator intg, struct _p_SnapCheckpoint *ck);
PetscBool      SnapIntegratorCanCheckpoint(SnapIntegrator intg);
/* Tolerances from the relative accuracy eps wanted in F_p and W
 * (-pull_accuracy), before SnapIntegratorSetUp; a type without a rule is a
 * PETSC_ERR_USER error naming the option. */
PetscErrorCode SnapIntegratorSetAccuracy(SnapIntegrator intg, PetscReal eps);
/* Reads the option blocks of every registered integrator (for -help). */
PetscErrorCode SnapIntegratorOptionsHelp(void);
/* -help of a run with -integrator type: the PETSc solver options it uses. */
PetscErrorCode SnapIntegratorSolverHelp(const char type[]);

/* Implementations */
PetscErrorCode SnapIntegratorCreate_IDA(SnapIntegrator);
PetscErrorCode SnapIntegratorCreate_TS(SnapIntegrator);   /* src/integrator/ts.c */
PetscErrorCode SnapIntegratorCreate_GFMD(SnapIntegrator); /* src/integrator/gfmd.c: explicit reference, docs/gfmd.md */
