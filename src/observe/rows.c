/* Observer "rows": the CSV series (-output FILE), one row of every active
 * observer's columns (in their order) at t = 0 and then at every accepted
 * step (-pull_output_dd 0) or at the multiples of -pull_output_dd in d, plus
 * the separation step's end (each row at its own time from the dense output,
 * with the energy integrals from 0 to that time); static: one row per
 * continuation point. With -pull_checkpoint the rows are also kept in memory,
 * so that a checkpoint carries them and a restarted run writes the same
 * series. */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>

typedef struct {
  PetscReal  next_out; /* pulled distance of the next -pull_output_dd row */
  PetscInt   ncol;
  PetscBool  keep;       /* keep the rows (checkpoints) */
  PetscReal *kept;       /* nkept rows of ncol values */
  PetscInt   nkept, cap; /* rows kept, room */
} RowsData;

static PetscErrorCode SetUp_Rows(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  RowsData *r = (RowsData *)o->data;

  PetscFunctionBegin;
  *active     = ctx->scene->output[0] ? PETSC_TRUE : PETSC_FALSE;
  r->next_out = ctx->mode == SNAP_OBS_PULL ? ctx->pp->output_dd : 0;
  r->keep     = ctx->mode == SNAP_OBS_PULL && ctx->pp->checkpoint[0] ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode Write(SnapObsCtx ctx, RowsData *r, SnapObsPoint *p)
{
  PetscReal row[SNAP_OBS_MAX * SNAP_OBS_MAXCOL];

  PetscFunctionBegin;
  if (!r->ncol) {
    const char *cols[SNAP_OBS_MAX * SNAP_OBS_MAXCOL];
    PetscCall(SnapObserversColumns(ctx, SNAP_OBS_MAX * SNAP_OBS_MAXCOL, cols, &r->ncol));
  }
  PetscCall(SnapObserversFill(ctx, p, row));
  PetscCall(SnapCSVRow(ctx->csv, row));
  if (r->keep) {
    if (r->nkept == r->cap) {
      PetscReal *k;
      PetscInt   cap = PetscMax(1024, 2 * r->cap);
      PetscCall(PetscMalloc1((size_t)cap * (size_t)r->ncol, &k));
      if (r->nkept) PetscCall(PetscArraycpy(k, r->kept, (size_t)r->nkept * (size_t)r->ncol));
      PetscCall(PetscFree(r->kept));
      r->kept = k;
      r->cap  = cap;
    }
    PetscCall(PetscArraycpy(r->kept + (size_t)r->nkept * (size_t)r->ncol, row, r->ncol));
    r->nkept++;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Point_Rows(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  PetscFunctionBegin;
  if (p->kind == SNAP_POINT_INIT || p->kind == SNAP_POINT_STATIC) PetscCall(Write(ctx, (RowsData *)o->data, p));
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_Rows(SnapObserver o, SnapObsCtx ctx)
{
  RowsData       *r  = (RowsData *)o->data;
  const PetscReal dd = ctx->pp->output_dd;

  PetscFunctionBegin;
  if (dd == 0) {
    PetscCall(Write(ctx, r, &ctx->end));
    PetscFunctionReturn(0);
  }
  while (r->next_out <= ctx->end.d * (1 + 1e-14)) {
    SnapObsPoint p;
    PetscCall(SnapObsEval(ctx, PetscMin(r->next_out / ctx->vp, ctx->si.t), SNAP_POINT_ROW, &p));
    PetscCall(Write(ctx, r, &p));
    r->next_out += dd;
  }
  if (ctx->separated) { /* the end of the separation step */
    SnapObsPoint p;
    PetscCall(SnapObsEval(ctx, ctx->si.t, SNAP_POINT_ROW, &p));
    PetscCall(Write(ctx, r, &p));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_Rows(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  RowsData *r = (RowsData *)o->data;
  PetscReal hdr[3];

  PetscFunctionBegin;
  hdr[0] = r->next_out;
  hdr[1] = (PetscReal)r->ncol;
  hdr[2] = (PetscReal)r->nkept;
  PetscCall(SnapCheckpointBytes(ck, "observer.rows", sizeof(hdr), hdr));
  if (SnapCheckpointLoading(ck)) {
    PetscReal *rows;
    PetscInt   n = (PetscInt)hdr[2], ncol = (PetscInt)hdr[1];
    PetscCall(PetscMalloc1(PetscMax(1, (size_t)n * (size_t)ncol), &rows));
    PetscCall(SnapCheckpointBytes(ck, "observer.rows.data", (size_t)n * (size_t)ncol * sizeof(PetscReal), rows));
    /* the rows of the interrupted run, then the restarted one's */
    r->next_out = hdr[0];
    r->nkept    = 0;
    if (n > 0) {
      const char *cols[SNAP_OBS_MAX * SNAP_OBS_MAXCOL];
      PetscCall(SnapObserversColumns(ctx, SNAP_OBS_MAX * SNAP_OBS_MAXCOL, cols, &r->ncol));
      PetscCheck(r->ncol == ncol, PETSC_COMM_WORLD, PETSC_ERR_USER,
                 "option -pull_restart: the checkpoint's CSV has %" PetscInt_FMT " columns, this run %" PetscInt_FMT, ncol, r->ncol);
    }
    for (PetscInt i = 0; i < n; i++) {
      PetscCall(SnapCSVRow(ctx->csv, rows + (size_t)i * (size_t)ncol));
      if (r->keep) {
        if (r->nkept == r->cap) {
          PetscReal *k;
          PetscInt   cap = PetscMax(1024, 2 * r->cap);
          PetscCall(PetscMalloc1((size_t)cap * (size_t)ncol, &k));
          if (r->nkept) PetscCall(PetscArraycpy(k, r->kept, (size_t)r->nkept * (size_t)ncol));
          PetscCall(PetscFree(r->kept));
          r->kept = k;
          r->cap  = cap;
        }
        PetscCall(PetscArraycpy(r->kept + (size_t)r->nkept * (size_t)ncol, rows + (size_t)i * (size_t)ncol, ncol));
        r->nkept++;
      }
    }
    PetscCall(PetscFree(rows));
  } else PetscCall(SnapCheckpointBytes(ck, "observer.rows.data", (size_t)r->nkept * (size_t)r->ncol * sizeof(PetscReal), r->kept));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Rows(SnapObserver o)
{
  RowsData *r = (RowsData *)o->data;

  PetscFunctionBegin;
  PetscCall(PetscFree(r->kept));
  PetscCall(PetscFree(o->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Rows(SnapObserver o)
{
  RowsData *r;

  PetscFunctionBegin;
  PetscCall(PetscNew(&r));
  o->data           = r;
  o->ops.setup      = SetUp_Rows;
  o->ops.point      = Point_Rows;
  o->ops.step       = Step_Rows;
  o->ops.checkpoint = Checkpoint_Rows;
  o->ops.destroy    = Destroy_Rows;
  PetscFunctionReturn(0);
}
