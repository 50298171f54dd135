/* -integrator ida: the pull-off DAE by SUNDIALS IDA (variable-order,
 * variable-step BDF), Newton with a matrix-free Krylov solver (snapoff's lean
 * GMRES, src/integrator/gmres_lean.c, or SUNDIALS' SPGMR, SPFGMR), the DAE's
 * exact Jacobian action (IDASetJacTimes) and its
 * Fourier-diagonal preconditioner (IDASetPreconditioner, left).
 *
 * The state lives in PETSc Vecs wrapped by nvecpetsc (N_VMake_Petsc); IDA's
 * own vectors are VecDuplicate'd from it, so every callback sees Vecs of the
 * DAE's block layout. Consistent initial values come from the caller (no
 * IDACalcIC). IDA runs in IDA_ONE_STEP mode towards a far stop time
 * (IDASetStopTime), so the caller observes every accepted step and uses
 * IDAGetDky for dense output inside it.
 *
 * Every SUNDIALS return value is checked: a negative one becomes a PETSc
 * error (PETSC_ERR_LIB) naming the call and IDAGetReturnFlagName's text;
 * a failure of IDASolve itself is returned to the caller as a failed step
 * (SnapStepInfo.failed), so that what was reached can still be written. */
#include <ida/ida.h>
#include <sunnonlinsol/sunnonlinsol_newton.h>
#include <nvector/nvector_petsc.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunlinsol/sunlinsol_spfgmr.h>
#include <snapoff/integrator.h>
#include <snapoff/checkpoint.h>
#include <snapoff/reduce.h>
#include "nvec_lean.h"
#include "gmres_lean.h"
#include "error_norm.h"
#include <stdio.h>
#include <string.h>

/* Exact restart from a checkpoint needs IDA's private state (the checkpoint
 * section below says what and why it is safe): SUNDIALS 6.4's private
 * headers only. Any other version restarts by IDAReInit. */
#if SUNDIALS_VERSION_MAJOR == 6 && SUNDIALS_VERSION_MINOR == 4
#define SNAP_IDA_EXACT 1
#include <ida/ida_impl.h>
#include <ida/ida_ls_impl.h>
#include <sundials/sundials_version.h>
/* Exported by libsundials_ida 6.4 (ida.c), declared in no installed header. */
int IDAInitialSetup(IDAMem IDA_mem);
#else
#define SNAP_IDA_EXACT 0
#endif

typedef struct {
  /* options */
  PetscReal rtol, atol, init_step, max_step, eplifac, eta_fixed_max;
  PetscReal atol_used, tstop; /* in use after the set-up (absolute tolerance [length], stop time [time]) */
  PetscReal rel_cap;          /* -ida_relative_cap [units of the state scale g_c]; 0: none */
  PetscReal ycap;             /* rel_cap g_c [length] after the set-up (0: none) */
  PetscInt  maxord, maxl, max_nonlin_iters, max_err_test_fails, max_conv_fails;
  PetscInt  refresh_krylov; /* -ida_pc_refresh_krylov (-1: IDA's set-ups only) */
  PetscReal refresh_cost;   /* -ida_pc_refresh_cost [N log2 N] */
  PetscBool suppress_alg, lean_vec;
  char      linsol[16];
  char      norm[8];        /* error norm of the local error and Newton tests: rms (IDA's) or max */
  char      newton_test[8]; /* Newton convergence test: ida (IDA's own) or carry (NewtonTestCarry) */
  /* objects */
  SUNContext         ctx;
  void              *mem;
  SUNLinearSolver    LS;
  SUNNonlinearSolver NLS;       /* ours only with -ida_newton_test carry (else IDA's own) */
  PetscReal          nt_ss;     /* carry: the Newton rate factor rate/(1 - rate) last measured (IDA's ss) */
  PetscReal          nt_oldnrm; /* carry: the first correction's norm of the current solve */
  Vec                Yv, Ypv, idv, dkyv;
  N_Vector           y, yp, id, dky;
  Vec                dkyuv; /* u-block-sized wrapper without an array (lean ops only): Interpolate_U_IDA */
  N_Vector           dkyu;
  PetscInt           nlu; /* local length of the u block */
  SnapDAE            dae;
  PetscReal          tlast; /* end of the last accepted step whose solution y, yp IDASolve returned (have_last) */
  PetscBool          have_last;
  PetscErrorCode     perr;        /* PETSc error raised inside a callback */
  char               errmsg[768]; /* last error message of IDA's error handler */
} IDAData;

#define SnapIDACall(call)                                                                                                                            \
  do {                                                                                                                                               \
    int _flag = (call);                                                                                                                              \
    PetscCheck(_flag >= 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNDIALS call %s failed: %s (flag %d)%s%s", #call, IDAGetReturnFlagName(_flag), _flag,  \
               d->errmsg[0] ? ": " : "", d->errmsg);                                                                                                 \
  } while (0)

static void ErrHandler(int code, const char *module, const char *function, char *msg, void *ud)
{
  IDAData *d = (IDAData *)ud;
  if (code < 0) snprintf(d->errmsg, sizeof(d->errmsg), "%s in %s: %s", module ? module : "IDA", function ? function : "?", msg ? msg : "");
  else PetscInfo(NULL, "IDA warning in %s: %s\n", function ? function : "?", msg ? msg : "");
}

/* ---------------------------------------------------------------- callbacks */
/* IDA's error weights w_i = 1/(rtol |y_i| + atol), recomputed from phi[0]
 * before every step. IDA's own version (IDAEwtSetSS) makes five passes over
 * the state (N_VAbs, N_VScale, N_VAddConst, N_VMin, N_VInv); this is one, with
 * the same arithmetic in the same order, so the weights are bit-identical.
 * atol > 0 (checked at set-up), so no weight can be zero or negative and the
 * N_VMin test (a reduction) is not needed.
 * -ida_relative_cap C (off by default; -pull_accuracy sets 20): the relative part uses
 * min(|y_i|, C g_c). The error of u is the error of the gap, which sets the
 * cohesive force on the scale g_c; a weight relative to |u| loosens that
 * control with the indentation, which grows with R0 (docs/convergence.md
 * section 7.3). */
static int ErrorWeights(N_Vector y, N_Vector ewt, void *ud)
{
  IDAData           *d    = (IDAData *)ud;
  const PetscReal    rtol = d->rtol, atol = d->atol_used;
  const PetscScalar *ya = NULL;
  PetscScalar       *wa = NULL;
  PetscInt           n;

  if (VecGetLocalSize(N_VGetVector_Petsc(y), &n) || VecGetArrayRead(N_VGetVector_Petsc(y), &ya) || VecGetArrayWrite(N_VGetVector_Petsc(ewt), &wa))
    return -1;
  {
    /* no cap: an infinite one, min(|y|, inf) = |y| exactly; written as
     * a > cap ? cap : a so that a NaN in y stays a NaN weight (the error
     * test then fails) instead of becoming the cap's weight */
    const PetscReal cap = d->ycap > 0 ? d->ycap : PETSC_INFINITY;
    for (PetscInt i = 0; i < n; i++) {
      const PetscReal a = PetscAbsScalar(ya[i]);
      wa[i]             = 1.0 / (rtol * (a > cap ? cap : a) + atol);
    }
  }
  if (VecRestoreArrayWrite(N_VGetVector_Petsc(ewt), &wa) || VecRestoreArrayRead(N_VGetVector_Petsc(y), &ya)) return -1;
  return 0;
}

static int Res(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, void *ud)
{
  IDAData *d = (IDAData *)ud;
  d->perr    = SnapDAEResidual(d->dae, t, N_VGetVector_Petsc(yy), N_VGetVector_Petsc(yp), N_VGetVector_Petsc(rr));
  return d->perr ? -1 : 0;
}

static int JacTimes(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, N_Vector v, N_Vector Jv, realtype cj, void *ud, N_Vector t1, N_Vector t2)
{
  IDAData *d = (IDAData *)ud;
  (void)yp;
  (void)rr;
  (void)t1;
  (void)t2;
  d->perr = SnapDAEJacobianApply(d->dae, t, N_VGetVector_Petsc(yy), cj, N_VGetVector_Petsc(v), N_VGetVector_Petsc(Jv));
  return d->perr ? -1 : 0;
}

static int PSetup(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, realtype cj, void *ud)
{
  IDAData *d = (IDAData *)ud;
  (void)yp;
  (void)rr;
  d->perr = SnapDAEPCSetup(d->dae, t, N_VGetVector_Petsc(yy), cj);
  return d->perr ? -1 : 0;
}

/* -ida_newton_test carry: IDA's convergence test (idaNlsConvTest of SUNDIALS
 * 6.4: accept when ss |delta| <= tol, ss = rate/(1 - rate) from the ratio of
 * successive corrections, rate > 0.9 a convergence failure) with one change:
 * ss is the rate last measured, kept across steps. IDA resets ss to 100
 * whenever the step size (cj) changed and to 20 at every preconditioner
 * set-up, which forces a second Newton iteration after every change: right
 * for its modified Newton, whose iteration matrix is that of an older cj,
 * but here every Jacobian product is exact at the current cj and iterate
 * (JacTimes) and only the preconditioner is older, which GMRES absorbs, so a
 * step change does not slow the convergence (measured: R0 = 1, v_p = 1e-2,
 * EPS = 1e-3, 1.30 Newton iterations per step with IDA's test, 1.04 with
 * this one, the same errors; docs/numerics.md). The first solve starts from
 * IDA's 20. */
static int NewtonTestCarry(SUNNonlinearSolver NLS, N_Vector ycor, N_Vector del, realtype tol, N_Vector ewt, void *ud)
{
  IDAData       *d      = (IDAData *)ud;
  const realtype delnrm = N_VWrmsNorm(del, ewt); /* the error norm in use (rms or max: the vectors' ops) */
  int            m;

  (void)ycor;
  if (SUNNonlinSolGetCurIter(NLS, &m) != SUN_NLS_SUCCESS) return -1;
  if (m == 0) {
    d->nt_oldnrm = delnrm;
    if (delnrm <= 1e-8 * tol) return SUN_NLS_SUCCESS; /* IDA's direct test, 1e-4 toldel = 1e-8 epsNewt */
  } else {
    const realtype rate = PetscPowReal(delnrm / d->nt_oldnrm, 1.0 / m);
    if (!(rate <= 0.9)) return SUN_NLS_CONV_RECVR; /* IDA's RATEMAX; a NaN fails too */
    d->nt_ss = rate / (1.0 - rate);
  }
  return d->nt_ss * delnrm <= tol ? SUN_NLS_SUCCESS : SUN_NLS_CONTINUE;
}

static int PSolve(realtype t, N_Vector yy, N_Vector yp, N_Vector rr, N_Vector rvec, N_Vector zvec, realtype cj, realtype delta, void *ud)
{
  IDAData *d = (IDAData *)ud;
  Vec      r = N_VGetVector_Petsc(rvec), z = N_VGetVector_Petsc(zvec);
  (void)yp;
  (void)rr;
  (void)delta;
  if (d->refresh_krylov >= 0) {
    d->perr = SnapDAEPCRefresh(d->dae, t, N_VGetVector_Petsc(yy), cj, d->refresh_krylov, d->refresh_cost);
    if (d->perr) return -1;
  }
  if (r == z) { /* not done by IDA's Krylov solvers, but allowed by the interface */
    d->perr = VecCopy(r, d->dkyv);
    if (!d->perr) d->perr = SnapDAEPCApply(d->dae, cj, d->dkyv, z);
  } else d->perr = SnapDAEPCApply(d->dae, cj, r, z);
  return d->perr ? -1 : 0;
}

/* ---------------------------------------------------------------- ops */
static PetscErrorCode SetUp_IDA(SnapIntegrator in, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop)
{
  IDAData  *d    = (IDAData *)in->data;
  MPI_Comm  comm = PETSC_COMM_WORLD;
  PetscReal atol;

  PetscFunctionBegin;
  d->dae       = dae;
  atol         = d->atol > 0 ? d->atol : d->rtol * SnapDAEStateScale(dae);
  d->atol_used = atol;
  d->ycap      = d->rel_cap > 0 ? d->rel_cap * SnapDAEStateScale(dae) : 0;
  d->tstop     = tstop;
  {
    int flag = SUNContext_Create((void *)&comm, &d->ctx);
    PetscCheck(flag == 0, comm, PETSC_ERR_LIB, "SUNDIALS call SUNContext_Create failed (flag %d)", flag);
  }
  PetscCall(VecDuplicate(Y0, &d->Yv));
  PetscCall(VecDuplicate(Y0, &d->Ypv));
  PetscCall(VecDuplicate(Y0, &d->idv));
  PetscCall(VecDuplicate(Y0, &d->dkyv));
  PetscCall(VecCopy(Y0, d->Yv));
  PetscCall(VecCopy(Ydot0, d->Ypv));
  PetscCall(SnapDAEDifferentialIds(dae, d->idv));
  d->y   = N_VMake_Petsc(d->Yv, d->ctx);
  d->yp  = N_VMake_Petsc(d->Ypv, d->ctx);
  d->id  = N_VMake_Petsc(d->idv, d->ctx);
  d->dky = N_VMake_Petsc(d->dkyv, d->ctx);
  PetscCheck(d->y && d->yp && d->id && d->dky, comm, PETSC_ERR_LIB, "SUNDIALS call N_VMake_Petsc failed");
  /* rank-independent WRMS norms (src/reduce.c); IDA's clones copy the ops */
  PetscCall(SnapReduceNVector(d->y));
  PetscCall(SnapReduceNVector(d->yp));
  PetscCall(SnapReduceNVector(d->id));
  PetscCall(SnapReduceNVector(d->dky));
  if (d->lean_vec) { /* before IDAInit and the linear solver: their vectors are clones of y and inherit the ops */
    PetscCall(SnapNVecLean(d->y));
    PetscCall(SnapNVecLean(d->yp));
    PetscCall(SnapNVecLean(d->id));
    PetscCall(SnapNVecLean(d->dky));
  }
  if (d->lean_vec) {
    /* dense output of the u block alone: the lean linear combination takes
     * its length from the output vector and reads that prefix of each history
     * vector, which is each rank's u block (local layout [u | w_1 .. w_m]) */
    Vec u;
    PetscCall(SnapDAEGetU(dae, Y0, &u));
    PetscCall(VecGetLocalSize(u, &d->nlu));
    PetscCall(SnapDAERestoreU(dae, Y0, &u));
    PetscCall(VecCreateMPIWithArray(comm, 1, d->nlu, PETSC_DECIDE, NULL, &d->dkyuv));
    d->dkyu = N_VMake_Petsc(d->dkyuv, d->ctx);
    PetscCheck(d->dkyu, comm, PETSC_ERR_LIB, "SUNDIALS call N_VMake_Petsc failed");
    PetscCall(SnapNVecLean(d->dkyu));
  }
  if (!strcmp(d->norm, "max")) { /* after the lean ops, which would replace the norms again */
    PetscCall(SnapNVecMaxNorm(d->y));
    PetscCall(SnapNVecMaxNorm(d->yp));
    PetscCall(SnapNVecMaxNorm(d->id));
    PetscCall(SnapNVecMaxNorm(d->dky));
  }
  d->mem = IDACreate(d->ctx);
  PetscCheck(d->mem, comm, PETSC_ERR_LIB, "SUNDIALS call IDACreate failed");
  SnapIDACall(IDASetErrHandlerFn(d->mem, ErrHandler, d));
  SnapIDACall(IDASetUserData(d->mem, d));
  SnapIDACall(IDAInit(d->mem, Res, t0, d->y, d->yp));
  PetscCheck(atol > 0 && d->rtol >= 0, comm, PETSC_ERR_USER,
             "IDA tolerances: need -ida_rtol >= 0 and an absolute tolerance > 0 (got rtol %g, atol %g)", (double)d->rtol, (double)atol);
  if (!strcmp(d->newton_test, "carry")) {
    /* SUNDIALS' Newton solver, as IDAInit makes it, with our test; before
     * IDASetMaxNonlinIters, which sets the attached solver's limit */
    d->NLS = SUNNonlinSol_Newton(d->y, d->ctx);
    PetscCheck(d->NLS, comm, PETSC_ERR_LIB, "SUNDIALS call SUNNonlinSol_Newton failed (out of memory?)");
    SnapIDACall(IDASetNonlinearSolver(d->mem, d->NLS));
    SnapIDACall(SUNNonlinSolSetConvTestFn(d->NLS, NewtonTestCarry, d)); /* after IDASetNonlinearSolver, which installs IDA's */
    d->nt_ss = 20.0;
  }
  SnapIDACall(IDASStolerances(d->mem, d->rtol, atol)); /* IDA checks them; the weights are then ours (one pass, same numbers) */
  SnapIDACall(IDAWFtolerances(d->mem, ErrorWeights));
  SnapIDACall(IDASetId(d->mem, d->id));
  SnapIDACall(IDASetSuppressAlg(d->mem, d->suppress_alg ? SUNTRUE : SUNFALSE));
  SnapIDACall(IDASetMaxOrd(d->mem, (int)d->maxord));
  SnapIDACall(IDASetMaxNumSteps(d->mem, 100000));
  /* IDA's own estimate of the first step assumes yp carries the time scale;
   * here Ydot(0) = 0 (an equilibrium) and it would try the whole interval */
  SnapIDACall(IDASetInitStep(d->mem, d->init_step > 0 ? d->init_step : 1e-3 * SnapDAETimeScale(dae)));
  if (d->max_step > 0) SnapIDACall(IDASetMaxStep(d->mem, d->max_step));
  SnapIDACall(IDASetMaxNonlinIters(d->mem, (int)d->max_nonlin_iters));
  SnapIDACall(IDASetMaxErrTestFails(d->mem, (int)d->max_err_test_fails));
  SnapIDACall(IDASetMaxConvFails(d->mem, (int)d->max_conv_fails));
  SnapIDACall(IDASetEtaFixedStepBounds(d->mem, 1.0, d->eta_fixed_max)); /* 1: IDA's lower bound (a step is kept unless it must shrink) */
  SnapIDACall(IDASetStopTime(d->mem, tstop));
  if (!strcmp(d->linsol, "spfgmr")) d->LS = SUNLinSol_SPFGMR(d->y, SUN_PREC_LEFT, (int)d->maxl, d->ctx);
  else if (!strcmp(d->linsol, "spgmr")) d->LS = SUNLinSol_SPGMR(d->y, SUN_PREC_LEFT, (int)d->maxl, d->ctx);
  else d->LS = SnapGMRESLean(d->y, (int)d->maxl, d->ctx); /* gmres: SPGMR's arithmetic without its copies */
  PetscCheck(d->LS, comm, PETSC_ERR_LIB, "creating the Krylov solver -ida_linsol %s failed (out of memory?)", d->linsol);
  SnapIDACall(IDASetLinearSolver(d->mem, d->LS, NULL));
  SnapIDACall(IDASetJacTimes(d->mem, NULL, JacTimes));
  SnapIDACall(IDASetPreconditioner(d->mem, PSetup, PSolve));
  SnapIDACall(IDASetEpsLin(d->mem, d->eplifac));
  in->rtol = d->rtol;
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_IDA(SnapIntegrator in, SnapStepInfo *info)
{
  IDAData *d    = (IDAData *)in->data;
  realtype tret = 0, h = 0, tcur = 0;
  int      flag, k = 0;

  PetscFunctionBegin;
  d->perr      = 0;
  d->errmsg[0] = 0;
  d->have_last = PETSC_FALSE;
  SnapIDACall(IDAGetCurrentTime(d->mem, &tcur));
  flag = IDASolve(d->mem, tcur + 1e300, &tret, d->y, d->yp, IDA_ONE_STEP);
  if (flag < 0) {
    PetscCall(d->perr); /* a PETSc error inside a callback is a bug or a resource problem, not a failed step */
    info->failed = PETSC_TRUE;
    info->t      = tcur;
    info->t_prev = tcur;
    snprintf(info->reason, sizeof(info->reason), "IDASolve returned %s (flag %d)%s%s", IDAGetReturnFlagName(flag), flag, d->errmsg[0] ? ": " : "",
             d->errmsg);
    PetscFunctionReturn(0);
  }
  SnapIDACall(IDAGetLastStep(d->mem, &h));
  SnapIDACall(IDAGetLastOrder(d->mem, &k));
  d->tlast     = tret;
  d->have_last = PETSC_TRUE;
  info->t      = tret;
  info->h      = h;
  info->t_prev = tret - h;
  info->order  = k;
  PetscFunctionReturn(0);
}

static PetscErrorCode Interpolate_IDA(SnapIntegrator in, PetscReal t, PetscInt k, Vec out)
{
  IDAData *d = (IDAData *)in->data;
  PetscInt nout, nown;
  int      dkyflag;

  PetscFunctionBegin;
  d->errmsg[0] = 0;
  if (d->have_last && t == d->tlast && k <= 1) {
    /* the step end: the solution and its derivative IDASolve returned (the
     * corrected y_n and the BDF y'_n, the values the interpolating polynomial
     * takes there up to rounding): a copy instead of a combination of the
     * k + 1 history vectors. The observers evaluate every step end. */
    PetscCall(VecCopy(k == 0 ? d->Yv : d->Ypv, out));
    PetscFunctionReturn(0);
  }
  if (k >= 2) { /* IDAGetDky refuses k above the order of the last step: that derivative of its polynomial is 0 */
    int kused = 0;
    SnapIDACall(IDAGetLastOrder(d->mem, &kused));
    if (k > kused) {
      PetscCall(VecSet(out, 0.0));
      PetscFunctionReturn(0);
    }
  }
  PetscCall(VecGetLocalSize(out, &nout));
  PetscCall(VecGetLocalSize(d->dkyv, &nown));
  if (nout == nown) { /* straight into out: the wrapper points at it for this call (no copy) */
    N_VSetVector_Petsc(d->dky, out);
    dkyflag = IDAGetDky(d->mem, t, (int)k, d->dky);
    N_VSetVector_Petsc(d->dky, d->dkyv);
    SnapIDACall(dkyflag); /* IDAGetDky */
  } else {
    SnapIDACall(IDAGetDky(d->mem, t, (int)k, d->dky));
    PetscCall(VecCopy(d->dkyv, out));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Interpolate_U_IDA(SnapIntegrator in, PetscReal t, Vec out)
{
  IDAData     *d = (IDAData *)in->data;
  PetscScalar *a;
  int          flag;

  PetscFunctionBegin;
  if (!d->dkyu) {
    PetscCall(Interpolate_IDA(in, t, 0, out));
    PetscFunctionReturn(0);
  }
  d->errmsg[0] = 0;
  PetscCall(VecGetArray(out, &a));
  if (d->have_last && t == d->tlast) { /* the step end: IDASolve's y, as in Interpolate_IDA */
    const PetscScalar *y;
    PetscCall(VecGetArrayRead(d->Yv, &y));
    PetscCall(PetscArraycpy(a, y, d->nlu));
    PetscCall(VecRestoreArrayRead(d->Yv, &y));
    PetscCall(VecRestoreArray(out, &a));
    PetscFunctionReturn(0);
  }
  PetscCall(VecPlaceArray(d->dkyuv, a));
  flag = IDAGetDky(d->mem, t, 0, d->dkyu);
  PetscCall(VecResetArray(d->dkyuv));
  PetscCall(VecRestoreArray(out, &a));
  SnapIDACall(flag); /* IDAGetDky */
  PetscFunctionReturn(0);
}

static PetscErrorCode GetStats_IDA(SnapIntegrator in, SnapIntegratorStats *s)
{
  IDAData *d = (IDAData *)in->data;
  long int v;

  PetscFunctionBegin;
  if (!d->mem) PetscFunctionReturn(0);
  SnapIDACall(IDAGetNumSteps(d->mem, &v));
  s->steps = v;
  SnapIDACall(IDAGetNumErrTestFails(d->mem, &v));
  s->err_test_fails = v;
  SnapIDACall(IDAGetNumNonlinSolvConvFails(d->mem, &v));
  s->conv_fails = v;
  SnapIDACall(IDAGetNumNonlinSolvIters(d->mem, &v));
  s->newton_iters = v;
  SnapIDACall(IDAGetNumLinIters(d->mem, &v));
  s->krylov_iters = v;
  SnapIDACall(IDAGetNumLinConvFails(d->mem, &v));
  s->lin_conv_fails = v;
  SnapIDACall(IDAGetNumResEvals(d->mem, &v));
  s->res_evals = v;
  SnapIDACall(IDAGetNumLinResEvals(d->mem, &v));
  s->res_evals += v;
  SnapIDACall(IDAGetNumJtimesEvals(d->mem, &v));
  s->jac_vecs = v;
  SnapIDACall(IDAGetNumPrecEvals(d->mem, &v));
  s->pc_setups = v;
  SnapIDACall(IDAGetNumPrecSolves(d->mem, &v));
  s->pc_solves = v;
  PetscFunctionReturn(0);
}

/* -pull_accuracy EPS (relative accuracy wanted in F_p and W): the rule
 * calibrated by the convergence study (docs/convergence.md section 7): the
 * local error test in the max norm (src/integrator/error_norm.c) with
 * rtol = EPS^(3/2) (1e-3, 3.2e-5, 1e-6 for EPS = 1e-2, 1e-3, 1e-4) and
 * atol = rtol gc (the default). Measured at R0 = 1, E1/E0 = 100,
 * v_p = 1e-3 ... 10, the error in F_p and W is at most 0.33 EPS, 0.18 EPS
 * and 0.53 EPS there. rtol = EPS/10 would also meet EPS, but with the error
 * of rtol 1e-5 ... 1e-7 stalling at 2e-5 - 8e-5 (v_p = 1e-2 ... 1) the run at
 * EPS/10 of -pull_error_estimate would not be more accurate than the run it
 * checks. Below EPS = 1e-4 that stall (the kink of the cohesive law at
 * g = gc, docs/convergence.md 7.1) is the error: the rule is not offered
 * there. The tolerances it chooses must not be given too. */
#define SNAP_ACCURACY_RELATIVE_CAP 20.0 /* -pull_accuracy's cap of the relative error weights [gc] */
#define SNAP_ACCURACY_ETA_FIXED_MAX 1.2 /* -pull_accuracy's -ida_eta_fixed_max [dimensionless] ... */
#define SNAP_ACCURACY_ETA_EPS 3e-3      /* ... for EPS up to this */
static PetscErrorCode Accuracy_IDA(SnapIntegrator in, PetscReal eps)
{
  IDAData           *d      = (IDAData *)in->data;
  static const char *own[3] = {"-ida_rtol", "-ida_atol", "-ida_error_norm"};

  PetscFunctionBegin;
  for (PetscInt k = 0; k < 3; k++) {
    PetscBool set;
    PetscCall(PetscOptionsHasName(NULL, NULL, own[k], &set));
    PetscCheck(!set, PETSC_COMM_WORLD, PETSC_ERR_USER, "option %s: cannot be combined with -pull_accuracy, which chooses it (docs/convergence.md)",
               own[k]);
  }
  d->rtol = eps * PetscSqrtReal(eps);
  d->atol = 0; /* rtol * gc */
  {
    /* the relative part of the weights capped at 20 gc unless -ida_relative_cap
     * is given (0 there turns it off): measured at R0 = 64, v_p = 0.1, EPS =
     * 1e-3 over FFTW plan variants, F_p errs +2.5e-4 ... +1.6e-3 without a cap
     * (the weights relative to |u| loosen the gap's control as the
     * indentation grows), +1.1e-4 and +2.4e-4 with it, for 2.2x the steps;
     * |u| stays below 20 gc at R0 = 1, where the rule was calibrated
     * (bit-identical there) and at R0 = 8, v_p = 1 (docs/convergence.md 7.3) */
    PetscBool set;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-ida_relative_cap", &set));
    if (!set) d->rel_cap = SNAP_ACCURACY_RELATIVE_CAP;
  }
  PetscCall(PetscStrncpy(d->norm, "max", sizeof(d->norm)));
  {
    /* unless chosen: the Newton test that keeps its rate across steps, and
     * for EPS <= 3e-3 a step that follows the error sooner (growth by 1.2
     * instead of IDA's all-or-2). The two go together: the smaller growth
     * changes the step at almost every step, and IDA's test then takes a
     * second Newton iteration each time. docs/convergence.md 7.4: R0 = 64,
     * v_p = 0.01, EPS = 1e-3 142.6 -> 96.4 s CPU; at EPS = 1e-2 (rtol 1e-3)
     * the growth of 1.2 let W err 1.3 EPS (v_p = 0.1), so IDA's bound stays
     * there. */
    PetscBool set;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-ida_newton_test", &set));
    if (!set) PetscCall(PetscStrncpy(d->newton_test, "carry", sizeof(d->newton_test)));
    PetscCall(PetscOptionsHasName(NULL, NULL, "-ida_eta_fixed_max", &set));
    if (!set && eps <= SNAP_ACCURACY_ETA_EPS) d->eta_fixed_max = SNAP_ACCURACY_ETA_FIXED_MAX;
  }
  in->rtol = d->rtol;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------- checkpoint
 *
 * Exact restart (SUNDIALS 6.4 only). After an accepted step in IDA_ONE_STEP
 * mode, what IDA does next is a function of (read off SUNDIALS 6.4.1's
 * ida.c, ida_nls.c, ida_ls.c and the Newton solver: IDASolve, IDAStopTest1,
 * IDAStep, IDASetCoeffs, IDAPredict, IDANls, IDATestError, IDAHandleNFlag,
 * IDACompleteStep, idaNlsLSetup, idaNlsConvTest, idaLsSolve):
 *  - the divided differences phi[0..max(maxord,3)] (IDAGetDky reads them too);
 *  - the step-size history psi, and alpha, beta, sigma, gamma, which
 *    IDASetCoeffs does not recompute after k + 2 steps at constant h and k
 *    (ns = kk + 2), so they carry over from older steps;
 *  - the order state kk, kused, knew, phase, ns; the step sizes hh, hused,
 *    eta (and hin, h0u: first step only, kept for IDAGetActualInitStep);
 *  - tn and tretlast (the ONE_STEP stop test compares them), tstop;
 *  - cj and cjlast (ss is reset when cj changes), cjold and cjratio (the
 *    preconditioner set-up is triggered when cj/cjold leaves
 *    [(1-dcj)/(1+dcj), (1+dcj)/(1-dcj)]), ss (the Newton convergence rate
 *    carried from step to step), oldnrm, epsNewt and toldel (set by the
 *    first call), tolsf; with -ida_newton_test carry our test's nt_ss in
 *    place of ss (NewtonTestCarry);
 *  - the counters nst (IDASolve's and IDAStep's "first step" branches test
 *    nst == 0), nre, ncfn, netf, nni, nnf, nsetups, and the linear solver
 *    interface's nje, npe, nli, nps, ncfl, nreDQ, njtsetup, njtimes.
 * Not needed: ewt (recomputed from phi[0] before every step), yy, yp,
 * yypredict, yppredict, delta, savres, ee, tempv* (scratch overwritten in
 * the step before being read), the IC and root-finding fields (unused
 * here), the options (identical: the same set-up, checked below). The
 * Newton solver holds no state across steps (its jcur is false after every
 * successful solve, as after its initialisation); the Krylov solver (gmres,
 * SPGMR) starts every solve from a zero guess; idaLsPerf's marks are reset at every IDASolve call.
 * The fields are written after IDAInit of the same problem; IDAInitialSetup
 * (what IDASolve does at its first call: error weights, linit: SPGMR's
 * allocation, the nonlinear solver's initialisation) is then called by hand,
 * because IDASolve only calls it while nst == 0. The restarted run then
 * takes the same steps, Newton and Krylov iterations as the uninterrupted one.
 *
 * Safety: ida_impl.h and ida_ls_impl.h are SUNDIALS' private headers, whose
 * layout changes between minor versions. The exact path is compiled only
 * against 6.4 headers and taken only when the library loaded at run time
 * reports 6.4 too (SUNDIALSGetVersionNumber); the record carries its own
 * layout version and size. Otherwise -- or when an option the continuation
 * depends on differs from the checkpoint's -- the restart re-initialises IDA
 * at the checkpoint (IDAReInit with t_n, y_n, y'_n, order 1, the step IDA
 * would have tried next as the first), which continues the pull within the
 * tolerance but not step for step (docs/robustness.md section 6). */

#if SNAP_IDA_EXACT
/* The options the continuation depends on: an exact restart needs them equal. */
typedef struct {
  PetscReal rtol, atol, max_step, eplifac, tstop, ycap, eta_fixed_max;
  PetscInt  maxord, maxl, max_nonlin_iters, max_err_test_fails, max_conv_fails;
  PetscBool suppress_alg;
  char      linsol[16];
  char      norm[8];        /* -ida_error_norm: the steps depend on it */
  char      newton_test[8]; /* -ida_newton_test: so do the Newton iterations */
} IDAConfig;

static void ConfigOf(IDAData *d, IDAConfig *c)
{
  memset(c, 0, sizeof(*c)); /* padding too: the record's bytes are compared */
  c->rtol               = d->rtol;
  c->atol               = d->atol_used;
  c->ycap               = d->ycap;
  c->max_step           = d->max_step;
  c->eplifac            = d->eplifac;
  c->eta_fixed_max      = d->eta_fixed_max;
  c->tstop              = d->tstop;
  c->maxord             = d->maxord;
  c->maxl               = d->maxl;
  c->max_nonlin_iters   = d->max_nonlin_iters;
  c->max_err_test_fails = d->max_err_test_fails;
  c->max_conv_fails     = d->max_conv_fails;
  c->suppress_alg       = d->suppress_alg;
  {
    /* gmres is SPGMR's arithmetic (test pull_gmres_lean): a checkpoint of one restarts with the other */
    const char  *ls = strcmp(d->linsol, "gmres") ? d->linsol : "spgmr";
    const size_t n  = PetscMin(strlen(ls), sizeof(c->linsol) - 1); /* c is zeroed: terminated */
    memcpy(c->linsol, ls, n);
  }
  memcpy(c->norm, d->norm, sizeof(c->norm));
  memcpy(c->newton_test, d->newton_test, sizeof(c->newton_test));
}

/* 6.4.1 field set, version 5 of this record (the error norm, the weights' cap, the fixed-step bound, then the Newton test in
 * IDAConfig and its carried rate nt_ss) */
#define SNAP_IDA_HISTORY_LAYOUT 640105

typedef struct {
  int       layout, maxcol;
  IDAConfig cfg;
  realtype  psi[MXORDP1], alpha[MXORDP1], beta[MXORDP1], sigma[MXORDP1], gamma[MXORDP1];
  int       kk, kused, knew, phase, ns, tstopset;
  realtype  hin, h0u, hh, hused, eta, tn, tretlast, tstop;
  realtype  cj, cjlast, cjold, cjratio, ss, oldnrm, epsNewt, toldel, tolsf;
  long int  nst, nre, ncfn, netf, nni, nnf, nsetups;
  long int  nje, npe, nli, nps, ncfl, nreDQ, njtsetup, njtimes;
  realtype  nt_ss; /* -ida_newton_test carry: the rate carried from step to step (our test's ss) */
} IDAHistory;

/* the library loaded at run time is the one the headers describe */
static PetscBool RuntimeIs64(void)
{
  int  major = 0, minor = 0, patch = 0;
  char label[64];
  if (SUNDIALSGetVersionNumber(&major, &minor, &patch, label, (int)sizeof(label))) return PETSC_FALSE;
  return major == 6 && minor == 4 ? PETSC_TRUE : PETSC_FALSE;
}

#define HCOPY(dst, src, f) (dst)->f = (src)->ida_##f
#define HBACK(dst, src, f) (dst)->ida_##f = (src)->f
#define HFIELDS(OP, a, b)                                                                                                                            \
  do {                                                                                                                                               \
    OP(a, b, kk);                                                                                                                                    \
    OP(a, b, kused);                                                                                                                                 \
    OP(a, b, knew);                                                                                                                                  \
    OP(a, b, phase);                                                                                                                                 \
    OP(a, b, ns);                                                                                                                                    \
    OP(a, b, tstopset);                                                                                                                              \
    OP(a, b, hin);                                                                                                                                   \
    OP(a, b, h0u);                                                                                                                                   \
    OP(a, b, hh);                                                                                                                                    \
    OP(a, b, hused);                                                                                                                                 \
    OP(a, b, eta);                                                                                                                                   \
    OP(a, b, tn);                                                                                                                                    \
    OP(a, b, tretlast);                                                                                                                              \
    OP(a, b, tstop);                                                                                                                                 \
    OP(a, b, cj);                                                                                                                                    \
    OP(a, b, cjlast);                                                                                                                                \
    OP(a, b, cjold);                                                                                                                                 \
    OP(a, b, cjratio);                                                                                                                               \
    OP(a, b, ss);                                                                                                                                    \
    OP(a, b, oldnrm);                                                                                                                                \
    OP(a, b, epsNewt);                                                                                                                               \
    OP(a, b, toldel);                                                                                                                                \
    OP(a, b, tolsf);                                                                                                                                 \
    OP(a, b, nst);                                                                                                                                   \
    OP(a, b, nre);                                                                                                                                   \
    OP(a, b, ncfn);                                                                                                                                  \
    OP(a, b, netf);                                                                                                                                  \
    OP(a, b, nni);                                                                                                                                   \
    OP(a, b, nnf);                                                                                                                                   \
    OP(a, b, nsetups);                                                                                                                               \
  } while (0)
#define LSFIELDS(OP, a, b)                                                                                                                           \
  do {                                                                                                                                               \
    OP(a, b, nje);                                                                                                                                   \
    OP(a, b, npe);                                                                                                                                   \
    OP(a, b, nli);                                                                                                                                   \
    OP(a, b, nps);                                                                                                                                   \
    OP(a, b, ncfl);                                                                                                                                  \
    OP(a, b, nreDQ);                                                                                                                                 \
    OP(a, b, njtsetup);                                                                                                                              \
    OP(a, b, njtimes);                                                                                                                               \
  } while (0)
#define LCOPY(dst, src, f) (dst)->f = (src)->f

/* Saves IDA's history, or restores it when the checkpoint's options match
 * (*exact then PETSC_TRUE). */
static PetscErrorCode History(SnapIntegrator in, SnapCheckpoint ck, PetscBool *exact)
{
  IDAData   *d  = (IDAData *)in->data;
  IDAMem     im = (IDAMem)d->mem;
  IDALsMem   lm = (IDALsMem)im->ida_lmem;
  IDAHistory h;
  IDAConfig  cfg;
  const int  maxcol = PetscMax(im->ida_maxord_alloc, 3);

  PetscFunctionBegin;
  *exact = PETSC_FALSE;
  PetscCheck(lm, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "IDA checkpoint: no linear solver attached");
  ConfigOf(d, &cfg);
  memset(&h, 0, sizeof(h));
  if (!SnapCheckpointLoading(ck)) {
    h.layout = SNAP_IDA_HISTORY_LAYOUT;
    h.maxcol = maxcol;
    h.cfg    = cfg;
    for (int j = 0; j < MXORDP1; j++) {
      h.psi[j]   = im->ida_psi[j];
      h.alpha[j] = im->ida_alpha[j];
      h.beta[j]  = im->ida_beta[j];
      h.sigma[j] = im->ida_sigma[j];
      h.gamma[j] = im->ida_gamma[j];
    }
    HFIELDS(HCOPY, &h, im);
    LSFIELDS(LCOPY, &h, lm);
    h.nt_ss = d->nt_ss;
  }
  PetscCall(SnapCheckpointBytes(ck, "integrator.ida.history", sizeof(h), &h));
  if (SnapCheckpointLoading(ck)) {
    if (h.layout != SNAP_IDA_HISTORY_LAYOUT || h.maxcol != maxcol || memcmp(&h.cfg, &cfg, sizeof(cfg))) {
      PetscCall(
          PetscInfo(NULL, "IDA restart: the checkpoint's IDA options or layout differ from this run's; re-initialising IDA (not step for step)\n"));
      PetscFunctionReturn(0);
    }
  }
  for (int j = 0; j <= maxcol; j++) {
    char name[64];
    snprintf(name, sizeof(name), "integrator.ida.phi%d", j);
    PetscCall(SnapCheckpointVec(ck, name, N_VGetVector_Petsc(im->ida_phi[j])));
  }
  if (SnapCheckpointLoading(ck)) {
    for (int j = 0; j < MXORDP1; j++) {
      im->ida_psi[j]   = h.psi[j];
      im->ida_alpha[j] = h.alpha[j];
      im->ida_beta[j]  = h.beta[j];
      im->ida_sigma[j] = h.sigma[j];
      im->ida_gamma[j] = h.gamma[j];
    }
    HFIELDS(HBACK, im, &h);
    /* IDASolve's first-call set-up (it skips it now that nst > 0); it zeroes
     * the linear solver interface's counters, so these come after it */
    SnapIDACall(IDAInitialSetup(im));
    im->ida_SetupDone = SUNTRUE;
    LSFIELDS(LCOPY, lm, &h);
    d->nt_ss = h.nt_ss;
    *exact   = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}
#undef HCOPY
#undef HBACK
#undef HFIELDS
#undef LSFIELDS
#undef LCOPY
#endif

/* The checkpoint: t_n, y_n, y'_n and the step IDA would try next (enough for
 * the fallback), whether IDA's history follows, and the history (above). */
static PetscErrorCode Checkpoint_IDA(SnapIntegrator in, SnapCheckpoint ck)
{
  IDAData  *d = (IDAData *)in->data;
  realtype  th[2];
  int       hist  = 0;
  PetscBool exact = PETSC_FALSE;

  PetscFunctionBegin;
  if (!SnapCheckpointLoading(ck)) {
    SnapIDACall(IDAGetCurrentTime(d->mem, &th[0]));
    SnapIDACall(IDAGetCurrentStep(d->mem, &th[1]));
#if SNAP_IDA_EXACT
    hist = RuntimeIs64() ? 1 : 0;
#endif
  }
  PetscCall(SnapCheckpointBytes(ck, "integrator.ida.t_h", sizeof(th), th));
  PetscCall(SnapCheckpointVec(ck, "integrator.ida.y", d->Yv));
  PetscCall(SnapCheckpointVec(ck, "integrator.ida.yp", d->Ypv));
  PetscCall(SnapCheckpointBytes(ck, "integrator.ida.has_history", sizeof(hist), &hist));
#if SNAP_IDA_EXACT
  if (hist && (!SnapCheckpointLoading(ck) || RuntimeIs64())) PetscCall(History(in, ck, &exact));
#endif
  if (SnapCheckpointLoading(ck) && !exact) { /* the fallback: IDA's own counters restart from 0 */
    SnapIDACall(IDAReInit(d->mem, th[0], d->y, d->yp));
    SnapIDACall(IDASetInitStep(d->mem, th[1]));
    d->nt_ss = 20.0; /* carry: a fresh start, as IDA's ss after IDAReInit */
  }
  if (SnapCheckpointLoading(ck)) {
    in->counters_restored = exact;
    /* y, yp are the solution of the checkpointed step end, as IDASolve
     * returned it: the step-end observations read them, as before the stop */
    d->tlast     = th[0];
    d->have_last = PETSC_TRUE;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_IDA(SnapIntegrator in)
{
  IDAData *d = (IDAData *)in->data;

  PetscFunctionBegin;
  if (d->mem) IDAFree(&d->mem);
  if (d->NLS) { /* ours (carry): IDA frees only the solver it made itself */
    int flag = SUNNonlinSolFree(d->NLS);
    PetscCheck(flag == 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNDIALS call SUNNonlinSolFree failed (flag %d)", flag);
    d->NLS = NULL;
  }
  if (d->LS) {
    int flag = SUNLinSolFree(d->LS);
    PetscCheck(flag == 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNDIALS call SUNLinSolFree failed (flag %d)", flag);
  }
  if (d->y) N_VDestroy(d->y);
  if (d->yp) N_VDestroy(d->yp);
  if (d->id) N_VDestroy(d->id);
  if (d->dky) N_VDestroy(d->dky);
  if (d->dkyu) N_VDestroy(d->dkyu);
  PetscCall(VecDestroy(&d->dkyuv));
  PetscCall(VecDestroy(&d->Yv));
  PetscCall(VecDestroy(&d->Ypv));
  PetscCall(VecDestroy(&d->idv));
  PetscCall(VecDestroy(&d->dkyv));
  if (d->ctx) {
    int flag = SUNContext_Free(&d->ctx);
    PetscCheck(flag == 0, PETSC_COMM_WORLD, PETSC_ERR_LIB, "SUNDIALS call SUNContext_Free failed (flag %d)", flag);
  }
  PetscCall(PetscFree(in->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorCreate_IDA(SnapIntegrator in)
{
  IDAData  *d;
  MPI_Comm  comm = PETSC_COMM_WORLD;
  PetscBool flg;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  d->rtol               = 1e-6;
  d->atol               = 0;
  d->maxord             = 5;
  d->init_step          = 0;
  d->max_step           = 0;
  d->maxl               = 30;
  d->eplifac            = 0.05;
  d->max_nonlin_iters   = 4;
  d->max_err_test_fails = 20;
  d->max_conv_fails     = 20;
  d->eta_fixed_max      = 2.0;
  d->suppress_alg       = PETSC_FALSE;
  d->lean_vec           = PETSC_TRUE;
  d->refresh_krylov     = 1;
  d->refresh_cost       = 10;
  PetscCall(PetscStrncpy(d->linsol, "gmres", sizeof(d->linsol)));
  PetscCall(PetscStrncpy(d->norm, "rms", sizeof(d->norm)));
  PetscCall(PetscStrncpy(d->newton_test, "ida", sizeof(d->newton_test)));
  PetscOptionsBegin(comm, NULL, "IDA integrator (-integrator ida): variable-order BDF for the pull-off DAE", NULL);
  PetscCall(PetscOptionsReal("-ida_rtol", "Relative tolerance of the local error test [dimensionless]", "IDASStolerances", d->rtol, &d->rtol, NULL));
  PetscCall(PetscOptionsReal(
      "-ida_atol", "Absolute tolerance of the local error test [length; internal variables in their own unit, length for all types]; 0: rtol * gc",
      "IDASStolerances", d->atol, &d->atol, NULL));
  PetscCall(PetscOptionsInt("-ida_maxord", "Maximum BDF order (1 to 5)", "IDASetMaxOrd", d->maxord, &d->maxord, NULL));
  PetscCall(PetscOptionsReal("-ida_init_step", "Initial step size [time]; 0: 1e-3 of the shortest physical time scale min(gc/vp, relaxation times)",
                             "IDASetInitStep", d->init_step, &d->init_step, NULL));
  PetscCall(PetscOptionsReal("-ida_max_step", "Largest step size [time]; 0: no limit", "IDASetMaxStep", d->max_step, &d->max_step, NULL));
  PetscCall(PetscOptionsInt("-ida_maxl", "Krylov subspace dimension of SPGMR/SPFGMR (>= 1)", "SUNLinSol_SPGMR", d->maxl, &d->maxl, NULL));
  PetscCall(PetscOptionsReal("-ida_eplifac", "Krylov tolerance factor: linear tolerance = eplifac * Newton tolerance [dimensionless]", "IDASetEpsLin",
                             d->eplifac, &d->eplifac, NULL));
  PetscCall(PetscOptionsInt("-ida_max_nonlin_iters", "Newton iterations per step at most", "IDASetMaxNonlinIters", d->max_nonlin_iters,
                            &d->max_nonlin_iters, NULL));
  PetscCall(PetscOptionsInt("-ida_max_err_test_fails", "Error-test failures per step at most before giving up", "IDASetMaxErrTestFails",
                            d->max_err_test_fails, &d->max_err_test_fails, NULL));
  PetscCall(PetscOptionsInt("-ida_max_conv_fails", "Nonlinear convergence failures per step at most before giving up", "IDASetMaxConvFails",
                            d->max_conv_fails, &d->max_conv_fails, NULL));
  PetscCall(PetscOptionsString("-ida_newton_test",
                               "Newton convergence test: ida (IDA's: its rate estimate is reset whenever the step size changes, which "
                               "forces a second Newton iteration) or carry (the same test with the rate last measured kept across steps: "
                               "the Jacobian products are exact at every step); default ida, carry with -pull_accuracy",
                               "SUNNonlinSolSetConvTestFn", d->newton_test, d->newton_test, sizeof(d->newton_test), NULL));
  PetscCall(PetscOptionsReal("-ida_eta_fixed_max",
                             "Growth of the step size below which IDA keeps the step unchanged: a step grows only when the error estimate "
                             "allows at least this factor (then up to 2x); 2 is IDA's default, -pull_accuracy EPS <= 3e-3 chooses 1.2 "
                             "[dimensionless, 1 to 2]",
                             "IDASetEtaFixedStepBounds", d->eta_fixed_max, &d->eta_fixed_max, NULL));
  PetscCall(PetscOptionsString("-ida_linsol",
                               "Krylov solver of the Newton systems: gmres (snapoff's: SPGMR's algorithm and arithmetic, left preconditioning, "
                               "modified Gram-Schmidt, without SPGMR's vector copies; src/integrator/gmres_lean.c), spgmr or spfgmr (SUNDIALS')",
                               "SUNLinSol_SPGMR", d->linsol, d->linsol, sizeof(d->linsol), &flg));
  PetscCall(PetscOptionsString("-ida_error_norm",
                               "Norm of the local error and Newton convergence tests [dimensionless, weighted by 1/(rtol |y| + atol)]: rms (IDA's, "
                               "over all unknowns) or max (every grid point within the tolerance; chosen by -pull_accuracy)",
                               "N_VWrmsNorm", d->norm, d->norm, sizeof(d->norm), NULL));
  PetscCall(PetscOptionsReal("-ida_relative_cap",
                             "Cap of the relative part of the error weights, 1/(rtol min(|y|, C gc) + atol), in units of gc [dimensionless]: the "
                             "error of u (of the gap) is then held to rtol (C + 1) gc however deep the indentation; 0: IDA's weights "
                             "1/(rtol |y| + atol), the default, except with -pull_accuracy, which sets C = 20 (docs/convergence.md 7.3: "
                             "R0 = 64 at v_p = 0.1, EPS = 1e-3 errs 1-2e-4 instead of up to 1.6e-3, for 2.2x the steps)",
                             "IDAWFtolerances", d->rel_cap, &d->rel_cap, NULL));
  PetscCall(PetscOptionsBool("-ida_suppress_alg", "Leave the algebraic variables (u when -reg_eta 0) out of the local error test",
                             "IDASetSuppressAlg", d->suppress_alg, &d->suppress_alg, NULL));
  PetscCall(PetscOptionsInt("-ida_pc_refresh_krylov",
                            "Refresh the contact preconditioner at a Newton iterate (SnapDAEPCRefresh: set up at the current V''(g) and alpha, "
                            "factors recomputed) when the last linear solve needed at least this many Krylov iterations and the refresh is "
                            "cheap (-ida_pc_refresh_cost); -1: only at IDA's own set-ups, which keep the preconditioner of an earlier "
                            "iterate for several steps [count]",
                            "IDASetPreconditioner", d->refresh_krylov, &d->refresh_krylov, NULL));
  PetscCall(PetscOptionsReal("-ida_pc_refresh_cost",
                             "Largest work of such a refresh per Krylov iteration of the last linear solve, SnapContactPCRefreshCost "
                             "(nystrom: n_Z r^2 + r^3/3 for the reduced matrix) in units of N log2 N, about 0.4 FFT pairs "
                             "[dimensionless]; a refresh costing more is left to IDA's set-ups (fourier and woodbury never refresh)",
                             "IDASetPreconditioner", d->refresh_cost, &d->refresh_cost, NULL));
  PetscCall(PetscOptionsBool("-ida_lean_vec",
                             "Lean vector operations for IDA (one pass each, fused linear combinations; src/integrator/nvec_lean.c) instead of "
                             "nvecpetsc's Vec calls; bit-identical results",
                             "N_VEnableFusedOps", d->lean_vec, &d->lean_vec, NULL));
  PetscOptionsEnd();
  PetscCheck(d->rtol > 0 && d->rtol < 0.1, comm, PETSC_ERR_USER, "option -ida_rtol: value %g is not allowed; must be in (0, 0.1)", (double)d->rtol);
  PetscCheck(d->atol >= 0, comm, PETSC_ERR_USER, "option -ida_atol: value %g is not allowed; must be >= 0 (0 = rtol * gc)", (double)d->atol);
  PetscCheck(d->maxord >= 1 && d->maxord <= 5, comm, PETSC_ERR_USER, "option -ida_maxord: value %" PetscInt_FMT " is not allowed; must be 1 to 5",
             d->maxord);
  PetscCheck(d->init_step >= 0, comm, PETSC_ERR_USER, "option -ida_init_step: value %g is not allowed; must be >= 0 (0 = automatic)",
             (double)d->init_step);
  PetscCheck(d->max_step >= 0, comm, PETSC_ERR_USER, "option -ida_max_step: value %g is not allowed; must be >= 0 (0 = no limit)",
             (double)d->max_step);
  PetscCheck(d->maxl >= 1 && d->maxl <= 1000, comm, PETSC_ERR_USER, "option -ida_maxl: value %" PetscInt_FMT " is not allowed; must be 1 to 1000",
             d->maxl);
  PetscCheck(d->refresh_krylov >= -1, comm, PETSC_ERR_USER,
             "option -ida_pc_refresh_krylov: value %" PetscInt_FMT " is not allowed; must be >= 0, or -1 (IDA's set-ups only)", d->refresh_krylov);
  PetscCheck(d->refresh_cost >= 0, comm, PETSC_ERR_USER, "option -ida_pc_refresh_cost: value %g is not allowed; must be >= 0",
             (double)d->refresh_cost);
  PetscCheck(d->rel_cap >= 0, comm, PETSC_ERR_USER, "option -ida_relative_cap: value %g is not allowed; must be >= 0 (0 = no cap)",
             (double)d->rel_cap);
  PetscCheck(d->eta_fixed_max >= 1 && d->eta_fixed_max <= 2, comm, PETSC_ERR_USER,
             "option -ida_eta_fixed_max: value %g is not allowed; must be in [1, 2] (IDA grows a step by 2 at most)", (double)d->eta_fixed_max);
  PetscCheck(d->eplifac > 0 && d->eplifac <= 1, comm, PETSC_ERR_USER, "option -ida_eplifac: value %g is not allowed; must be in (0, 1]",
             (double)d->eplifac);
  PetscCheck(d->max_nonlin_iters >= 1, comm, PETSC_ERR_USER, "option -ida_max_nonlin_iters: value %" PetscInt_FMT " is not allowed; must be >= 1",
             d->max_nonlin_iters);
  PetscCheck(d->max_err_test_fails >= 1, comm, PETSC_ERR_USER, "option -ida_max_err_test_fails: value %" PetscInt_FMT " is not allowed; must be >= 1",
             d->max_err_test_fails);
  PetscCheck(d->max_conv_fails >= 1, comm, PETSC_ERR_USER, "option -ida_max_conv_fails: value %" PetscInt_FMT " is not allowed; must be >= 1",
             d->max_conv_fails);
  PetscCheck(!strcmp(d->newton_test, "ida") || !strcmp(d->newton_test, "carry"), comm, PETSC_ERR_USER,
             "option -ida_newton_test: value '%s' is not allowed; must be ida or carry", d->newton_test);
  PetscCheck(!strcmp(d->linsol, "gmres") || !strcmp(d->linsol, "spgmr") || !strcmp(d->linsol, "spfgmr"), comm, PETSC_ERR_USER,
             "option -ida_linsol: value '%s' is not allowed; must be gmres, spgmr or spfgmr", d->linsol);
  PetscCheck(!strcmp(d->norm, "rms") || !strcmp(d->norm, "max"), comm, PETSC_ERR_USER,
             "option -ida_error_norm: value '%s' is not allowed; must be rms or max", d->norm);
  (void)flg;
  in->caps.adaptive      = PETSC_TRUE;
  in->caps.max_internal  = -1;
  in->caps.petsc_solvers = PETSC_FALSE; /* SUNDIALS IDA with its own SPGMR; -ida_* are snapoff's options */
  in->caps.dense_order   = 2;
  in->data               = d;
  in->rtol               = d->rtol;
  in->ops.setup          = SetUp_IDA;
  in->ops.step           = Step_IDA;
  in->ops.interpolate    = Interpolate_IDA;
  in->ops.interpolate_u  = Interpolate_U_IDA;
  in->ops.getstats       = GetStats_IDA;
  in->ops.checkpoint     = Checkpoint_IDA;
  in->ops.accuracy       = Accuracy_IDA;
  in->ops.destroy        = Destroy_IDA;
  PetscFunctionReturn(0);
}
