/* Registry of the observers and the points they observe (include/snapoff/observer.h). */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapObserverList       = NULL;
static PetscBool         SnapObserverRegistered = PETSC_FALSE;

const PetscReal SnapObsGaussX[3] = {0.5 - 0.3872983346207417, 0.5, 0.5 + 0.3872983346207417};
const PetscReal SnapObsGaussW[3] = {5.0 / 18.0, 8.0 / 18.0, 5.0 / 18.0};

PetscErrorCode SnapObserverRegister(const char name[], PetscErrorCode (*create)(SnapObserver))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapObserverList, name, create));
  PetscFunctionReturn(0);
}

/* The order here is the order of the CSV column groups (unless an observer
 * ranks its group elsewhere) and of the summary keys. */
PetscErrorCode SnapObserverRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapObserverRegistered) PetscFunctionReturn(0);
  SnapObserverRegistered = PETSC_TRUE;
  PetscCall(SnapObserverRegister("force", SnapObserverCreate_Force));
  PetscCall(SnapObserverRegister("tips", SnapObserverCreate_Tips));
  PetscCall(SnapObserverRegister("fmax", SnapObserverCreate_FMax));
  PetscCall(SnapObserverRegister("rupture", SnapObserverCreate_Rupture));
  PetscCall(SnapObserverRegister("separation", SnapObserverCreate_Separation));
  PetscCall(SnapObserverRegister("steps", SnapObserverCreate_Steps));
  PetscCall(SnapObserverRegister("energy", SnapObserverCreate_Energy));
  PetscCall(SnapObserverRegister("snapshots", SnapObserverCreate_Snapshots));
  PetscCall(SnapObserverRegister("progress", SnapObserverCreate_Progress));
  PetscCall(SnapObserverRegister("rows", SnapObserverCreate_Rows));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversSetUp(SnapObsCtx ctx)
{
  const char **names = NULL;
  int          n     = 0;

  PetscFunctionBegin;
  PetscCall(SnapObserverRegisterAll());
  PetscCall(PetscFunctionListGet(SnapObserverList, &names, &n));
  ctx->nobs = 0;
  for (int i = 0; i < n; i++) {
    PetscErrorCode (*create)(SnapObserver) = NULL;
    SnapObserver obs;
    if (!names[i]) continue; /* PETSc 3.18's PetscFunctionListGet counts one name too many */
    PetscCheck(ctx->nobs < SNAP_OBS_MAX, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "more than %d observers", SNAP_OBS_MAX);
    PetscCall(SnapRegistryFind(SnapObserverList, "observer", names[i], &create));
    PetscCall(PetscNew(&obs));
    PetscCall(PetscStrncpy(obs->type, names[i], sizeof(obs->type)));
    obs->col_rank = 10 * (PetscInt)ctx->nobs;
    PetscCall((*create)(obs));
    obs->active = PETSC_TRUE;
    if (obs->ops.setup) PetscCall(obs->ops.setup(obs, ctx, &obs->active));
    PetscCheck(obs->ncol <= SNAP_OBS_MAXCOL, PETSC_COMM_SELF, PETSC_ERR_PLIB, "observer %s: too many columns", obs->type);
    ctx->obs[ctx->nobs++] = obs;
  }
  PetscCall(PetscFree(names));
  {
    /* column groups by rank (stable), their offsets in the row */
    PetscInt col = 0, done[SNAP_OBS_MAX] = {0};
    for (PetscInt k = 0; k < ctx->nobs; k++) {
      PetscInt best = -1;
      for (PetscInt i = 0; i < ctx->nobs; i++)
        if (!done[i] && (best < 0 || ctx->obs[i]->col_rank < ctx->obs[best]->col_rank)) best = i;
      done[best]           = 1;
      ctx->obs[best]->col0 = col;
      if (ctx->obs[best]->active) col += ctx->obs[best]->ncol;
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversColumns(SnapObsCtx ctx, PetscInt ncolmax, const char *cols[], PetscInt *ncol)
{
  PetscFunctionBegin;
  *ncol = 0;
  for (PetscInt i = 0; i < ctx->nobs; i++) {
    SnapObserver o = ctx->obs[i];
    if (!o->active) continue;
    PetscCheck(o->col0 + o->ncol <= ncolmax, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "too many CSV columns");
    for (PetscInt k = 0; k < o->ncol; k++) cols[o->col0 + k] = o->cols[k];
    *ncol += o->ncol;
  }
  PetscFunctionReturn(0);
}

SnapObserver SnapObserversFind(SnapObsCtx ctx, const char type[])
{
  for (PetscInt i = 0; i < ctx->nobs; i++) {
    PetscBool eq = PETSC_FALSE;
    if (PetscStrcmp(ctx->obs[i]->type, type, &eq) == 0 && eq && ctx->obs[i]->active) return ctx->obs[i];
  }
  return NULL;
}

PetscErrorCode SnapObserversPoint(SnapObsCtx ctx, SnapObsPoint *p)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ctx->nobs; i++)
    if (ctx->obs[i]->active && ctx->obs[i]->ops.point) PetscCall(ctx->obs[i]->ops.point(ctx->obs[i], ctx, p));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversStep(SnapObsCtx ctx)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ctx->nobs; i++)
    if (ctx->obs[i]->active && ctx->obs[i]->ops.step) PetscCall(ctx->obs[i]->ops.step(ctx->obs[i], ctx));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversFill(SnapObsCtx ctx, SnapObsPoint *p, PetscReal *row)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ctx->nobs; i++) {
    SnapObserver o = ctx->obs[i];
    if (o->active && o->ncol > 0 && o->ops.fill) PetscCall(o->ops.fill(o, ctx, p, row + o->col0));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversFinish(SnapObsCtx ctx, SnapSummary s)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ctx->nobs; i++)
    if (ctx->obs[i]->active && ctx->obs[i]->ops.finish) PetscCall(ctx->obs[i]->ops.finish(ctx->obs[i], ctx, s));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversCheckpoint(SnapObsCtx ctx, SnapCheckpoint ck)
{
  PetscInt64 nev[2] = {ctx->n_evals, ctx->n_evals_light};

  PetscFunctionBegin;
  /* the dense-output evaluations so far, so that a restarted run reports the
   * uninterrupted run's counts */
  PetscCall(SnapCheckpointBytes(ck, "observers.evals", sizeof(nev), nev));
  ctx->n_evals       = nev[0];
  ctx->n_evals_light = nev[1];
  for (PetscInt i = 0; i < ctx->nobs; i++)
    if (ctx->obs[i]->active && ctx->obs[i]->ops.checkpoint) PetscCall(ctx->obs[i]->ops.checkpoint(ctx->obs[i], ctx, ck));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserversDestroy(SnapObsCtx ctx)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ctx->nobs; i++) {
    if (ctx->obs[i]->ops.destroy) PetscCall(ctx->obs[i]->ops.destroy(ctx->obs[i]));
    else PetscCall(PetscFree(ctx->obs[i]->data));
    PetscCall(PetscFree(ctx->obs[i]));
  }
  ctx->nobs = 0;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ points */

/* The base observables of the loaded state (ctx->Y, ctx->Yd) at time t: the
 * model's g, s = V'(g), c = V''(g) and dg/dt = vp - du/dt in one pass over
 * the grid (in chunks for the cohesive law), with gmin; then F = dA sum s and
 * dF/dt = dA sum c dg/dt by VecSum and VecDot (whatever reductions the
 * model's Vecs carry). The same numbers as SnapModelInterface, the dg/dt loop
 * and VecMin. */
#define OBS_CHUNK 512
static PetscErrorCode Observe(SnapObsCtx c, PetscReal t, PetscBool light, SnapObsPoint *r)
{
  SnapModel          m = c->m;
  Vec                u;
  const PetscScalar *ua, *uda = NULL, *ha;
  PetscScalar       *ga, *sa, *ca = NULL, *gda = NULL, s, cd;
  const PetscReal    z = SnapDAEHeight(c->dae, t), vp = c->vp;
  PetscReal          gmin = PETSC_MAX_REAL, gmin_all;
  PetscInt           n;

  PetscFunctionBegin;
  /* the u blocks of Y, Yd in place (no copies) */
  PetscCall(SnapDAEGetU(c->dae, c->Y, &u));
  PetscCall(VecGetLocalSize(u, &n));
  PetscCall(VecGetArrayRead(u, &ua));
  PetscCall(VecGetArrayRead(m->h, &ha));
  PetscCall(VecGetArrayWrite(m->g, &ga));
  PetscCall(VecGetArrayWrite(m->s, &sa));
  if (!light) { /* light: g, V'(g) and gmin only (no Yd, no V'', no dg/dt) */
    PetscCall(VecGetArrayWrite(m->c, &ca));
    PetscCall(VecGetArrayWrite(c->gd, &gda));
    /* Yd's u block: the DAE's view is in use for Y, so the block is found by offset (local layout [u | w_1 .. w_m]) */
    PetscCall(VecGetArrayRead(c->Yd, &uda));
  }
  {
    PetscReal gm = gmin; /* in a register: gmin is address-taken by the reduction below */
    for (PetscInt i0 = 0; i0 < n; i0 += OBS_CHUNK) {
      const PetscInt nc = PetscMin(OBS_CHUNK, n - i0);
      for (PetscInt i = i0; i < i0 + nc; i++) {
        ga[i] = (ha[i] - ua[i]) + z;
        gm    = PetscMin(gm, ga[i]);
      }
      if (!light)
        for (PetscInt i = i0; i < i0 + nc; i++) gda[i] = vp - uda[i];
      SnapCZMEval(m->czm, nc, ga + i0, NULL, sa + i0, light ? NULL : ca + i0);
    }
    gmin = gm;
  }
  if (!light) {
    PetscCall(VecRestoreArrayRead(c->Yd, &uda));
    PetscCall(VecRestoreArrayWrite(c->gd, &gda));
    PetscCall(VecRestoreArrayWrite(m->c, &ca));
  }
  PetscCall(VecRestoreArrayWrite(m->s, &sa));
  PetscCall(VecRestoreArrayWrite(m->g, &ga));
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecRestoreArrayRead(u, &ua));
  PetscCall(SnapDAERestoreU(c->dae, c->Y, &u));
  if (!r) PetscFunctionReturn(0);
  PetscCall(VecSum(m->s, &s));
  if (!light) PetscCall(VecDot(m->c, c->gd, &cd));
  else cd = 0;
  PetscCall(MPIU_Allreduce(&gmin, &gmin_all, 1, MPIU_REAL, MPIU_MIN, PetscObjectComm((PetscObject)m->g)));
  r->gmin      = gmin_all;
  r->t         = t;
  r->d         = c->vp * t;
  r->z         = c->z0 + r->d;
  r->F         = m->dA * PetscRealPart(s);
  r->dFdt      = m->dA * PetscRealPart(cd);
  r->separated = r->gmin >= m->czm->gc ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

static void Clear(SnapObsPoint *p, SnapPointKind kind)
{
  PetscCallAbort(PETSC_COMM_SELF, PetscMemzero(p, sizeof(*p)));
  p->kind = kind;
}

static PetscLogEvent EV_Interp = 0, EV_Observe = 0;

/* The dense output at t into the loaded state and the base observables:
 * light, Y only (F, gmin); else Y and Yd (dF/dt too). */
static PetscErrorCode EvalAt(SnapObsCtx c, PetscReal t, PetscBool light, SnapPointKind kind, SnapObsPoint *p)
{
  PetscFunctionBegin;
  if (!EV_Interp) {
    PetscCall(PetscLogEventRegister("SnapObsInterp", PETSC_VIEWER_CLASSID, &EV_Interp));
    PetscCall(PetscLogEventRegister("SnapObsBase", PETSC_VIEWER_CLASSID, &EV_Observe));
  }
  Clear(p, kind);
  if (light) c->n_evals_light++;
  else c->n_evals++;
  PetscCall(PetscLogEventBegin(EV_Interp, 0, 0, 0, 0));
  if (light) PetscCall(SnapIntegratorInterpolateU(c->in, t, c->Y)); /* u only: Observe reads nothing else of Y here */
  else {
    PetscCall(SnapIntegratorInterpolate(c->in, t, 0, c->Y));
    PetscCall(SnapIntegratorInterpolate(c->in, t, 1, c->Yd));
  }
  PetscCall(PetscLogEventEnd(EV_Interp, 0, 0, 0, 0));
  PetscCall(PetscLogEventBegin(EV_Observe, 0, 0, 0, 0));
  PetscCall(Observe(c, t, light, p));
  PetscCall(PetscLogEventEnd(EV_Observe, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsEval(SnapObsCtx c, PetscReal t, SnapPointKind kind, SnapObsPoint *p)
{
  PetscFunctionBegin;
  PetscCall(EvalAt(c, t, PETSC_FALSE, kind, p));
  p->id = c->cur_id = ++c->next_id;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsEvalLight(SnapObsCtx c, PetscReal t, SnapObsPoint *p)
{
  PetscFunctionBegin;
  PetscCall(EvalAt(c, t, PETSC_TRUE, SNAP_POINT_OTHER, p));
  /* Y's internal variables (only u was interpolated), Yd, c and dg/dt are not this state's: no point owns it */
  p->dFdt   = 0;
  c->cur_id = ++c->next_id;
  p->id     = -1;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsEvalInitial(SnapObsCtx c, SnapObsPoint *p)
{
  PetscFunctionBegin;
  Clear(p, SNAP_POINT_INIT);
  PetscCall(VecCopy(c->Y0, c->Y));
  PetscCall(VecCopy(c->Yd0, c->Yd));
  PetscCall(Observe(c, 0.0, PETSC_FALSE, p));
  p->id = c->cur_id = ++c->next_id;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsLoadState(SnapObsCtx c, Vec Y, Vec Yd, SnapObsPoint *p)
{
  PetscFunctionBegin;
  PetscCall(VecCopy(Y, c->Y));
  PetscCall(VecCopy(Yd, c->Yd));
  PetscCall(Observe(c, p->t, PETSC_FALSE, NULL));
  p->id = c->cur_id = ++c->next_id;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsLoad(SnapObsCtx c, SnapObsPoint *p)
{
  PetscFunctionBegin;
  if (c->mode != SNAP_OBS_PULL || p->id == c->cur_id) PetscFunctionReturn(0);
  if (p->kind == SNAP_POINT_INIT) {
    PetscCall(VecCopy(c->Y0, c->Y));
    PetscCall(VecCopy(c->Yd0, c->Yd));
  } else {
    PetscCall(SnapIntegratorInterpolate(c->in, p->t, 0, c->Y));
    PetscCall(SnapIntegratorInterpolate(c->in, p->t, 1, c->Yd));
  }
  PetscCall(Observe(c, p->t, PETSC_FALSE, NULL));
  c->cur_id = p->id;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsTips(SnapObsCtx c, SnapObsPoint *r)
{
  SnapModel        m = c->m;
  SnapCrackTipInfo t;

  PetscFunctionBegin;
  if (r->have_tips) PetscFunctionReturn(0);
  PetscCall(SnapObsLoad(c, r));
  /* the cut through the tip axis only (never a whole field) */
  PetscCall(SnapSpectralGatherRow(m->sp, m->g, SnapModelCutRow(m), c->gfull));
  PetscCall(SnapSpectralGatherRow(m->sp, c->gd, SnapModelCutRow(m), c->gdfull));
  SnapCrackTips(c->gfull, c->gdfull, m->Nside, m->dx, m->L, m->czm->g_peak, &t);
  r->contact = t.contact;
  r->xl      = t.xl;
  r->xr      = t.xr;
  r->w       = t.contact ? t.xr - t.xl : 0.0;
  r->v       = t.contact ? -0.5 * (t.vr - t.vl) : 0.0;
  PetscCall(SnapModelContactArea(m, m->g, m->czm->g_peak, &r->area));
  r->have_tips = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsEnergy(SnapObsCtx c, SnapObsPoint *r)
{
  SnapModel          m = c->m;
  const PetscScalar *ga;
  PetscScalar       *va, sv;

  PetscFunctionBegin;
  if (r->have_energy) PetscFunctionReturn(0);
  PetscCall(SnapObsLoad(c, r));
  PetscCall(VecGetArrayRead(m->g, &ga));
  PetscCall(VecGetArray(c->V, &va));
  SnapCZMEval(m->czm, m->nlocal, ga, va, NULL, NULL);
  PetscCall(VecRestoreArray(c->V, &va));
  PetscCall(VecRestoreArrayRead(m->g, &ga));
  PetscCall(VecSum(c->V, &sv));
  r->E_int = m->dA * PetscRealPart(sv);
  PetscCall(SnapDAEStoredEnergy(c->dae, c->Y, &r->E_el));
  r->have_energy = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsDissipationDerivative(SnapObsCtx c, SnapObsPoint *r)
{
  PetscFunctionBegin;
  if (r->have_ddiss) PetscFunctionReturn(0);
  PetscCheck(c->mode == SNAP_OBS_PULL && r->kind != SNAP_POINT_INIT, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
             "dissipation derivative requested without a dense output");
  PetscCall(SnapObsLoad(c, r));
  PetscCall(SnapIntegratorInterpolate(c->in, r->t, 2, c->Ydd));
  {
    PetscReal Pv, Pr; /* the rates come with the derivatives at no extra cost; a point's earlier values are kept */
    PetscCall(SnapDAEDissipationRatesAndDerivatives(c->dae, c->Yd, c->Ydd, &Pv, &Pr, &r->dPvisc, &r->dPreg));
    if (!r->have_diss) {
      r->Pvisc     = Pv;
      r->Preg      = Pr;
      r->have_diss = PETSC_TRUE;
    }
  }
  r->have_ddiss = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObsDissipation(SnapObsCtx c, SnapObsPoint *r)
{
  PetscFunctionBegin;
  if (r->have_diss) PetscFunctionReturn(0);
  PetscCall(SnapObsLoad(c, r));
  PetscCall(SnapDAEDissipationRate(c->dae, c->Y, c->Yd, &r->Pvisc, &r->Preg));
  r->have_diss = PETSC_TRUE;
  PetscFunctionReturn(0);
}
