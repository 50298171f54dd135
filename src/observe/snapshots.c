/* Observer "snapshots" (-pull_snapshots PREFIX; spec section 6, paper
 * Fig. 1): the fields x, u, g, sigma_int = V'(g), sigma_el = (|q| E0/2) u,
 * sigma_el_inst = (|q| E1/2) u, sigma_ve = K(a u + sum b_i w_i), the three
 * elastic stresses plus the mean interfacial stress <V'(g)> = F/L (the q = 0
 * reaction that holds <u> = 0), so that each equals sigma_int in its own
 * equilibrium (sigma_el at t = 0; sigma_ve, up to eta du/dt, at every t), at
 * t = 0, at the force maximum and at final rupture: PREFIX_t0.csv,
 * PREFIX_tmax.csv, PREFIX_rup.csv. The events "fmax" and "rupture" copy the
 * state of each new candidate into ctx->Ymax, ctx->Yrup (created here); all
 * three files are written at the end, so that a killed run does not replace
 * the t0 file of an earlier run and leave its tmax and rup files beside it. */
#include <snapoff/observer.h>
#include <stdio.h>

static PetscErrorCode SetUp_Snapshots(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  PetscFunctionBegin;
  (void)o;
  *active = ctx->mode == SNAP_OBS_PULL && ctx->pp->snapshots[0] ? PETSC_TRUE : PETSC_FALSE;
  if (!*active) PetscFunctionReturn(0);
  PetscCall(VecDuplicate(ctx->Y0, &ctx->Ymax));
  PetscCall(VecDuplicate(ctx->Y0, &ctx->Yrup));
  PetscCall(VecCopy(ctx->Y0, ctx->Ymax));
  PetscCall(VecCopy(ctx->Y0, ctx->Yrup));
  PetscFunctionReturn(0);
}

/* 2-D: the row iy = Nside/2 (y = 0) through the tip axis; x recomputed (m->x
 * holds r there). Only that row of each field is gathered (on every rank). */
static PetscErrorCode WriteSnapshot(SnapObsCtx c, const char prefix[], const char suffix[], Vec Y, PetscReal t)
{
  SnapModel      m = c->m;
  SnapCSV        csv;
  Vec            v;
  PetscScalar    s;
  PetscReal      smean, *cut, row[7];
  char           path[PETSC_MAX_PATH_LEN + 16];
  const char    *cols[7] = {"x", "u", "g", "sigma_int", "sigma_el", "sigma_el_inst", "sigma_ve"};
  const PetscInt N = m->N, iy = SnapModelCutRow(m), nrow = m->Nside;

  PetscFunctionBegin;
  snprintf(path, sizeof(path), "%s%s", prefix, suffix);
  c->cur_id = 0; /* the model's fields are overwritten below */
  PetscCall(PetscMalloc1(7 * nrow, &cut));
  PetscCall(SnapDAEGetU(c->dae, Y, &v));
  PetscCall(VecCopy(v, c->u));
  PetscCall(SnapDAERestoreU(c->dae, Y, &v));
  PetscCall(SnapModelInterface(m, SnapDAEHeight(c->dae, t), c->u));
  PetscCall(VecSum(m->s, &s));
  smean = PetscRealPart(s) / (PetscReal)N;
  PetscCall(SnapSpectralGatherRow(m->sp, m->x, iy, cut));
  PetscCall(SnapSpectralGatherRow(m->sp, c->u, iy, cut + nrow));
  PetscCall(SnapSpectralGatherRow(m->sp, m->g, iy, cut + 2 * nrow));
  PetscCall(SnapSpectralGatherRow(m->sp, m->s, iy, cut + 3 * nrow));
  PetscCall(SnapModelElasticStress(m, m->rheo->E_relaxed, c->u, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGatherRow(m->sp, c->V, iy, cut + 4 * nrow));
  PetscCall(SnapModelElasticStress(m, m->rheo->E_instant, c->u, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGatherRow(m->sp, c->V, iy, cut + 5 * nrow));
  PetscCall(SnapDAEStress(c->dae, Y, c->V));
  PetscCall(VecShift(c->V, smean));
  PetscCall(SnapSpectralGatherRow(m->sp, c->V, iy, cut + 6 * nrow));
  PetscCall(SnapCSVOpenOption(PETSC_COMM_WORLD, "-pull_snapshots", path, cols, 7, &csv));
  for (PetscInt i = 0; i < nrow; i++) {
    for (PetscInt k = 0; k < 7; k++) row[k] = cut[k * nrow + i];
    if (m->dim > 1) row[0] = -0.5 * m->L + (PetscReal)i * m->dx;
    PetscCall(SnapCSVRow(csv, row));
  }
  PetscCall(SnapCSVClose(&csv));
  PetscCall(PetscFree(cut));
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Snapshots(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  const char *prefix = ctx->pp->snapshots;

  PetscFunctionBegin;
  (void)o;
  (void)s;
  if (ctx->interrupted) PetscFunctionReturn(0); /* an interrupted run leaves the snapshots of an earlier one */
  PetscCall(WriteSnapshot(ctx, prefix, "_t0.csv", ctx->Y0, 0.0));
  PetscCall(WriteSnapshot(ctx, prefix, "_tmax.csv", ctx->Ymax, ctx->t_Ymax));
  PetscCall(WriteSnapshot(ctx, prefix, "_rup.csv", ctx->Yrup, ctx->t_Yrup));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Snapshots(SnapObserver o)
{
  PetscFunctionBegin;
  o->ops.setup  = SetUp_Snapshots;
  o->ops.finish = Finish_Snapshots;
  PetscFunctionReturn(0);
}
