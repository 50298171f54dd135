/* The geometry's theory values in a summary (include/snapoff/geometry_report.h). */
#include <snapoff/geometry_report.h>

PetscErrorCode SnapGeometryReportFace(SnapModel m, SnapSummary s)
{
  const PetscScalar *ha;
  PetscReal          n = 0, nall = 0;
  const PetscReal    rho0 = SnapGeometryPunchSize(m->geo);

  PetscFunctionBegin;
  if (!m->geo->flat_face) PetscFunctionReturn(0);
  PetscCall(VecGetArrayRead(m->h, &ha));
  for (PetscInt i = 0; i < m->nlocal; i++)
    if (PetscRealPart(ha[i]) == 0.0) n += 1.0;
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(MPIU_Allreduce(&n, &nall, 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
  PetscCall(SnapSummaryReal(s, "rho0", rho0));
  PetscCall(SnapSummaryReal(s, "face_area", m->dA * nall));
  PetscCall(SnapSummaryReal(s, "face_area_nominal", m->dim == 1 ? 2.0 * rho0 : PETSC_PI * rho0 * rho0));
  PetscCall(SnapSummaryReal(s, "W_2dgamma_area", 2.0 * m->scene.dgamma * m->dA * nall));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryReportTheory(SnapGeometry geo, PetscReal E, PetscReal dg, const char *sfx, SnapSummary s)
{
  const PetscReal L = geo->L;
  PetscReal       Fp, b, d, W;
  char            key[128];

  PetscFunctionBegin;
  if (!geo->ops.dmax_theory || !geo->ops.work_theory) PetscFunctionReturn(0);
  PetscCall(geo->ops.pulloff_theory(geo, E, dg, &Fp, &b));
  PetscCall(geo->ops.dmax_theory(geo, E, dg, &d));
  PetscCall(geo->ops.work_theory(geo, E, dg, &W));
  PetscCall(PetscSNPrintf(key, sizeof(key), "Fp_theory%s", sfx));
  PetscCall(SnapSummaryReal(s, key, Fp));
  PetscCall(PetscSNPrintf(key, sizeof(key), "d_max_theory%s", sfx));
  if (!PetscIsInfOrNanReal(d)) PetscCall(SnapSummaryReal(s, key, d));
  PetscCall(PetscSNPrintf(key, sizeof(key), "W_theory%s", sfx));
  if (!PetscIsInfOrNanReal(W)) PetscCall(SnapSummaryReal(s, key, W));
  /* the isolated punch (no periodic images) */
  PetscCall(SnapGeometrySetCell(geo, 0.0));
  PetscCall(geo->ops.pulloff_theory(geo, E, dg, &Fp, &b));
  PetscCall(geo->ops.dmax_theory(geo, E, dg, &d));
  PetscCall(SnapGeometrySetCell(geo, L));
  PetscCall(PetscSNPrintf(key, sizeof(key), "Fp_isolated%s", sfx));
  PetscCall(SnapSummaryReal(s, key, Fp));
  PetscCall(PetscSNPrintf(key, sizeof(key), "d_max_isolated%s", sfx));
  if (!PetscIsInfOrNanReal(d)) PetscCall(SnapSummaryReal(s, key, d));
  PetscFunctionReturn(0);
}
