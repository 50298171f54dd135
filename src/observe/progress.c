/* Observer "progress": a line on stderr every -pull_progress seconds (wall)
 * with the step, d, F, the step size and order, the force maximum so far and,
 * past the maximum, an estimate of the time left (the pulled distance still
 * to go at the current slope, F / (-dF/dd), over the mean rate so far).
 * Silenced by -quiet or -pull_progress 0. No columns, no summary keys. */
#include <snapoff/observer.h>
#include <stdio.h>

typedef struct {
  PetscLogDouble tlast;
} ProgressData;

static PetscErrorCode SetUp_Progress(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  ProgressData *p = (ProgressData *)o->data;

  PetscFunctionBegin;
  *active  = ctx->mode == SNAP_OBS_PULL && !ctx->scene->quiet && ctx->pp->progress > 0 ? PETSC_TRUE : PETSC_FALSE;
  p->tlast = ctx->wall_start;
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_Progress(SnapObserver o, SnapObsCtx ctx)
{
  ProgressData       *p  = (ProgressData *)o->data;
  const SnapObsPoint *rn = &ctx->end;
  PetscLogDouble      now;

  PetscFunctionBegin;
  PetscCall(PetscTime(&now));
  if (now - p->tlast < ctx->pp->progress) PetscFunctionReturn(0);
  {
    char left[64] = "?";
    if (rn->dFdt < 0 && rn->F < ctx->Fmax) {
      const PetscReal drem = rn->F / (-rn->dFdt / ctx->vp), rate = rn->d / (PetscReal)(now - ctx->wall_start);
      if (rate > 0) snprintf(left, sizeof(left), "~%.0f s", (double)(drem / rate));
    }
    PetscCall(PetscFPrintf(PETSC_COMM_WORLD, stderr,
                           "pull: step %" PetscInt_FMT "  d = %.6g  F = %.6g  h = %.3g  order %" PetscInt_FMT "  Fmax = %.6g  left %s\n", ctx->n,
                           (double)rn->d, (double)rn->F, (double)ctx->si.h, ctx->si.order, (double)ctx->Fmax, left));
  }
  p->tlast = now;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Progress(SnapObserver o)
{
  ProgressData *p;

  PetscFunctionBegin;
  PetscCall(PetscNew(&p));
  o->data      = p;
  o->ops.setup = SetUp_Progress;
  o->ops.step  = Step_Progress;
  PetscFunctionReturn(0);
}
