/* -mode pull: the dynamic pull-off (spec sections 5 and 6): a driver.
 *
 * 1. The relaxed force-free static state (u0, z0) from the static solver
 *    (include/snapoff/static.h); internal variables in equilibrium.
 * 2. The DAE F(t, Y, Ydot) = 0 of include/snapoff/dae.h with z(t) = z0 + vp t,
 *    integrated by the integrator chosen with -integrator, one accepted step
 *    at a time, until complete separation (every g >= gc: F = 0 exactly; the
 *    separation time by a bracketed root search on gmin(t) - gc inside the step).
 * 3. Every accepted step [t_prev, t] is handed to the registered observers
 *    (include/snapoff/observer.h, src/observe/, docs/observers.md) on the
 *    integrator's dense output: its end point, with -pull_quadrature gauss3
 *    the 3 Gauss-Legendre nodes of [t_prev, tend] (tend the separation time
 *    in the separation step; hermite: only the point at tend, the observers
 *    integrate from the step ends), then each observer's step call. What is observed (force and distance, W,
 *    crack tips, the events F maximum / rupture / separation, energies, CSV
 *    rows, snapshots, progress) lives in the observers; the summary is this
 *    driver's header (scene, z0), the observers' keys in their order, then the
 *    solver's counters.
 * If the integrator cannot proceed, the rows and a summary of what was reached
 * ("status": "failed") are still written, then the run stops with an error
 * that says where (t, d, F) and why. */
#include <snapoff/modes.h>
#include <snapoff/pull.h>
#include <snapoff/static.h>
#include <snapoff/integrator.h>
#include <snapoff/observer.h>
#include <snapoff/snapshot.h>
#include <snapoff/checkpoint.h>
#include <snapoff/output.h>
#include <snapoff/version.h>
#include <snapoff/checks.h>
#include <snapoff/geometry_report.h>
#include "pull_impl.h"
#include <stdio.h>
#include <string.h>
#include <signal.h>
#include <time.h>

/* -pull_snapshots, -pull_snapshots_format, -pull_snapshot_every: known
 * formats, each once; a series only with a writer that holds one; every
 * file's folder writable; the format's own refusals. */
static PetscErrorCode CheckSnapshotOptions(MPI_Comm comm, const SnapPullParams *p)
{
  PetscBool series = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCheck(p->snapshot_every >= 0, comm, PETSC_ERR_USER,
             "option -pull_snapshot_every: value %" PetscInt_FMT " is not allowed; must be >= 0 (0 = none)", p->snapshot_every);
  for (PetscInt k = 0; k < p->nsnapshot_formats; k++) {
    SnapSnapshotWriter w;
    PetscCall(SnapSnapshotWriterCreate("-pull_snapshots_format", p->snapshot_formats[k], p->snapshots, &w));
    for (PetscInt j = 0; j < k; j++) {
      PetscBool same;
      PetscCall(PetscStrcmp(p->snapshot_formats[j], p->snapshot_formats[k], &same));
      PetscCheck(!same, comm, PETSC_ERR_USER, "option -pull_snapshots_format: format '%s' is given twice", p->snapshot_formats[k]);
    }
    if (w->series) series = PETSC_TRUE;
    if (p->snapshots[0]) {
      for (PetscInt i = 0; i < SNAP_SNAPSHOT_MAXPATHS; i++) {
        char path[PETSC_MAX_PATH_LEN + 16];
        PetscCall(w->ops.path(p->snapshots, i, path, sizeof(path)));
        if (path[0]) PetscCall(SnapCheckWritable("-pull_snapshots", path));
      }
      if (w->ops.check) PetscCall(w->ops.check(comm, p->snapshots));
    }
    PetscCall(SnapSnapshotWriterDestroy(&w));
  }
  if (p->snapshot_every > 0) {
    PetscCheck(p->snapshots[0], comm, PETSC_ERR_USER, "option -pull_snapshot_every: needs -pull_snapshots PREFIX (and -pull_snapshots_format hdf5)");
    PetscCheck(series, comm, PETSC_ERR_USER,
               "option -pull_snapshot_every: none of the -pull_snapshots_format formats holds a series of snapshots; add hdf5 (e.g. "
               "-pull_snapshots_format csv,hdf5)");
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapPullParams *p)
{
  char types[256];

  PetscFunctionBegin;
  p->eta               = -1;
  p->output_dd         = 0;
  p->dmax              = 0;
  p->max_steps         = 1000000;
  p->progress          = 5;
  p->energy            = PETSC_TRUE;
  p->quadrature        = SNAP_PULL_QUAD_AUTO;
  p->snapshots[0]      = 0;
  p->nsnapshot_formats = 1;
  p->snapshot_every    = 0;
  PetscCall(PetscStrncpy(p->snapshot_formats[0], "csv", sizeof(p->snapshot_formats[0])));
  p->checkpoint[0]       = 0;
  p->restart[0]          = 0;
  p->checkpoint_interval = 600;
  p->stop_after          = 0;
  p->step_timing         = PETSC_FALSE;
  p->accuracy            = 0;
  p->error_estimate      = PETSC_FALSE;
  PetscCall(PetscStrncpy(p->integrator, scene->integrator, sizeof(p->integrator)));
  PetscCall(SnapIntegratorTypes(types, sizeof(types)));
  PetscOptionsBegin(comm, NULL, "Dynamic pull-off (-mode pull)", NULL);
  PetscCall(
      PetscOptionsString("-integrator", "Time integrator of the pull-off DAE", types, p->integrator, p->integrator, sizeof(p->integrator), NULL));
  PetscCall(PetscOptionsReal(
      "-reg_eta",
      "Snap-off regularisation: surface dashpot eta in F_u = eta du/dt + ... [stress*time/length]; 0: none (u algebraic); default 1e-4 k0 min(tau_R, "
      "gc/vp), k0 = pi E0/L the stiffness of the slowest mode, tau_R = shortest relaxation time min tau_i/(-d_i) of the internal variables",
      NULL, p->eta, &p->eta, NULL));
  PetscCall(PetscOptionsReal("-pull_output_dd", "CSV row interval in pulled distance d [length]; 0: one row per accepted step", NULL, p->output_dd,
                             &p->output_dd, NULL));
  PetscCall(PetscOptionsReal("-pull_dmax",
                             "Stop with an error if not separated after this pulled distance [length]; 0: 100 * 2.3 b_c^2/R0 + 20 gc (flat "
                             "punches: 100 times the relaxed continuum pulled distance to F_p, + 20 gc)",
                             NULL, p->dmax, &p->dmax, NULL));
  PetscCall(PetscOptionsInt("-pull_max_steps", "Accepted time steps at most", NULL, p->max_steps, &p->max_steps, NULL));
  PetscCall(PetscOptionsReal("-pull_progress", "Seconds between progress lines on stderr (0: none; -quiet also silences them) [s]", NULL, p->progress,
                             &p->progress, NULL));
  PetscCall(
      PetscOptionsBool("-pull_energy",
                       "Energies (stored elastic, interfacial, dissipated) in the CSV and summary, and the energy balance; costs 3m/2 FFT pairs "
                       "per accepted step (the dissipation rates and, -pull_quadrature hermite, their time derivatives at the step end; gauss3: "
                       "the rates at the 3 Gauss nodes; m internal variables) and 1 + m per CSV row",
                       NULL, p->energy, &p->energy, NULL));
  PetscCall(PetscOptionsString("-pull_snapshots",
                               "Write the fields at t = 0, at the force maximum and at final rupture (and every -pull_snapshot_every steps) to files "
                               "named PREFIX...: with -pull_snapshots_format csv (the default) x, u, g, sigma_int, sigma_el, sigma_el_inst, sigma_ve "
                               "to PREFIX_t0.csv, PREFIX_tmax.csv, PREFIX_rup.csv; with hdf5 PREFIX.h5 and PREFIX.xmf",
                               NULL, p->snapshots, p->snapshots, sizeof(p->snapshots), NULL));
  {
    char     *fmt[SNAP_SNAPSHOT_MAXFORMATS], help[1024], formats[256];
    PetscInt  nf = SNAP_SNAPSHOT_MAXFORMATS;
    PetscBool set;
    PetscCall(SnapSnapshotWriterTypes(formats, sizeof(formats)));
    snprintf(help, sizeof(help),
             "Formats of the -pull_snapshots files, a comma-separated list of %s (default csv): csv = PREFIX_t0.csv, PREFIX_tmax.csv, PREFIX_rup.csv "
             "(the line; "
             "2-D: the cut y = 0); hdf5 = PREFIX.h5, u, g, V'(g) and the internal variables on the whole interface, written in parallel, "
             "and its XDMF index PREFIX.xmf (ParaView)",
             formats);
    PetscCall(PetscOptionsStringArray("-pull_snapshots_format", help, NULL, fmt, &nf, &set));
    if (set) {
      PetscCheck(nf > 0, comm, PETSC_ERR_USER, "option -pull_snapshots_format: give one or more of %s", formats);
      p->nsnapshot_formats = 0;
      for (PetscInt k = 0; k < nf; k++) {
        PetscCall(PetscStrncpy(p->snapshot_formats[p->nsnapshot_formats++], fmt[k], sizeof(p->snapshot_formats[0])));
        PetscCall(PetscFree(fmt[k]));
      }
    }
  }
  PetscCall(PetscOptionsInt("-pull_snapshot_every",
                            "With -pull_snapshots and a format that holds a series (hdf5): also a snapshot at the end of every N-th accepted time "
                            "step [accepted steps]; 0: none",
                            NULL, p->snapshot_every, &p->snapshot_every, NULL));
  PetscCall(PetscOptionsString("-pull_checkpoint",
                               "Checkpoint FILE: the state after an accepted step and every observer's accumulators, written atomically every "
                               "-pull_checkpoint_interval seconds and on SIGTERM/SIGINT (continue with -pull_restart FILE)",
                               NULL, p->checkpoint, p->checkpoint, sizeof(p->checkpoint), NULL));
  PetscCall(PetscOptionsReal("-pull_checkpoint_interval", "Wall-clock seconds between checkpoints (0: after every accepted step) [s]", NULL,
                             p->checkpoint_interval, &p->checkpoint_interval, NULL));
  PetscCall(PetscOptionsString("-pull_restart", "Continue the pull from the checkpoint FILE written by -pull_checkpoint for the same scene", NULL,
                               p->restart, p->restart, sizeof(p->restart), NULL));
  PetscCall(PetscOptionsInt("-pull_stop_after_steps",
                            "Stop after this many accepted steps of the pull (counted from its start, also in a restarted run) as on SIGTERM: "
                            "checkpoint, summary with \"status\": \"interrupted\", exit status 143; needs -pull_checkpoint (tests of "
                            "restarts at a chosen step); 0: never",
                            NULL, p->stop_after, &p->stop_after, NULL));
  PetscCall(PetscOptionsBool("-pull_step_timing",
                             "Add the CPU time of the stepping loop to the summary: steps_cpu_s and observe_cpu_s [s], cpu_us_per_step and "
                             "cpu_us_per_later_step (without the first step) [us], observe_share (timings: they change from run to run)",
                             NULL, p->step_timing, &p->step_timing, NULL));
  PetscCall(PetscOptionsReal("-pull_accuracy",
                             "Relative accuracy wanted in F_p and W [dimensionless], 1e-4 to 0.1: the integrator's tolerances are chosen from it by "
                             "the rule of docs/convergence.md (-integrator ida); 0: the integrator's own tolerance options",
                             NULL, p->accuracy, &p->accuracy, NULL));
  PetscCall(PetscOptionsBool("-pull_error_estimate",
                             "With -pull_accuracy EPS: estimate the relative errors of F_p and W (summary Fp_err_est, W_err_est [dimensionless]) "
                             "by a second pull at EPS/10 from the same force-free state; takes 2.5-15x the pull's steps",
                             NULL, p->error_estimate, &p->error_estimate, NULL));
  {
    static const char *quads[] = {"auto", "hermite", "gauss3"};
    PetscCall(PetscOptionsEList(
        "-pull_quadrature",
        "Rule of the integrals over each accepted step (W = vp int F dt, the dissipation E_diss): hermite, the corrected trapezoid rule on the "
        "step ends h/2 (f0 + f1) + h^2/12 (f0' - f1') with the exact time derivatives (dF/dt from the cohesive curvature; the dissipation rates' "
        "from the dense output's second derivative: needs -integrator ida with -pull_energy), no evaluation inside the step; gauss3, the 3-point "
        "Gauss-Legendre rule on the dense output (3 evaluations of the whole state per step; the rule of sessions before 8); auto: hermite "
        "where the integrator's dense output has a second derivative (ida), else gauss3",
        NULL, quads, 3, quads[p->quadrature], &p->quadrature, NULL));
  }
  PetscOptionsEnd();
  {
    PetscBool set;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-reg_eta", &set));
    PetscCheck(!set || p->eta >= 0, comm, PETSC_ERR_USER, "option -reg_eta: value %g is not allowed; the surface dashpot must be >= 0",
               (double)p->eta);
  }
  PetscCheck(p->output_dd >= 0, comm, PETSC_ERR_USER, "option -pull_output_dd: value %g is not allowed; must be >= 0 (0 = every step)",
             (double)p->output_dd);
  PetscCheck(p->dmax >= 0, comm, PETSC_ERR_USER, "option -pull_dmax: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->dmax);
  PetscCheck(p->max_steps > 0, comm, PETSC_ERR_USER, "option -pull_max_steps: value %" PetscInt_FMT " is not allowed; must be > 0", p->max_steps);
  PetscCheck(p->progress >= 0, comm, PETSC_ERR_USER, "option -pull_progress: value %g is not allowed; must be >= 0", (double)p->progress);
  PetscCheck(p->checkpoint_interval >= 0, comm, PETSC_ERR_USER, "option -pull_checkpoint_interval: value %g is not allowed; must be >= 0 [s]",
             (double)p->checkpoint_interval);
  PetscCheck(p->accuracy == 0 || (p->accuracy >= 1e-4 && p->accuracy <= 0.1), comm, PETSC_ERR_USER,
             "option -pull_accuracy: value %g is not allowed; must be 0 (unset) or in [1e-4, 0.1], the range the tolerance rule is calibrated for "
             "(docs/convergence.md)",
             (double)p->accuracy);
  PetscCheck(!p->error_estimate || p->accuracy > 0, comm, PETSC_ERR_USER,
             "option -pull_error_estimate: needs -pull_accuracy EPS (the second pull runs at EPS/10)");
  PetscCheck(!p->error_estimate || !(p->checkpoint[0] || p->restart[0]), comm, PETSC_ERR_USER, "option -pull_error_estimate: not supported with %s",
             p->restart[0] ? "-pull_restart" : "-pull_checkpoint");
  PetscCheck(p->stop_after >= 0, comm, PETSC_ERR_USER, "option -pull_stop_after_steps: value %" PetscInt_FMT " is not allowed; must be >= 0",
             p->stop_after);
  PetscCheck(!p->stop_after || p->checkpoint[0], comm, PETSC_ERR_USER,
             "option -pull_stop_after_steps: needs -pull_checkpoint FILE (the stop writes the checkpoint)");
  if (p->checkpoint[0]) PetscCall(SnapCheckWritable("-pull_checkpoint", p->checkpoint));
  PetscCall(CheckSnapshotOptions(comm, p));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullOptionsHelp(const SnapScene *scene)
{
  SnapPullParams p;

  PetscFunctionBegin;
  PetscCall(SnapPullParamsFromOptions(PETSC_COMM_WORLD, scene, &p));
  PetscCall(SnapIntegratorOptionsHelp());
  PetscFunctionReturn(0);
}

/* Checks of the pull that need the model, made before anything is computed:
 * - the relaxation times: an arm faster than 1e-12 of the loading time g_c/v_p
 *   is relaxed to 1e-12 at every step (use its relaxed limit, -rheology
 *   elastic), and its rates E_i/tau_i overflow the energy integrals (-tau
 *   1e-300 ended in a non-finite E_diss after the CSV was opened);
 * - the output paths: the snapshots and the -static_state cache are files of
 *   their own, distinct from -output and -summary. */
static PetscErrorCode CheckPullSetUp(const SnapScene *scene, const SnapPullParams *pp, const SnapStaticParams *sp, SnapModel m)
{
  const MPI_Comm  comm = PETSC_COMM_WORLD;
  const PetscReal tl   = scene->gc / scene->vp;

  PetscFunctionBegin;
  /* (-ts_rtol, -ts_atol: checked by the ts integrator's constructor) */
  for (PetscInt i = 0; i < m->rheo->m; i++) {
    const PetscReal tr = SnapRheologyRelaxationTime(m->rheo, i);
    PetscCheck(tr >= 1e-12 * tl, comm, PETSC_ERR_USER,
               "option %s: value %g is not allowed here; the relaxation time %g of arm %" PetscInt_FMT
               " is below 1e-12 of the loading time g_c/v_p = %g, i.e. the solid is relaxed at every step (use -rheology elastic)",
               m->rheo->time_option, (double)m->rheo->time_value[i], (double)tr, i + 1, (double)tl);
  }
  {
    enum { NMAX = 4 + SNAP_SNAPSHOT_MAXFORMATS * SNAP_SNAPSHOT_MAXPATHS };
    char        snap[SNAP_SNAPSHOT_MAXFORMATS * SNAP_SNAPSHOT_MAXPATHS][PETSC_MAX_PATH_LEN + 16];
    const char *opts[NMAX]  = {"-summary", "-output", "-static_state", "-pull_checkpoint"};
    const char *paths[NMAX] = {scene->summary, scene->output, sp->state, pp->checkpoint};
    PetscInt    n = 4, ns = 0;
    for (PetscInt k = 0; k < pp->nsnapshot_formats && pp->snapshots[0]; k++) {
      SnapSnapshotWriter w;
      PetscCall(SnapSnapshotWriterCreate("-pull_snapshots_format", pp->snapshot_formats[k], pp->snapshots, &w));
      for (PetscInt i = 0; i < SNAP_SNAPSHOT_MAXPATHS; i++) {
        PetscCall(w->ops.path(pp->snapshots, i, snap[ns], sizeof(snap[ns])));
        if (!snap[ns][0]) continue;
        opts[n]    = "-pull_snapshots";
        paths[n++] = snap[ns++];
      }
      PetscCall(SnapSnapshotWriterDestroy(&w));
    }
    PetscCall(SnapCheckDistinctOutputs(n, opts, paths));
    if (pp->restart[0]) { /* the restart file may be the checkpoint file (continued), not another output */
      const char *ro[4] = {"-summary", "-output", "-static_state", "-pull_restart"}, *rp[4] = {scene->summary, scene->output, sp->state, pp->restart};
      PetscCall(SnapCheckDistinctOutputs(4, ro, rp));
    }
  }
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ the driver */

typedef struct {
  PetscBool state_loaded;                /* force-free state read from -static_state */
  PetscReal pairs_static;                /* transform pairs spent before the pull (static solver) */
  PetscReal ff_wall, ff_cpu;             /* start of the run to the force-free state [s] */
  PetscReal ff_solve_wall, ff_solve_cpu; /* the force-free solve alone (SnapStaticForceFree; CPU summed over the ranks) [s] */
  PetscInt  ff_newton, ff_krylov;        /* the static solver's iterations for it */
  PetscReal z0, ic_rms;
  /* counters of the run before a restart (0 in a fresh run), and the spectral
   * pairs at the start of this process's part of the pull */
  PetscReal       pairs_done, pairs_base;
  SnapDAECounters dc_done;
} PullRun;

/* CPU time of the stepping loop of this process (not checkpointed): all of it
 * and the part spent observing (SnapPullObserveStep), with the steps it took. */
typedef SnapPullTimes PullTimes;

PetscReal SnapPullProcessCPU(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts)) return 0;
  return (PetscReal)ts.tv_sec + 1e-9 * (PetscReal)ts.tv_nsec;
}

/* What the driver itself carries across a restart. */
typedef struct {
  PullRun      run;
  PetscInt     n;
  PetscReal    t_prev;
  SnapObsPoint end;
  SnapStepInfo si;
} DriverState;

/* The DAE counters and spectral pairs of the whole pull (a restarted run adds those before the checkpoint). */
static PetscErrorCode RunCounters(SnapObsCtx c, const PullRun *run, SnapDAECounters *dc, PetscReal *pairs)
{
  PetscFunctionBegin;
  PetscCall(SnapDAEGetCounters(c->dae, dc));
  dc->residual_evals += run->dc_done.residual_evals;
  dc->jac_vecs += run->dc_done.jac_vecs;
  dc->pc_setups += run->dc_done.pc_setups;
  dc->pc_solves += run->dc_done.pc_solves;
  dc->pc_refreshes += run->dc_done.pc_refreshes;
  dc->fft_pairs += run->dc_done.fft_pairs;
  *pairs = run->pairs_done + (SnapSpectralPairs(c->m->sp) - run->pairs_base);
  PetscFunctionReturn(0);
}

static PetscErrorCode Summary(const SnapScene *scene, SnapObsCtx c, const PullRun *run, const PullTimes *pt, const SnapPullEstimate *est,
                              PetscReal wall_static, PetscReal wall, const char *failure, int signal)
{
  SnapSummary         s;
  SnapIntegratorStats is;
  SnapDAECounters     dc;
  PetscReal           Fth, bth;
  PetscReal           pairs = 0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&is, sizeof(is)));
  PetscCall(SnapIntegratorGetStats(c->in, &is));
  PetscCall(RunCounters(c, run, &dc, &pairs));
  PetscCall(c->m->geo->ops.pulloff_theory(c->m->geo, c->m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  PetscCall(SnapSummaryCreate(&s));
  PetscCall(SnapSummaryString(s, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(SnapSummaryString(s, "mode", "pull"));
  PetscCall(SnapSummaryString(s, "status", failure ? "failed" : (signal ? "interrupted" : "separated")));
  if (failure) PetscCall(SnapSummaryString(s, "failure", failure));
  if (signal) PetscCall(SnapSummaryString(s, "interrupted_by", signal == SIGTERM ? "SIGTERM" : (signal == SIGINT ? "SIGINT" : "signal")));
  PetscCall(SnapSummaryString(s, "integrator", c->in->type));
  PetscCall(SnapSummaryString(s, "quadrature", c->hermite ? "hermite" : "gauss3"));
  PetscCall(SnapSummaryString(s, "geometry", scene->geometry));
  PetscCall(SnapSummaryString(s, "czm", scene->czm));
  PetscCall(SnapSummaryString(s, "rheology", scene->rheology));
  PetscCall(SnapSummaryString(s, "force_free_state", run->state_loaded ? "loaded" : "computed"));
  PetscCall(SnapSummaryReal(s, "R0", scene->R0));
  PetscCall(SnapSummaryReal(s, "L", scene->L));
  PetscCall(SnapSummaryReal(s, "dx", scene->dx));
  PetscCall(SnapSummaryInt(s, "N", scene->N));
  if (c->m->dim == 2) PetscCall(SnapSummaryInt(s, "dim", c->m->dim));
  PetscCall(SnapSummaryReal(s, "E0", scene->E0));
  PetscCall(SnapSummaryReal(s, "E1", scene->E1));
  PetscCall(SnapSummaryReal(s, "E_relaxed", c->m->rheo->E_relaxed));
  PetscCall(SnapSummaryReal(s, "E_instant", c->m->rheo->E_instant));
  PetscCall(SnapSummaryReal(s, "tau", scene->tau));
  PetscCall(SnapSummaryReal(s, "dgamma", scene->dgamma));
  PetscCall(SnapSummaryReal(s, "gc", scene->gc));
  PetscCall(SnapSummaryReal(s, "vp", scene->vp));
  PetscCall(SnapSummaryReal(s, "reg_eta", SnapDAEEta(c->dae)));
  PetscCall(SnapSummaryReal(s, "rtol", c->in->rtol));
  if (c->pp->accuracy > 0) PetscCall(SnapSummaryReal(s, "accuracy_requested", c->pp->accuracy));
  PetscCall(SnapSummaryReal(s, "z0", run->z0));
  PetscCall(SnapSummaryReal(s, "ic_residual_rms", run->ic_rms));
  PetscCall(SnapSummaryReal(s, "Fp_static_theory", Fth));
  /* flat punches: both adiabatic limits (v_p -> 0: E_relaxed, v_p -> inf: E_instant) and the face */
  PetscCall(SnapGeometryReportFace(c->m, s));
  PetscCall(SnapGeometryReportTheory(c->m->geo, c->m->rheo->E_relaxed, scene->dgamma, "_relaxed", s));
  PetscCall(SnapGeometryReportTheory(c->m->geo, c->m->rheo->E_instant, scene->dgamma, "_instant", s));
  /* the observables, in the observers' order */
  PetscCall(SnapObserversFinish(c, s));
  if (c->pp->error_estimate && !failure && !signal) PetscCall(SnapPullEstimateSummary(est, c->Fmax, c->W, s));
  /* the solver's counters */
  PetscCall(SnapSummaryInt(s, "steps", is.steps));
  PetscCall(SnapSummaryInt(s, "rejected_steps", is.err_test_fails + is.conv_fails));
  PetscCall(SnapSummaryInt(s, "err_test_fails", is.err_test_fails));
  PetscCall(SnapSummaryInt(s, "conv_fails", is.conv_fails));
  PetscCall(SnapSummaryInt(s, "newton_iters", is.newton_iters));
  PetscCall(SnapSummaryInt(s, "krylov_iters", is.krylov_iters));
  PetscCall(SnapSummaryInt(s, "lin_conv_fails", is.lin_conv_fails));
  PetscCall(SnapSummaryInt(s, "residual_evals", dc.residual_evals));
  PetscCall(SnapSummaryInt(s, "jac_vecs", dc.jac_vecs));
  /* the observers' dense-output evaluations (a restart continues the checkpoint's counts) */
  PetscCall(SnapSummaryInt(s, "dense_output_evals", (PetscInt)c->n_evals));
  PetscCall(SnapSummaryInt(s, "dense_output_evals_light", (PetscInt)c->n_evals_light));
  PetscCall(SnapSummaryInt(s, "pc_setups", dc.pc_setups));
  PetscCall(SnapSummaryInt(s, "pc_solves", dc.pc_solves));
  PetscCall(SnapSummaryInt(s, "pc_refreshes", dc.pc_refreshes));
  {
    SnapContactStats cs;
    PetscCall(SnapContactGetStats(SnapDAEContact(c->dae), &cs));
    PetscCall(SnapSummaryString(s, "contact_pc_type", SnapContactPCType(SnapDAEContact(c->dae))));
    PetscCall(SnapSummaryInt(s, "pc_factorisations", (PetscInt)cs.factorisations));
    PetscCall(SnapSummaryInt(s, "pc_fallbacks", (PetscInt)cs.fallbacks));
    PetscCall(SnapSummaryInt(s, "pc_basis_builds", (PetscInt)cs.basis_builds));
    PetscCall(SnapSummaryInt(s, "pc_basis_rescales", (PetscInt)cs.basis_rescales));
    PetscCall(SnapSummaryInt(s, "pc_blocks_recomputed", (PetscInt)cs.blocks_recomputed));
    PetscCall(SnapSummaryInt(s, "pc_blocks_reused", (PetscInt)cs.blocks_reused));
    PetscCall(SnapSummaryInt(s, "pc_rank", cs.rank));
    PetscCall(SnapSummaryInt(s, "zone_max", cs.zone_max));
    PetscCall(SnapSummaryReal(s, "krylov_per_newton", is.newton_iters > 0 ? (PetscReal)is.krylov_iters / (PetscReal)is.newton_iters : 0.0));
  }
  PetscCall(SnapSummaryReal(s, "fft_pairs", pairs));
  PetscCall(SnapSummaryReal(s, "fft_pairs_dae", dc.fft_pairs));
  PetscCall(SnapSummaryReal(s, "fft_pairs_static", run->pairs_static));
  PetscCall(SnapSummaryReal(s, "forcefree_wall_s", run->ff_wall));
  PetscCall(SnapSummaryReal(s, "forcefree_cpu_s", run->ff_cpu));
  PetscCall(SnapSummaryReal(s, "forcefree_solve_wall_s", run->ff_solve_wall)); /* the solve alone: without start-up, model and plans */
  PetscCall(SnapSummaryReal(s, "forcefree_solve_cpu_s", run->ff_solve_cpu));
  PetscCall(SnapSummaryInt(s, "forcefree_newton_iters", run->ff_newton));
  PetscCall(SnapSummaryInt(s, "forcefree_krylov_iters", run->ff_krylov));
  PetscCall(SnapSummaryReal(s, "fft_pairs_pull", pairs - run->pairs_static));
  PetscCall(SnapSummaryReal(s, "fft_pairs_dae_per_step", is.steps > 0 ? (PetscReal)dc.fft_pairs / (PetscReal)is.steps : 0.0));
  PetscCall(SnapSummaryReal(s, "residual_evals_per_step", is.steps > 0 ? (PetscReal)dc.residual_evals / (PetscReal)is.steps : 0.0));
  if (c->pp->step_timing) {
    /* the stepping loop's CPU summed over the ranks, as cpu_s; per step of this process's part of the pull */
    PetscReal loc[2] = {pt->loop_cpu, pt->obs_cpu}, all[2];
    PetscCall(MPIU_Allreduce(loc, all, 2, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
    PetscCall(SnapSummaryReal(s, "steps_cpu_s", all[0]));
    PetscCall(SnapSummaryReal(s, "observe_cpu_s", all[1]));
    PetscCall(SnapSummaryReal(s, "cpu_us_per_step", pt->steps > 0 ? 1e6 * all[0] / (PetscReal)pt->steps : 0.0));
    {
      PetscReal f = 0;
      PetscCall(MPIU_Allreduce(&pt->first_cpu, &f, 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
      PetscCall(SnapSummaryReal(s, "cpu_us_per_later_step", pt->steps > 1 ? 1e6 * (all[0] - f) / (PetscReal)(pt->steps - 1) : 0.0));
    }
    PetscCall(SnapSummaryReal(s, "observe_share", all[0] > 0 ? all[1] / all[0] : 0.0));
  }
  PetscCall(SnapSummaryReal(s, "wall_static_s", wall_static));
  PetscCall(SnapSummaryReal(s, "wall_s", wall));
  PetscCall(SnapSummaryCPU(s, PETSC_COMM_WORLD));
  PetscCall(SnapSummaryWrite(s, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SnapSummaryDestroy(&s));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullQuadratureHermite(const SnapPullParams *p, SnapIntegrator in, PetscBool *hermite)
{
  PetscFunctionBegin;
  switch (p->quadrature) {
  case SNAP_PULL_QUAD_HERMITE:
    PetscCheck(!p->energy || in->caps.dense_order >= 2, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "-pull_quadrature hermite: the dissipation's end-point rule needs the second time derivative of the dense output, which "
               "-integrator %s does not give; use -pull_quadrature gauss3 (or auto), or -pull_energy false",
               in->type);
    *hermite = PETSC_TRUE;
    break;
  case SNAP_PULL_QUAD_GAUSS3:
    *hermite = PETSC_FALSE;
    break;
  default:
    *hermite = in->caps.dense_order >= 2 ? PETSC_TRUE : PETSC_FALSE;
  }
  PetscFunctionReturn(0);
}

/* Separation time inside [a, b] (separated at b, not at a): the root of
 * f(t) = gmin(t) - gc, fa = f(a) < 0 <= fb = f(b), by the Illinois variant
 * of regula falsi (always bracketed; superlinear where gmin(t) is smooth,
 * and it is near the separation: one last point leaves the cohesive range),
 * to 1e-14 of t as the bisection it replaces (session 8: 6-10 dense-output
 * evaluations instead of ~47, 12 % of all evaluations of a pull at
 * v_p = 0.1). */
static PetscErrorCode SeparationTime(SnapObsCtx c, PetscReal a, PetscReal fa, PetscReal b, PetscReal fb, PetscReal *ts)
{
  const PetscReal gc   = c->m->czm->gc;
  PetscInt        side = 0;
  SnapObsPoint    r;

  PetscFunctionBegin;
  for (PetscInt it = 0; it < 100 && b - a > 1e-14 * PetscMax(1.0, b); it++) {
    PetscReal x = (fb - fa != 0) ? (a * fb - b * fa) / (fb - fa) : 0.5 * (a + b), fx;
    if (!(x > a && x < b)) x = 0.5 * (a + b);
    PetscCall(SnapObsEvalLight(c, x, &r)); /* gmin and separated only */
    fx = r.gmin - gc;
    if (r.separated) {
      b  = x;
      fb = fx;
      if (side == 1) fa *= 0.5; /* Illinois: the end kept twice in a row is halved */
      side = 1;
    } else {
      a  = x;
      fa = fx;
      if (side == -1) fb *= 0.5;
      side = -1;
    }
  }
  *ts = b;
  PetscFunctionReturn(0);
}

/* One accepted step [t_prev, si.t] through the observers: the end point,
 * the separation time if it separated in the step, the Gauss nodes of the
 * integration interval [t_prev, tend] (gauss3) or its right end qend
 * (hermite), then each observer's step call. */
static PetscLogEvent SNAP_Observe = 0;

PetscErrorCode SnapPullObserveStep(SnapObsCtx c)
{
  PetscFunctionBegin;
  c->start = c->end; /* the last step's end (not separated): where this step starts */
  if (!SNAP_Observe) PetscCall(PetscLogEventRegister("SnapObserve", PETSC_VIEWER_CLASSID, &SNAP_Observe));
  PetscCall(PetscLogEventBegin(SNAP_Observe, 0, 0, 0, 0));
  PetscCall(SnapObsEval(c, c->si.t, SNAP_POINT_END, &c->end));
  PetscCall(SnapObserversPoint(c, &c->end));
  c->tend = c->si.t;
  if (c->end.separated && !c->separated) {
    const PetscReal gc = c->m->czm->gc;
    PetscCall(SeparationTime(c, c->t_prev, PetscMin(c->start.gmin - gc, 0.0), c->si.t, c->end.gmin - gc, &c->t_sep));
    c->separated = PETSC_TRUE;
    c->tend      = c->t_sep;
  }
  if (c->tend > c->t_prev && c->hermite) { /* the quadrature's right end: no points inside the step */
    if (c->tend < c->si.t) PetscCall(SnapObsEval(c, c->tend, SNAP_POINT_OTHER, &c->qend));
    else c->qend = c->end;
  } else if (c->tend > c->t_prev) {
    for (PetscInt k = 0; k < 3; k++) {
      SnapObsPoint p;
      PetscCall(SnapObsEval(c, c->t_prev + SnapObsGaussX[k] * (c->tend - c->t_prev), SNAP_POINT_GAUSS, &p));
      p.weight = SnapObsGaussW[k];
      PetscCall(SnapObserversPoint(c, &p));
    }
  }
  PetscCall(SnapObserversStep(c));
  PetscCall(PetscLogEventEnd(SNAP_Observe, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullStepLoop(SnapObsCtx c, PetscInt max_steps, PetscReal dmax, SnapPullTimes *pt, SnapPullAfterStep hook, void *hctx,
                                char failure[], size_t len, PetscBool *failed)
{
  PetscFunctionBegin;
  *failed = PETSC_FALSE;
  for (;;) {
    PetscBool stop = PETSC_FALSE;
    if (c->n >= max_steps) {
      snprintf(failure, len, "not separated after %" PetscInt_FMT " steps (-pull_max_steps) at t = %g, d = %g, F = %g", c->n, (double)c->end.t,
               (double)c->end.d, (double)c->end.F);
      *failed = PETSC_TRUE;
      break;
    }
    PetscCall(SnapIntegratorStep(c->in, &c->si));
    if (c->si.failed) {
      snprintf(failure, len, "integrator %s cannot proceed at t = %.10g, d = %.10g, F = %.10g: %s", c->in->type, (double)c->end.t, (double)c->end.d,
               (double)c->end.F, c->si.reason);
      *failed = PETSC_TRUE;
      break;
    }
    c->n++;
    if (pt) {
      const PetscReal o0 = SnapPullProcessCPU();
      PetscCall(SnapPullObserveStep(c));
      pt->obs_cpu += SnapPullProcessCPU() - o0;
      if (pt->steps + c->n == 1) pt->first_cpu = SnapPullProcessCPU() + pt->loop_cpu; /* loop_cpu holds minus the start */
    } else PetscCall(SnapPullObserveStep(c));
    c->t_prev = c->si.t;
    if (c->separated) break;
    if (c->end.d >= dmax * (1 - 1e-12)) {
      snprintf(failure, len, "not separated after pulling d = %g (-pull_dmax) at t = %g, F = %g", (double)c->end.d, (double)c->end.t,
               (double)c->end.F);
      *failed = PETSC_TRUE;
      break;
    }
    if (hook) PetscCall(hook(c, hctx, &stop));
    if (stop) break;
  }
  PetscFunctionReturn(0);
}

/* The scene's fingerprint in a checkpoint: every parameter the pull's
 * numbers depend on, one "name = value" line each (the first differing line
 * names the refusal of a restart file). Integrator options other than the
 * type and the tolerance are not in it. */
static PetscErrorCode Fingerprint(const SnapScene *scene, const SnapPullParams *pp, SnapModel m, SnapIntegrator in, PetscReal eta, PetscReal dmax,
                                  char *fp, size_t len)
{
  PetscMPIInt size;
  size_t      o = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
#define FP(...) o += (size_t)snprintf(fp + o, o < len ? len - o : 0, __VA_ARGS__)
  FP("geometry = %s\nczm = %s\nrheology = %s\nintegrator = %s\n", scene->geometry, scene->czm, scene->rheology, in->type);
  FP("N = %" PetscInt_FMT "\ndim = %" PetscInt_FMT "\nL = %.17g\ndx = %.17g\nR0 = %.17g\n", m->N, m->dim, (double)scene->L, (double)scene->dx,
     (double)scene->R0);
  if (m->geo->flat_face) FP("rho0 = %.17g\n", (double)SnapGeometryPunchSize(m->geo)); /* the punch size (curved tips: R0 above) */
  FP("E_relaxed = %.17g\nE_instant = %.17g\ninternal variables = %" PetscInt_FMT "\n", (double)m->rheo->E_relaxed, (double)m->rheo->E_instant,
     m->rheo->m);
  for (PetscInt i = 0; i < m->rheo->m; i++)
    FP("arm %" PetscInt_FMT " = %.17g %.17g %.17g %.17g %.17g\n", i + 1, (double)m->rheo->tau[i], (double)m->rheo->b[i], (double)m->rheo->c[i],
       (double)m->rheo->d[i], (double)m->rheo->a);
  FP("dgamma = %.17g\ngc = %.17g\nvp = %.17g\nreg_eta = %.17g\nrtol = %.17g\n", (double)scene->dgamma, (double)m->czm->gc, (double)scene->vp,
     (double)eta, (double)in->rtol);
  FP("pull_accuracy = %.17g\npull_quadrature = %d\n", (double)pp->accuracy, (int)pp->quadrature);
  FP("pull_dmax = %.17g\npull_output_dd = %.17g\npull_energy = %d\noutput = %s\nsnapshots = %s\nranks = %d\n", (double)dmax, (double)pp->output_dd,
     (int)pp->energy, scene->output[0] ? "yes" : "no", pp->snapshots[0] ? "yes" : "no", (int)size);
#undef FP
  PetscCheck(o < len, PETSC_COMM_SELF, PETSC_ERR_PLIB, "checkpoint fingerprint too long");
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullObsCtxAlloc(SnapObsCtx c)
{
  PetscFunctionBegin;
  PetscCall(VecDuplicate(c->Y0, &c->Y));
  PetscCall(VecDuplicate(c->Y0, &c->Yd));
  if (c->hermite && c->pp->energy) PetscCall(VecDuplicate(c->Y0, &c->Ydd));
  PetscCall(SnapModelCreateVec(c->m, &c->u));
  PetscCall(SnapModelCreateVec(c->m, &c->ud));
  PetscCall(SnapModelCreateVec(c->m, &c->gd));
  PetscCall(SnapModelCreateVec(c->m, &c->V));
  PetscCall(PetscMalloc2(c->m->Nside, &c->gfull, c->m->Nside, &c->gdfull)); /* the cut of the crack tips */
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullObsCtxFree(SnapObsCtx c)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(c->gfull, c->gdfull));
  PetscCall(VecDestroy(&c->Y));
  PetscCall(VecDestroy(&c->Yd));
  PetscCall(VecDestroy(&c->Ydd));
  PetscCall(VecDestroy(&c->u));
  PetscCall(VecDestroy(&c->ud));
  PetscCall(VecDestroy(&c->gd));
  PetscCall(VecDestroy(&c->V));
  PetscCall(VecDestroy(&c->Ymax));
  PetscCall(VecDestroy(&c->Yrup));
  PetscFunctionReturn(0);
}

/* The driver's hook after each step: signals, -pull_stop_after_steps and
 * the periodic checkpoint. A signal on any rank stops every rank after this
 * step; the checkpoint is due when any rank's clock says so: every rank takes
 * the same decision (the writing is collective), and writing one changes
 * nothing in the computation (docs/robustness.md section 10). */
static PetscErrorCode WriteCheckpoint(SnapObsCtx c, PullRun *run, const char fp[]);

typedef struct {
  const SnapPullParams *pp;
  SnapObsCtx            c;
  PullRun              *run;
  const char           *fp;
  PetscLogDouble        tck; /* wall clock of the last checkpoint */
  int                   sig; /* the signal that stopped the loop (0: none) */
} AfterStepCtx;

static PetscErrorCode AfterStep(SnapObsCtx c, void *ctx, PetscBool *stop)
{
  AfterStepCtx         *a   = (AfterStepCtx *)ctx;
  const SnapPullParams *pp  = a->pp;
  PetscLogDouble        now = 0;
  int                   mine[2], all[2];

  PetscFunctionBegin;
  if (pp->checkpoint[0]) PetscCall(PetscTime(&now));
  mine[0] = SnapOutputPendingSignal();
  if (!mine[0] && pp->stop_after && c->n == pp->stop_after) mine[0] = SIGTERM; /* -pull_stop_after_steps: as if SIGTERM had come in this step */
  mine[1] = pp->checkpoint[0] && now - a->tck >= pp->checkpoint_interval;
  PetscCallMPI(MPI_Allreduce(mine, all, 2, MPI_INT, MPI_MAX, PETSC_COMM_WORLD));
  a->sig = all[0];
  if (pp->checkpoint[0] && (a->sig || all[1])) {
    PetscCall(WriteCheckpoint(c, a->run, a->fp));
    a->tck = now;
  }
  *stop = a->sig ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Writes the checkpoint: the driver's state, the initial state, the
 * integrator's, the DAE's (its preconditioner) and every observer's. */
static PetscErrorCode WriteCheckpoint(SnapObsCtx c, PullRun *run, const char fp[])
{
  SnapCheckpoint ck;
  DriverState    ds;
  PetscReal      pairs;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&ds, sizeof(ds)));
  ds.run = *run;
  PetscCall(RunCounters(c, run, &ds.run.dc_done, &pairs));
  ds.run.pairs_done = pairs;
  ds.run.pairs_base = 0;
  ds.n              = c->n;
  ds.t_prev         = c->t_prev;
  ds.end            = c->end;
  ds.si             = c->si;
  PetscCall(SnapCheckpointCreate(PETSC_COMM_WORLD, &ck));
  PetscCall(SnapCheckpointBytes(ck, "pull.driver", sizeof(ds), &ds));
  PetscCall(SnapCheckpointVec(ck, "pull.Y0", c->Y0));
  PetscCall(SnapCheckpointVec(ck, "pull.Yd0", c->Yd0));
  PetscCall(SnapIntegratorCheckpoint(c->in, ck));
  PetscCall(SnapDAECheckpoint(c->dae, ck));
  PetscCall(SnapObserversCheckpoint(c, ck));
  PetscCall(SnapCheckpointWrite(ck, "-pull_checkpoint", c->pp->checkpoint, fp));
  PetscCall(SnapCheckpointDestroy(&ck));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeRun_Pull(const SnapScene *scene)
{
  SnapPullParams       pp;
  SnapStaticParams     sp;
  SnapModel            m;
  SnapStatic           st;
  SnapIntegrator       in;
  SnapDAE              dae;
  struct _p_SnapObsCtx cx;
  SnapObsCtx           c = &cx;
  PullRun              run;
  PullTimes            pt = {0, 0, 0, 0};
  DriverState          ds;
  SnapPullEstimate     est;
  SnapCheckpoint       ckin = NULL;
  Vec                  u0, Y0, Yd0;
  PetscReal            eta, dmax, Fth, bth;
  PetscLogDouble       t0, t1, tck;
  PetscBool            failed        = PETSC_FALSE;
  char                 failure[2600] = "", *fp = NULL;
  const char          *cols[SNAP_OBS_MAX * SNAP_OBS_MAXCOL];
  PetscInt             ncol;
  PetscLogStage        stage;
  int                  sig   = 0;
  const size_t         fplen = 8192;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscMemzero(&run, sizeof(run)));
  PetscCall(PetscMemzero(&ds, sizeof(ds)));
  /* every option first */
  PetscCall(SnapSceneCheckRoom(PETSC_COMM_WORLD, scene));
  PetscCall(SnapPullParamsFromOptions(PETSC_COMM_WORLD, scene, &pp));
  PetscCall(SnapStaticParamsFromOptions(PETSC_COMM_WORLD, &sp));
  PetscCall(SnapIntegratorCreate(pp.integrator, &in));
  if (pp.accuracy > 0) PetscCall(SnapIntegratorSetAccuracy(in, pp.accuracy));
  PetscCheck(!(pp.checkpoint[0] || pp.restart[0]) || SnapIntegratorCanCheckpoint(in), PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option %s: not supported with -integrator %s (use ida or gfmd)", pp.restart[0] ? "-pull_restart" : "-pull_checkpoint", in->type);
  PetscCall(SnapModelCreate(scene, &m));
  PetscCall(CheckPullSetUp(scene, &pp, &sp, m)); /* before SnapStaticCreate reads -static_state */
  PetscCall(SnapStaticCreate(m, &sp, &st));
  if (pp.eta >= 0) eta = pp.eta;
  else eta = 1e-4 * m->k0 * SnapModelPhysicalTimeScale(m, scene->vp);
  PetscCall(m->geo->ops.pulloff_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  {
    PetscReal ds;
    PetscCall(SnapGeometryDScale(m->geo, m->rheo->E_relaxed, scene->dgamma, &ds));
    dmax = pp.dmax > 0 ? pp.dmax : 100.0 * ds + 20.0 * scene->gc;
  }
  if (pp.checkpoint[0] || pp.restart[0]) {
    PetscCall(PetscMalloc1(fplen, &fp));
    PetscCall(Fingerprint(scene, &pp, m, in, eta, dmax, fp, fplen));
  }
  if (pp.restart[0]) {
    /* a checkpoint of another scene is refused here, before anything is computed or written */
    PetscCall(SnapCheckpointRead(PETSC_COMM_WORLD, "-pull_restart", pp.restart, fp, &ckin));
    PetscCall(SnapCheckpointBytes(ckin, "pull.driver", sizeof(ds), &ds));
    run = ds.run;
  }

  /* 1. relaxed force-free state (a restart has it in the checkpoint) */
  PetscCall(SnapModelCreateVec(m, &u0));
  if (!ckin) {
    PetscLogDouble w0, w1;
    PetscReal      c0, c1;
    PetscCall(SnapCPUSeconds(PETSC_COMM_WORLD, &c0));
    PetscCall(PetscTime(&w0));
    PetscCall(SnapStaticForceFree(st, u0, &run.z0));
    PetscCall(PetscTime(&w1));
    PetscCall(SnapCPUSeconds(PETSC_COMM_WORLD, &c1));
    run.ff_solve_wall = (PetscReal)(w1 - w0);
    run.ff_solve_cpu  = c1 - c0;
  }
  PetscCall(PetscTime(&t1));
  if (!ckin) PetscCall(SnapCPUSeconds(PETSC_COMM_WORLD, &run.ff_cpu));

  /* 2. DAE, consistent initial values, integrator */
  PetscCall(SnapDAECreate(m, run.z0, scene->vp, eta, &dae));
  PetscCall(SnapDAECreateState(dae, &Y0));
  PetscCall(VecDuplicate(Y0, &Yd0));
  if (!ckin) {
    PetscCall(SnapDAEInitialState(dae, u0, Y0, Yd0, &run.ic_rms));
    PetscCheck(run.ic_rms <= 10.0 * sp.rtol * m->czm->sigma_c, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
               "initial values not consistent: RMS of F_u(0, Y0, Ydot0) = %g > 10 * static_rtol * sigma_c = %g", (double)run.ic_rms,
               (double)(10.0 * sp.rtol * m->czm->sigma_c));
  } else {
    PetscCall(SnapCheckpointVec(ckin, "pull.Y0", Y0));
    PetscCall(SnapCheckpointVec(ckin, "pull.Yd0", Yd0));
  }
  PetscCall(SnapIntegratorSetUp(in, dae, 0.0, Y0, Yd0, dmax / scene->vp));
  if (ckin) { /* the state at the checkpoint: the integrator's, and the DAE's preconditioner */
    PetscCall(SnapIntegratorCheckpoint(in, ckin));
    PetscCall(SnapDAECheckpoint(dae, ckin));
  }

  /* 3. the observers */
  PetscCall(PetscMemzero(c, sizeof(*c)));
  c->mode       = SNAP_OBS_PULL;
  c->scene      = scene;
  c->pp         = &pp;
  c->m          = m;
  c->dae        = dae;
  c->in         = in;
  c->vp         = scene->vp;
  c->z0         = run.z0;
  c->wall_start = (PetscReal)t1;
  c->Y0         = Y0;
  c->Yd0        = Yd0;
  PetscCall(SnapPullQuadratureHermite(&pp, in, &c->hermite));
  PetscCall(SnapPullObsCtxAlloc(c));
  PetscCall(SnapObserversSetUp(c));
  PetscCall(SnapObserversColumns(c, SNAP_OBS_MAX * SNAP_OBS_MAXCOL, cols, &ncol));
  if (!ckin) {
    run.pairs_static = SnapSpectralPairs(m->sp);
    run.ff_wall      = (PetscReal)(t1 - t0);
    PetscCall(SnapStaticCounters(st, &run.ff_newton, &run.ff_krylov));
    run.state_loaded = SnapStaticForceFreeLoaded(st);
  }

  /* Every component is set up now (the integrator read its options, e.g. the
   * TS ones in TSSetFromOptions, and checked its stability condition; the
   * -static_state file was read and checked): an option nobody read stops the
   * run here, and only now are files created. The force-free state cost ~1 s
   * at R0 = 1 before these checks; a -static_state cache it saved is valid
   * whatever happens next. */
  PetscCall(SnapOptionsCheckUnused(PETSC_COMM_WORLD, scene));
  if (scene->output[0]) PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, ncol, &c->csv));
  /* after the checks: a refusal is the only line on stderr */
  if (!scene->quiet) {
    if (ckin)
      PetscCall(PetscFPrintf(PETSC_COMM_WORLD, stderr,
                             "pull: restarting from %s at step %" PetscInt_FMT ", t = %.10g, d = %.10g; integrating with %s\n", pp.restart, ds.n,
                             (double)ds.t_prev, (double)(scene->vp * ds.t_prev), in->type));
    else
      PetscCall(PetscFPrintf(PETSC_COMM_WORLD, stderr, "pull: force-free state z0 = %.10g in %.1f s; eta = %g; integrating with %s\n", (double)run.z0,
                             (double)(t1 - t0), (double)eta, in->type));
  }

  /* 4. the pull. Before the first step the dense output is not available:
   * the initial state is observed directly. A restart continues the
   * observers' accumulators (and the CSV rows) from the checkpoint. */
  PetscCall(PetscLogStageRegister("Pull", &stage));
  PetscCall(PetscLogStagePush(stage));
  if (ckin) {
    PetscCall(SnapObserversCheckpoint(c, ckin));
    PetscCall(SnapCheckpointDestroy(&ckin));
    c->n           = ds.n;
    c->t_prev      = ds.t_prev;
    c->end         = ds.end;
    c->end.id      = -1; /* not a loaded state */
    c->si          = ds.si;
    run.pairs_base = SnapSpectralPairs(m->sp);
  } else {
    SnapObsPoint p0;
    PetscCall(SnapObsEvalInitial(c, &p0));
    c->end = p0;
    PetscCall(SnapObserversPoint(c, &p0));
  }
  /* With -pull_checkpoint, SIGTERM and SIGINT from here on let the step
   * finish, then the checkpoint, the summary ("status": "interrupted") and the
   * rows so far are written, and the process ends by the signal. Without it
   * a signal ends the run at once and leaves every earlier output file as it
   * was (docs/robustness.md section 5). */
  if (pp.checkpoint[0]) SnapOutputDeferSignals(PETSC_TRUE);
  PetscCall(PetscTime(&tck));
  {
    AfterStepCtx as = {&pp, c, &run, fp, tck, 0};
    pt.steps        = -c->n;
    pt.loop_cpu     = -SnapPullProcessCPU();
    PetscCall(SnapPullStepLoop(c, pp.max_steps, dmax, &pt, AfterStep, &as, failure, sizeof(failure), &failed));
    sig = as.sig;
  }
  pt.loop_cpu += SnapPullProcessCPU();
  pt.steps += c->n;
  PetscCall(PetscLogStagePop());
  c->interrupted = sig ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscMemzero(&est, sizeof(est)));
  if (pp.error_estimate && !failed && !sig) {
    /* the second pull: its transform pairs are not the run's (pairs_base),
     * and it overwrote the model's loaded state (cur_id) */
    const PetscReal pairs0 = SnapSpectralPairs(m->sp);
    PetscCall(SnapPullErrorEstimate(scene, &pp, m, run.z0, eta, Y0, Yd0, dmax, &est));
    run.pairs_base += SnapSpectralPairs(m->sp) - pairs0;
    c->cur_id = -2;
  }
  {
    PetscLogDouble t2;
    PetscCall(PetscTime(&t2));
    PetscCall(Summary(scene, c, &run, &pt, &est, (PetscReal)(t1 - t0), (PetscReal)(t2 - t0), failed ? failure : NULL, sig));
  }
  /* the series last: the summary, written in one piece at the end, is the
   * output a full disk is most likely to stop; if it fails, the earlier CSV
   * stays too (main() removes the unfinished one) */
  PetscCall(SnapCSVClose(&c->csv));
  /* exit status 128 + signal; a signal that came after the last step ends
   * the process the same way, its outputs complete */
  if (!sig) {
    int mine = SnapOutputPendingSignal();
    PetscCallMPI(MPI_Allreduce(&mine, &sig, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD));
  }
  if (sig) SnapOutputEndBySignal(sig);
  SnapOutputDeferSignals(PETSC_FALSE);
  PetscCall(SnapObserversDestroy(c));
  PetscCall(PetscFree(fp));
  PetscCall(SnapPullObsCtxFree(c));
  PetscCall(VecDestroy(&Y0));
  PetscCall(VecDestroy(&Yd0));
  PetscCall(VecDestroy(&u0));
  PetscCall(SnapIntegratorDestroy(&in));
  PetscCall(SnapDAEDestroy(&dae));
  PetscCall(SnapStaticDestroy(&st));
  PetscCall(SnapModelDestroy(&m));
  PetscCheck(!failed, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "pull: %s", failure);
  PetscFunctionReturn(0);
}
