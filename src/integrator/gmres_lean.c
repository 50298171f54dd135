/* Lean GMRES for IDA (include: gmres_lean.h; -ida_linsol gmres, the default).
 *
 * Why: with the contact preconditioner most Newton systems of a pull need no
 * Krylov iteration at all (R0 = 64: 0.2-0.3 per Newton iteration), and then
 * SPGMR's work is all copies: x.x to detect the zero guess, b copied twice,
 * P^-1 b scaled into V[0], its norm; each a pass over the 2N state (4 MB at
 * N = 262144). This solver does the same mathematics with the passes it needs:
 *
 *   zero guess:  vtemp = P^-1 b                  (P reads b directly)
 *   V[0] = s1 vtemp, beta = |V[0]|               (the residual test)
 *   beta <= delta: done; IDA takes vtemp (SUNLinSolResid) as the solution,
 *   else Arnoldi with modified Gram-Schmidt and Givens QR (SUNDIALS' own
 *   SUNModifiedGS, SUNQRfact, SUNQRsol), x = s2^-1 sum_k y_k V[k]
 *   written straight into x.
 *
 * The arithmetic is SPGMR's (SUNDIALS 6.4, SUN_PREC_LEFT, MODIFIED_GS,
 * max_restarts 0): the same preconditioner and operator calls on the same
 * numbers, the same reductions (N_VDotProd, i.e. the rank-independent sums
 * of src/reduce.c), the same QR. The only difference is the correction's
 * first term: SPGMR adds sum_k y_k V[k] to a zeroed vector (0 + a), this
 * solver starts from y_0 V[0]; the two differ at most in the sign of an
 * exact zero. tests/integration/pull_gmres_lean.sh checks a pull step for
 * step against SPGMR.
 *
 * Units: delta is IDA's tolerance on the scaled residual |s1 P^-1 (b - A x)|
 * (s1 = s2 = the error weights, so the norm is the WRMS norm times sqrt(n)). */
#include <stdlib.h>
#include <sundials/sundials_iterative.h>
#include <sundials/sundials_math.h>
#include "gmres_lean.h"

typedef struct {
  int         maxl, numiters;
  long int    last_flag;
  booleantype zeroguess;
  realtype    resnorm;
  N_Vector   *V;     /* maxl + 1 Krylov vectors */
  N_Vector    vtemp; /* P^-1 r0 on return (SUNLinSolResid) */
  N_Vector    s1, s2;
  realtype  **hes;    /* (maxl + 1) x maxl Hessenberg matrix, row-wise */
  realtype   *givens; /* 2 maxl */
  realtype   *yg;     /* maxl + 1 */
  void       *adata, *pdata;
  SUNATimesFn atimes;
  SUNPSetupFn psetup;
  SUNPSolveFn psolve;
} Lean;

#define LEAN(S) ((Lean *)(S)->content)

static SUNLinearSolver_Type GetType(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_ITERATIVE;
}
static SUNLinearSolver_ID GetID(SUNLinearSolver S)
{
  (void)S;
  return SUNLINEARSOLVER_CUSTOM;
}

static int SetATimes(SUNLinearSolver S, void *data, SUNATimesFn f)
{
  LEAN(S)->adata  = data;
  LEAN(S)->atimes = f;
  return SUNLS_SUCCESS;
}

static int SetPreconditioner(SUNLinearSolver S, void *data, SUNPSetupFn setup, SUNPSolveFn solve)
{
  LEAN(S)->pdata  = data;
  LEAN(S)->psetup = setup;
  LEAN(S)->psolve = solve;
  return SUNLS_SUCCESS;
}

static int SetScalingVectors(SUNLinearSolver S, N_Vector s1, N_Vector s2)
{
  LEAN(S)->s1 = s1;
  LEAN(S)->s2 = s2;
  return SUNLS_SUCCESS;
}

static int SetZeroGuess(SUNLinearSolver S, booleantype on)
{
  LEAN(S)->zeroguess = on;
  return SUNLS_SUCCESS;
}

static int Initialize(SUNLinearSolver S)
{
  Lean *c      = LEAN(S);
  c->last_flag = (c->atimes == NULL) ? SUNLS_ATIMES_NULL : SUNLS_SUCCESS;
  return (int)c->last_flag;
}

static int Setup(SUNLinearSolver S, SUNMatrix A)
{
  Lean *c = LEAN(S);
  (void)A;
  c->last_flag = SUNLS_SUCCESS;
  if (c->psetup) {
    const int st = c->psetup(c->pdata);
    if (st) c->last_flag = st < 0 ? SUNLS_PSET_FAIL_UNREC : SUNLS_PSET_FAIL_REC;
  }
  return (int)c->last_flag;
}

/* x = s2^-1 sum_{k < n} y_k V[k] (zero guess) or x += that (vtemp as room). */
static int Correction(Lean *c, int n, N_Vector x)
{
  N_Vector out = c->zeroguess ? x : c->vtemp;
  int      st  = N_VLinearCombination(n, c->yg, c->V, out);
  if (st) return SUNLS_VECTOROP_ERR;
  if (c->s2) N_VDiv(out, c->s2, out);
  if (!c->zeroguess) N_VLinearSum(1.0, x, 1.0, out, x);
  return SUNLS_SUCCESS;
}

static int Solve(SUNLinearSolver S, SUNMatrix A, N_Vector x, N_Vector b, realtype delta)
{
  Lean       *c = LEAN(S);
  N_Vector   *V = c->V, vt = c->vtemp;
  realtype    beta, rho, rot = 1.0;
  int         st, krydim = 0;
  booleantype converged = SUNFALSE;
  (void)A;

  c->numiters = 0;
  if (!c->atimes) return (int)(c->last_flag = SUNLS_ATIMES_NULL);
  /* r0 = b - A x (b itself for the zero guess), then vtemp = P^-1 r0 */
  {
    N_Vector r0 = b;
    if (!c->zeroguess) {
      st = c->atimes(c->adata, x, V[0]);
      if (st) return (int)(c->last_flag = st < 0 ? SUNLS_ATIMES_FAIL_UNREC : SUNLS_ATIMES_FAIL_REC);
      N_VLinearSum(1.0, b, -1.0, V[0], V[0]);
      r0 = V[0];
    }
    if (c->psolve) {
      st = c->psolve(c->pdata, r0, vt, delta, SUN_PREC_LEFT);
      if (st) return (int)(c->last_flag = st < 0 ? SUNLS_PSOLVE_FAIL_UNREC : SUNLS_PSOLVE_FAIL_REC);
    } else N_VScale(1.0, r0, vt);
  }
  if (c->s1) N_VProd(c->s1, vt, V[0]);
  else N_VScale(1.0, vt, V[0]);
  c->resnorm = beta = rho = SUNRsqrt(N_VDotProd(V[0], V[0]));
  if (beta <= delta) return (int)(c->last_flag = SUNLS_SUCCESS); /* x unchanged; IDA takes vtemp */

  for (int i = 0; i <= c->maxl; i++)
    for (int j = 0; j < c->maxl; j++) c->hes[i][j] = 0;
  N_VScale(1.0 / beta, V[0], V[0]);
  for (int l = 0; l < c->maxl; l++) {
    c->numiters++;
    krydim = l + 1;
    /* V[l+1] = s1 P^-1 A s2^-1 V[l] */
    if (c->s2) N_VDiv(V[l], c->s2, vt);
    else N_VScale(1.0, V[l], vt);
    st = c->atimes(c->adata, vt, V[l + 1]);
    if (st) return (int)(c->last_flag = st < 0 ? SUNLS_ATIMES_FAIL_UNREC : SUNLS_ATIMES_FAIL_REC);
    if (c->psolve) {
      st = c->psolve(c->pdata, V[l + 1], vt, delta, SUN_PREC_LEFT);
      if (st) return (int)(c->last_flag = st < 0 ? SUNLS_PSOLVE_FAIL_UNREC : SUNLS_PSOLVE_FAIL_REC);
    } else N_VScale(1.0, V[l + 1], vt);
    if (c->s1) N_VProd(c->s1, vt, V[l + 1]);
    else N_VScale(1.0, vt, V[l + 1]);
    if (SUNModifiedGS(V, c->hes, l + 1, c->maxl, &c->hes[l + 1][l])) return (int)(c->last_flag = SUNLS_GS_FAIL);
    if (SUNQRfact(krydim, c->hes, c->givens, l)) return (int)(c->last_flag = SUNLS_QRFACT_FAIL);
    rot *= c->givens[2 * l + 1];
    c->resnorm = rho = SUNRabs(rot * beta);
    if (rho <= delta) {
      converged = SUNTRUE;
      break;
    }
    N_VScale(1.0 / c->hes[l + 1][l], V[l + 1], V[l + 1]);
  }
  /* no restarts (SPGMR's default): converged, or the residual reduced, or a failure */
  if (!converged && !(rho < beta)) return (int)(c->last_flag = SUNLS_CONV_FAIL);
  c->yg[0] = beta;
  for (int i = 1; i <= krydim; i++) c->yg[i] = 0;
  if (SUNQRsol(krydim, c->hes, c->givens, c->yg)) return (int)(c->last_flag = SUNLS_QRSOL_FAIL);
  st = Correction(c, krydim, x);
  if (st) return (int)(c->last_flag = st);
  return (int)(c->last_flag = converged ? SUNLS_SUCCESS : SUNLS_RES_REDUCED);
}

static int          NumIters(SUNLinearSolver S) { return LEAN(S)->numiters; }
static realtype     ResNorm(SUNLinearSolver S) { return LEAN(S)->resnorm; }
static N_Vector     Resid(SUNLinearSolver S) { return LEAN(S)->vtemp; }
static sunindextype LastFlag(SUNLinearSolver S) { return (sunindextype)LEAN(S)->last_flag; }

static int Free(SUNLinearSolver S)
{
  Lean *c;
  if (!S) return SUNLS_SUCCESS;
  c = LEAN(S);
  if (c) {
    if (c->V) N_VDestroyVectorArray(c->V, c->maxl + 1);
    if (c->vtemp) N_VDestroy(c->vtemp);
    if (c->hes) {
      for (int i = 0; i <= c->maxl; i++) free(c->hes[i]);
      free(c->hes);
    }
    free(c->givens);
    free(c->yg);
    free(c);
    S->content = NULL;
  }
  SUNLinSolFreeEmpty(S);
  return SUNLS_SUCCESS;
}

SUNLinearSolver SnapGMRESLean(N_Vector y, int maxl, SUNContext ctx)
{
  SUNLinearSolver S;
  Lean           *c;

  if (!y || maxl < 1) return NULL;
  S = SUNLinSolNewEmpty(ctx);
  if (!S) return NULL;
  S->ops->gettype           = GetType;
  S->ops->getid             = GetID;
  S->ops->setatimes         = SetATimes;
  S->ops->setpreconditioner = SetPreconditioner;
  S->ops->setscalingvectors = SetScalingVectors;
  S->ops->setzeroguess      = SetZeroGuess;
  S->ops->initialize        = Initialize;
  S->ops->setup             = Setup;
  S->ops->solve             = Solve;
  S->ops->numiters          = NumIters;
  S->ops->resnorm           = ResNorm;
  S->ops->resid             = Resid;
  S->ops->lastflag          = LastFlag;
  S->ops->free              = Free;
  c                         = (Lean *)calloc(1, sizeof(Lean));
  if (!c) {
    SUNLinSolFreeEmpty(S);
    return NULL;
  }
  S->content   = c;
  c->maxl      = maxl;
  c->zeroguess = SUNFALSE;
  c->V         = N_VCloneVectorArray(maxl + 1, y);
  c->vtemp     = N_VClone(y);
  c->hes       = (realtype **)calloc((size_t)maxl + 1, sizeof(realtype *));
  c->givens    = (realtype *)calloc(2 * (size_t)maxl, sizeof(realtype));
  c->yg        = (realtype *)calloc((size_t)maxl + 1, sizeof(realtype));
  if (!c->V || !c->vtemp || !c->hes || !c->givens || !c->yg) {
    Free(S);
    return NULL;
  }
  for (int i = 0; i <= maxl; i++)
    if (!(c->hes[i] = (realtype *)calloc((size_t)maxl, sizeof(realtype)))) {
      Free(S);
      return NULL;
    }
  return S;
}
