/* Model: discrete equations of one scene (see include/snapoff/model.h). */
#include <snapoff/model.h>

PetscErrorCode SnapModelCreate(const SnapScene *scene, SnapModel *out)
{
  SnapModel          m;
  PetscScalar       *xa;
  SnapRheologyParams rp;

  PetscFunctionBegin;
  PetscCall(PetscNew(&m));
  m->scene = *scene;
  m->Nside = scene->N;
  m->dx    = scene->dx;
  m->L     = scene->L;
  PetscCall(SnapGeometryCreate(scene->geometry, scene->R0, &m->geo));
  PetscCall(SnapGeometrySetCell(m->geo, scene->L)); /* the theory values refer to this periodic cell */
  m->dim = m->geo->dim;
  PetscCall(SnapSpectralCreateDim(PETSC_COMM_WORLD, m->dim, m->Nside, m->L, &m->sp));
  m->N  = SnapSpectralN(m->sp);
  m->dA = m->dim == 1 ? m->dx : m->dx * m->dx; /* = SnapSpectralCellMeasure(m->sp) */
  PetscCall(SnapCZMCreate(scene->czm, scene->dgamma, scene->gc, &m->czm));
  rp.E0  = scene->E0;
  rp.E1  = scene->E1;
  rp.tau = scene->tau;
  PetscCall(SnapRheologyCreate(scene->rheology, &rp, &m->rheo));
  m->k0 = 0.5 * scene->E0 * SnapSpectralQ1(m->sp);

  PetscCall(SnapSpectralCreateVec(m->sp, &m->x));
  PetscCall(VecGetLocalSize(m->x, &m->nlocal));
  PetscCall(VecGetOwnershipRange(m->x, &m->rstart, NULL));
  /* Grid x_i = -L/2 + i dx: the tip's lowest point x = 0 sits on grid point N/2.
   * 2-D: r = |(x, y)| with x, y on that grid, the axis on point (N/2, N/2). */
  PetscCall(VecGetArray(m->x, &xa));
  if (m->dim == 1) {
    for (PetscInt i = 0; i < m->nlocal; i++) xa[i] = -0.5 * m->L + (PetscReal)(m->rstart + i) * m->dx;
  } else {
    for (PetscInt i = 0; i < m->nlocal; i++) {
      const PetscInt  k = m->rstart + i, ix = k % m->Nside, iy = k / m->Nside;
      const PetscReal x = -0.5 * m->L + (PetscReal)ix * m->dx, y = -0.5 * m->L + (PetscReal)iy * m->dx;
      xa[i] = PetscSqrtReal(x * x + y * y);
    }
  }
  PetscCall(VecDuplicate(m->x, &m->h));
  {
    PetscScalar *ha;
    PetscCall(VecGetArray(m->h, &ha));
    PetscCall(m->geo->ops.height(m->geo, m->nlocal, xa, ha));
    PetscCall(VecRestoreArray(m->h, &ha));
  }
  PetscCall(VecRestoreArray(m->x, &xa));
  PetscCall(VecDuplicate(m->x, &m->g));
  PetscCall(VecDuplicate(m->x, &m->s));
  PetscCall(VecDuplicate(m->x, &m->c));
  PetscCall(VecDuplicate(m->x, &m->w));
  PetscCall(PetscMalloc1(SnapSpectralNumModes(m->sp), &m->mult));
  PetscCall(PetscMalloc1(m->Nside, &m->full)); /* one row: the cut of the crack tips */
  *out = m;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelDestroy(SnapModel *model)
{
  SnapModel m = *model;

  PetscFunctionBegin;
  if (!m) PetscFunctionReturn(0);
  PetscCall(VecDestroy(&m->x));
  PetscCall(VecDestroy(&m->h));
  PetscCall(VecDestroy(&m->g));
  PetscCall(VecDestroy(&m->s));
  PetscCall(VecDestroy(&m->c));
  PetscCall(VecDestroy(&m->w));
  PetscCall(PetscFree(m->mult));
  PetscCall(PetscFree(m->full));
  PetscCall(SnapSpectralDestroy(&m->sp));
  PetscCall(SnapGeometryDestroy(&m->geo));
  PetscCall(SnapCZMDestroy(&m->czm));
  PetscCall(SnapRheologyDestroy(&m->rheo));
  PetscCall(PetscFree(*model));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelCreateVec(SnapModel model, Vec *v)
{
  PetscFunctionBegin;
  PetscCall(VecDuplicate(model->x, v));
  PetscCall(VecSet(*v, 0.0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelStiffnessMultiplier(SnapModel m, PetscReal E, PetscReal shift, PetscReal *mult)
{
  const PetscReal *q    = SnapSpectralAbsQ(m->sp);
  const PetscInt   n    = SnapSpectralNumModes(m->sp);
  const PetscInt   mean = SnapSpectralMeanMode(m->sp);

  PetscFunctionBegin;
  for (PetscInt k = 0; k < n; k++) mult[k] = 0.5 * E * q[k] + shift;
  if (mean >= 0) mult[mean] = m->k0 + shift;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelElasticStress(SnapModel m, PetscReal E, Vec u, Vec sigma)
{
  PetscFunctionBegin;
  PetscCall(SnapModelStiffnessMultiplier(m, E, 0.0, m->mult));
  PetscCall(SnapSpectralApply(m->sp, m->mult, u, sigma));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelGap(SnapModel m, PetscReal z, Vec u, Vec g)
{
  PetscFunctionBegin;
  PetscCall(VecWAXPY(g, -1.0, u, m->h));
  PetscCall(VecShift(g, z));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelInterface(SnapModel m, PetscReal z, Vec u)
{
  const PetscScalar *ga;
  PetscScalar       *sa, *ca;

  PetscFunctionBegin;
  PetscCall(SnapModelGap(m, z, u, m->g));
  PetscCall(VecGetArrayRead(m->g, &ga));
  PetscCall(VecGetArray(m->s, &sa));
  PetscCall(VecGetArray(m->c, &ca));
  SnapCZMEval(m->czm, m->nlocal, ga, NULL, sa, ca);
  PetscCall(VecRestoreArray(m->c, &ca));
  PetscCall(VecRestoreArray(m->s, &sa));
  PetscCall(VecRestoreArrayRead(m->g, &ga));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelForce(SnapModel m, PetscReal z, Vec u, PetscReal *F)
{
  PetscScalar sum;

  PetscFunctionBegin;
  PetscCall(SnapModelInterface(m, z, u));
  PetscCall(VecSum(m->s, &sum));
  *F = m->dA * PetscRealPart(sum);
  PetscFunctionReturn(0);
}

/* Crack tips: outermost crossings of g = gp (the tensile-stress peak), by
 * linear interpolation between grid points, scanning the gathered gap from
 * both ends of the cell. The tip sits at the cell centre, so the contact never
 * wraps around the periodic boundary. With gdot, also the tips' speeds: the
 * exact time derivative of the interpolation formula, the crossing cell held
 * fixed. */
void SnapCrackTips(const PetscReal *g, const PetscReal *gdot, PetscInt N, PetscReal dx, PetscReal L, PetscReal gp, SnapCrackTipInfo *t)
{
  PetscInt il = -1, ir = -1;

  t->xl = t->xr = t->vl = t->vr = 0;
  for (PetscInt i = 0; i < N; i++)
    if (g[i] < gp) {
      il = i;
      break;
    }
  for (PetscInt i = N - 1; i >= 0; i--)
    if (g[i] < gp) {
      ir = i;
      break;
    }
  t->contact = il < 0 ? PETSC_FALSE : PETSC_TRUE;
  if (!t->contact) return;
  if (il > 0) { /* g[il-1] >= gp > g[il] */
    const PetscReal a = g[il - 1] - gp, b = g[il - 1] - g[il];
    t->xl = -0.5 * L + ((PetscReal)(il - 1) + a / b) * dx;
    if (gdot) t->vl = dx * (gdot[il - 1] * b - a * (gdot[il - 1] - gdot[il])) / (b * b);
  } else t->xl = -0.5 * L;
  if (ir < N - 1) { /* g[ir] < gp <= g[ir+1] */
    const PetscReal a = gp - g[ir], b = g[ir + 1] - g[ir];
    t->xr = -0.5 * L + ((PetscReal)ir + a / b) * dx;
    if (gdot) t->vr = dx * (-gdot[ir] * b - a * (gdot[ir + 1] - gdot[ir])) / (b * b);
  } else t->xr = 0.5 * L - dx;
}

PetscInt SnapModelCutOffset(SnapModel m) { return m->dim == 1 ? 0 : (m->Nside / 2) * m->Nside; }

PetscInt SnapModelCutRow(SnapModel m) { return m->dim == 1 ? 0 : m->Nside / 2; }

PetscErrorCode SnapModelContactArea(SnapModel m, Vec g, PetscReal gp, PetscReal *area)
{
  const PetscScalar *ga;
  PetscInt           n = 0;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(g, &ga));
  for (PetscInt i = 0; i < m->nlocal; i++)
    if (PetscRealPart(ga[i]) < gp) n++;
  PetscCall(VecRestoreArrayRead(g, &ga));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &n, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)g))); /* integers: exact in any order */
  *area = m->dA * (PetscReal)n;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModelObserve(SnapModel m, PetscReal z, Vec u, SnapObservables *obs)
{
  const PetscScalar *ga;
  PetscScalar       *va;
  PetscScalar        sum, uKu;
  PetscReal          gmin;

  PetscFunctionBegin;
  PetscCall(SnapModelForce(m, z, u, &obs->F));
  /* interfacial energy: V(g) into the scratch vector */
  PetscCall(VecGetArrayRead(m->g, &ga));
  PetscCall(VecGetArray(m->w, &va));
  SnapCZMEval(m->czm, m->nlocal, ga, va, NULL, NULL);
  PetscCall(VecRestoreArray(m->w, &va));
  PetscCall(VecRestoreArrayRead(m->g, &ga));
  PetscCall(VecSum(m->w, &sum));
  obs->E_int = m->dA * PetscRealPart(sum);
  PetscCall(VecMin(m->g, NULL, &gmin));
  obs->gmin      = gmin;
  obs->separated = (gmin >= m->czm->gc) ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(SnapSpectralGatherRow(m->sp, m->g, SnapModelCutRow(m), m->full));
  {
    SnapCrackTipInfo tips;
    SnapCrackTips(m->full, NULL, m->Nside, m->dx, m->L, m->czm->g_peak, &tips);
    obs->x_lc    = tips.xl;
    obs->x_rc    = tips.xr;
    obs->contact = tips.contact;
  }
  obs->w = obs->contact ? obs->x_rc - obs->x_lc : 0.0;
  PetscCall(SnapModelContactArea(m, m->g, m->czm->g_peak, &obs->area));
  PetscCall(SnapModelElasticStress(m, m->scene.E0, u, m->w));
  PetscCall(VecDot(m->w, u, &uKu));
  obs->E_el = 0.5 * m->dA * PetscRealPart(uKu);
  PetscFunctionReturn(0);
}
