/* The pull-off DAE F(t, Y, Ydot) = 0: residual, shifted Jacobian,
 * preconditioner and consistent initial values (equations in
 * include/snapoff/dae.h and docs/numerics.md). */
#include <petscksp.h>
#include <petsc/private/petscimpl.h> /* PetscObjectStateGet (documented, declared only here in 3.18) */
#include <snapoff/dae.h>
#include <snapoff/simd.h>
#include <snapoff/contact.h>
#include <snapoff/reduce.h>
#include <snapoff/checkpoint.h>

/* A set of views of the 1+m blocks of one state Vec. */
typedef struct {
  Vec                b[SNAP_MAX_ARMS + 1];
  Vec                owner;
  const PetscScalar *ra;
  PetscScalar       *wa;
} Blocks;

struct _p_SnapDAE {
  SnapModel       m;
  SnapRheology    rh;
  PetscInt        nb, nl, N; /* blocks (1+m), local and global grid size */
  PetscReal       z0, vp, eta;
  Blocks          A, B, C, U;
  Vec             S, T, tmp;
  Vec             ah, bh, kh; /* mode-space scratch of the dissipation rates (created on first use) */
  PetscReal      *kmult;      /* |q|/2, 0 at q = 0 */
  PetscReal      *amult;      /* Schur multiplier (|q|/2) E_eff(alpha) + alpha eta (q = 0: k0 + alpha eta) at pc_alpha */
  PetscReal       pc_alpha;
  SnapContact     ct; /* interface residual, curvature, preconditioner (include/snapoff/contact.h) */
  SnapDAECounters cnt;
  PetscInt64      jv_mark, ps_mark; /* jac_vecs, pc_solves at the last set-up */
  PetscInt64      setups_before;    /* preconditioner set-ups of the run before a restart (SnapDAECheckpoint) */
  /* the state the contact operator is linearised at (Curvature): J v at the
   * same (t, Y) -- every Krylov iteration of one Newton iteration -- reuses it */
  Vec              lin_Y;
  PetscObjectState lin_state;
  PetscReal        lin_t;
  /* the linearisation the preconditioner was set up at (SnapDAEPCRefresh) */
  Vec              pcl_Y;
  PetscObjectState pcl_state;
  PetscReal        pcl_t;
  Vec              chk_Y; /* the last iterate SnapDAEPCRefresh saw, and the J v count then */
  PetscObjectState chk_state;
  PetscReal        chk_t;
  PetscInt64       chk_jv;
};

static PetscErrorCode BlocksCreate(SnapDAE d, Blocks *bl)
{
  PetscFunctionBegin;
  PetscCall(PetscMemzero(bl, sizeof(*bl)));
  for (PetscInt j = 0; j < d->nb; j++) {
    PetscCall(VecCreateMPIWithArray(PETSC_COMM_WORLD, 1, d->nl, d->N, NULL, &bl->b[j]));
    PetscCall(SnapReduceAttach(bl->b[j])); /* rank-independent sums (src/reduce.c) */
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode BlocksDestroy(SnapDAE d, Blocks *bl)
{
  PetscFunctionBegin;
  for (PetscInt j = 0; j < d->nb; j++) PetscCall(VecDestroy(&bl->b[j]));
  PetscFunctionReturn(0);
}

static PetscErrorCode BlocksGetRead(SnapDAE d, Vec Y, Blocks *bl)
{
  PetscFunctionBegin;
  PetscCheck(!bl->owner, PETSC_COMM_SELF, PETSC_ERR_PLIB, "DAE block views already in use");
  PetscCall(VecGetArrayRead(Y, &bl->ra));
  for (PetscInt j = 0; j < d->nb; j++) PetscCall(VecPlaceArray(bl->b[j], bl->ra + j * d->nl));
  bl->owner = Y;
  PetscFunctionReturn(0);
}

static PetscErrorCode BlocksGetWrite(SnapDAE d, Vec Y, Blocks *bl)
{
  PetscFunctionBegin;
  PetscCheck(!bl->owner, PETSC_COMM_SELF, PETSC_ERR_PLIB, "DAE block views already in use");
  PetscCall(VecGetArray(Y, &bl->wa));
  for (PetscInt j = 0; j < d->nb; j++) PetscCall(VecPlaceArray(bl->b[j], bl->wa + j * d->nl));
  bl->owner = Y;
  PetscFunctionReturn(0);
}

static PetscErrorCode BlocksRestore(SnapDAE d, Blocks *bl)
{
  PetscFunctionBegin;
  for (PetscInt j = 0; j < d->nb; j++) PetscCall(VecResetArray(bl->b[j]));
  if (bl->ra) PetscCall(VecRestoreArrayRead(bl->owner, &bl->ra));
  if (bl->wa) {
    PetscCall(VecRestoreArray(bl->owner, &bl->wa));
  }
  bl->ra    = NULL;
  bl->wa    = NULL;
  bl->owner = NULL;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAECreate(SnapModel m, PetscReal z0, PetscReal vp, PetscReal eta, SnapDAE *out)
{
  SnapDAE          d;
  const PetscReal *q  = SnapSpectralAbsQ(m->sp);
  PetscInt         nm = SnapSpectralNumModes(m->sp);

  PetscFunctionBegin;
  PetscCheck(eta >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -reg_eta: value %g is not allowed; the surface dashpot must be >= 0", (double)eta);
  PetscCheck(m->rheo->m <= SNAP_MAX_ARMS, PETSC_COMM_WORLD, PETSC_ERR_SUP, "rheology with %" PetscInt_FMT " internal variables: at most %d supported",
             m->rheo->m, SNAP_MAX_ARMS);
  for (PetscInt i = 0; i < m->rheo->m; i++)
    PetscCheck(m->rheo->tau[i] > 0 && m->rheo->d[i] < 0, PETSC_COMM_WORLD, PETSC_ERR_SUP,
               "rheology '%s': internal variable %" PetscInt_FMT " needs tau > 0 and d < 0 (stable relaxation)", m->rheo->type, i);
  PetscCall(PetscNew(&d));
  d->m   = m;
  d->rh  = m->rheo;
  d->nb  = 1 + m->rheo->m;
  d->nl  = m->nlocal;
  d->N   = m->N;
  d->z0  = z0;
  d->vp  = vp;
  d->eta = eta;
  PetscCall(BlocksCreate(d, &d->A));
  PetscCall(BlocksCreate(d, &d->B));
  PetscCall(BlocksCreate(d, &d->C));
  PetscCall(BlocksCreate(d, &d->U));
  PetscCall(SnapModelCreateVec(m, &d->S));
  PetscCall(SnapModelCreateVec(m, &d->T));
  PetscCall(SnapModelCreateVec(m, &d->tmp));
  PetscCall(PetscMalloc2(nm, &d->kmult, nm, &d->amult));
  for (PetscInt k = 0; k < nm; k++) d->kmult[k] = 0.5 * q[k];
  if (SnapSpectralMeanMode(m->sp) >= 0) d->kmult[SnapSpectralMeanMode(m->sp)] = 0.0;
  for (PetscInt k = 0; k < nm; k++) d->amult[k] = 0.0; /* set by the first preconditioner set-up; defined bytes for a checkpoint before it */
  PetscCall(SnapContactCreate(m, NULL, &d->ct));
  *out = d;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEDestroy(SnapDAE *dae)
{
  SnapDAE d = *dae;

  PetscFunctionBegin;
  if (!d) PetscFunctionReturn(0);
  PetscCall(BlocksDestroy(d, &d->A));
  PetscCall(BlocksDestroy(d, &d->B));
  PetscCall(BlocksDestroy(d, &d->C));
  PetscCall(BlocksDestroy(d, &d->U));
  PetscCall(VecDestroy(&d->S));
  PetscCall(VecDestroy(&d->T));
  PetscCall(VecDestroy(&d->tmp));
  PetscCall(VecDestroy(&d->ah));
  PetscCall(VecDestroy(&d->bh));
  PetscCall(VecDestroy(&d->kh));
  PetscCall(PetscFree2(d->kmult, d->amult));
  PetscCall(SnapContactDestroy(&d->ct));
  PetscCall(PetscFree(*dae));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAECreateState(SnapDAE d, Vec *Y)
{
  PetscFunctionBegin;
  PetscCall(VecCreateMPI(PETSC_COMM_WORLD, d->nb * d->nl, d->nb * d->N, Y));
  PetscCall(SnapReduceAttach(*Y)); /* rank-independent reductions over all blocks (src/reduce.c) */
  PetscCall(VecSet(*Y, 0.0));
  PetscFunctionReturn(0);
}

PetscInt    SnapDAENumInternal(SnapDAE d) { return d->nb - 1; }
PetscReal   SnapDAEEta(SnapDAE d) { return d->eta; }
PetscReal   SnapDAEHeight(SnapDAE d, PetscReal t) { return d->z0 + d->vp * t; }
SnapModel   SnapDAEModel(SnapDAE d) { return d->m; }
SnapContact SnapDAEContact(SnapDAE d) { return d->ct; }
PetscReal   SnapDAEStateScale(SnapDAE d) { return d->m->czm->gc; }
PetscReal   SnapDAETimeScale(SnapDAE d) { return SnapModelPhysicalTimeScale(d->m, d->vp); }

PetscReal SnapModelPhysicalTimeScale(SnapModel m, PetscReal vp)
{
  PetscReal tr = m->czm->gc / vp;
  for (PetscInt i = 0; i < m->rheo->m; i++) tr = PetscMin(tr, m->rheo->tau[i] / (-m->rheo->d[i]));
  return tr;
}

PetscErrorCode SnapDAEGetCounters(SnapDAE d, SnapDAECounters *c)
{
  PetscFunctionBegin;
  *c = d->cnt;
  PetscFunctionReturn(0);
}

static PetscErrorCode Mean(Vec v, PetscReal N, PetscReal *mean)
{
  PetscScalar s;

  PetscFunctionBegin;
  PetscCall(VecSum(v, &s));
  *mean = PetscRealPart(s) / N;
  PetscFunctionReturn(0);
}

/* S = a x_u + sum_i b_i x_wi over the blocks of bl, in one pass (VecCopy,
 * VecScale and VecAXPY fused: the same expressions in the same order, so the
 * same numbers) */
static PetscErrorCode StressArgument(SnapDAE d, Blocks *bl, Vec S)
{
  const PetscScalar *x = bl->ra ? bl->ra : bl->wa;
  PetscScalar       *sa;
  const PetscInt     nl = d->nl, m = d->nb - 1;
  const PetscReal    a = d->rh->a;

  PetscFunctionBegin;
  PetscCall(VecGetArrayWrite(S, &sa));
  if (m == 1) {
    const PetscReal    b0 = d->rh->b[0];
    const PetscScalar *w  = x + nl;
    for (PetscInt i = 0; i < nl; i++) sa[i] = a * x[i] + b0 * w[i];
  } else {
    for (PetscInt i = 0; i < nl; i++) {
      PetscReal v = a * x[i];
      for (PetscInt k = 0; k < m; k++) v += d->rh->b[k] * x[(1 + k) * nl + i];
      sa[i] = v;
    }
  }
  PetscCall(VecRestoreArrayWrite(S, &sa));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEResidual(SnapDAE d, PetscReal t, Vec Y, Vec Ydot, Vec F)
{
  SnapModel    m     = d->m;
  SnapRheology rh    = d->rh;
  PetscReal    umean = 0;

  PetscFunctionBegin;
  PetscCall(BlocksGetRead(d, Y, &d->A));
  PetscCall(BlocksGetRead(d, Ydot, &d->B));
  PetscCall(BlocksGetWrite(d, F, &d->C));
  /* F_u */
  PetscCall(StressArgument(d, &d->A, d->S));
  PetscCall(Mean(d->A.b[0], (PetscReal)d->N, &umean));
  PetscCall(SnapSpectralApply(m->sp, d->kmult, d->S, d->C.b[0]));
  d->cnt.fft_pairs++;
  PetscCall(SnapContactInterfaceResidual(d->ct, SnapDAEHeight(d, t), d->A.b[0], PETSC_TRUE, d->C.b[0])); /* - P V'(g) */
  {
    /* + k0 <u> + eta du/dt (VecShift, VecAXPY), F_wi = tau_i dw_i/dt - c_i u - d_i w_i (VecCopy, VecScale,
     * VecAXPBYPCZ): one pass each, the same expressions in the same order */
    const PetscInt     nl = d->nl;
    const PetscScalar *y = d->A.ra, *yd = d->B.ra;
    PetscScalar       *f;
    const PetscReal    shift = m->k0 * umean, eta = d->eta;
    PetscCall(VecGetArray(d->C.b[0], &f));
    if (eta > 0)
      for (PetscInt i = 0; i < nl; i++) f[i] = (f[i] + shift) + eta * yd[i];
    else
      for (PetscInt i = 0; i < nl; i++) f[i] += shift;
    PetscCall(VecRestoreArray(d->C.b[0], &f));
    for (PetscInt k = 0; k < d->nb - 1; k++) {
      const PetscReal    ck = -rh->c[k], dk = -rh->d[k], tk = rh->tau[k];
      const PetscScalar *w = y + (1 + k) * nl, *wd = yd + (1 + k) * nl;
      PetscCall(VecGetArrayWrite(d->C.b[1 + k], &f));
      for (PetscInt i = 0; i < nl; i++) f[i] = ck * y[i] + dk * w[i] + tk * wd[i];
      PetscCall(VecRestoreArrayWrite(d->C.b[1 + k], &f));
    }
  }
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(BlocksRestore(d, &d->B));
  PetscCall(BlocksRestore(d, &d->A));
  d->cnt.residual_evals++;
  PetscFunctionReturn(0);
}

/* linearisation of the contact operator at Y, time t: V''(g(Y)); with reuse,
 * kept if it is already at (t, Y) and Y has not changed since (its object
 * state): then the same numbers without the gap, V'' and the copy */
static PetscErrorCode Curvature(SnapDAE d, PetscReal t, Vec Y, PetscBool reuse)
{
  PetscObjectState st;

  PetscFunctionBegin;
  PetscCall(PetscObjectStateGet((PetscObject)Y, &st));
  if (reuse && d->lin_Y == Y && d->lin_state == st && d->lin_t == t) PetscFunctionReturn(0);
  PetscCall(BlocksGetRead(d, Y, &d->A));
  PetscCall(SnapContactLinearise(d->ct, SnapDAEHeight(d, t), d->A.b[0]));
  PetscCall(BlocksRestore(d, &d->A));
  PetscCall(PetscObjectStateGet((PetscObject)Y, &st));
  d->lin_Y     = Y;
  d->lin_state = st;
  d->lin_t     = t;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEJacobianApply(SnapDAE d, PetscReal t, Vec Y, PetscReal alpha, Vec v, Vec Jv)
{
  SnapModel    m     = d->m;
  SnapRheology rh    = d->rh;
  PetscReal    vmean = 0;

  PetscFunctionBegin;
  PetscCall(Curvature(d, t, Y, PETSC_TRUE));
  PetscCall(BlocksGetRead(d, v, &d->A));
  PetscCall(BlocksGetWrite(d, Jv, &d->C));
  PetscCall(StressArgument(d, &d->A, d->S));
  PetscCall(Mean(d->A.b[0], (PetscReal)d->N, &vmean));
  PetscCall(SnapSpectralApply(m->sp, d->kmult, d->S, d->C.b[0]));
  d->cnt.fft_pairs++;
  {
    /* + alpha eta v + k0 <v> (VecAXPY, VecShift), then J_wi = (alpha tau_i - d_i) dw_i - c_i du (VecCopy,
     * VecScale, VecAXPY): one pass each, the same expressions in the same order */
    const PetscInt     nl = d->nl;
    const PetscScalar *x  = d->A.ra;
    PetscScalar       *f;
    const PetscReal    shift = m->k0 * vmean, ae = alpha * d->eta;
    PetscCall(VecGetArray(d->C.b[0], &f));
    if (d->eta > 0)
      for (PetscInt i = 0; i < nl; i++) f[i] = (f[i] + ae * x[i]) + shift;
    else
      for (PetscInt i = 0; i < nl; i++) f[i] += shift;
    PetscCall(VecRestoreArray(d->C.b[0], &f));
    for (PetscInt k = 0; k < d->nb - 1; k++) {
      const PetscReal    sk = alpha * rh->tau[k] - rh->d[k], ck = -rh->c[k];
      const PetscScalar *w = x + (1 + k) * nl;
      PetscCall(VecGetArrayWrite(d->C.b[1 + k], &f));
      for (PetscInt i = 0; i < nl; i++) f[i] = sk * w[i] + ck * x[i];
      PetscCall(VecRestoreArrayWrite(d->C.b[1 + k], &f));
    }
  }
  PetscCall(SnapContactCurvatureAdd(d->ct, d->A.b[0], d->C.b[0])); /* + P V'' v */
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(BlocksRestore(d, &d->A));
  d->cnt.jac_vecs++;
  PetscFunctionReturn(0);
}

/* Schur multiplier of the u block at alpha: a(q) = (|q|/2) E_eff(alpha) +
 * alpha eta, q = 0: k0 + alpha eta (dae.h) */
static void SchurMultiplier(SnapDAE d, PetscReal alpha)
{
  const PetscReal *q    = SnapSpectralAbsQ(d->m->sp);
  const PetscInt   nm   = SnapSpectralNumModes(d->m->sp);
  const PetscReal  Eeff = SnapRheologyEffectiveModulus(d->rh, alpha);

  const PetscInt mean = SnapSpectralMeanMode(d->m->sp);

  for (PetscInt k = 0; k < nm; k++) d->amult[k] = 0.5 * q[k] * Eeff + alpha * d->eta;
  if (mean >= 0) d->amult[mean] = d->m->k0 + alpha * d->eta;
  d->pc_alpha = alpha;
}

/* The preconditioner is (about to be) set up at the linearisation just made
 * (Curvature) and alpha: recorded for SnapDAEPCRefresh, and the Schur
 * multiplier for alpha. */
static void PreconditionedAt(SnapDAE d, PetscReal alpha)
{
  d->pcl_Y     = d->lin_Y;
  d->pcl_state = d->lin_state;
  d->pcl_t     = d->lin_t;
  SchurMultiplier(d, alpha);
}

PetscErrorCode SnapDAEPCSetup(SnapDAE d, PetscReal t, Vec Y, PetscReal alpha)
{
  PetscReal p0 = SnapSpectralPairs(d->m->sp);

  PetscFunctionBegin;
  {
    /* Krylov iterations per Newton iteration since the last set-up, from the
     * counters: with left-preconditioned GMRES each Newton iteration costs one
     * preconditioner solve more than it has Krylov iterations (J v each) */
    const PetscInt64 jv = d->cnt.jac_vecs - d->jv_mark, ps = d->cnt.pc_solves - d->ps_mark;
    if (ps > jv && d->cnt.pc_setups + d->setups_before > 0) PetscCall(SnapContactPCSetQuality(d->ct, (PetscReal)jv / (PetscReal)(ps - jv)));
    d->jv_mark = d->cnt.jac_vecs;
    d->ps_mark = d->cnt.pc_solves;
  }
  PetscCall(Curvature(d, t, Y, PETSC_FALSE));
  PreconditionedAt(d, alpha);
  PetscCall(SnapContactPCSetUp(d->ct, d->amult));
  d->cnt.fft_pairs += SnapSpectralPairs(d->m->sp) - p0;
  d->cnt.pc_setups++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEPCRefresh(SnapDAE d, PetscReal t, Vec Y, PetscReal alpha, PetscInt kmin, PetscReal maxcost)
{
  PetscObjectState st;
  PetscInt64       klast;
  PetscReal        cost, p0;

  PetscFunctionBegin;
  PetscCall(PetscObjectStateGet((PetscObject)Y, &st));
  if (d->chk_Y == Y && d->chk_state == st && d->chk_t == t) PetscFunctionReturn(0);
  klast        = d->cnt.jac_vecs - d->chk_jv;
  d->chk_Y     = Y;
  d->chk_state = st;
  d->chk_t     = t;
  d->chk_jv    = d->cnt.jac_vecs;
  if (d->pcl_Y == Y && d->pcl_state == st && d->pcl_t == t) PetscFunctionReturn(0);
  if (klast < kmin) PetscFunctionReturn(0);
  PetscCall(SnapContactPCRefreshCost(d->ct, &cost));
  /* worth it when it costs less than the iterations it saves: the stale
   * preconditioner's next solve would take about klast iterations again */
  if (!(cost <= maxcost * (PetscReal)klast)) PetscFunctionReturn(0);
  p0 = SnapSpectralPairs(d->m->sp);
  PetscCall(Curvature(d, t, Y, PETSC_TRUE)); /* the J v of this iterate will reuse it */
  PreconditionedAt(d, alpha);
  PetscCall(SnapContactPCRefresh(d->ct, d->amult));
  d->cnt.fft_pairs += SnapSpectralPairs(d->m->sp) - p0;
  d->cnt.pc_refreshes++;
  PetscFunctionReturn(0);
}

/* The element-wise stages of SnapDAEPCApply as vector loops (AVX2 clones; no
 * FMA, the order of the operations as written, so the same numbers as the
 * loops they replace, which the compiler left scalar: the arms' loop nested
 * in the points' one, and the outputs possibly aliasing the inputs; 5 % of a
 * step at R0 = 1). ta_i = sum_k coef_k ra_(k, i), from 0 (0 + x, not x: a -0
 * term stays +0, as before); zw_i = inv (ck zu_i + rw_i). */
SNAP_SIMD_CLONES static void SchurRHS(PetscInt n, PetscInt arms, const PetscReal *coef, const PetscScalar *restrict ra, PetscScalar *restrict ta)
{
  for (PetscInt i = 0; i < n; i++) ta[i] = 0.0 + coef[0] * ra[i];
  for (PetscInt k = 1; k < arms; k++) {
    const PetscScalar *rk = ra + k * n;
    for (PetscInt i = 0; i < n; i++) ta[i] = ta[i] + coef[k] * rk[i];
  }
}

SNAP_SIMD_CLONES static void ArmUpdate(PetscInt n, PetscReal inv, PetscReal ck, const PetscScalar *restrict zu, const PetscScalar *restrict rw,
                                       PetscScalar *restrict zw)
{
  for (PetscInt i = 0; i < n; i++) zw[i] = inv * (ck * zu[i] + rw[i]);
}

PetscErrorCode SnapDAEPCApply(SnapDAE d, PetscReal alpha, Vec r, Vec z)
{
  SnapRheology rh = d->rh;
  PetscReal    p0 = SnapSpectralPairs(d->m->sp);

  PetscFunctionBegin;
  PetscCheck(r != z, PETSC_COMM_SELF, PETSC_ERR_ARG_IDN, "SnapDAEPCApply: r and z must differ");
  if (alpha != d->pc_alpha) { /* same linearisation, new alpha */
    SchurMultiplier(d, alpha);
    PetscCall(SnapContactPCSetMultiplier(d->ct, d->amult));
  }
  PetscCall(BlocksGetRead(d, r, &d->A));
  PetscCall(BlocksGetWrite(d, z, &d->C));
  if (d->nb > 1) {
    /* Schur right-hand side r_u - K sum_i b_i r_i/(alpha tau_i - d_i), the
     * K product fused into the preconditioner's first Fourier stage */
    PetscScalar *ta;
    PetscReal    coef[SNAP_MAX_ARMS];
    for (PetscInt k = 0; k < d->nb - 1; k++) coef[k] = rh->b[k] / (alpha * rh->tau[k] - rh->d[k]);
    PetscCall(VecGetArrayWrite(d->T, &ta)); /* VecSet and one VecAXPY per arm, in one pass */
    SchurRHS(d->nl, d->nb - 1, coef, d->A.ra + d->nl, ta);
    PetscCall(VecRestoreArrayWrite(d->T, &ta));
    PetscCall(SnapContactPCApply2(d->ct, d->A.b[0], d->kmult, d->T, d->C.b[0]));
  } else PetscCall(SnapContactPCApply(d->ct, d->A.b[0], d->C.b[0]));
  /* dw_i = (r_i + c_i du)/(alpha tau_i - d_i) (VecWAXPY, VecScale: one pass) */
  if (d->nb > 1) {
    const PetscScalar *zu;
    PetscScalar       *zw;
    PetscCall(VecGetArrayRead(d->C.b[0], &zu));
    for (PetscInt k = 0; k < d->nb - 1; k++) {
      const PetscReal    ck = rh->c[k], inv = 1.0 / (alpha * rh->tau[k] - rh->d[k]);
      const PetscScalar *rw = d->A.ra + (1 + k) * d->nl;
      PetscCall(VecGetArrayWrite(d->C.b[1 + k], &zw));
      ArmUpdate(d->nl, inv, ck, zu, rw, zw);
      PetscCall(VecRestoreArrayWrite(d->C.b[1 + k], &zw));
    }
    PetscCall(VecRestoreArrayRead(d->C.b[0], &zu));
  }
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(BlocksRestore(d, &d->A));
  d->cnt.fft_pairs += SnapSpectralPairs(d->m->sp) - p0;
  d->cnt.pc_solves++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEDifferentialIds(SnapDAE d, Vec id)
{
  PetscFunctionBegin;
  PetscCall(BlocksGetWrite(d, id, &d->C));
  PetscCall(VecSet(d->C.b[0], d->eta > 0 ? 1.0 : 0.0));
  for (PetscInt i = 1; i < d->nb; i++) PetscCall(VecSet(d->C.b[i], 1.0));
  PetscCall(BlocksRestore(d, &d->C));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEGetU(SnapDAE d, Vec Y, Vec *u)
{
  PetscFunctionBegin;
  PetscCall(BlocksGetRead(d, Y, &d->U));
  *u = d->U.b[0];
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAERestoreU(SnapDAE d, Vec Y, Vec *u)
{
  PetscFunctionBegin;
  PetscCheck(d->U.owner == Y, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SnapDAERestoreU: not the Vec given to SnapDAEGetU");
  PetscCall(BlocksRestore(d, &d->U));
  *u = NULL;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------ consistent initial values */

/* Operator of the differentiated force balance (eta = 0), a contact
 * operator with multiplier a |q|/2 (q = 0: k0):
 *   A v = K a v + k0 <v> + V'' v - <V'' v>,
 * preconditioned by the contact preconditioner (exact with woodbury). */
typedef struct {
  SnapDAE    d;
  PetscReal *amult;
} ICCtx;

static PetscErrorCode ICMult(Mat A, Vec v, Vec y)
{
  ICCtx *ic;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(A, &ic));
  PetscCall(SnapContactApply(ic->d->ct, ic->amult, v, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode ICPC(PC pc, Vec r, Vec y)
{
  ICCtx *ic;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &ic));
  PetscCall(SnapContactPCApply(ic->d->ct, r, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode InitialRateAlgebraic(SnapDAE d, Vec Y, Vec Ydot)
{
  SnapModel          m  = d->m;
  PetscInt           nm = SnapSpectralNumModes(m->sp);
  ICCtx              ic;
  Mat                A;
  KSP                ksp;
  PC                 pc;
  Vec                rhs;
  KSPConvergedReason reason;

  PetscFunctionBegin;
  ic.d = d;
  PetscCall(PetscMalloc1(nm, &ic.amult));
  PetscCall(SnapModelStiffnessMultiplier(m, d->rh->a, 0.0, ic.amult));
  PetscCall(Curvature(d, 0.0, Y, PETSC_FALSE));
  PetscCall(SnapContactPCSetUp(d->ct, ic.amult));
  /* rhs = vp (V'' - <V''>) - K sum_i b_i dw_i/dt */
  PetscCall(SnapModelCreateVec(m, &rhs));
  PetscCall(BlocksGetRead(d, Ydot, &d->B));
  PetscCall(VecSet(d->T, 0.0));
  for (PetscInt i = 0; i < d->nb - 1; i++) PetscCall(VecAXPY(d->T, d->rh->b[i], d->B.b[1 + i]));
  PetscCall(BlocksRestore(d, &d->B));
  PetscCall(SnapSpectralApply(m->sp, d->kmult, d->T, rhs));
  PetscCall(VecScale(rhs, -1.0));
  PetscCall(VecSet(d->tmp, d->vp));
  PetscCall(SnapContactCurvatureAdd(d->ct, d->tmp, rhs)); /* + vp P V'' */
  PetscCall(MatCreateShell(PETSC_COMM_WORLD, d->nl, d->nl, d->N, d->N, &ic, &A));
  PetscCall(MatShellSetOperation(A, MATOP_MULT, (void (*)(void))ICMult));
  PetscCall(KSPCreate(PETSC_COMM_WORLD, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "dae_ic_"));
  PetscCall(KSPSetOperators(ksp, A, A));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 200));
  PetscCall(KSPSetTolerances(ksp, 1e-12, 1e-300, PETSC_DEFAULT, 2000));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, &ic));
  PetscCall(PCShellSetApply(pc, ICPC));
  PetscCall(KSPSetFromOptions(ksp));
  PetscCall(BlocksGetWrite(d, Ydot, &d->C));
  PetscCall(KSPSolve(ksp, rhs, d->C.b[0]));
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCheck(reason > 0, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED,
             "consistent initial rate du/dt(0) (-reg_eta 0): KSP did not converge (%s); try -reg_eta > 0", KSPConvergedReasons[reason]);
  PetscCall(KSPDestroy(&ksp));
  PetscCall(MatDestroy(&A));
  PetscCall(VecDestroy(&rhs));
  PetscCall(PetscFree(ic.amult));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEInitialState(SnapDAE d, Vec u0, Vec Y, Vec Ydot, PetscReal *rms)
{
  SnapRheology rh = d->rh;
  Vec          F;
  PetscReal    nrm;

  PetscFunctionBegin;
  PetscCall(BlocksGetWrite(d, Y, &d->C));
  PetscCall(VecCopy(u0, d->C.b[0]));
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscCall(VecCopy(u0, d->C.b[1 + i]));
    PetscCall(VecScale(d->C.b[1 + i], rh->w_eq[i]));
  }
  PetscCall(BlocksRestore(d, &d->C));
  /* dw_i/dt = (c_i u + d_i w_i)/tau_i (zero up to rounding at the relaxed
   * equilibrium); du/dt = 0 for eta > 0: the state is an equilibrium at z0 and
   * dz/dt enters only through g */
  PetscCall(BlocksGetRead(d, Y, &d->A));
  PetscCall(BlocksGetWrite(d, Ydot, &d->C));
  PetscCall(VecSet(d->C.b[0], 0.0));
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscCall(VecSet(d->C.b[1 + i], 0.0));
    PetscCall(VecAXPBYPCZ(d->C.b[1 + i], rh->c[i] / rh->tau[i], rh->d[i] / rh->tau[i], 1.0, d->A.b[0], d->A.b[1 + i]));
  }
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(BlocksRestore(d, &d->A));
  if (d->eta == 0) PetscCall(InitialRateAlgebraic(d, Y, Ydot));
  PetscCall(VecDuplicate(Y, &F));
  PetscCall(SnapDAEResidual(d, 0.0, Y, Ydot, F));
  PetscCall(BlocksGetRead(d, F, &d->A));
  PetscCall(VecNorm(d->A.b[0], NORM_2, &nrm));
  PetscCall(BlocksRestore(d, &d->A));
  *rms = nrm / PetscSqrtReal((PetscReal)d->N);
  PetscCall(VecDestroy(&F));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ energies */

/* Coefficients of the free energy and of the arm viscosities (dae.h):
 * C_i = b_i d_i / c_i, mu_i = -b_i / c_i; both 0 for a decoupled arm (c_i = 0). */
static void ArmEnergyCoefficients(SnapRheology rh, PetscInt i, PetscReal *C, PetscReal *mu)
{
  if (rh->c[i] == 0) {
    *C  = 0;
    *mu = 0;
  } else {
    *C  = rh->b[i] * rh->d[i] / rh->c[i];
    *mu = -rh->b[i] / rh->c[i];
  }
}

PetscErrorCode SnapDAEStoredEnergy(SnapDAE d, Vec Y, PetscReal *E)
{
  SnapModel    m  = d->m;
  SnapRheology rh = d->rh;
  PetscScalar  dot;
  PetscReal    e;

  PetscFunctionBegin;
  PetscCall(BlocksGetRead(d, Y, &d->A));
  /* <u, K(a u + 2 sum b_i w_i)> */
  PetscCall(VecCopy(d->A.b[0], d->S));
  PetscCall(VecScale(d->S, rh->a));
  for (PetscInt i = 0; i < d->nb - 1; i++) PetscCall(VecAXPY(d->S, 2.0 * rh->b[i], d->A.b[1 + i]));
  PetscCall(SnapSpectralApply(m->sp, d->kmult, d->S, d->T));
  PetscCall(VecDot(d->T, d->A.b[0], &dot));
  e = PetscRealPart(dot);
  /* + sum C_i <w_i, K w_i> */
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscReal C, mu;
    ArmEnergyCoefficients(rh, i, &C, &mu);
    if (C == 0) continue;
    PetscCall(SnapSpectralApply(m->sp, d->kmult, d->A.b[1 + i], d->T));
    PetscCall(VecDot(d->T, d->A.b[1 + i], &dot));
    e += C * PetscRealPart(dot);
  }
  PetscCall(BlocksRestore(d, &d->A));
  *E = 0.5 * m->dA * e;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEDissipationRate(SnapDAE d, Vec Y, Vec Ydot, PetscReal *visc, PetscReal *reg)
{
  SnapModel    m  = d->m;
  SnapRheology rh = d->rh;
  PetscReal    dv = 0, nrm = 0, q;

  PetscFunctionBegin;
  (void)Y; /* the rates depend on Ydot only; Y kept in the interface for rheologies that may need it */
  PetscCall(BlocksGetRead(d, Ydot, &d->B));
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscReal C, mu;
    ArmEnergyCoefficients(rh, i, &C, &mu);
    if (mu == 0) continue;
    PetscCall(SnapSpectralQuadForm(m->sp, d->kmult, d->B.b[1 + i], &q)); /* <w', K w'>: half a pair */
    dv += mu * rh->tau[i] * q;
  }
  if (d->eta > 0) PetscCall(VecNorm(d->B.b[0], NORM_2, &nrm));
  PetscCall(BlocksRestore(d, &d->B));
  *visc = m->dA * dv;
  *reg  = m->dA * d->eta * nrm * nrm;
  PetscFunctionReturn(0);
}

/* The rates and their time derivatives, from the state's first and second
 * time derivatives, for the end-point (corrected trapezoid) quadrature of
 * the dissipation (src/observe/energy.c): with the orthonormal Fourier
 * coefficients a = F w', b = F w'' (include/snapoff/spectral.h, mode space)
 * <w', K w'> = a . (k a) and d/dt (mu tau <w', K w'>) = 2 mu tau b . (k a);
 * d/dt (eta |u'|^2) = 2 eta <u', u''>. One forward transform of each, m FFT
 * pairs in all (session 9: the rate by SnapSpectralQuadForm, m/2, and the
 * derivative by polarisation, m more). The rates are SnapDAEDissipationRate's
 * up to rounding (Parseval; the sums in another order). */
PetscErrorCode SnapDAEDissipationRatesAndDerivatives(SnapDAE d, Vec Ydot, Vec Yddot, PetscReal *visc, PetscReal *reg, PetscReal *dvisc,
                                                     PetscReal *dreg)
{
  SnapModel    m  = d->m;
  SnapRheology rh = d->rh;
  PetscReal    v = 0, dv = 0, nrm = 0;
  PetscScalar  uu = 0;

  PetscFunctionBegin;
  if (!d->ah) {
    PetscCall(SnapSpectralCreateModeVec(m->sp, &d->ah));
    PetscCall(VecDuplicate(d->ah, &d->bh));
    PetscCall(VecDuplicate(d->ah, &d->kh));
  }
  PetscCall(BlocksGetRead(d, Ydot, &d->B));
  PetscCall(BlocksGetRead(d, Yddot, &d->C));
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscReal   C, mu;
    PetscScalar q, qd;
    ArmEnergyCoefficients(rh, i, &C, &mu);
    if (mu == 0) continue;
    PetscCall(SnapSpectralToModes(m->sp, d->B.b[1 + i], d->ah));
    PetscCall(SnapSpectralToModes(m->sp, d->C.b[1 + i], d->bh));
    PetscCall(SnapSpectralModeScale(m->sp, d->kmult, PETSC_FALSE, d->ah, d->kh));
    PetscCall(VecDot(d->ah, d->kh, &q));
    PetscCall(VecDot(d->bh, d->kh, &qd));
    v += mu * rh->tau[i] * PetscRealPart(q);
    dv += 2.0 * mu * rh->tau[i] * PetscRealPart(qd);
  }
  if (d->eta > 0) {
    PetscCall(VecNorm(d->B.b[0], NORM_2, &nrm));
    PetscCall(VecDot(d->B.b[0], d->C.b[0], &uu));
  }
  PetscCall(BlocksRestore(d, &d->C));
  PetscCall(BlocksRestore(d, &d->B));
  *visc  = m->dA * v;
  *reg   = m->dA * d->eta * nrm * nrm;
  *dvisc = m->dA * dv;
  *dreg  = 2.0 * m->dA * d->eta * PetscRealPart(uu);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDAEStress(SnapDAE d, Vec Y, Vec sigma)
{
  PetscFunctionBegin;
  PetscCall(BlocksGetRead(d, Y, &d->A));
  PetscCall(StressArgument(d, &d->A, d->S));
  PetscCall(SnapSpectralApply(d->m->sp, d->kmult, d->S, sigma));
  PetscCall(BlocksRestore(d, &d->A));
  PetscFunctionReturn(0);
}

/* -help of -mode pull: the KSP of the consistent initial rate (-reg_eta 0,
 * SnapDAEInitialState), prefix -dae_ic_ (GMRES, PC shell), so that PETSc
 * lists its options. */
PetscErrorCode SnapDAESolverOptionsHelp(MPI_Comm comm)
{
  KSP ksp;
  PC  pc;

  PetscFunctionBegin;
  PetscCall(KSPCreate(comm, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "dae_ic_"));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(KSPSetFromOptions(ksp));
  PetscCall(KSPDestroy(&ksp));
  PetscFunctionReturn(0);
}

/* What SnapDAECheckpoint saves besides the multiplier. */
typedef struct {
  PetscReal  pc_alpha;
  PetscInt64 jv_rel, ps_rel; /* the set-up marks relative to the counters (which a restart starts from 0) */
  PetscInt64 setups;         /* preconditioner set-ups of the run so far */
  PetscInt64 chk_rel;        /* SnapDAEPCRefresh's J v mark relative to the counters */
} DAEState;

PetscErrorCode SnapDAECheckpoint(SnapDAE d, SnapCheckpoint ck)
{
  DAEState s;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&s, sizeof(s)));
  if (!SnapCheckpointLoading(ck)) {
    s.pc_alpha = d->pc_alpha;
    s.jv_rel   = d->jv_mark - d->cnt.jac_vecs;
    s.ps_rel   = d->ps_mark - d->cnt.pc_solves;
    s.setups   = d->cnt.pc_setups + d->setups_before;
    s.chk_rel  = d->chk_jv - d->cnt.jac_vecs;
  }
  PetscCall(SnapCheckpointBytes(ck, "dae.pc", sizeof(s), &s));
  PetscCall(SnapCheckpointModes(ck, "dae.amult", d->m->sp, d->amult)); /* local modes in 2-D */
  if (SnapCheckpointLoading(ck)) {
    d->pc_alpha      = s.pc_alpha;
    d->jv_mark       = d->cnt.jac_vecs + s.jv_rel;
    d->ps_mark       = d->cnt.pc_solves + s.ps_rel;
    d->setups_before = s.setups - d->cnt.pc_setups;
    d->lin_Y         = NULL; /* the next J v linearises afresh (the same numbers as the cached ones) */
    d->chk_jv        = d->cnt.jac_vecs + s.chk_rel;
    d->chk_Y         = NULL; /* the next psolve is at a new iterate, as it would have been */
    d->pcl_Y         = NULL;
  }
  PetscCall(SnapContactCheckpoint(d->ct, ck));
  PetscFunctionReturn(0);
}
