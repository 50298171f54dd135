/* Observer "snapshots" (-pull_snapshots PREFIX; spec section 6, paper
 * Fig. 1 and 3a,b): the fields at t = 0, at the force maximum and at final
 * rupture, and with -pull_snapshot_every N at every N-th accepted step, in
 * the formats of -pull_snapshots_format (the writers of
 * include/snapoff/snapshot.h: csv, hdf5). The events "fmax" and "rupture"
 * copy the state of each new candidate into ctx->Ymax, ctx->Yrup (created
 * here); those two snapshots, and t = 0 for a writer that has none yet, are
 * handed over at the end, so that a killed run does not replace the t0 file
 * of an earlier run and leave its tmax and rup files beside it. A writer
 * that holds a series (hdf5) gets t = 0 and then the step snapshots as the
 * run goes (into its temporary file). An interrupted run publishes nothing:
 * the earlier files stay. */
#include <snapoff/snapshot.h>
#include <stdio.h>

typedef struct {
  SnapSnapshotWriter w[SNAP_SNAPSHOT_MAXFORMATS];
  PetscBool          t0_done[SNAP_SNAPSHOT_MAXFORMATS];
  PetscInt           nw;
  PetscBool          series; /* some writer holds a series */
} SnapshotsData;

static PetscErrorCode SetUp_Snapshots(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  SnapshotsData *d = (SnapshotsData *)o->data;

  PetscFunctionBegin;
  *active = ctx->mode == SNAP_OBS_PULL && ctx->pp->snapshots[0] ? PETSC_TRUE : PETSC_FALSE;
  if (!*active) PetscFunctionReturn(0);
  PetscCall(VecDuplicate(ctx->Y0, &ctx->Ymax));
  PetscCall(VecDuplicate(ctx->Y0, &ctx->Yrup));
  PetscCall(VecCopy(ctx->Y0, ctx->Ymax));
  PetscCall(VecCopy(ctx->Y0, ctx->Yrup));
  for (PetscInt k = 0; k < ctx->pp->nsnapshot_formats; k++) {
    PetscCall(SnapSnapshotWriterCreate("-pull_snapshots_format", ctx->pp->snapshot_formats[k], ctx->pp->snapshots, &d->w[d->nw]));
    if (d->w[d->nw]->series) d->series = PETSC_TRUE;
    d->nw++;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode WriteT0(SnapshotsData *d, PetscInt k, SnapObsCtx ctx)
{
  SnapSnapshot s = {"t0", ctx->Y0, 0.0, 0};

  PetscFunctionBegin;
  if (d->t0_done[k]) PetscFunctionReturn(0);
  PetscCall(d->w[k]->ops.write(d->w[k], ctx, &s));
  d->t0_done[k] = PETSC_TRUE;
  PetscFunctionReturn(0);
}

/* every N-th accepted step: the state at the step's end */
static PetscErrorCode Step_Snapshots(SnapObserver o, SnapObsCtx ctx)
{
  SnapshotsData *d     = (SnapshotsData *)o->data;
  const PetscInt every = ctx->pp->snapshot_every;
  SnapSnapshot   s;

  PetscFunctionBegin;
  if (!d->series || every <= 0 || ctx->n % every) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < d->nw; k++) {
    if (!d->w[k]->series) continue;
    PetscCall(WriteT0(d, k, ctx));
    PetscCall(SnapObsLoad(ctx, &ctx->end)); /* ctx->Y: the state at the step's end */
    s.label = "step";
    s.Y     = ctx->Y;
    s.t     = ctx->end.t;
    s.step  = ctx->n;
    PetscCall(d->w[k]->ops.write(d->w[k], ctx, &s));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Snapshots(SnapObserver o, SnapObsCtx ctx, SnapSummary sum)
{
  SnapshotsData *d = (SnapshotsData *)o->data;

  PetscFunctionBegin;
  (void)sum;
  for (PetscInt k = 0; k < d->nw; k++) {
    SnapSnapshotWriter w = d->w[k];
    if (!ctx->interrupted) { /* an interrupted run leaves the snapshots of an earlier one */
      SnapSnapshot smax = {"tmax", ctx->Ymax, ctx->t_Ymax, ctx->n_Ymax}, srup = {"rup", ctx->Yrup, ctx->t_Yrup, ctx->n_Yrup};
      PetscCall(WriteT0(d, k, ctx));
      PetscCall(w->ops.write(w, ctx, &smax));
      PetscCall(w->ops.write(w, ctx, &srup));
    }
    if (w->ops.close) PetscCall(w->ops.close(w, ctx, ctx->interrupted ? PETSC_FALSE : PETSC_TRUE));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Snapshots(SnapObserver o)
{
  SnapshotsData *d = (SnapshotsData *)o->data;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < d->nw; k++) PetscCall(SnapSnapshotWriterDestroy(&d->w[k]));
  PetscCall(PetscFree(o->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Snapshots(SnapObserver o)
{
  SnapshotsData *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  o->data        = d;
  o->ops.setup   = SetUp_Snapshots;
  o->ops.step    = Step_Snapshots;
  o->ops.finish  = Finish_Snapshots;
  o->ops.destroy = Destroy_Snapshots;
  PetscFunctionReturn(0);
}
