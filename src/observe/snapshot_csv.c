/* Snapshot writer "csv" (include/snapoff/snapshot.h; spec section 6, paper
 * Fig. 1): PREFIX_t0.csv, PREFIX_tmax.csv, PREFIX_rup.csv, one file per
 * snapshot, each written atomically when the snapshot is handed over (the
 * observer hands all three over at the end of the run). Columns x, u, g,
 * sigma_int = V'(g), sigma_el = (|q| E0/2) u, sigma_el_inst = (|q| E1/2) u,
 * sigma_ve = K(a u + sum b_i w_i); the three elastic stresses plus the mean
 * interfacial stress <V'(g)> = F/L (the q = 0 reaction that holds <u> = 0),
 * so that each equals sigma_int in its own equilibrium (sigma_el at t = 0;
 * sigma_ve, up to eta du/dt, at every t). 2-D: the row iy = Nside/2 (y = 0)
 * through the tip axis. No series: -pull_snapshot_every needs hdf5. */
#include <snapoff/snapshot.h>
#include <stdio.h>

static PetscErrorCode Path_CSV(const char prefix[], PetscInt k, char path[], size_t len)
{
  static const char *suffix[3] = {"_t0.csv", "_tmax.csv", "_rup.csv"};

  PetscFunctionBegin;
  path[0] = 0;
  if (k < 0 || k >= 3) PetscFunctionReturn(0);
  PetscCheck((size_t)snprintf(path, len, "%s%s", prefix, suffix[k]) < len, PETSC_COMM_SELF, PETSC_ERR_USER,
             "option -pull_snapshots: value '%s' is too long", prefix);
  PetscFunctionReturn(0);
}

/* x recomputed in 2-D (m->x holds r there); only the cut y = 0 of each field
 * is gathered (on every rank), never a whole field */
static PetscErrorCode Write_CSV(SnapSnapshotWriter w, SnapObsCtx c, const SnapSnapshot *snap)
{
  SnapModel      m = c->m;
  SnapCSV        csv;
  PetscScalar    sum;
  PetscReal      F, smean, *cut, row[7];
  char           path[PETSC_MAX_PATH_LEN + 16];
  const char    *cols[7] = {"x", "u", "g", "sigma_int", "sigma_el", "sigma_el_inst", "sigma_ve"};
  const PetscInt N = m->N, iy = SnapModelCutRow(m), nrow = m->Nside;

  PetscFunctionBegin;
  PetscCheck(snprintf(path, sizeof(path), "%s_%s.csv", w->prefix, snap->label) < (int)sizeof(path), PETSC_COMM_SELF, PETSC_ERR_USER,
             "option -pull_snapshots: value '%s' is too long", w->prefix);
  PetscCall(SnapSnapshotFields(c, snap, &F));
  PetscCall(VecSum(m->s, &sum));
  smean = PetscRealPart(sum) / (PetscReal)N;
  PetscCall(PetscMalloc1(7 * nrow, &cut));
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
  PetscCall(SnapDAEStress(c->dae, snap->Y, c->V));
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

PetscErrorCode SnapSnapshotWriterCreate_CSV(SnapSnapshotWriter w)
{
  PetscFunctionBegin;
  w->ops.path  = Path_CSV;
  w->ops.write = Write_CSV;
  w->series    = PETSC_FALSE;
  PetscFunctionReturn(0);
}
