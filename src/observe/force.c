/* Observer "force": force and pulled distance (spec section 6).
 * Columns: t, d, z, F (static: d, z, F). Summary: W = vp int F dt over
 * [0, t_end] (each step by the rule of -pull_quadrature: hermite, the
 * corrected trapezoid rule on F and the exact dF/dt at the step's ends;
 * gauss3, 3-point Gauss-Legendre on the dense output; the separation step
 * only up to the separation time), and the last state reached (t_last,
 * d_last, F_last). */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>

typedef struct {
  PetscReal    W;     /* work from t = 0 to the end of the last step (or separation) */
  PetscReal    Wstep; /* sum of the Gauss weights times F in the current step */
  SnapObsPoint last;
} ForceData;

static PetscErrorCode SetUp_Force(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  static const char *pull[4] = {"t", "d", "z", "F"}, *stat[3] = {"d", "z", "F"};

  PetscFunctionBegin;
  *active = PETSC_TRUE;
  o->ncol = ctx->mode == SNAP_OBS_PULL ? 4 : 3;
  for (PetscInt k = 0; k < o->ncol; k++) o->cols[k] = ctx->mode == SNAP_OBS_PULL ? pull[k] : stat[k];
  PetscFunctionReturn(0);
}

static PetscErrorCode Point_Force(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  ForceData *f = (ForceData *)o->data;

  PetscFunctionBegin;
  (void)ctx;
  switch (p->kind) {
  case SNAP_POINT_INIT:
  case SNAP_POINT_STATIC:
    f->last = *p;
    break;
  case SNAP_POINT_END:
    f->Wstep = 0;
    break;
  case SNAP_POINT_GAUSS:
    f->Wstep += p->weight * p->F;
    break;
  default:
    break;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_Force(SnapObserver o, SnapObsCtx ctx)
{
  ForceData *f = (ForceData *)o->data;

  PetscFunctionBegin;
  if (ctx->tend > ctx->t_prev && ctx->hermite) {
    f->W += ctx->vp * SnapObsHermite(ctx->tend - ctx->t_prev, ctx->start.F, ctx->start.dFdt, ctx->qend.F, ctx->qend.dFdt);
  } else if (ctx->tend > ctx->t_prev)
    f->W += f->Wstep * (ctx->vp * (ctx->tend - ctx->t_prev)); /* the grouping of the pre-observer code: bit-identical W */
  f->last = ctx->end;
  ctx->W  = f->W;
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Force(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  PetscFunctionBegin;
  (void)o;
  if (ctx->mode == SNAP_OBS_PULL) {
    v[0] = p->t;
    v[1] = p->d;
    v[2] = ctx->z0 + p->d;
    v[3] = p->F;
  } else {
    v[0] = p->d;
    v[1] = p->z;
    v[2] = p->F;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Force(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  ForceData *f = (ForceData *)o->data;

  PetscFunctionBegin;
  if (ctx->mode != SNAP_OBS_PULL) PetscFunctionReturn(0);
  PetscCall(SnapSummaryReal(s, "W", f->W));
  PetscCall(SnapSummaryReal(s, "t_last", f->last.t));
  PetscCall(SnapSummaryReal(s, "d_last", f->last.d));
  PetscCall(SnapSummaryReal(s, "F_last", f->last.F));
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_Force(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  PetscFunctionBegin;
  PetscCall(SnapCheckpointBytes(ck, "observer.force", sizeof(ForceData), o->data));
  ctx->W = ((ForceData *)o->data)->W;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Force(SnapObserver o)
{
  ForceData *f;

  PetscFunctionBegin;
  PetscCall(PetscNew(&f));
  o->data           = f;
  o->ops.setup      = SetUp_Force;
  o->ops.point      = Point_Force;
  o->ops.step       = Step_Force;
  o->ops.fill       = Fill_Force;
  o->ops.finish     = Finish_Force;
  o->ops.checkpoint = Checkpoint_Force;
  PetscFunctionReturn(0);
}
