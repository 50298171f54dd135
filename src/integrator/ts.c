/* -integrator ts: the pull-off DAE by PETSc TS (default TSBDF of order 2 with
 * TSAdapt basic), on the same SnapDAE residual, Jacobian action and
 * preconditioner as -integrator ida.
 *
 * - IFunction: SnapDAEResidual (TSSetIFunction).
 * - IJacobian: a MATSHELL whose MatMult is SnapDAEJacobianApply at the
 *   (t, U, shift a) of the last IJacobian call; that call also sets up the
 *   PCSHELL (SnapDAEPCSetup with the same a), whose apply is SnapDAEPCApply.
 * - SNES newtonls + KSP gmres + the PCSHELL; SNES atol scaled to the state
 *   tolerance (below), everything else PETSc's defaults.
 * - Equation type TS_EQ_DAE_IMPLICIT_INDEX1 when u is algebraic (-reg_eta 0),
 *   TS_EQ_IMPLICIT otherwise.
 * - Defaults (tolerances, first step, order, max rejections) are set before
 *   TSSetFromOptions, which is called last: every -ts_*, -ts_adapt_*, -snes_*,
 *   -ksp_*, -pc_* option overrides them.
 *
 * One SnapIntegratorStep = one TSStep (one accepted step, rejections
 * included), towards TSSetMaxTime(tstop) with TS_EXACTFINALTIME_MATCHSTEP.
 *
 * Dense output. After each accepted step [t0, t1] the integrator stores a
 * polynomial of degree p in node form (values at p+1 Chebyshev-Lobatto
 * nodes of the step); Interpolate evaluates it (k = 0) or its derivative
 * (k = 1) by Lagrange bases.
 * - "ts" (default when the TS type has TSInterpolate: bdf, theta/beuler/cn,
 *   arkimex and rosw schemes with an interpolation formula): node values from
 *   TSInterpolate, end nodes the accepted solutions themselves. For TSBDF
 *   (p = the BDF order) this reproduces TSBDF's own interpolant exactly, so
 *   k = 1 at t1 is exactly the BDF derivative Ydot the residual was solved
 *   with.
 * - "lagrange" (fallback, or -tsi_dense lagrange): the polynomial through the
 *   last min(p, n)+1 accepted solutions (p = 2 unless -tsi_dense_degree).
 * Ydot at the step ends is thus always the derivative of that polynomial; it
 * is never formed from the residual (with -reg_eta 0, du/dt is not determined
 * by F at all, and with small eta it would be F_u/eta, amplifying the Newton
 * error by 1/eta). */
#include <petscts.h>
#include <snapoff/integrator.h>
#include <stdio.h>
#include <string.h>

#define TSI_MAXNODES 8
#define TSI_KSP_MAX_IT 50 /* default Krylov cap per linear solve (see SetUp_TS) */

typedef enum { TSI_DENSE_AUTO, TSI_DENSE_TS, TSI_DENSE_LAGRANGE } TSIDense;
static const char *const TSIDenseTypes[] = {"auto", "ts", "lagrange", "TSIDense", "TSI_DENSE_", NULL};

typedef struct {
  /* options */
  TSIDense  dense;
  PetscInt  dense_degree;
  PetscReal min_step, snes_atol_factor;
  /* objects */
  TS        ts;
  Mat       J;
  SnapDAE   dae;
  Vec       Ujac; /* U of the last IJacobian call */
  PetscReal tjac, ajac;
  /* dense output */
  PetscBool use_tsinterp; /* decided at the first step */
  PetscBool interp_checked;
  PetscInt  nnodes;
  PetscReal tn[TSI_MAXNODES];
  Vec       Yn[TSI_MAXNODES];
  PetscInt  nhist; /* accepted solutions held in Yh (newest first) */
  PetscReal th[TSI_MAXNODES];
  Vec       Yh[TSI_MAXNODES];
  Vec       work;
  /* counters of the wrappers */
  PetscInt64 res_evals, jac_vecs, pc_setups, pc_solves;
  PetscReal  T; /* physical time scale */
} TSIData;

/* ---------------------------------------------------------------- callbacks */
static PetscErrorCode IFunction(TS ts, PetscReal t, Vec U, Vec Udot, Vec F, void *ctx)
{
  TSIData *d = (TSIData *)ctx;

  PetscFunctionBegin;
  (void)ts;
  PetscCall(SnapDAEResidual(d->dae, t, U, Udot, F));
  d->res_evals++;
  PetscFunctionReturn(0);
}

static PetscErrorCode IJacobian(TS ts, PetscReal t, Vec U, Vec Udot, PetscReal a, Mat A, Mat P, void *ctx)
{
  TSIData *d = (TSIData *)ctx;

  PetscFunctionBegin;
  (void)ts;
  (void)Udot;
  (void)A;
  (void)P;
  PetscCall(VecCopy(U, d->Ujac));
  d->tjac = t;
  d->ajac = a;
  PetscCall(SnapDAEPCSetup(d->dae, t, U, a));
  d->pc_setups++;
  PetscFunctionReturn(0);
}

static PetscErrorCode JacMult(Mat A, Vec v, Vec Jv)
{
  TSIData *d;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(A, &d));
  PetscCall(SnapDAEJacobianApply(d->dae, d->tjac, d->Ujac, d->ajac, v, Jv));
  d->jac_vecs++;
  PetscFunctionReturn(0);
}

static PetscErrorCode PCApplyDAE(PC pc, Vec r, Vec z)
{
  TSIData *d;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &d));
  if (r == z) {
    PetscCall(VecCopy(r, d->work));
    PetscCall(SnapDAEPCApply(d->dae, d->ajac, d->work, z));
  } else PetscCall(SnapDAEPCApply(d->dae, d->ajac, r, z));
  d->pc_solves++;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- dense output */
static void LagrangeVals(PetscInt n, PetscReal t, const PetscReal T[], PetscScalar L[])
{
  for (PetscInt k = 0; k < n; k++) {
    L[k] = 1;
    for (PetscInt j = 0; j < n; j++)
      if (j != k) L[k] *= (t - T[j]) / (T[k] - T[j]);
  }
}

static void LagrangeDers(PetscInt n, PetscReal t, const PetscReal T[], PetscScalar dL[])
{
  for (PetscInt k = 0; k < n; k++) {
    dL[k] = 0;
    for (PetscInt j = 0; j < n; j++)
      if (j != k) {
        PetscReal L = 1 / (T[k] - T[j]);
        for (PetscInt i = 0; i < n; i++)
          if (i != j && i != k) L *= (t - T[i]) / (T[k] - T[i]);
        dL[k] += L;
      }
  }
}

/* TS types with TSInterpolate: try it once, errors silenced (PETSC_ERR_SUP:
 * the type or its tableau has no interpolation formula). */
static PetscErrorCode CheckTSInterpolate(TSIData *d, PetscReal t)
{
  PetscErrorCode ierr;

  PetscFunctionBegin;
  d->interp_checked = PETSC_TRUE;
  if (d->dense == TSI_DENSE_LAGRANGE) {
    d->use_tsinterp = PETSC_FALSE;
    PetscFunctionReturn(0);
  }
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = TSInterpolate(d->ts, t, d->work);
  PetscCall(PetscPopErrorHandler());
  if (ierr == PETSC_ERR_SUP) {
    TSType type;
    PetscCall(TSGetType(d->ts, &type));
    PetscCheck(d->dense != TSI_DENSE_TS, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -tsi_dense ts: TS type %s (with this scheme) has no TSInterpolate; use -tsi_dense auto or lagrange", type);
    PetscCall(PetscInfo(d->ts, "TS type %s has no TSInterpolate: dense output by Lagrange interpolation of the accepted solutions\n", type));
    d->use_tsinterp = PETSC_FALSE;
  } else {
    PetscCall(ierr);
    d->use_tsinterp = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

/* Degree of the node polynomial in the "ts" mode. */
static PetscErrorCode DenseDegree(TSIData *d, PetscInt *p)
{
  PetscBool isbdf;

  PetscFunctionBegin;
  if (d->dense_degree > 0) {
    *p = d->dense_degree;
    PetscFunctionReturn(0);
  }
  PetscCall(PetscObjectTypeCompare((PetscObject)d->ts, TSBDF, &isbdf));
  if (isbdf) PetscCall(TSBDFGetOrder(d->ts, p)); /* TSBDF's interpolant has degree <= its order */
  else *p = 3;                                   /* theta: 1; arkimex/rosw dense output: <= 3 */
  PetscFunctionReturn(0);
}

/* After an accepted step [t0, t1]: shift the history, build the nodes. */
static PetscErrorCode UpdateDense(TSIData *d, PetscReal t0, PetscReal t1)
{
  Vec      X, tail;
  PetscInt nh = TSI_MAXNODES;

  PetscFunctionBegin;
  PetscCall(TSGetSolution(d->ts, &X));
  tail = d->Yh[nh - 1];
  for (PetscInt i = nh - 1; i > 0; i--) {
    d->Yh[i] = d->Yh[i - 1];
    d->th[i] = d->th[i - 1];
  }
  d->Yh[0] = tail;
  d->th[0] = t1;
  PetscCall(VecCopy(X, d->Yh[0]));
  d->nhist = PetscMin(d->nhist + 1, nh);
  if (!d->interp_checked) PetscCall(CheckTSInterpolate(d, 0.5 * (t0 + t1)));
  if (d->use_tsinterp && d->dense == TSI_DENSE_AUTO) {
    /* a dense output must reproduce the step's end point; TSARKIMEX's does
     * not in fully implicit mode (it is built from the explicit stage
     * derivatives, zero without an RHS function): then use lagrange */
    PetscReal e, nx;
    PetscCall(TSInterpolate(d->ts, t1, d->work));
    PetscCall(VecAXPY(d->work, -1.0, d->Yh[0]));
    PetscCall(VecNorm(d->work, NORM_INFINITY, &e));
    PetscCall(VecNorm(d->Yh[0], NORM_INFINITY, &nx));
    if (e > 1e-8 * nx) {
      PetscCall(PetscInfo(
          d->ts, "TSInterpolate at the step end t = %g misses the solution by %g (max norm, solution %g): dense output by lagrange from now on\n",
          (double)t1, (double)e, (double)nx));
      d->use_tsinterp = PETSC_FALSE;
    }
  }
  if (d->use_tsinterp) {
    PetscInt p;
    PetscCall(DenseDegree(d, &p));
    p         = PetscMax(1, PetscMin(p, TSI_MAXNODES - 1));
    d->nnodes = p + 1;
    d->tn[0]  = t0;
    d->tn[p]  = t1;
    PetscCall(VecCopy(d->Yh[1], d->Yn[0]));
    PetscCall(VecCopy(d->Yh[0], d->Yn[p]));
    for (PetscInt j = 1; j < p; j++) {
      d->tn[j] = t0 + 0.5 * (t1 - t0) * (1.0 - PetscCosReal(PETSC_PI * (PetscReal)j / (PetscReal)p));
      PetscCall(TSInterpolate(d->ts, d->tn[j], d->Yn[j]));
    }
  } else {
    const PetscInt p = PetscMin(d->dense_degree > 0 ? d->dense_degree : 2, d->nhist - 1);
    d->nnodes        = p + 1;
    for (PetscInt j = 0; j <= p; j++) {
      d->tn[j] = d->th[j];
      PetscCall(VecCopy(d->Yh[j], d->Yn[j]));
    }
  }
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- ops */
static PetscErrorCode SetUp_TS(SnapIntegrator in, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop)
{
  TSIData  *d    = (TSIData *)in->data;
  MPI_Comm  comm = PETSC_COMM_WORLD;
  SnapModel m    = SnapDAEModel(dae);
  SNES      snes;
  KSP       ksp;
  PC        pc;
  TSAdapt   adapt;
  Vec       X;
  PetscInt  nloc, nglob;
  PetscReal rtol = 1e-6, atol, snes_atol;
  PetscBool set, ok = PETSC_FALSE;
  TSType    type;

  PetscFunctionBegin;
  (void)Ydot0; /* the implicit TS methods need no initial rate (u is not differentiated by TSBDF's start) */
  d->dae = dae;
  d->T   = SnapDAETimeScale(dae);
  PetscCall(VecGetLocalSize(Y0, &nloc));
  PetscCall(VecGetSize(Y0, &nglob));
  PetscCall(VecDuplicate(Y0, &d->Ujac));
  PetscCall(VecDuplicate(Y0, &d->work));
  for (PetscInt i = 0; i < TSI_MAXNODES; i++) {
    PetscCall(VecDuplicate(Y0, &d->Yn[i]));
    PetscCall(VecDuplicate(Y0, &d->Yh[i]));
  }
  PetscCall(VecCopy(Y0, d->Yh[0]));
  d->th[0] = t0;
  d->nhist = 1;
  PetscCall(VecDuplicate(Y0, &X));
  PetscCall(VecCopy(Y0, X));

  PetscCall(MatCreateShell(comm, nloc, nloc, nglob, nglob, d, &d->J));
  PetscCall(MatShellSetOperation(d->J, MATOP_MULT, (void (*)(void))JacMult));

  PetscCall(TSCreate(comm, &d->ts));
  PetscCall(TSSetProblemType(d->ts, TS_NONLINEAR));
  PetscCall(TSSetType(d->ts, TSBDF));
  PetscCall(TSBDFSetOrder(d->ts, 2));
  PetscCall(TSSetEquationType(d->ts, SnapDAEEta(dae) > 0 ? TS_EQ_IMPLICIT : TS_EQ_DAE_IMPLICIT_INDEX1));
  PetscCall(TSSetIFunction(d->ts, NULL, IFunction, d));
  PetscCall(TSSetIJacobian(d->ts, d->J, d->J, IJacobian, d));
  PetscCall(TSSetSolution(d->ts, X));
  PetscCall(VecDestroy(&X));
  PetscCall(TSSetTime(d->ts, t0));
  PetscCall(TSSetTimeStep(d->ts, 1e-3 * d->T)); /* as IDA: Ydot(0) = 0 carries no time scale */
  PetscCall(TSSetMaxTime(d->ts, tstop));
  PetscCall(TSSetMaxSteps(d->ts, PETSC_MAX_INT));
  PetscCall(TSSetExactFinalTime(d->ts, TS_EXACTFINALTIME_MATCHSTEP));
  PetscCall(TSSetMaxSNESFailures(d->ts, -1));
  PetscCall(TSSetMaxStepRejections(d->ts, 20));
  PetscCall(TSSetErrorIfStepFails(d->ts, PETSC_FALSE));
  /* tolerances: IDA's defaults (rtol 1e-6, atol rtol*gc); the values the
   * options will give are anticipated here for the SNES atol */
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_rtol", &rtol, NULL));
  atol = rtol * SnapDAEStateScale(dae);
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_atol", &atol, NULL));
  PetscCall(TSSetTolerances(d->ts, atol, NULL, rtol, NULL));
  PetscCall(TSGetAdapt(d->ts, &adapt));
  PetscCall(TSAdaptSetType(adapt, TSADAPTBASIC));
  /* Newton: stop when ||F||_2 <= factor * atol * k0 * sqrt(n): a residual
   * that size moves the state by at most ~factor * atol in RMS through the
   * softest stiffness of the u block, k0 = pi E0/L (the q = 0 / slowest
   * mode), which is the smallest multiplier of J for V'' >= 0 */
  snes_atol = d->snes_atol_factor * atol * m->k0 * PetscSqrtReal((PetscReal)nglob);
  PetscCall(TSGetSNES(d->ts, &snes));
  PetscCall(SNESSetType(snes, SNESNEWTONLS));
  PetscCall(SNESSetTolerances(snes, snes_atol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  /* Krylov cap (as IDA's -ida_maxl 30 without restarts): with the long steps
   * a loose -ts_rtol allows, the Fourier-diagonal preconditioner is poor and
   * uncapped GMRES ground on (TS, rtol 1e-2, v_p 1e-4: 620 iterations per
   * Newton iteration, 157 s CPU); a capped solve that fails fails the SNES
   * solve and TSAdapt shrinks the step (8.3 s, same accuracy;
   * docs/robustness.md section 3). -ksp_max_it overrides. */
  PetscCall(KSPSetTolerances(ksp, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, TSI_KSP_MAX_IT));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, d));
  PetscCall(PCShellSetApply(pc, PCApplyDAE));
  PetscCall(PCShellSetName(pc, "SnapDAE Fourier-diagonal preconditioner"));
  PetscCall(TSSetFromOptions(d->ts));

  /* only the types tested on this DAE (docs/numerics.md, "PETSc TS
   * integrator"); explicit types need an RHS function, irk an assembled AIJ
   * Jacobian (MatKAIJ), discgrad a gradient structure, glle and radau5 do not
   * step in this PETSc build */
  PetscCall(TSGetType(d->ts, &type));
  {
    const char *good[] = {TSBDF, TSBEULER, TSTHETA, TSCN, TSARKIMEX, TSROSW, TSALPHA};
    for (size_t i = 0; i < sizeof(good) / sizeof(good[0]); i++) {
      PetscBool same;
      PetscCall(PetscStrcmp(type, good[i], &same));
      if (same) ok = PETSC_TRUE;
    }
  }
  PetscCheck(ok, comm, PETSC_ERR_USER,
             "option -ts_type: value '%s' is not allowed with -integrator ts: the pull-off DAE is given only as an implicit F(t, Y, Ydot) = 0 (no "
             "RHS function), with a matrix-free Jacobian, so it needs one of the implicit methods bdf (default), beuler, theta, cn, alpha, rosw, "
             "arkimex with -ts_arkimex_fully_implicit",
             type);
  {
    PetscBool isark;
    PetscCall(PetscStrcmp(type, TSARKIMEX, &isark));
    if (isark) {
      PetscBool fi = PETSC_FALSE;
      PetscCall(PetscOptionsGetBool(NULL, NULL, "-ts_arkimex_fully_implicit", &fi, &set));
      PetscCheck(fi, comm, PETSC_ERR_USER,
                 "option -ts_type arkimex needs -ts_arkimex_fully_implicit with -integrator ts: the DAE has no explicit (RHS) part");
    }
  }
  PetscCall(TSSetUp(d->ts));
  PetscCall(TSGetTolerances(d->ts, &atol, NULL, &rtol, NULL));
  PetscCheck(rtol > 0 && rtol < 0.1, comm, PETSC_ERR_USER, "option -ts_rtol: value %g is not allowed with -integrator ts; must be in (0, 0.1)",
             (double)rtol);
  PetscCheck(atol > 0, comm, PETSC_ERR_USER, "option -ts_atol: value %g is not allowed with -integrator ts; must be > 0", (double)atol);
  in->rtol = rtol;
  PetscCall(PetscInfo(d->ts, "-integrator ts: type %s, rtol %g, atol %g, SNES atol %g, first step %g\n", type, (double)rtol, (double)atol,
                      (double)snes_atol, (double)(1e-3 * d->T)));
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_TS(SnapIntegrator in, SnapStepInfo *info)
{
  TSIData          *d = (TSIData *)in->data;
  PetscReal         t0, t1, hnext, hmin;
  TSConvergedReason reason;
  PetscInt          rej0, rej1, nc = 0;
  const PetscInt   *order = NULL;
  TSAdapt           adapt;

  PetscFunctionBegin;
  PetscCall(TSGetTime(d->ts, &t0));
  PetscCall(TSGetStepRejections(d->ts, &rej0));
  PetscCall(TSStep(d->ts));
  PetscCall(TSGetConvergedReason(d->ts, &reason));
  PetscCall(TSGetTime(d->ts, &t1));
  PetscCall(TSGetStepRejections(d->ts, &rej1));
  PetscCall(TSGetTimeStep(d->ts, &hnext));
  if (reason < 0 || t1 <= t0) {
    SNES                snes;
    SNESConvergedReason sr;
    PetscCall(TSGetSNES(d->ts, &snes));
    PetscCall(SNESGetConvergedReason(snes, &sr));
    info->failed = PETSC_TRUE;
    info->t      = t0;
    info->t_prev = t0;
    snprintf(info->reason, sizeof(info->reason), "TSStep from t = %.10g returned %s after %d rejections (next step size %g; last SNES: %s)",
             (double)t0, reason < 0 ? TSConvergedReasons[reason] : "no progress", (int)(rej1 - rej0), (double)hnext, SNESConvergedReasons[sr]);
    PetscFunctionReturn(0);
  }
  hmin = d->min_step > 0 ? d->min_step : 1e-12 * PetscMax(PetscAbsReal(t1), d->T);
  if (hnext < hmin) {
    info->failed = PETSC_TRUE;
    info->t      = t0;
    info->t_prev = t0;
    snprintf(info->reason, sizeof(info->reason), "TS (%s) at t = %.10g: next step size %g below the minimum %g (-tsi_min_step)",
             TSConvergedReasons[reason], (double)t1, (double)hnext, (double)hmin);
    PetscFunctionReturn(0);
  }
  PetscCall(UpdateDense(d, t0, t1));
  PetscCall(TSGetAdapt(d->ts, &adapt));
  PetscCall(TSAdaptCandidatesGet(adapt, &nc, &order, NULL, NULL, NULL));
  info->t_prev = t0;
  info->t      = t1;
  info->h      = t1 - t0;
  info->order  = nc > 0 && order ? order[0] : 0;
  PetscFunctionReturn(0);
}

static PetscErrorCode Interpolate_TS(SnapIntegrator in, PetscReal t, PetscInt k, Vec out)
{
  TSIData    *d = (TSIData *)in->data;
  PetscScalar L[TSI_MAXNODES];

  PetscFunctionBegin;
  PetscCheck(d->nnodes > 0, PETSC_COMM_WORLD, PETSC_ERR_ORDER, "-integrator ts: no step taken yet, no dense output");
  PetscCheck(k == 0 || k == 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-integrator ts: derivative order %" PetscInt_FMT " not available (0 or 1)", k);
  if (k == 0) LagrangeVals(d->nnodes, t, d->tn, L);
  else LagrangeDers(d->nnodes, t, d->tn, L);
  PetscCall(VecSet(out, 0.0));
  PetscCall(VecMAXPY(out, d->nnodes, L, d->Yn));
  PetscFunctionReturn(0);
}

static PetscErrorCode GetStats_TS(SnapIntegrator in, SnapIntegratorStats *s)
{
  TSIData *d = (TSIData *)in->data;
  PetscInt v, rej, sf;

  PetscFunctionBegin;
  if (!d->ts) PetscFunctionReturn(0);
  PetscCall(TSGetStepNumber(d->ts, &v));
  s->steps = v;
  PetscCall(TSGetStepRejections(d->ts, &rej));
  PetscCall(TSGetSNESFailures(d->ts, &sf));
  s->conv_fails     = sf;
  s->err_test_fails = rej - sf; /* TS counts a step rejected for a failed SNES solve as a rejection too */
  PetscCall(TSGetSNESIterations(d->ts, &v));
  s->newton_iters = v;
  PetscCall(TSGetKSPIterations(d->ts, &v));
  s->krylov_iters = v;
  s->res_evals    = d->res_evals;
  s->jac_vecs     = d->jac_vecs;
  s->pc_setups    = d->pc_setups;
  s->pc_solves    = d->pc_solves;
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_TS(SnapIntegrator in)
{
  TSIData *d = (TSIData *)in->data;

  PetscFunctionBegin;
  PetscCall(TSDestroy(&d->ts));
  PetscCall(MatDestroy(&d->J));
  PetscCall(VecDestroy(&d->Ujac));
  PetscCall(VecDestroy(&d->work));
  for (PetscInt i = 0; i < TSI_MAXNODES; i++) {
    PetscCall(VecDestroy(&d->Yn[i]));
    PetscCall(VecDestroy(&d->Yh[i]));
  }
  PetscCall(PetscFree(in->data));
  PetscFunctionReturn(0);
}

/* -help: the TS of SetUp_TS with its types (no prefix: -ts_*, -ts_adapt_*,
 * -snes_*, -ksp_*, -pc_*), so that PETSc lists the options that apply. */
static PetscErrorCode SolverHelp_TS(SnapIntegrator in)
{
  TS       ts;
  TSAdapt  adapt;
  SNES     snes;
  KSP      ksp;
  PC       pc;
  MPI_Comm comm = PETSC_COMM_WORLD;

  PetscFunctionBegin;
  (void)in;
  PetscCall(TSCreate(comm, &ts));
  PetscCall(TSSetProblemType(ts, TS_NONLINEAR));
  PetscCall(TSSetType(ts, TSBDF));
  PetscCall(TSGetAdapt(ts, &adapt));
  PetscCall(TSAdaptSetType(adapt, TSADAPTBASIC));
  PetscCall(TSGetSNES(ts, &snes));
  PetscCall(SNESSetType(snes, SNESNEWTONLS));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(TSSetFromOptions(ts));
  PetscCall(TSDestroy(&ts));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorCreate_TS(SnapIntegrator in)
{
  TSIData *d;
  MPI_Comm comm = PETSC_COMM_WORLD;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  d->dense            = TSI_DENSE_AUTO;
  d->dense_degree     = 0;
  d->min_step         = 0;
  d->snes_atol_factor = 0.1;
  PetscOptionsBegin(
      comm, NULL,
      "PETSc TS integrator (-integrator ts): TSBDF order 2 by default; every -ts_*, -ts_adapt_*, -snes_*, -ksp_* option applies (defaults: -ts_rtol "
      "1e-6, -ts_atol rtol * gc [length], -ts_dt 1e-3 of the shortest physical time scale [time], -ts_max_reject 20, -ksp_max_it 50)",
      NULL);
  PetscCall(PetscOptionsEnum("-tsi_dense",
                             "Dense output: auto (TSInterpolate if the TS type has it, else lagrange), ts (TSInterpolate), lagrange (polynomial "
                             "through the last accepted solutions)",
                             "TSInterpolate", TSIDenseTypes, (PetscEnum)d->dense, (PetscEnum *)&d->dense, NULL));
  PetscCall(PetscOptionsInt(
      "-tsi_dense_degree",
      "Degree of the dense-output polynomial (0: automatic = the BDF order for bdf, 3 for other types with TSInterpolate, 2 for lagrange)",
      "TSInterpolate", d->dense_degree, &d->dense_degree, NULL));
  PetscCall(PetscOptionsReal("-tsi_min_step",
                             "Stop with a failure when TS proposes a step below this [time]; 0: 1e-12 max(t, T), T the shortest physical time scale",
                             "TSGetTimeStep", d->min_step, &d->min_step, NULL));
  PetscCall(PetscOptionsReal(
      "-tsi_snes_atol_factor",
      "Newton stops when ||F||_2 <= factor * ts_atol * k0 * sqrt(n), k0 = pi E0/L the softest stiffness [dimensionless]; -snes_atol overrides",
      "SNESSetTolerances", d->snes_atol_factor, &d->snes_atol_factor, NULL));
  PetscOptionsEnd();
  PetscCheck(d->dense_degree >= 0 && d->dense_degree < TSI_MAXNODES, comm, PETSC_ERR_USER,
             "option -tsi_dense_degree: value %" PetscInt_FMT " is not allowed; must be 0 (automatic) to %d", d->dense_degree, TSI_MAXNODES - 1);
  PetscCheck(d->min_step >= 0, comm, PETSC_ERR_USER, "option -tsi_min_step: value %g is not allowed; must be >= 0 (0 = automatic)",
             (double)d->min_step);
  PetscCheck(d->snes_atol_factor > 0, comm, PETSC_ERR_USER, "option -tsi_snes_atol_factor: value %g is not allowed; must be > 0",
             (double)d->snes_atol_factor);
  /* the tolerances now, before any solver exists: TSSetTolerances would
   * refuse a negative atol at set-up with a message that names no option */
  {
    PetscReal rtol = 1e-6, atol = 1;
    PetscBool set;
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_rtol", &rtol, NULL));
    PetscCheck(rtol > 0 && rtol < 0.1, comm, PETSC_ERR_USER, "option -ts_rtol: value %g is not allowed with -integrator ts; must be in (0, 0.1)",
               (double)rtol);
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-ts_atol", &atol, &set));
    PetscCheck(!set || atol > 0, comm, PETSC_ERR_USER, "option -ts_atol: value %g is not allowed with -integrator ts; must be > 0", (double)atol);
  }
  in->caps.adaptive      = PETSC_TRUE;
  in->caps.max_internal  = -1;
  in->caps.petsc_solvers = PETSC_TRUE;
  in->caps.dense_order   = 1;
  in->data               = d;
  in->rtol               = 1e-6;
  in->ops.setup          = SetUp_TS;
  in->ops.step           = Step_TS;
  in->ops.interpolate    = Interpolate_TS;
  in->ops.getstats       = GetStats_TS;
  in->ops.destroy        = Destroy_TS;
  in->ops.solver_help    = SolverHelp_TS;
  PetscFunctionReturn(0);
}
