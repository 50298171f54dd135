#pragma once
/* Observers of a pull-off (issue 12 item 1; docs/observers.md): each
 * observable is a registered object, fed by the driver of -mode pull
 * (src/pull/pull.c) with the integrator's dense output of every accepted step,
 * and by the quasi-static continuation of -mode static (src/static/mode.c)
 * with one point per continuation height z (z in place of t).
 *
 * Life cycle of an observer (SnapObserverOps):
 *   setup   its CSV columns (they depend on the mode) and whether it is active
 *           in this run (an inactive one is never called again);
 *   point   every state the driver evaluates: the initial state (INIT), the
 *           end of each accepted step (END), with -pull_quadrature gauss3 the
 *           3-point Gauss-Legendre nodes of the step's integration interval
 *           [t_prev, tend] (GAUSS, with their weight; hermite: none, the
 *           integrals come from the step ends and ctx->qend), the rows of
 *           -pull_output_dd (ROW), and in static
 *           mode each continuation point (STATIC);
 *   step    after all points of a step: searches inside the step (the force
 *           maximum), rows, progress lines (pull only);
 *   fill    its CSV columns at a point (called by the rows observer);
 *   finish  its summary keys (pull only; the static summary is the solver's);
 *   checkpoint  saves or restores its accumulators (-pull_checkpoint).
 *
 * A point carries what every observer needs (t, d, z, F, dF/dt, gmin) and
 * computes the rest only on request and at most once per point: crack tips
 * (SnapObsTips: two gathers, no transform), stored energies (SnapObsEnergy:
 * 1 + m FFT pairs, m internal variables) and dissipation rates
 * (SnapObsDissipation: m/2 pairs, forward transforms only). A request on a point that is no longer the
 * loaded state re-evaluates the dense output at its time first.
 *
 * Adding an observable: one file src/observe/NAME.c with a
 * SnapObserverCreate_NAME(SnapObserver) filling obs->ops and obs->data, and
 * one line in SnapObserverRegisterAll (src/observe/registry.c); the order of
 * registration is the order of the CSV columns and of the summary keys. */
#include <snapoff/integrator.h>
#include <snapoff/pull.h>
#include <snapoff/output.h>

typedef enum { SNAP_OBS_PULL = 0, SNAP_OBS_STATIC = 1 } SnapObsMode;
typedef enum { SNAP_POINT_INIT, SNAP_POINT_END, SNAP_POINT_GAUSS, SNAP_POINT_ROW, SNAP_POINT_STATIC, SNAP_POINT_OTHER } SnapPointKind;

typedef struct {
  SnapPointKind kind;
  PetscInt      id;     /* serial number of the evaluation (which state is loaded) */
  PetscReal     t;      /* time (static: the height z) */
  PetscReal     d, z;   /* pulled distance, indenter height [length] */
  PetscReal     F;      /* force [stress*length] */
  PetscReal     dFdt;   /* dF/dt (static: 0) */
  PetscReal     gmin;   /* smallest gap */
  PetscReal     weight; /* GAUSS: quadrature weight times the interval length [time] */
  PetscBool     separated;
  /* on request */
  PetscBool have_tips, have_energy, have_diss, have_ddiss;
  PetscBool contact;
  PetscReal xl, xr, w, v, area; /* crack tips, width, crack speed, contact area */
  PetscReal E_el, E_int;        /* stored elastic and interfacial energy [stress*length^2] */
  PetscReal Pvisc, Preg;        /* dissipation rates of the rheology and of the dashpot eta */
  PetscReal dPvisc, dPreg;      /* their time derivatives (end-point quadrature, -pull_quadrature hermite) */
  PetscReal newton_total;       /* static: Newton iterations so far */
} SnapObsPoint;

typedef struct _p_SnapObserver   *SnapObserver;
typedef struct _p_SnapObsCtx     *SnapObsCtx;
typedef struct _p_SnapCheckpoint *SnapCheckpoint;

#define SNAP_OBS_MAXCOL 8
#define SNAP_OBS_MAX 32

typedef struct {
  PetscErrorCode (*setup)(SnapObserver, SnapObsCtx, PetscBool *active);
  PetscErrorCode (*point)(SnapObserver, SnapObsCtx, SnapObsPoint *);
  PetscErrorCode (*step)(SnapObserver, SnapObsCtx);
  PetscErrorCode (*fill)(SnapObserver, SnapObsCtx, SnapObsPoint *, PetscReal *values);
  PetscErrorCode (*finish)(SnapObserver, SnapObsCtx, SnapSummary);
  PetscErrorCode (*checkpoint)(SnapObserver, SnapObsCtx, SnapCheckpoint);
  PetscErrorCode (*destroy)(SnapObserver);
} SnapObserverOps;

struct _p_SnapObserver {
  char            type[64];
  SnapObserverOps ops;
  void           *data;
  PetscInt        ncol;                  /* set by setup */
  const char     *cols[SNAP_OBS_MAXCOL]; /* set by setup */
  PetscInt        col_rank;              /* columns are grouped by increasing rank; setup may change it (default: 10 x registration index) */
  PetscInt        col0;                  /* first column of the group in the row */
  PetscBool       active;
};

/* What the observers share: the run and the step being observed. */
struct _p_SnapObsCtx {
  SnapObsMode           mode;
  const SnapScene      *scene;
  const SnapPullParams *pp; /* pull only */
  SnapModel             m;
  SnapDAE               dae; /* pull only */
  SnapIntegrator        in;  /* pull only */
  PetscReal             vp, z0;
  SnapCSV               csv; /* opened by the driver from the columns of the active observers */
  /* the step: [t_prev, si.t]; tend = separation time if it separated in it, else si.t */
  PetscInt     n; /* accepted steps so far */
  SnapStepInfo si;
  PetscReal    t_prev, tend;
  PetscBool    separated; /* separated (in this step or before) */
  /* The quadrature of the integrals over a step (W, E_diss; -pull_quadrature):
   * hermite: the corrected trapezoid rule on the ends of [t_prev, tend],
   *   h/2 (f_0 + f_1) + h^2/12 (f'_0 - f'_1), with qend the point at tend
   *   (the END point, or the separation time); no GAUSS points;
   * gauss3: the 3 GAUSS points of [t_prev, tend]. */
  PetscBool    hermite;
  SnapObsPoint qend;
  SnapObsPoint start; /* the state at t_prev: the last step's END point (the INIT point before the first step) */
  PetscReal    t_sep;
  SnapObsPoint end; /* the state at si.t */
  /* shared by observers: the force maximum so far (events -> progress), the
   * states at the candidates (events -> snapshots; NULL without snapshots) */
  PetscReal Fmax;
  PetscReal W; /* work so far (force -> the error estimate of -pull_error_estimate) */
  Vec       Ymax, Yrup;
  PetscReal t_Ymax, t_Yrup;
  PetscInt  n_Ymax, n_Yrup; /* the accepted step they lie in (0: the initial state) */
  PetscReal wall_start;     /* wall clock at the start of the pull [s] */
  PetscBool interrupted;    /* stopped by a signal: the finish calls write no new files (snapshots) */
  /* loaded state and scratch (pull) */
  Vec        Y, Yd, Y0, Yd0, u, ud, gd, V;
  Vec        Ydd;            /* second time derivative of the dense output (hermite quadrature of the dissipation) */
  PetscReal *gfull, *gdfull; /* gathered cut (Nside values) of g and dg/dt: the crack tips */
  PetscInt   cur_id, next_id;
  PetscInt64 n_evals, n_evals_light; /* dense-output evaluations of this process: full (SnapObsEval), light (SnapObsEvalLight) */
  /* the observers */
  SnapObserver obs[SNAP_OBS_MAX];
  PetscInt     nobs;
};

PetscErrorCode SnapObserverRegister(const char name[], PetscErrorCode (*create)(SnapObserver));
PetscErrorCode SnapObserverRegisterAll(void);
/* Creates every registered observer in ctx (in registration order) and calls
 * their setup; ctx must be filled in before. */
PetscErrorCode SnapObserversSetUp(SnapObsCtx ctx);
/* Column names of the active observers, in order (at most ncolmax). */
PetscErrorCode SnapObserversColumns(SnapObsCtx ctx, PetscInt ncolmax, const char *cols[], PetscInt *ncol);
PetscErrorCode SnapObserversPoint(SnapObsCtx ctx, SnapObsPoint *p);
PetscErrorCode SnapObserversStep(SnapObsCtx ctx);
/* One CSV row of every active observer's columns at p (row holds ncol values). */
PetscErrorCode SnapObserversFill(SnapObsCtx ctx, SnapObsPoint *p, PetscReal *row);
PetscErrorCode SnapObserversFinish(SnapObsCtx ctx, SnapSummary s);
PetscErrorCode SnapObserversCheckpoint(SnapObsCtx ctx, SnapCheckpoint ck);
PetscErrorCode SnapObserversDestroy(SnapObsCtx ctx);
/* The observer of that type, NULL if none is active. */
SnapObserver SnapObserversFind(SnapObsCtx ctx, const char type[]);

/* Pull: the state at t inside the last accepted step (dense output), with t,
 * d, z, F, dF/dt, gmin, separated; the lazily computed parts empty. */
PetscErrorCode SnapObsEval(SnapObsCtx ctx, PetscReal t, SnapPointKind kind, SnapObsPoint *p);
/* Pull: the light evaluation for searches inside a step: the state Y at t
 * (not Yd), with t, d, z, F, gmin and separated only (dF/dt = 0, not
 * computed); about half the cost of SnapObsEval. F and gmin are bit-identical
 * to SnapObsEval's. p cannot be loaded later (its id is -1): evaluate the
 * point found by a search again with SnapObsEval. */
PetscErrorCode SnapObsEvalLight(SnapObsCtx ctx, PetscReal t, SnapObsPoint *p);
/* Pull: the initial state (Y0, Yd0 in ctx) as a point. */
PetscErrorCode SnapObsEvalInitial(SnapObsCtx ctx, SnapObsPoint *p);
/* The parts on request (each computed once per point). */
PetscErrorCode SnapObsTips(SnapObsCtx ctx, SnapObsPoint *p);
PetscErrorCode SnapObsEnergy(SnapObsCtx ctx, SnapObsPoint *p);
PetscErrorCode SnapObsDissipation(SnapObsCtx ctx, SnapObsPoint *p);
/* The time derivatives of the dissipation rates at p (dPvisc, dPreg): the
 * dense output's second derivative at p->t, m FFT pairs; pull only, not at
 * the initial point (no dense output before the first step). */
PetscErrorCode SnapObsDissipationDerivative(SnapObsCtx ctx, SnapObsPoint *p);
/* The corrected trapezoid rule on [a, b] of f with f_a, f'_a, f_b, f'_b:
 * h/2 (f_a + f_b) + h^2/12 (f'_a - f'_b), h = b - a; exact for cubics. */
static inline PetscReal SnapObsHermite(PetscReal h, PetscReal fa, PetscReal dfa, PetscReal fb, PetscReal dfb)
{
  return 0.5 * h * (fa + fb) + h * h / 12.0 * (dfa - dfb);
}
/* Loads the state (Y, Yd) as p's (p->t must be its time); p gets a new id. */
PetscErrorCode SnapObsLoadState(SnapObsCtx ctx, Vec Y, Vec Yd, SnapObsPoint *p);
/* Makes p's state the loaded one (ctx->Y, ctx->Yd, the model's g, s, c). */
PetscErrorCode SnapObsLoad(SnapObsCtx ctx, SnapObsPoint *p);

/* 3-point Gauss-Legendre rule on [0, 1] used for every integral over a step */
extern const PetscReal SnapObsGaussX[3], SnapObsGaussW[3];

/* Implementations (src/observe/), in registration order */
PetscErrorCode SnapObserverCreate_Force(SnapObserver);      /* t, d, z, F; W; the last state */
PetscErrorCode SnapObserverCreate_Tips(SnapObserver);       /* crack tips, width, speed; a_0, area_0 */
PetscErrorCode SnapObserverCreate_FMax(SnapObserver);       /* event: force maximum */
PetscErrorCode SnapObserverCreate_Rupture(SnapObserver);    /* event: final rupture (steepest dF/dd) */
PetscErrorCode SnapObserverCreate_Separation(SnapObserver); /* event: complete separation; gmin */
PetscErrorCode SnapObserverCreate_Steps(SnapObserver);      /* step size and order (pull); Newton count (static) */
PetscErrorCode SnapObserverCreate_Energy(SnapObserver);     /* energies, dissipation, balance */
PetscErrorCode SnapObserverCreate_Snapshots(SnapObserver);  /* field snapshots at t = 0, F max, rupture, every N steps */
PetscErrorCode SnapObserverCreate_Progress(SnapObserver);   /* progress lines on stderr */
PetscErrorCode SnapObserverCreate_Rows(SnapObserver);       /* the CSV rows */
