/* -mode pull: the dynamic pull-off (spec sections 5 and 6).
 *
 * 1. The relaxed force-free static state (u0, z0) from the static solver
 *    (include/snapoff/static.h); internal variables in equilibrium.
 * 2. The DAE F(t, Y, Ydot) = 0 of include/snapoff/dae.h with z(t) = z0 + vp t,
 *    integrated by the integrator chosen with -integrator, one accepted step
 *    at a time, until complete separation (every g >= gc: F = 0 exactly).
 * 3. After every accepted step [t_prev, t], from the integrator's dense output:
 *    - CSV rows at every step or at fixed intervals -pull_output_dd in d;
 *    - W += vp * integral of F dt over the step (3-point Gauss-Legendre on the
 *      interpolant; the separation step only up to the separation time);
 *    - the force maximum: where dF/dt changes sign inside a step, golden-
 *      section search on the interpolated F(t);
 *    - final rupture: the most negative dF/dd at the step points and the
 *      Gauss nodes, dF/dt = dx sum V''(g) (vp - du/dt) (exact, no
 *      differencing);
 *    - crack tips x_lc, x_rc (outermost g = g_peak, linear interpolation
 *      between grid points) and their speeds from the time derivative of that
 *      interpolation formula, dg/dt = vp - du/dt: v = -(dx_rc/dt - dx_lc/dt)/2;
 *    - energies (spec section 6, include/snapoff/dae.h): stored elastic energy
 *      E_el and interfacial energy E_int at the step end, the dissipation of the
 *      rheology and of the regularisation dashpot integrated over the step by
 *      the same 3-point Gauss rule as W; the balance
 *      W = (E_el - E_el(0)) + (E_int - E_int(0)) + E_diss closes up to the
 *      integration and quadrature error (-pull_energy false skips all this);
 *    - snapshots (-pull_snapshots PREFIX): the state is copied when a new force
 *      maximum or a steeper rupture slope is found, and PREFIX_t0.csv,
 *      PREFIX_tmax.csv, PREFIX_rup.csv are written from the copies at the end.
 * If the integrator cannot proceed, the rows and a summary of what was reached
 * ("status": "failed") are still written, then the run stops with an error
 * that says where (t, d, F) and why. */
#include <snapoff/modes.h>
#include <snapoff/pull.h>
#include <snapoff/static.h>
#include <snapoff/integrator.h>
#include <snapoff/version.h>
#include <snapoff/checks.h>
#include <stdio.h>
#include <string.h>

PetscErrorCode SnapPullParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapPullParams *p)
{
  char types[256];

  PetscFunctionBegin;
  p->eta          = -1;
  p->output_dd    = 0;
  p->dmax         = 0;
  p->max_steps    = 1000000;
  p->progress     = 5;
  p->energy       = PETSC_TRUE;
  p->snapshots[0] = 0;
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
  PetscCall(PetscOptionsReal("-pull_dmax", "Stop with an error if not separated after this pulled distance [length]; 0: 100 * 2.3 b_c^2/R0 + 20 gc",
                             NULL, p->dmax, &p->dmax, NULL));
  PetscCall(PetscOptionsInt("-pull_max_steps", "Accepted time steps at most", NULL, p->max_steps, &p->max_steps, NULL));
  PetscCall(PetscOptionsReal("-pull_progress", "Seconds between progress lines on stderr (0: none; -quiet also silences them) [s]", NULL, p->progress,
                             &p->progress, NULL));
  PetscCall(PetscOptionsBool("-pull_energy",
                             "Energies (stored elastic, interfacial, dissipated) in the CSV and summary, and the energy balance; costs 1 + 4m FFT "
                             "pairs per accepted step (m internal variables)",
                             NULL, p->energy, &p->energy, NULL));
  PetscCall(PetscOptionsString("-pull_snapshots",
                               "Write the fields x, u, g, sigma_int, sigma_el, sigma_el_inst, sigma_ve at t = 0, at the force maximum and at final "
                               "rupture to PREFIX_t0.csv, PREFIX_tmax.csv, PREFIX_rup.csv",
                               NULL, p->snapshots, p->snapshots, sizeof(p->snapshots), NULL));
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
  if (p->snapshots[0]) {
    static const char *suffix[3] = {"_t0.csv", "_tmax.csv", "_rup.csv"};
    for (PetscInt k = 0; k < 3; k++) {
      char path[PETSC_MAX_PATH_LEN + 16];
      PetscCheck(strlen(p->snapshots) + strlen(suffix[k]) < sizeof(path), comm, PETSC_ERR_USER, "option -pull_snapshots: value '%s' is too long",
                 p->snapshots);
      snprintf(path, sizeof(path), "%s%s", p->snapshots, suffix[k]);
      PetscCall(SnapCheckWritable("-pull_snapshots", path));
    }
  }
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

/* ------------------------------------------------------------ observation */

typedef struct {
  PetscReal t, d, F, dFdt, xl, xr, w, v, gmin;
  PetscReal area;        /* contact area (2-D; 1-D: contact length), with EV_TIPS */
  PetscReal E_el, E_int; /* stored elastic and interfacial energy (EV_ENERGY) [stress*length^2] */
  PetscReal Pvisc, Preg; /* dissipation rates of the rheology and of eta (EV_DISS) [stress*length^2/time] */
  PetscBool contact, separated;
} Rec;

/* what EvalAt computes beyond F, dF/dt and gmin */
enum { EV_TIPS = 1, EV_ENERGY = 2, EV_DISS = 4 };

typedef struct {
  SnapModel      m;
  SnapDAE        dae;
  SnapIntegrator in;
  Vec            Y, Yd, u, ud, gd, V;
  Vec            Ymax, Yrup; /* state copies at the candidates (snapshots only) */
  PetscReal     *gfull, *gdfull;
  PetscReal      vp;
  PetscBool      energy;
  PetscReal      pairs_static;         /* transform pairs spent before the pull (static solver) */
  PetscBool      state_loaded;         /* force-free state read from -static_state */
  PetscReal      ff_wall, ff_cpu;      /* start of the run to the force-free state [s] */
  PetscInt       ff_newton, ff_krylov; /* the static solver's iterations for it */
} Ctx;

/* Energy integrals of a time interval (or cumulative from t = 0). */
typedef struct {
  PetscReal W, Dvisc, Dreg;
} Acc;

typedef struct {
  Rec       max, rup, last, first, fin; /* first: t = 0; fin: the end (separation time, or last step) */
  Acc       acc;                        /* from 0 to fin.t */
  PetscReal dFdd_rup, t_sep;
  PetscBool have_max, separated;
} Results;

/* Crack tips and their speeds (SnapCrackTips, model.h). */
static void Tips(const PetscReal *g, const PetscReal *gd, PetscInt N, PetscReal dx, PetscReal L, PetscReal gp, Rec *r)
{
  SnapCrackTipInfo t;

  SnapCrackTips(g, gd, N, dx, L, gp, &t);
  r->contact = t.contact;
  r->xl      = t.xl;
  r->xr      = t.xr;
  r->w       = t.contact ? t.xr - t.xl : 0.0;
  r->v       = t.contact ? -0.5 * (t.vr - t.vl) : 0.0;
}

/* Observes the state (c->Y, c->Yd) at time t. */
static PetscErrorCode Observe(Ctx *c, PetscReal t, int what, Rec *r)
{
  SnapModel   m = c->m;
  Vec         v;
  PetscScalar s, cd;

  PetscFunctionBegin;
  PetscCall(SnapDAEGetU(c->dae, c->Y, &v));
  PetscCall(VecCopy(v, c->u));
  PetscCall(SnapDAERestoreU(c->dae, c->Y, &v));
  PetscCall(SnapDAEGetU(c->dae, c->Yd, &v));
  PetscCall(VecCopy(v, c->ud));
  PetscCall(SnapDAERestoreU(c->dae, c->Yd, &v));
  PetscCall(SnapModelInterface(m, SnapDAEHeight(c->dae, t), c->u));
  /* dg/dt = vp - du/dt */
  PetscCall(VecCopy(c->ud, c->gd));
  PetscCall(VecScale(c->gd, -1.0));
  PetscCall(VecShift(c->gd, c->vp));
  PetscCall(VecSum(m->s, &s));
  PetscCall(VecDot(m->c, c->gd, &cd));
  PetscCall(VecMin(m->g, NULL, &r->gmin));
  r->t         = t;
  r->d         = c->vp * t;
  r->F         = m->dA * PetscRealPart(s);
  r->dFdt      = m->dA * PetscRealPart(cd);
  r->separated = r->gmin >= m->czm->gc ? PETSC_TRUE : PETSC_FALSE;
  r->contact   = PETSC_FALSE;
  r->xl = r->xr = r->w = r->v = r->area = 0;
  r->E_el = r->E_int = r->Pvisc = r->Preg = 0;
  if (what & EV_ENERGY) {
    const PetscScalar *ga;
    PetscScalar       *va, sv;
    PetscCall(VecGetArrayRead(m->g, &ga));
    PetscCall(VecGetArray(c->V, &va));
    SnapCZMEval(m->czm, m->nlocal, ga, va, NULL, NULL);
    PetscCall(VecRestoreArray(c->V, &va));
    PetscCall(VecRestoreArrayRead(m->g, &ga));
    PetscCall(VecSum(c->V, &sv));
    r->E_int = m->dA * PetscRealPart(sv);
    PetscCall(SnapDAEStoredEnergy(c->dae, c->Y, &r->E_el));
  }
  if (what & EV_DISS) PetscCall(SnapDAEDissipationRate(c->dae, c->Y, c->Yd, &r->Pvisc, &r->Preg));
  if (what & EV_TIPS) {
    PetscCall(SnapSpectralGather(m->sp, m->g, c->gfull));
    PetscCall(SnapSpectralGather(m->sp, c->gd, c->gdfull));
    const PetscInt off = SnapModelCutOffset(m);
    Tips(c->gfull + off, c->gdfull + off, m->Nside, m->dx, m->L, m->czm->g_peak, r);
    r->area = SnapModelContactArea(m, c->gfull, m->czm->g_peak);
  }
  PetscFunctionReturn(0);
}

/* Everything asked for at time t inside the last accepted step (dense output);
 * leaves the state at t in c->Y, c->Yd. */
static PetscErrorCode EvalAt(Ctx *c, PetscReal t, int what, Rec *r)
{
  PetscFunctionBegin;
  PetscCall(SnapIntegratorInterpolate(c->in, t, 0, c->Y));
  PetscCall(SnapIntegratorInterpolate(c->in, t, 1, c->Yd));
  PetscCall(Observe(c, t, what, r));
  PetscFunctionReturn(0);
}

/* Candidates of the force maximum and of final rupture; c->Y must hold the
 * state at r->t (copied only when the candidate wins). */
static PetscErrorCode MaxCandidate(Ctx *c, Results *res, const Rec *r)
{
  PetscFunctionBegin;
  if (r->F > res->max.F) {
    res->max = *r;
    if (c->Ymax) PetscCall(VecCopy(c->Y, c->Ymax));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode RuptureCandidate(Ctx *c, Results *res, const Rec *r)
{
  PetscFunctionBegin;
  if (r->dFdt / c->vp < res->dFdd_rup) {
    res->dFdd_rup = r->dFdt / c->vp;
    res->rup      = *r;
    if (c->Yrup) PetscCall(VecCopy(c->Y, c->Yrup));
  }
  PetscFunctionReturn(0);
}

/* Integrals over [a, b] inside the last step by 3-point Gauss-Legendre on the
 * dense output: W = vp int F dt and the dissipation; with res the Gauss nodes
 * are also rupture candidates. */
static PetscErrorCode StepIntegrals(Ctx *c, PetscReal a, PetscReal b, Results *res, Acc *ia)
{
  const PetscReal gx[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417}, gw[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};
  Rec             r;

  PetscFunctionBegin;
  ia->W = ia->Dvisc = ia->Dreg = 0;
  if (!(b > a)) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < 3; k++) {
    PetscCall(EvalAt(c, a + gx[k] * (b - a), c->energy ? EV_DISS : 0, &r));
    ia->W += gw[k] * r.F;
    ia->Dvisc += gw[k] * r.Pvisc;
    ia->Dreg += gw[k] * r.Preg;
    if (res) PetscCall(RuptureCandidate(c, res, &r));
  }
  ia->W *= c->vp * (b - a);
  ia->Dvisc *= b - a;
  ia->Dreg *= b - a;
  PetscFunctionReturn(0);
}

static void AccAdd(Acc *x, const Acc *y)
{
  x->W += y->W;
  x->Dvisc += y->Dvisc;
  x->Dreg += y->Dreg;
}

#define NCOL_BASE 12
#define NCOL_ENERGY 4
static PetscErrorCode WriteRow(SnapCSV csv, PetscBool energy, const Rec *r, const Acc *cum, PetscReal z0, PetscReal vp, const SnapStepInfo *si)
{
  PetscReal row[NCOL_BASE + NCOL_ENERGY];

  PetscFunctionBegin;
  if (!csv) PetscFunctionReturn(0);
  row[0]  = r->t;
  row[1]  = r->d;
  row[2]  = z0 + r->d;
  row[3]  = r->F;
  row[4]  = r->xl;
  row[5]  = r->xr;
  row[6]  = r->w;
  row[7]  = r->v;
  row[8]  = r->dFdt / vp;
  row[9]  = r->gmin;
  row[10] = si ? si->h : 0.0;
  row[11] = si ? (PetscReal)si->order : 0.0;
  if (energy) {
    row[12] = r->E_el;
    row[13] = r->E_int;
    row[14] = cum->Dvisc + cum->Dreg;
    row[15] = cum->W;
  }
  PetscCall(SnapCSVRow(csv, row));
  PetscFunctionReturn(0);
}

/* Golden-section search for the maximum of F(t) on [a, b]; leaves the state
 * at the maximum in c->Y. */
static PetscErrorCode GoldenMax(Ctx *c, PetscReal a, PetscReal b, Rec *best)
{
  const PetscReal gr = 0.6180339887498949;
  PetscReal       x1 = b - gr * (b - a), x2 = a + gr * (b - a), tol = 1e-7 * (b - a);
  Rec             r1, r2;

  PetscFunctionBegin;
  PetscCall(EvalAt(c, x1, 0, &r1));
  PetscCall(EvalAt(c, x2, 0, &r2));
  while (b - a > tol) {
    if (r1.F >= r2.F) {
      b  = x2;
      x2 = x1;
      r2 = r1;
      x1 = b - gr * (b - a);
      PetscCall(EvalAt(c, x1, 0, &r1));
    } else {
      a  = x1;
      x1 = x2;
      r1 = r2;
      x2 = a + gr * (b - a);
      PetscCall(EvalAt(c, x2, 0, &r2));
    }
  }
  PetscCall(EvalAt(c, 0.5 * (a + b), EV_TIPS | (c->energy ? EV_ENERGY : 0), best));
  PetscFunctionReturn(0);
}

/* Separation time inside [a, b] (separated at b, not at a): bisection on gmin(t) >= gc. */
static PetscErrorCode SeparationTime(Ctx *c, PetscReal a, PetscReal b, PetscReal *ts)
{
  Rec r;

  PetscFunctionBegin;
  for (PetscInt it = 0; it < 60 && b - a > 1e-14 * PetscMax(1.0, b); it++) {
    const PetscReal x = 0.5 * (a + b);
    PetscCall(EvalAt(c, x, 0, &r));
    if (r.separated) b = x;
    else a = x;
  }
  *ts = b;
  PetscFunctionReturn(0);
}

/* Snapshot of the fields of state Y at time t (spec section 6; paper Fig. 1):
 * x, u, g, sigma_int = V'(g), sigma_el = (|q| E0/2) u, sigma_el_inst =
 * (|q| E1/2) u, sigma_ve = K(a u + sum b_i w_i), the three elastic stresses
 * plus the mean interfacial stress <V'(g)> = F/L (the q = 0 reaction that
 * holds <u> = 0), so that each equals sigma_int in its own equilibrium
 * (sigma_el at t = 0; sigma_ve, up to eta du/dt, at every t). */
static PetscErrorCode WriteSnapshot(Ctx *c, const char prefix[], const char suffix[], Vec Y, PetscReal t)
{
  SnapModel      m = c->m;
  SnapCSV        csv;
  Vec            v;
  PetscScalar    s;
  PetscReal      smean, *full, row[7];
  char           path[PETSC_MAX_PATH_LEN + 16];
  const char    *cols[7] = {"x", "u", "g", "sigma_int", "sigma_el", "sigma_el_inst", "sigma_ve"};
  const PetscInt N = m->N, off = SnapModelCutOffset(m), nrow = m->Nside;

  PetscFunctionBegin;
  /* 2-D: the row iy = Nside/2 (y = 0) through the tip axis; x recomputed
   * (m->x holds r there) */
  snprintf(path, sizeof(path), "%s%s", prefix, suffix);
  PetscCall(PetscMalloc1(7 * N, &full));
  PetscCall(SnapDAEGetU(c->dae, Y, &v));
  PetscCall(VecCopy(v, c->u));
  PetscCall(SnapDAERestoreU(c->dae, Y, &v));
  PetscCall(SnapModelInterface(m, SnapDAEHeight(c->dae, t), c->u));
  PetscCall(VecSum(m->s, &s));
  smean = PetscRealPart(s) / (PetscReal)N;
  PetscCall(SnapSpectralGather(m->sp, m->x, full));
  PetscCall(SnapSpectralGather(m->sp, c->u, full + N));
  PetscCall(SnapSpectralGather(m->sp, m->g, full + 2 * N));
  PetscCall(SnapSpectralGather(m->sp, m->s, full + 3 * N));
  PetscCall(SnapModelElasticStress(m, m->rheo->E_relaxed, c->u, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGather(m->sp, c->V, full + 4 * N));
  PetscCall(SnapModelElasticStress(m, m->rheo->E_instant, c->u, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGather(m->sp, c->V, full + 5 * N));
  PetscCall(SnapDAEStress(c->dae, Y, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGather(m->sp, c->V, full + 6 * N));
  PetscCall(SnapCSVOpenOption(PETSC_COMM_WORLD, "-pull_snapshots", path, cols, 7, &csv));
  for (PetscInt i = 0; i < nrow; i++) {
    for (PetscInt k = 0; k < 7; k++) row[k] = full[k * N + off + i];
    if (m->dim > 1) row[0] = -0.5 * m->L + (PetscReal)i * m->dx;
    PetscCall(SnapCSVRow(csv, row));
  }
  PetscCall(SnapCSVClose(&csv));
  PetscCall(PetscFree(full));
  PetscFunctionReturn(0);
}

static PetscErrorCode Summary(const SnapScene *scene, const SnapPullParams *pp, Ctx *c, const Results *res, PetscReal z0, PetscReal ic_rms,
                              PetscReal wall_static, PetscReal wall, const char *failure)
{
  SnapSummary         s;
  SnapIntegratorStats is;
  SnapDAECounters     dc;
  PetscReal           Fth, bth;
  PetscReal           pairs = SnapSpectralPairs(c->m->sp);

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&is, sizeof(is)));
  PetscCall(SnapIntegratorGetStats(c->in, &is));
  PetscCall(SnapDAEGetCounters(c->dae, &dc));
  PetscCall(c->m->geo->ops.pulloff_theory(c->m->geo, c->m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  PetscCall(SnapSummaryCreate(&s));
  PetscCall(SnapSummaryString(s, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(SnapSummaryString(s, "mode", "pull"));
  PetscCall(SnapSummaryString(s, "status", failure ? "failed" : "separated"));
  if (failure) PetscCall(SnapSummaryString(s, "failure", failure));
  PetscCall(SnapSummaryString(s, "integrator", c->in->type));
  PetscCall(SnapSummaryString(s, "geometry", scene->geometry));
  PetscCall(SnapSummaryString(s, "czm", scene->czm));
  PetscCall(SnapSummaryString(s, "rheology", scene->rheology));
  PetscCall(SnapSummaryString(s, "force_free_state", c->state_loaded ? "loaded" : "computed"));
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
  PetscCall(SnapSummaryReal(s, "z0", z0));
  PetscCall(SnapSummaryReal(s, "ic_residual_rms", ic_rms));
  PetscCall(SnapSummaryReal(s, "Fp_static_theory", Fth));
  if (res->have_max) {
    PetscCall(SnapSummaryReal(s, "Fp", res->max.F));
    PetscCall(SnapSummaryReal(s, "t_max", res->max.t));
    PetscCall(SnapSummaryReal(s, "d_max", res->max.d));
    PetscCall(SnapSummaryReal(s, "w_at_max", res->max.w));
    PetscCall(SnapSummaryReal(s, "v_at_max", res->max.v));
    PetscCall(SnapSummaryReal(s, "x_lc_at_max", res->max.xl));
    PetscCall(SnapSummaryReal(s, "x_rc_at_max", res->max.xr));
    PetscCall(SnapSummaryReal(s, "sigma_c_w_at_max", c->m->czm->sigma_c * res->max.w));
    if (c->m->dim == 2) {
      /* sphere: contact radius along x (w/2) and from the contact area,
       * and the cohesive bound sigma_c * area */
      PetscCall(SnapSummaryReal(s, "a_at_max", 0.5 * res->max.w));
      PetscCall(SnapSummaryReal(s, "area_at_max", res->max.area));
      PetscCall(SnapSummaryReal(s, "a_area_at_max", PetscSqrtReal(res->max.area / PETSC_PI)));
      PetscCall(SnapSummaryReal(s, "sigma_c_area_at_max", c->m->czm->sigma_c * res->max.area));
      PetscCall(SnapSummaryReal(s, "a_0", 0.5 * res->first.w));
      PetscCall(SnapSummaryReal(s, "area_0", res->first.area));
    }
  }
  PetscCall(SnapSummaryReal(s, "W", res->acc.W));
  PetscCall(SnapSummaryReal(s, "t_rup", res->rup.t));
  PetscCall(SnapSummaryReal(s, "d_rup", res->rup.d));
  PetscCall(SnapSummaryReal(s, "dFdd_rup", res->dFdd_rup));
  PetscCall(SnapSummaryReal(s, "F_rup", res->rup.F));
  if (res->separated) {
    PetscCall(SnapSummaryReal(s, "t_sep", res->t_sep));
    PetscCall(SnapSummaryReal(s, "d_sep", c->vp * res->t_sep));
  }
  PetscCall(SnapSummaryReal(s, "t_last", res->last.t));
  PetscCall(SnapSummaryReal(s, "d_last", res->last.d));
  PetscCall(SnapSummaryReal(s, "F_last", res->last.F));
  if (pp->energy) {
    /* W = dE_el + dE_int + E_diss from t = 0 to the end (the separation time) */
    const PetscReal Ed = res->acc.Dvisc + res->acc.Dreg, dEel = res->fin.E_el - res->first.E_el, dEint = res->fin.E_int - res->first.E_int;
    const PetscReal bal = res->acc.W - (dEel + dEint + Ed);
    PetscCall(SnapSummaryReal(s, "t_energy_final", res->fin.t));
    PetscCall(SnapSummaryReal(s, "E_el_0", res->first.E_el));
    PetscCall(SnapSummaryReal(s, "E_int_0", res->first.E_int));
    PetscCall(SnapSummaryReal(s, "E_el_final", res->fin.E_el));
    PetscCall(SnapSummaryReal(s, "E_int_final", res->fin.E_int));
    PetscCall(SnapSummaryReal(s, "E_diss", Ed));
    PetscCall(SnapSummaryReal(s, "E_diss_visc", res->acc.Dvisc));
    PetscCall(SnapSummaryReal(s, "E_diss_reg", res->acc.Dreg));
    PetscCall(SnapSummaryReal(s, "W_ext", res->acc.W));
    PetscCall(SnapSummaryReal(s, "energy_balance_abs", bal));
    PetscCall(SnapSummaryReal(s, "energy_balance_rel", res->acc.W != 0 ? bal / res->acc.W : 0.0));
  }
  PetscCall(SnapSummaryInt(s, "steps", is.steps));
  PetscCall(SnapSummaryInt(s, "rejected_steps", is.err_test_fails + is.conv_fails));
  PetscCall(SnapSummaryInt(s, "err_test_fails", is.err_test_fails));
  PetscCall(SnapSummaryInt(s, "conv_fails", is.conv_fails));
  PetscCall(SnapSummaryInt(s, "newton_iters", is.newton_iters));
  PetscCall(SnapSummaryInt(s, "krylov_iters", is.krylov_iters));
  PetscCall(SnapSummaryInt(s, "lin_conv_fails", is.lin_conv_fails));
  PetscCall(SnapSummaryInt(s, "residual_evals", dc.residual_evals));
  PetscCall(SnapSummaryInt(s, "jac_vecs", dc.jac_vecs));
  PetscCall(SnapSummaryInt(s, "pc_setups", dc.pc_setups));
  PetscCall(SnapSummaryInt(s, "pc_solves", dc.pc_solves));
  {
    SnapContactStats cs;
    PetscCall(SnapContactGetStats(SnapDAEContact(c->dae), &cs));
    PetscCall(SnapSummaryString(s, "contact_pc_type", SnapContactPCType(SnapDAEContact(c->dae))));
    PetscCall(SnapSummaryInt(s, "pc_factorisations", (PetscInt)cs.factorisations));
    PetscCall(SnapSummaryInt(s, "pc_fallbacks", (PetscInt)cs.fallbacks));
    PetscCall(SnapSummaryInt(s, "pc_basis_builds", (PetscInt)cs.basis_builds));
    PetscCall(SnapSummaryInt(s, "pc_rank", cs.rank));
    PetscCall(SnapSummaryInt(s, "zone_max", cs.zone_max));
    PetscCall(SnapSummaryReal(s, "krylov_per_newton", is.newton_iters > 0 ? (PetscReal)is.krylov_iters / (PetscReal)is.newton_iters : 0.0));
  }
  PetscCall(SnapSummaryReal(s, "fft_pairs", pairs));
  PetscCall(SnapSummaryReal(s, "fft_pairs_dae", dc.fft_pairs));
  PetscCall(SnapSummaryReal(s, "fft_pairs_static", c->pairs_static));
  PetscCall(SnapSummaryReal(s, "forcefree_wall_s", c->ff_wall));
  PetscCall(SnapSummaryReal(s, "forcefree_cpu_s", c->ff_cpu));
  PetscCall(SnapSummaryInt(s, "forcefree_newton_iters", c->ff_newton));
  PetscCall(SnapSummaryInt(s, "forcefree_krylov_iters", c->ff_krylov));
  PetscCall(SnapSummaryReal(s, "fft_pairs_pull", pairs - c->pairs_static));
  PetscCall(SnapSummaryReal(s, "fft_pairs_dae_per_step", is.steps > 0 ? (PetscReal)dc.fft_pairs / (PetscReal)is.steps : 0.0));
  PetscCall(SnapSummaryReal(s, "residual_evals_per_step", is.steps > 0 ? (PetscReal)dc.residual_evals / (PetscReal)is.steps : 0.0));
  PetscCall(SnapSummaryReal(s, "wall_static_s", wall_static));
  PetscCall(SnapSummaryReal(s, "wall_s", wall));
  PetscCall(SnapSummaryCPU(s, PETSC_COMM_WORLD));
  PetscCall(SnapSummaryWrite(s, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SnapSummaryDestroy(&s));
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
    static const char *suffix[3] = {"_t0.csv", "_tmax.csv", "_rup.csv"};
    char               snap[3][PETSC_MAX_PATH_LEN + 16];
    const char        *opts[6]  = {"-summary", "-output", "-static_state", "-pull_snapshots", "-pull_snapshots", "-pull_snapshots"};
    const char        *paths[6] = {scene->summary, scene->output, sp->state, "", "", ""};
    for (PetscInt k = 0; k < 3 && pp->snapshots[0]; k++) {
      snprintf(snap[k], sizeof(snap[k]), "%s%s", pp->snapshots, suffix[k]);
      paths[3 + k] = snap[k];
    }
    PetscCall(SnapCheckDistinctOutputs(6, opts, paths));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeRun_Pull(const SnapScene *scene)
{
  SnapPullParams   pp;
  SnapStaticParams sp;
  SnapModel        m;
  SnapStatic       st;
  SnapIntegrator   in;
  SnapDAE          dae;
  SnapCSV          csv = NULL;
  Ctx              c;
  Results          res;
  SnapStepInfo     si;
  Vec              u0, Y0, Yd0;
  PetscReal        ff_cpu = 0, z0, eta, ic_rms, dmax, Fth, bth, next_out, t_prev = 0, dFdt_prev, F_prev;
  PetscLogDouble   t0, t1, tlast;
  PetscBool        failed                        = PETSC_FALSE;
  char             failure[1400]                 = "";
  const char      *cols[NCOL_BASE + NCOL_ENERGY] = {"t",     "d",    "z", "F",     "x_lc", "x_rc",  "w",      "v",
                                                    "dF_dd", "gmin", "h", "order", "E_el", "E_int", "E_diss", "W"};
  int              what_end;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  /* every option first */
  PetscCall(SnapSceneCheckRoom(PETSC_COMM_WORLD, scene));
  PetscCall(SnapPullParamsFromOptions(PETSC_COMM_WORLD, scene, &pp));
  PetscCall(SnapStaticParamsFromOptions(PETSC_COMM_WORLD, &sp));
  PetscCall(SnapIntegratorCreate(pp.integrator, &in));
  PetscCall(SnapModelCreate(scene, &m));
  PetscCall(CheckPullSetUp(scene, &pp, &sp, m)); /* before SnapStaticCreate reads -static_state */
  PetscCall(SnapStaticCreate(m, &sp, &st));
  if (pp.eta >= 0) eta = pp.eta;
  else eta = 1e-4 * m->k0 * SnapModelPhysicalTimeScale(m, scene->vp);
  PetscCall(m->geo->ops.pulloff_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  dmax     = pp.dmax > 0 ? pp.dmax : 100.0 * 2.3 * bth * bth / scene->R0 + 20.0 * scene->gc;
  what_end = EV_TIPS | (pp.energy ? EV_ENERGY : 0);

  /* 1. relaxed force-free state */
  PetscCall(SnapModelCreateVec(m, &u0));
  PetscCall(SnapStaticForceFree(st, u0, &z0));
  PetscCall(PetscTime(&t1));
  PetscCall(SnapCPUSeconds(PETSC_COMM_WORLD, &ff_cpu));

  /* 2. DAE, consistent initial values, integrator */
  PetscCall(SnapDAECreate(m, z0, scene->vp, eta, &dae));
  PetscCall(SnapDAECreateState(dae, &Y0));
  PetscCall(VecDuplicate(Y0, &Yd0));
  PetscCall(SnapDAEInitialState(dae, u0, Y0, Yd0, &ic_rms));
  PetscCheck(ic_rms <= 10.0 * sp.rtol * m->czm->sigma_c, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
             "initial values not consistent: RMS of F_u(0, Y0, Ydot0) = %g > 10 * static_rtol * sigma_c = %g", (double)ic_rms,
             (double)(10.0 * sp.rtol * m->czm->sigma_c));
  PetscCall(SnapIntegratorSetUp(in, dae, 0.0, Y0, Yd0, dmax / scene->vp));
  /* Every component is set up now (the integrator read its options, e.g. the
   * TS ones in TSSetFromOptions, and checked its stability condition; the
   * -static_state file was read and checked): an option nobody read stops the
   * run here, and only now are files created. The force-free state cost ~1 s
   * at R0 = 1 before these checks; a -static_state cache it saved is valid
   * whatever happens next. */
  PetscCall(SnapOptionsCheckUnused(PETSC_COMM_WORLD, scene));
  if (scene->output[0]) PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, pp.energy ? NCOL_BASE + NCOL_ENERGY : NCOL_BASE, &csv));
  /* after the checks: a refusal is the only line on stderr */
  if (!scene->quiet)
    PetscCall(PetscFPrintf(PETSC_COMM_WORLD, stderr, "pull: force-free state z0 = %.10g in %.1f s; eta = %g; integrating with %s\n", (double)z0,
                           (double)(t1 - t0), (double)eta, in->type));

  PetscCall(PetscMemzero(&c, sizeof(c)));
  c.m            = m;
  c.dae          = dae;
  c.in           = in;
  c.vp           = scene->vp;
  c.energy       = pp.energy;
  c.pairs_static = SnapSpectralPairs(m->sp);
  c.ff_wall      = (PetscReal)(t1 - t0);
  c.ff_cpu       = ff_cpu;
  PetscCall(SnapStaticCounters(st, &c.ff_newton, &c.ff_krylov));
  c.state_loaded = SnapStaticForceFreeLoaded(st);
  PetscCall(VecDuplicate(Y0, &c.Y));
  PetscCall(VecDuplicate(Y0, &c.Yd));
  PetscCall(SnapModelCreateVec(m, &c.u));
  PetscCall(SnapModelCreateVec(m, &c.ud));
  PetscCall(SnapModelCreateVec(m, &c.gd));
  PetscCall(SnapModelCreateVec(m, &c.V));
  PetscCall(PetscMalloc2(m->N, &c.gfull, m->N, &c.gdfull));
  if (pp.snapshots[0]) {
    PetscCall(VecDuplicate(Y0, &c.Ymax));
    PetscCall(VecDuplicate(Y0, &c.Yrup));
    PetscCall(VecCopy(Y0, c.Ymax));
    PetscCall(VecCopy(Y0, c.Yrup));
  }

  /* 3. the pull. Before the first step the dense output is not available:
   * observe the initial state directly. */
  PetscCall(PetscMemzero(&res, sizeof(res)));
  PetscCall(VecCopy(Y0, c.Y));
  PetscCall(VecCopy(Yd0, c.Yd));
  PetscCall(Observe(&c, 0.0, what_end, &res.last));
  PetscCall(WriteRow(csv, pp.energy, &res.last, &res.acc, z0, c.vp, NULL));
  res.first    = res.last;
  res.fin      = res.last;
  res.max      = res.last;
  res.have_max = PETSC_TRUE;
  res.rup      = res.last;
  res.dFdd_rup = res.last.dFdt / c.vp;
  dFdt_prev    = res.last.dFdt;
  F_prev       = res.last.F;
  next_out     = pp.output_dd;
  tlast        = t1;

  for (PetscInt n = 0;; n++) {
    Rec       r, rn;
    PetscReal tend;
    Acc       before = res.acc, ia;

    if (n >= pp.max_steps) {
      snprintf(failure, sizeof(failure), "not separated after %" PetscInt_FMT " steps (-pull_max_steps) at t = %g, d = %g, F = %g", n,
               (double)res.last.t, (double)res.last.d, (double)res.last.F);
      failed = PETSC_TRUE;
      break;
    }
    PetscCall(SnapIntegratorStep(in, &si));
    if (si.failed) {
      snprintf(failure, sizeof(failure), "integrator %s cannot proceed at t = %.10g, d = %.10g, F = %.10g: %s", in->type, (double)res.last.t,
               (double)res.last.d, (double)res.last.F, si.reason);
      failed = PETSC_TRUE;
      break;
    }
    PetscCall(EvalAt(&c, si.t, what_end, &rn));
    PetscCall(MaxCandidate(&c, &res, &rn));
    PetscCall(RuptureCandidate(&c, &res, &rn));
    tend = si.t;
    if (rn.separated && !res.separated) {
      PetscCall(SeparationTime(&c, t_prev, si.t, &res.t_sep));
      res.separated = PETSC_TRUE;
      tend          = res.t_sep;
    }
    /* work, dissipation and rupture over [t_prev, tend] */
    PetscCall(StepIntegrals(&c, t_prev, tend, &res, &ia));
    AccAdd(&res.acc, &ia);
    if (tend < si.t) PetscCall(EvalAt(&c, tend, EV_ENERGY, &res.fin));
    else res.fin = rn;
    /* force maximum inside the step */
    if (dFdt_prev > 0 && rn.dFdt <= 0 && PetscMax(F_prev, rn.F) >= 0.98 * res.max.F) {
      Rec best;
      PetscCall(GoldenMax(&c, t_prev, si.t, &best));
      PetscCall(MaxCandidate(&c, &res, &best));
    }
    /* rows, with the energy integrals from 0 to the row's time */
    if (pp.output_dd == 0) {
      Acc cum = res.acc;
      if (pp.energy && tend < si.t) {
        PetscCall(StepIntegrals(&c, tend, si.t, NULL, &ia));
        AccAdd(&cum, &ia);
      }
      PetscCall(WriteRow(csv, pp.energy, &rn, &cum, z0, c.vp, &si));
    } else {
      while (next_out <= rn.d * (1 + 1e-14)) {
        PetscReal tt  = PetscMin(next_out / c.vp, si.t);
        Acc       cum = before;
        if (csv) {
          PetscCall(EvalAt(&c, tt, what_end, &r));
          if (pp.energy) {
            PetscCall(StepIntegrals(&c, t_prev, tt, NULL, &ia));
            AccAdd(&cum, &ia);
          }
          PetscCall(WriteRow(csv, pp.energy, &r, &cum, z0, c.vp, &si));
        }
        next_out += pp.output_dd;
      }
    }
    res.last  = rn;
    dFdt_prev = rn.dFdt;
    F_prev    = rn.F;
    if (!scene->quiet && pp.progress > 0) {
      PetscLogDouble now;
      PetscCall(PetscTime(&now));
      if (now - tlast >= pp.progress) {
        char left[64] = "?";
        if (rn.dFdt < 0 && rn.F < res.max.F) {
          const PetscReal drem = rn.F / (-rn.dFdt / c.vp), rate = rn.d / (PetscReal)(now - t1);
          if (rate > 0) snprintf(left, sizeof(left), "~%.0f s", (double)(drem / rate));
        }
        PetscCall(PetscFPrintf(PETSC_COMM_WORLD, stderr,
                               "pull: step %" PetscInt_FMT "  d = %.6g  F = %.6g  h = %.3g  order %" PetscInt_FMT "  Fmax = %.6g  left %s\n", n + 1,
                               (double)rn.d, (double)rn.F, (double)si.h, si.order, (double)res.max.F, left));
        tlast = now;
      }
    }
    if (res.separated) {
      if (pp.output_dd > 0 && csv) {
        Acc cum = before;
        if (pp.energy) {
          PetscCall(StepIntegrals(&c, t_prev, si.t, NULL, &ia));
          AccAdd(&cum, &ia);
        }
        PetscCall(WriteRow(csv, pp.energy, &rn, &cum, z0, c.vp, &si));
      }
      t_prev = si.t;
      break;
    }
    t_prev = si.t;
    if (rn.d >= dmax * (1 - 1e-12)) {
      snprintf(failure, sizeof(failure), "not separated after pulling d = %g (-pull_dmax) at t = %g, F = %g", (double)rn.d, (double)rn.t,
               (double)rn.F);
      failed = PETSC_TRUE;
      break;
    }
  }
  if (pp.snapshots[0]) {
    /* all three at the end (Y0 is kept): a killed run must not replace the
     * t0 file of an earlier run and leave its tmax and rup files beside it */
    PetscCall(WriteSnapshot(&c, pp.snapshots, "_t0.csv", Y0, 0.0));
    PetscCall(WriteSnapshot(&c, pp.snapshots, "_tmax.csv", c.Ymax, res.max.t));
    PetscCall(WriteSnapshot(&c, pp.snapshots, "_rup.csv", c.Yrup, res.rup.t));
  }
  {
    PetscLogDouble t2;
    PetscCall(PetscTime(&t2));
    PetscCall(Summary(scene, &pp, &c, &res, z0, ic_rms, (PetscReal)(t1 - t0), (PetscReal)(t2 - t0), failed ? failure : NULL));
  }
  /* the series last: the summary, written in one piece at the end, is the
   * output a full disk is most likely to stop; if it fails, the earlier CSV
   * stays too (main() removes the unfinished one) */
  PetscCall(SnapCSVClose(&csv));
  PetscCall(PetscFree2(c.gfull, c.gdfull));
  PetscCall(VecDestroy(&c.Y));
  PetscCall(VecDestroy(&c.Yd));
  PetscCall(VecDestroy(&c.u));
  PetscCall(VecDestroy(&c.ud));
  PetscCall(VecDestroy(&c.gd));
  PetscCall(VecDestroy(&c.V));
  PetscCall(VecDestroy(&c.Ymax));
  PetscCall(VecDestroy(&c.Yrup));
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
