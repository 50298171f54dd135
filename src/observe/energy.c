/* Observer "energy" (spec section 6, include/snapoff/dae.h): stored elastic
 * energy E_el and interfacial energy E_int at a point, the dissipation of the
 * rheology and of the regularisation dashpot integrated over every step by
 * the rule of W (-pull_quadrature: hermite, the corrected trapezoid rule on
 * the step ends with the rates' exact time derivatives; gauss3, 3-point
 * Gauss-Legendre on the dense output); the balance
 *   W = (E_el - E_el(0)) + (E_int - E_int(0)) + E_diss
 * closes up to the integration and quadrature error. -pull_energy false
 * switches it off.
 *
 * Cost per accepted step: hermite, m FFT pairs at the step end (the
 * rates and their derivatives from one forward transform each of w' and of
 * the dense output's second derivative w'': one more interpolation of the
 * state; 3m/2 before session 10); gauss3, m/2 FFT pairs
 * (one forward transform per internal variable, SnapSpectralQuadForm) at
 * each of the 3 Gauss nodes; m internal variables. 1 + m pairs for E_el only
 * where a CSV row prints it; the final E_el once at the end. (Before the
 * observers, E_el was computed at every step end whether printed or not.)
 * Columns: E_el, E_int, E_diss, W (static: E_el, E_int of the relaxed solid).
 * Summary: t_energy_final, E_el_0, E_int_0, E_el_final, E_int_final, E_diss,
 * E_diss_visc, E_diss_reg, W_ext, energy_balance_abs, energy_balance_rel. */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>

typedef struct {
  PetscReal W, Dvisc, Dreg;
} Acc;

/* hermite: the integrands and their time derivatives at one time */
typedef struct {
  PetscReal t, F, dF, Pv, dPv, Pr, dPr;
  PetscBool ok;
} QVal;

typedef struct {
  Acc          acc, before, step; /* from 0 to the end of the last step (or separation); at its start; this step's Gauss sums */
  QVal         start, next;       /* hermite: at the start of the current step; at its quadrature end */
  SnapObsPoint first, fin;
  Vec          Yfin, Ydfin; /* the state at fin (its energies are computed at the end) */
} EnergyData;

static void AccAdd(Acc *x, const Acc *y)
{
  x->W += y->W;
  x->Dvisc += y->Dvisc;
  x->Dreg += y->Dreg;
}

static PetscErrorCode SetUp_Energy(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  static const char *cols[4] = {"E_el", "E_int", "E_diss", "W"};
  EnergyData        *e       = (EnergyData *)o->data;

  PetscFunctionBegin;
  *active = ctx->mode == SNAP_OBS_STATIC || ctx->pp->energy ? PETSC_TRUE : PETSC_FALSE;
  o->ncol = ctx->mode == SNAP_OBS_PULL ? 4 : 2;
  for (PetscInt k = 0; k < o->ncol; k++) o->cols[k] = cols[k];
  if (*active && ctx->mode == SNAP_OBS_PULL) {
    PetscCall(VecDuplicate(ctx->Y0, &e->Yfin));
    PetscCall(VecDuplicate(ctx->Y0, &e->Ydfin));
  }
  PetscFunctionReturn(0);
}

/* Integrals over [a, b] inside the last step (a row's partial step): W = vp
 * int F dt and the dissipation, by the Gauss rule on the dense output. */
static PetscErrorCode Integrals(SnapObsCtx c, PetscReal a, PetscReal b, Acc *ia)
{
  SnapObsPoint r;

  PetscFunctionBegin;
  ia->W = ia->Dvisc = ia->Dreg = 0;
  if (!(b > a)) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < 3; k++) {
    PetscCall(SnapObsEval(c, a + SnapObsGaussX[k] * (b - a), SNAP_POINT_OTHER, &r));
    PetscCall(SnapObsDissipation(c, &r));
    ia->W += SnapObsGaussW[k] * r.F;
    ia->Dvisc += SnapObsGaussW[k] * r.Pvisc;
    ia->Dreg += SnapObsGaussW[k] * r.Preg;
  }
  ia->W *= c->vp * (b - a);
  ia->Dvisc *= b - a;
  ia->Dreg *= b - a;
  PetscFunctionReturn(0);
}

static PetscErrorCode QAt(SnapObsCtx c, SnapObsPoint *p, QVal *q)
{
  PetscFunctionBegin;
  PetscCall(SnapObsDissipationDerivative(c, p)); /* first: it computes the rates too (m FFT pairs for both) */
  PetscCall(SnapObsDissipation(c, p));
  q->t   = p->t;
  q->F   = p->F;
  q->dF  = p->dFdt;
  q->Pv  = p->Pvisc;
  q->dPv = p->dPvisc;
  q->Pr  = p->Preg;
  q->dPr = p->dPreg;
  q->ok  = PETSC_TRUE;
  PetscFunctionReturn(0);
}

static void QInt(const QVal *a, const QVal *b, PetscReal vp, Acc *ia)
{
  const PetscReal h = b->t - a->t;
  ia->W             = vp * SnapObsHermite(h, a->F, a->dF, b->F, b->dF);
  ia->Dvisc         = SnapObsHermite(h, a->Pv, a->dPv, b->Pv, b->dPv);
  ia->Dreg          = SnapObsHermite(h, a->Pr, a->dPr, b->Pr, b->dPr);
}

/* hermite: the start values of the first step come from its own dense output
 * (the initial point has no second derivative); later steps start where the
 * last one ended. */
static PetscErrorCode EnsureStart(SnapObsCtx c, EnergyData *e)
{
  SnapObsPoint p;

  PetscFunctionBegin;
  if (e->start.ok) PetscFunctionReturn(0);
  PetscCall(SnapObsEval(c, c->t_prev, SNAP_POINT_OTHER, &p));
  PetscCall(QAt(c, &p, &e->start));
  PetscFunctionReturn(0);
}

static PetscErrorCode SaveFin(SnapObsCtx ctx, EnergyData *e, SnapObsPoint *p)
{
  PetscFunctionBegin;
  PetscCall(SnapObsLoad(ctx, p));
  PetscCall(VecCopy(ctx->Y, e->Yfin));
  PetscCall(VecCopy(ctx->Yd, e->Ydfin));
  e->fin = *p;
  PetscFunctionReturn(0);
}

static PetscErrorCode Point_Energy(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  EnergyData *e = (EnergyData *)o->data;

  PetscFunctionBegin;
  switch (p->kind) {
  case SNAP_POINT_INIT:
    PetscCall(SnapObsEnergy(ctx, p));
    e->first = *p;
    PetscCall(SaveFin(ctx, e, p));
    break;
  case SNAP_POINT_END:
    e->before = e->acc;
    e->step.W = e->step.Dvisc = e->step.Dreg = 0;
    e->start                                 = e->next;
    /* the state at the step end, in case it is the last one (O(N) copies) */
    PetscCall(SaveFin(ctx, e, p));
    break;
  case SNAP_POINT_GAUSS:
    PetscCall(SnapObsDissipation(ctx, p));
    e->step.W += p->weight * p->F;
    e->step.Dvisc += p->weight * p->Pvisc;
    e->step.Dreg += p->weight * p->Preg;
    break;
  default:
    break;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_Energy(SnapObserver o, SnapObsCtx ctx)
{
  EnergyData     *e = (EnergyData *)o->data;
  const PetscReal a = ctx->t_prev, b = ctx->tend;

  PetscFunctionBegin;
  if (b > a && ctx->hermite) {
    Acc ia;
    PetscCall(EnsureStart(ctx, e));
    PetscCall(QAt(ctx, &ctx->qend, &e->next));
    QInt(&e->start, &e->next, ctx->vp, &ia);
    AccAdd(&e->acc, &ia);
  } else if (b > a) {
    Acc ia = e->step;
    ia.W *= ctx->vp * (b - a);
    ia.Dvisc *= b - a;
    ia.Dreg *= b - a;
    AccAdd(&e->acc, &ia);
  }
  if (ctx->tend < ctx->si.t) { /* separated inside this step: the energies at the separation time */
    SnapObsPoint p;
    PetscCall(SnapObsEval(ctx, ctx->tend, SNAP_POINT_OTHER, &p));
    PetscCall(SnapObsEnergy(ctx, &p));
    PetscCall(SaveFin(ctx, e, &p));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Energy(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  EnergyData *e = (EnergyData *)o->data;
  Acc         cum, ia;

  PetscFunctionBegin;
  PetscCall(SnapObsEnergy(ctx, p));
  v[0] = p->E_el;
  v[1] = p->E_int;
  if (ctx->mode != SNAP_OBS_PULL) PetscFunctionReturn(0);
  /* the energy integrals from 0 to the row's time */
  switch (p->kind) {
  case SNAP_POINT_INIT:
    cum = e->acc;
    break;
  case SNAP_POINT_END: /* past a separation inside the step: the rest of the step too */
    cum = e->acc;
    if (ctx->tend < ctx->si.t) {
      if (ctx->hermite) {
        QVal q;
        PetscCall(QAt(ctx, p, &q));
        QInt(&e->next, &q, ctx->vp, &ia);
      } else PetscCall(Integrals(ctx, ctx->tend, ctx->si.t, &ia));
      AccAdd(&cum, &ia);
    }
    break;
  default: /* a row inside the step */
    cum = e->before;
    if (ctx->hermite) {
      QVal q;
      PetscCall(EnsureStart(ctx, e));
      PetscCall(QAt(ctx, p, &q));
      QInt(&e->start, &q, ctx->vp, &ia);
    } else PetscCall(Integrals(ctx, ctx->t_prev, p->t, &ia));
    AccAdd(&cum, &ia);
    break;
  }
  v[2] = cum.Dvisc + cum.Dreg;
  v[3] = cum.W;
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Energy(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  EnergyData *e = (EnergyData *)o->data;

  PetscFunctionBegin;
  if (ctx->mode != SNAP_OBS_PULL) PetscFunctionReturn(0);
  if (!e->fin.have_energy) {
    PetscCall(SnapObsLoadState(ctx, e->Yfin, e->Ydfin, &e->fin)); /* the saved state, not the dense output */
    PetscCall(SnapObsEnergy(ctx, &e->fin));
  }
  {
    /* W = dE_el + dE_int + E_diss from t = 0 to the end (the separation time) */
    const Acc      *a  = &e->acc;
    const PetscReal Ed = a->Dvisc + a->Dreg, dEel = e->fin.E_el - e->first.E_el, dEint = e->fin.E_int - e->first.E_int;
    const PetscReal bal = a->W - (dEel + dEint + Ed);
    PetscCall(SnapSummaryReal(s, "t_energy_final", e->fin.t));
    PetscCall(SnapSummaryReal(s, "E_el_0", e->first.E_el));
    PetscCall(SnapSummaryReal(s, "E_int_0", e->first.E_int));
    PetscCall(SnapSummaryReal(s, "E_el_final", e->fin.E_el));
    PetscCall(SnapSummaryReal(s, "E_int_final", e->fin.E_int));
    PetscCall(SnapSummaryReal(s, "E_diss", Ed));
    PetscCall(SnapSummaryReal(s, "E_diss_visc", a->Dvisc));
    PetscCall(SnapSummaryReal(s, "E_diss_reg", a->Dreg));
    PetscCall(SnapSummaryReal(s, "W_ext", a->W));
    PetscCall(SnapSummaryReal(s, "energy_balance_abs", bal));
    PetscCall(SnapSummaryReal(s, "energy_balance_rel", a->W != 0 ? bal / a->W : 0.0));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_Energy(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  EnergyData *e = (EnergyData *)o->data;

  PetscFunctionBegin;
  (void)ctx;
  PetscCall(SnapCheckpointBytes(ck, "observer.energy.acc", sizeof(Acc), &e->acc));
  PetscCall(SnapCheckpointBytes(ck, "observer.energy.next", sizeof(QVal), &e->next));
  PetscCall(SnapCheckpointBytes(ck, "observer.energy.first", sizeof(SnapObsPoint), &e->first));
  PetscCall(SnapCheckpointBytes(ck, "observer.energy.fin", sizeof(SnapObsPoint), &e->fin));
  PetscCall(SnapCheckpointVec(ck, "observer.energy.Yfin", e->Yfin));
  PetscCall(SnapCheckpointVec(ck, "observer.energy.Ydfin", e->Ydfin));
  e->fin.id = e->first.id = -1; /* neither is a loaded state after a restart */
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Energy(SnapObserver o)
{
  EnergyData *e = (EnergyData *)o->data;

  PetscFunctionBegin;
  PetscCall(VecDestroy(&e->Yfin));
  PetscCall(VecDestroy(&e->Ydfin));
  PetscCall(PetscFree(o->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Energy(SnapObserver o)
{
  EnergyData *e;

  PetscFunctionBegin;
  PetscCall(PetscNew(&e));
  o->data           = e;
  o->ops.setup      = SetUp_Energy;
  o->ops.point      = Point_Energy;
  o->ops.step       = Step_Energy;
  o->ops.fill       = Fill_Energy;
  o->ops.finish     = Finish_Energy;
  o->ops.checkpoint = Checkpoint_Energy;
  o->ops.destroy    = Destroy_Energy;
  PetscFunctionReturn(0);
}
