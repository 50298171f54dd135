/* Observer "steps": how the solver advances. Pull: columns h (the accepted
 * step's size) and order (its method order), 0 in the initial row; rows of
 * -pull_output_dd carry the step they fall in. Static: column newton_total
 * (Newton iterations of the continuation so far), after the energy columns
 * as the static CSV always had it. No summary keys: the solver counters are
 * the driver's. */
#include <snapoff/observer.h>

static PetscErrorCode SetUp_Steps(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  PetscFunctionBegin;
  *active = PETSC_TRUE;
  if (ctx->mode == SNAP_OBS_PULL) {
    o->ncol    = 2;
    o->cols[0] = "h";
    o->cols[1] = "order";
  } else {
    o->ncol     = 1;
    o->cols[0]  = "newton_total";
    o->col_rank = 1000; /* last */
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Steps(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  PetscFunctionBegin;
  (void)o;
  if (ctx->mode == SNAP_OBS_PULL) {
    const PetscBool init = p->kind == SNAP_POINT_INIT ? PETSC_TRUE : PETSC_FALSE;
    v[0]                 = init ? 0.0 : ctx->si.h;
    v[1]                 = init ? 0.0 : (PetscReal)ctx->si.order;
  } else v[0] = p->newton_total;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Steps(SnapObserver o)
{
  PetscFunctionBegin;
  o->ops.setup = SetUp_Steps;
  o->ops.fill  = Fill_Steps;
  PetscFunctionReturn(0);
}
