/* Observer "tips": crack tips x_lc, x_rc (outermost g = g_peak, linear
 * interpolation between grid points), the contact width w = x_rc - x_lc and
 * the crack speed v = -(dx_rc/dt - dx_lc/dt)/2 from the time derivative of
 * that interpolation formula, dg/dt = vp - du/dt (SnapCrackTips, model.h).
 * Columns: x_lc, x_rc, w, v (static: x_lc, x_rc, w). Summary (sphere only):
 * the contact radius a_0 = w/2 and the contact area at t = 0. The tips at the
 * force maximum are reported by the "fmax" observer. Cost: two gathers, no
 * transform, and only at the points that ask for them. */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>

typedef struct {
  PetscReal a0, area0;
} TipsData;

static PetscErrorCode SetUp_Tips(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  static const char *cols[4] = {"x_lc", "x_rc", "w", "v"};

  PetscFunctionBegin;
  *active = PETSC_TRUE;
  o->ncol = ctx->mode == SNAP_OBS_PULL ? 4 : 3;
  for (PetscInt k = 0; k < o->ncol; k++) o->cols[k] = cols[k];
  PetscFunctionReturn(0);
}

static PetscErrorCode Point_Tips(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  TipsData *d = (TipsData *)o->data;

  PetscFunctionBegin;
  if (p->kind != SNAP_POINT_INIT || ctx->m->dim != 2) PetscFunctionReturn(0);
  PetscCall(SnapObsTips(ctx, p));
  d->a0    = 0.5 * p->w;
  d->area0 = p->area;
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Tips(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  PetscFunctionBegin;
  PetscCall(SnapObsTips(ctx, p));
  v[0] = p->xl;
  v[1] = p->xr;
  v[2] = p->w;
  if (o->ncol > 3) v[3] = p->v;
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Tips(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  TipsData *d = (TipsData *)o->data;

  PetscFunctionBegin;
  if (ctx->mode != SNAP_OBS_PULL || ctx->m->dim != 2) PetscFunctionReturn(0);
  PetscCall(SnapSummaryReal(s, "a_0", d->a0));
  PetscCall(SnapSummaryReal(s, "area_0", d->area0));
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_Tips(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  PetscFunctionBegin;
  (void)ctx;
  PetscCall(SnapCheckpointBytes(ck, "observer.tips", sizeof(TipsData), o->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Tips(SnapObserver o)
{
  TipsData *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  o->data           = d;
  o->ops.setup      = SetUp_Tips;
  o->ops.point      = Point_Tips;
  o->ops.fill       = Fill_Tips;
  o->ops.finish     = Finish_Tips;
  o->ops.checkpoint = Checkpoint_Tips;
  PetscFunctionReturn(0);
}
