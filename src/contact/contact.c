/* The contact operator: interface residual, Newton-matrix action and the
 * preconditioner registry (equations in include/snapoff/contact.h). */
#include "contact_impl.h"
#include <petsc/private/petscimpl.h> /* PetscObjectStateGet (documented, declared only here in 3.18) */
#include <snapoff/registry.h>
#include <string.h>

static PetscFunctionList SnapContactPCList       = NULL;
static PetscBool         SnapContactPCRegistered = PETSC_FALSE;
static PetscLogEvent     SNAP_ContactPCSetUp = 0, SNAP_ContactPCApply = 0; /* -log_view */

static PetscErrorCode SnapContactPCRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapContactPCRegistered) PetscFunctionReturn(0);
  SnapContactPCRegistered = PETSC_TRUE;
  {
    PetscClassId cid;
    PetscCall(PetscClassIdRegister("SnapContact", &cid));
    PetscCall(PetscLogEventRegister("SnapContactPCSet", cid, &SNAP_ContactPCSetUp));
    PetscCall(PetscLogEventRegister("SnapContactPCApp", cid, &SNAP_ContactPCApply));
  }
  PetscCall(PetscFunctionListAdd(&SnapContactPCList, "woodbury", SnapContactPCCreate_Woodbury));
  PetscCall(PetscFunctionListAdd(&SnapContactPCList, "nystrom", SnapContactPCCreate_Nystrom));
  PetscCall(PetscFunctionListAdd(&SnapContactPCList, "fourier", SnapContactPCCreate_Fourier));
  PetscCall(PetscFunctionListAdd(&SnapContactPCList, "deflation", SnapContactPCCreate_Deflation));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapContactPCRegisterAll());
  PetscCall(SnapRegistryNames(SnapContactPCList, buf, len));
  PetscFunctionReturn(0);
}

/* Makes pc[k] the current preconditioner (ops, data) of ct. */
static void Select(SnapContact ct, PetscInt k)
{
  ct->ops  = ct->pc[k].ops;
  ct->data = ct->pc[k].data;
}

static PetscErrorCode SetType(SnapContact ct, PetscInt k, const char option[], const char type[])
{
  PetscErrorCode (*create)(SnapContact) = NULL;

  PetscFunctionBegin;
  PetscCall(SnapContactPCRegisterAll());
  PetscCall(SnapRegistryFind(SnapContactPCList, option, type, &create));
  Select(ct, k);
  if (ct->ops.destroy) PetscCall((*ct->ops.destroy)(ct));
  PetscCall(PetscMemzero(&ct->ops, sizeof(ct->ops)));
  ct->data = NULL;
  PetscCall((*create)(ct));
  PetscCall(PetscStrncpy(ct->pc[k].type, type, sizeof(ct->pc[k].type)));
  ct->pc[k].ops  = ct->ops;
  ct->pc[k].data = ct->data;
  Select(ct, 0);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactSetPCType(SnapContact ct, const char type[])
{
  PetscFunctionBegin;
  PetscCall(SetType(ct, 0, "-contact_pc_type", type));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactSetSPDPCType(SnapContact ct, const char type[])
{
  PetscFunctionBegin;
  PetscCall(SetType(ct, 1, "-contact_spd_pc_type", type));
  PetscFunctionReturn(0);
}

const char *SnapContactPCType(SnapContact ct) { return ct->pc[0].type; }
const char *SnapContactSPDPCType(SnapContact ct) { return ct->pc[1].type; }

PetscBool SnapContactSPDAuto(SnapContact ct) { return strcmp(ct->par.spdtype, "auto") ? PETSC_FALSE : PETSC_TRUE; }

PetscErrorCode SnapContactParamsFromOptions(MPI_Comm comm, const char deftype[], SnapContactParams *p)
{
  char      types[128];
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(PetscStrncpy(p->type, deftype ? deftype : "nystrom", sizeof(p->type)));
  PetscCall(PetscStrncpy(p->spdtype, "auto", sizeof(p->spdtype)));
  p->coarse_p     = 8;
  p->wb_max       = 4000;
  p->wb_refactor  = 3;
  p->spd_refactor = 15;
  p->wb_aratio    = 2.0;
  p->ny_eps       = 0.3;
  p->ny_rmax      = 200;
  p->ny_maxfrac   = 0.2;
  p->ny_single    = PETSC_TRUE;
  p->ny_trim      = PETSC_TRUE;
  set             = PETSC_FALSE;
  PetscCall(SnapContactPCTypes(types, sizeof(types)));
  PetscOptionsBegin(comm, NULL, "Contact operator: preconditioner of the elastic + cohesive Newton matrix (static solver and DAE)", NULL);
  PetscCall(PetscOptionsString("-contact_pc_type",
                               "Preconditioner of the contact problem: nystrom (Woodbury inverse on the interacting zone g < gc with a low-rank "
                               "zone Green's matrix: scales to large zones), woodbury (the exact zone inverse, dense LAPACK), fourier "
                               "(Fourier-diagonal, cohesive curvature replaced by its grid mean), deflation (coarse hats on the zone, then "
                               "fourier; 1-D only). Default nystrom for the pull-off DAE; the static solver (force-free state, -mode static) "
                               "uses fourier unless this option is given (measured faster there, same answers: docs/numerics.md)",
                               types, p->type, p->type, sizeof(p->type), NULL));
  PetscCall(PetscOptionsString("-contact_spd_pc_type",
                               "Preconditioner of the symmetric surrogate K + P max(V'', 0) P that the static solver's trust-region steps use "
                               "(snaps across folds), or auto (default): fourier for the force-free state, which keeps the branch of "
                               "lattice-trapped minima of the Fourier-diagonal era (at R0 = 64 nystrom lands on a neighbouring minimum, z0 "
                               "0.2 % apart; woodbury moves static F_p(0) by 1.2e-4 at R0 = 1), and nystrom for the -mode static continuation "
                               "(R0 = 8: 4.8x fewer CG iterations, 2.1x fewer FFT pairs, F_p(0) on a neighbouring tooth 6e-6 higher; at R0 = 1 "
                               "the zone is too wide and nystrom is fourier)",
                               types, p->spdtype, p->spdtype, sizeof(p->spdtype), NULL));
  PetscCall(PetscOptionsInt("-contact_coarse_p", "deflation: half-width of the coarse hat functions [grid spacings]", NULL, p->coarse_p, &p->coarse_p,
                            NULL));
  PetscCall(PetscOptionsInt("-contact_woodbury_max",
                            "woodbury: largest interacting zone factorised densely [grid points]; a larger zone is preconditioned by fourier "
                            "(memory 8 n^2 bytes, time ~ n^3)",
                            NULL, p->wb_max, &p->wb_max, NULL));
  PetscCall(PetscOptionsReal("-contact_woodbury_refactor",
                             "woodbury, nystrom: keep the zone factorisation across set-ups (Newton iterations, time steps) while the linear "
                             "solves since the last set-up needed at most this many Krylov iterations each on average; 0: refactorise at every "
                             "set-up [count]",
                             NULL, p->wb_refactor, &p->wb_refactor, NULL));
  PetscCall(PetscOptionsReal("-contact_spd_refactor",
                             "woodbury, nystrom as the SPD surrogate (the static solver's trust-region CG): the same rule with this many "
                             "Krylov iterations; its solves take ~9 CG iterations with a fresh factorisation, so the exact operator's 3 "
                             "would refactorise at every set-up (R0 = 8 -mode static: 2786 factorisations, 98 s, against 189 and 32 s at 15) "
                             "[count]",
                             NULL, p->spd_refactor, &p->spd_refactor, NULL));
  PetscCall(PetscOptionsReal("-contact_woodbury_aratio",
                             "woodbury, nystrom: rebuild when the multiplier a(q) of the Newton matrix (the DAE's alpha) moved by more than this "
                             "factor since the factorisation [dimensionless, > 1]",
                             NULL, p->wb_aratio, &p->wb_aratio, NULL));
  PetscCall(PetscOptionsReal("-contact_nystrom_eps",
                             "nystrom: eigenvalues of C G (cohesive curvature times zone Green's matrix) below this are left to the Krylov "
                             "solver; the rank follows from it [dimensionless]",
                             NULL, p->ny_eps, &p->ny_eps, NULL));
  PetscCall(PetscOptionsInt("-contact_nystrom_rmax", "nystrom: largest rank of the zone basis (eps is raised until it fits) [count]", NULL,
                            p->ny_rmax, &p->ny_rmax, NULL));
  PetscCall(PetscOptionsBool("-contact_nystrom_single",
                             "nystrom: keep the zone basis in single precision (rounded when it is built; the reduced matrix, the SPD bound and "
                             "the apply all use the rounded basis, so the preconditioner stays the exact Woodbury inverse of its Nystrom "
                             "approximation, which differs from the double one by ~1e-7 relative): the apply reads half the bytes (R0 = 64: "
                             "15 % less time per step); false: double, exact at full rank",
                             NULL, p->ny_single, &p->ny_single, NULL));
  PetscCall(PetscOptionsBool("-contact_nystrom_trim",
                             "nystrom, line contacts, exact operator (the pull's DAE): factorise and apply only the leading basis functions "
                             "the current a(q) asks for (the basis keeps the largest rank any earlier a(q) asked for; R0 = 8, v_p = 0.01: "
                             "~28 of ~80); false: every function of the basis",
                             NULL, p->ny_trim, &p->ny_trim, NULL));
  PetscCall(PetscOptionsReal("-contact_nystrom_max_fraction",
                             "nystrom: if the interacting zone at the first set-up (the widest contact of the run) is larger than this "
                             "fraction of the cell, the run is preconditioned by fourier (the grid mean of V'' is then a good stand-in: R0 = 1). "
                             "By default the rule applies to the static solver's SPD surrogate only; the pull's DAE, whose preconditioner "
                             "is refreshed at Newton iterates (-ida_pc_refresh_krylov), keeps nystrom at any zone size (R0 = 1: 10.7 "
                             "instead of 12.7 FFT pairs per step at v_p = 0.01); given, it applies to both [dimensionless]",
                             NULL, p->ny_maxfrac, &p->ny_maxfrac, &set));
  p->ny_maxfrac_exact = set ? p->ny_maxfrac : 1.0;
  PetscOptionsEnd();
  PetscCheck(p->ny_maxfrac > 0 && p->ny_maxfrac <= 1, comm, PETSC_ERR_USER,
             "option -contact_nystrom_max_fraction: value %g is not allowed; must be in (0, 1]", (double)p->ny_maxfrac);
  PetscCheck(p->ny_eps > 0 && PetscIsNormalReal(p->ny_eps), comm, PETSC_ERR_USER, "option -contact_nystrom_eps: value %g is not allowed; must be > 0",
             (double)p->ny_eps);
  PetscCheck(p->ny_rmax >= 1, comm, PETSC_ERR_USER, "option -contact_nystrom_rmax: value %" PetscInt_FMT " is not allowed; must be >= 1", p->ny_rmax);
  PetscCheck(p->wb_aratio > 1 && PetscIsNormalReal(p->wb_aratio), comm, PETSC_ERR_USER,
             "option -contact_woodbury_aratio: value %g is not allowed; must be > 1", (double)p->wb_aratio);
  PetscCheck(p->coarse_p >= 1, comm, PETSC_ERR_USER, "option -contact_coarse_p: value %" PetscInt_FMT " is not allowed; must be >= 1", p->coarse_p);
  PetscCheck(p->wb_max >= 0, comm, PETSC_ERR_USER, "option -contact_woodbury_max: value %" PetscInt_FMT " is not allowed; must be >= 0", p->wb_max);
  PetscCheck(p->wb_refactor >= 0 && p->wb_refactor < 1e300, comm, PETSC_ERR_USER,
             "option -contact_woodbury_refactor: value %g is not allowed; must be >= 0", (double)p->wb_refactor);
  PetscCheck(p->spd_refactor >= 0 && p->spd_refactor < 1e300, comm, PETSC_ERR_USER,
             "option -contact_spd_refactor: value %g is not allowed; must be >= 0", (double)p->spd_refactor);
  {
    void (*f)(void) = NULL;
    PetscCall(SnapContactPCRegisterAll());
    PetscCall(SnapRegistryFind(SnapContactPCList, "-contact_pc_type", p->type, &f));
    if (strcmp(p->spdtype, "auto")) PetscCall(SnapRegistryFind(SnapContactPCList, "-contact_spd_pc_type", p->spdtype, &f));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactCreate(SnapModel m, const char deftype[], SnapContact *out)
{
  SnapContact       ct;
  SnapContactParams p;

  PetscFunctionBegin;
  PetscCall(SnapContactParamsFromOptions(PETSC_COMM_WORLD, deftype, &p));
  PetscCall(PetscNew(&ct));
  ct->m       = m;
  ct->nm      = SnapSpectralNumModes(m->sp);
  ct->par     = p;
  ct->quality = -1;
  PetscCall(SnapModelCreateVec(m, &ct->c));
  PetscCall(SnapModelCreateVec(m, &ct->cpc));
  PetscCall(SnapModelCreateVec(m, &ct->tmp));
  PetscCall(SnapModelCreateVec(m, &ct->rhs));
  PetscCall(PetscMalloc5(ct->nm, &ct->a, ct->nm, &ct->ainv, ct->nm, &ct->finv, ct->nm, &ct->kinv, ct->nm, &ct->mbuf));
  for (PetscInt k = 0; k < ct->nm; k++) ct->a[k] = ct->ainv[k] = ct->finv[k] = ct->kinv[k] = ct->mbuf[k] = 0;
  PetscCall(SnapContactSetPCType(ct, p.type));
  PetscCall(SnapContactSetSPDPCType(ct, strcmp(p.spdtype, "auto") ? p.spdtype : "fourier")); /* auto: see SnapContactSPDAuto */
  *out = ct;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactDestroy(SnapContact *ct)
{
  PetscFunctionBegin;
  if (!*ct) PetscFunctionReturn(0);
  for (PetscInt k = 0; k < 2; k++) {
    Select(*ct, k);
    if ((*ct)->ops.destroy) PetscCall((*(*ct)->ops.destroy)(*ct));
  }
  PetscCall(VecDestroy(&(*ct)->c));
  PetscCall(VecDestroy(&(*ct)->cpc));
  PetscCall(VecDestroy(&(*ct)->tmp));
  PetscCall(VecDestroy(&(*ct)->rhs));
  PetscCall(VecDestroy(&(*ct)->mh));
  PetscCall(PetscFree((*ct)->zs_idx));
  PetscCall(PetscFree5((*ct)->a, (*ct)->ainv, (*ct)->finv, (*ct)->kinv, (*ct)->mbuf));
  PetscCall(PetscFree(*ct));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCSetQuality(SnapContact ct, PetscReal krylov_per_solve)
{
  PetscFunctionBegin;
  ct->quality = krylov_per_solve;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactGetStats(SnapContact ct, SnapContactStats *s)
{
  PetscFunctionBegin;
  *s = ct->st;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactInterfaceResidual(SnapContact ct, PetscReal z, Vec u, PetscBool add, Vec f)
{
  SnapModel   m = ct->m;
  PetscScalar sum;

  PetscFunctionBegin;
  PetscCall(SnapModelInterface(m, z, u));
  PetscCall(VecSum(m->s, &sum));
  if (add) PetscCall(VecAXPY(f, -1.0, m->s));
  else PetscCall(VecAXPBY(f, -1.0, 0.0, m->s));
  PetscCall(VecShift(f, PetscRealPart(sum) / (PetscReal)m->N));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactLinearise(SnapContact ct, PetscReal z, Vec u)
{
  PetscFunctionBegin;
  PetscCall(SnapModelInterface(ct->m, z, u));
  PetscCall(VecCopy(ct->m->c, ct->c));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactCurvatureAdd(SnapContact ct, Vec v, Vec y)
{
  PetscScalar sum;

  PetscFunctionBegin;
  PetscCall(VecPointwiseMult(ct->tmp, ct->c, v));
  PetscCall(VecSum(ct->tmp, &sum));
  PetscCall(VecAXPY(y, 1.0, ct->tmp));
  PetscCall(VecShift(y, -PetscRealPart(sum) / (PetscReal)ct->m->N));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactCurvatureMeanAdd(SnapContact ct, Vec v, Vec y)
{
  PetscScalar dot;

  PetscFunctionBegin;
  PetscCall(VecDot(ct->c, v, &dot));
  PetscCall(VecShift(y, PetscRealPart(dot) / (PetscReal)ct->m->N));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactApply(SnapContact ct, const PetscReal *a, Vec v, Vec y)
{
  PetscFunctionBegin;
  PetscCall(SnapSpectralApply(ct->m->sp, a, v, y));
  PetscCall(SnapContactCurvatureAdd(ct, v, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode SetMultiplier(SnapContact ct, const PetscReal *a)
{
  PetscFunctionBegin;
  for (PetscInt k = 0; k < ct->nm; k++) {
    PetscCheck(a[k] > 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact preconditioner: multiplier a(q_%" PetscInt_FMT ") = %g must be > 0", k,
               (double)a[k]);
    ct->a[k]    = a[k];
    ct->ainv[k] = 1.0 / a[k];
    ct->kinv[k] = (k != SnapSpectralMeanMode(ct->m->sp) || ct->unprojected) ? 1.0 / a[k] : 0.0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCSetMultiplier(SnapContact ct, const PetscReal *a)
{
  PetscFunctionBegin;
  PetscCall(SetMultiplier(ct, a));
  ct->quality = 0; /* only the multiplier moved: no verdict on the factors */
  PetscCall(PetscLogEventBegin(SNAP_ContactPCSetUp, 0, 0, 0, 0));
  ct->rebuild = ct->pc[ct->spd ? 1 : 0].unproj != ct->unprojected ? PETSC_TRUE : PETSC_FALSE;
  PetscCall((*ct->ops.setup)(ct));
  ct->pc[ct->spd ? 1 : 0].unproj = ct->unprojected;
  ct->rebuild                    = PETSC_FALSE;
  PetscCall(PetscLogEventEnd(SNAP_ContactPCSetUp, 0, 0, 0, 0));
  ct->st.pc_setups++;
  ct->quality = -1;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp(SnapContact ct, const PetscReal *a, PetscBool spd)
{
  PetscFunctionBegin;
  PetscCall(SetMultiplier(ct, a));
  ct->spd = spd;
  Select(ct, spd ? 1 : 0);
  {
    PetscScalar sum;
    PetscCall(VecSum(ct->c, &sum));
    ct->cbar = PetscMax(PetscRealPart(sum) / (PetscReal)ct->m->N, 0.0);
  }
  PetscCall(PetscLogEventBegin(SNAP_ContactPCSetUp, 0, 0, 0, 0));
  PetscCall(VecCopy(ct->c, ct->cpc));
  if (spd) {
    PetscScalar *ca;
    PetscInt     n;
    PetscCall(VecGetLocalSize(ct->cpc, &n));
    PetscCall(VecGetArray(ct->cpc, &ca));
    for (PetscInt i = 0; i < n; i++) ca[i] = PetscMax(PetscRealPart(ca[i]), 0.0);
    PetscCall(VecRestoreArray(ct->cpc, &ca));
  }
  ct->rebuild = ct->pc[spd ? 1 : 0].unproj != ct->unprojected ? PETSC_TRUE : PETSC_FALSE;
  PetscCall((*ct->ops.setup)(ct));
  ct->pc[spd ? 1 : 0].unproj = ct->unprojected;
  ct->rebuild                = PETSC_FALSE;
  PetscCall(PetscLogEventEnd(SNAP_ContactPCSetUp, 0, 0, 0, 0));
  ct->st.pc_setups++;
  ct->quality = -1;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCRefresh(SnapContact ct, const PetscReal *a)
{
  PetscFunctionBegin;
  PetscCheck(!ct->spd, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE, "SnapContactPCRefresh: the last set-up was the SPD surrogate");
  ct->quality    = PETSC_MAX_REAL; /* the factors are stale by definition: the linearisation moved */
  ct->refreshing = PETSC_TRUE;
  PetscCall(SetUp(ct, a, PETSC_FALSE));
  ct->refreshing = PETSC_FALSE;
  ct->st.refreshes++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCRefreshCost(SnapContact ct, PetscReal *cost)
{
  PetscFunctionBegin;
  *cost = PETSC_MAX_REAL;
  if (ct->ops.refresh_cost) PetscCall((*ct->ops.refresh_cost)(ct, cost));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactSetUnprojected(SnapContact ct, PetscBool unprojected)
{
  PetscFunctionBegin;
  ct->unprojected = unprojected;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCSetUp(SnapContact ct, const PetscReal *a)
{
  PetscFunctionBegin;
  PetscCall(SetUp(ct, a, PETSC_FALSE));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCSetUpSPD(SnapContact ct, const PetscReal *a)
{
  PetscFunctionBegin;
  PetscCall(SetUp(ct, a, PETSC_TRUE));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCApply(SnapContact ct, Vec r, Vec y)
{
  PetscFunctionBegin;
  PetscCheck(r != y, PETSC_COMM_SELF, PETSC_ERR_ARG_IDN, "SnapContactPCApply: r and y must differ");
  PetscCall(PetscLogEventBegin(SNAP_ContactPCApply, 0, 0, 0, 0));
  PetscCall((*ct->ops.apply)(ct, r, y));
  PetscCall(PetscLogEventEnd(SNAP_ContactPCApply, 0, 0, 0, 0));
  ct->st.pc_applies++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCApplyModes(SnapContact ct, Vec rh, Vec yh)
{
  PetscFunctionBegin;
  PetscCheck(rh != yh, PETSC_COMM_SELF, PETSC_ERR_ARG_IDN, "SnapContactPCApplyModes: r and y must differ");
  PetscCall(PetscLogEventBegin(SNAP_ContactPCApply, 0, 0, 0, 0));
  if (ct->ops.apply_modes) PetscCall((*ct->ops.apply_modes)(ct, rh, yh));
  else {
    PetscCall(SnapSpectralFromModes(ct->m->sp, rh, ct->rhs));
    PetscCall((*ct->ops.apply)(ct, ct->rhs, ct->tmp));
    PetscCall(SnapSpectralToModes(ct->m->sp, ct->tmp, yh));
  }
  PetscCall(PetscLogEventEnd(SNAP_ContactPCApply, 0, 0, 0, 0));
  ct->st.pc_applies++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactCurvatureMult(SnapContact ct, Vec v, Vec y)
{
  PetscFunctionBegin;
  PetscCall(VecPointwiseMult(y, ct->c, v));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCApply2(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y)
{
  PetscFunctionBegin;
  PetscCheck(r != y && x2 != y, PETSC_COMM_SELF, PETSC_ERR_ARG_IDN, "SnapContactPCApply2: y must differ from r and x2");
  PetscCall(PetscLogEventBegin(SNAP_ContactPCApply, 0, 0, 0, 0));
  if (ct->ops.apply2) PetscCall((*ct->ops.apply2)(ct, r, m2, x2, y));
  else {
    PetscCall(SnapSpectralApply(ct->m->sp, m2, x2, ct->rhs));
    PetscCall(VecAYPX(ct->rhs, -1.0, r));
    PetscCall((*ct->ops.apply)(ct, ct->rhs, y));
  }
  PetscCall(PetscLogEventEnd(SNAP_ContactPCApply, 0, 0, 0, 0));
  ct->st.pc_applies++;
  PetscFunctionReturn(0);
}

/* e = E_Z (sign w): the zone values scattered into a field that is zero
 * elsewhere. The field was cleared whole (VecSet: at R0 = 64 a 2 MB write
 * per preconditioner apply for a zone of 6 % of the cell); now, when e is
 * the field this function wrote last and nothing has written it since (its
 * object state is the one recorded then), only the points set then are
 * cleared. The same field either way. */
static PetscErrorCode ZoneScatter(SnapContact ct, Vec e, PetscInt nz, const PetscInt *idx, const PetscReal *w, PetscReal sign)
{
  SnapModel        m = ct->m;
  PetscScalar     *ea;
  PetscObjectState st;
  PetscInt         n = 0;

  PetscFunctionBegin;
  PetscCall(PetscObjectStateGet((PetscObject)e, &st));
  if (ct->zs_vec == e && st == ct->zs_state) {
    PetscCall(VecGetArray(e, &ea));
    for (PetscInt j = 0; j < ct->zs_n; j++) ea[ct->zs_idx[j]] = 0.0;
  } else {
    PetscCall(VecSet(e, 0.0));
    PetscCall(VecGetArray(e, &ea));
  }
  if (nz > ct->zs_cap) {
    PetscCall(PetscFree(ct->zs_idx));
    ct->zs_cap = PetscMax(nz, 2 * ct->zs_cap);
    PetscCall(PetscMalloc1(ct->zs_cap, &ct->zs_idx));
  }
  for (PetscInt j = 0; j < nz; j++) {
    const PetscInt i = idx[j] - m->rstart;
    if (i >= 0 && i < m->nlocal) {
      ea[i]           = sign * w[j];
      ct->zs_idx[n++] = i;
    }
  }
  PetscCall(VecRestoreArray(e, &ea));
  ct->zs_n   = n;
  ct->zs_vec = e;
  PetscCall(PetscObjectStateGet((PetscObject)e, &ct->zs_state));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactZoneCorrect(SnapContact ct, PetscInt nz, const PetscInt *idx, const PetscReal *w, const PetscReal *kinv, Vec e, Vec work,
                                      Vec y)
{
  SnapModel m = ct->m;

  PetscFunctionBegin;
  PetscCall(ZoneScatter(ct, e, nz, idx, w, 1.0));
  PetscCall(SnapSpectralApply(m->sp, kinv, e, work));
  PetscCall(VecAXPY(y, -1.0, work));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactZoneApplyModes(SnapContact ct, Vec rh, Vec yh, const PetscReal *afinv, const PetscReal *kinv, PetscBool projected_spd,
                                         PetscInt nz, const PetscInt *idx, const PetscReal *cz, PetscReal *t,
                                         PetscErrorCode (*solve)(SnapContact, PetscReal *), Vec e, Vec work)
{
  SnapModel m = ct->m;

  PetscFunctionBegin;
  PetscCall(SnapSpectralModeScale(m->sp, afinv, PETSC_FALSE, rh, yh));
  if (nz == 0) PetscFunctionReturn(0);
  if (!ct->mh) PetscCall(SnapSpectralCreateModeVec(m->sp, &ct->mh));
  PetscCall(SnapSpectralModeScale(m->sp, projected_spd ? kinv : afinv, PETSC_FALSE, rh, ct->mh));
  PetscCall(SnapSpectralFromModes(m->sp, ct->mh, work));
  PetscCall(SnapSpectralGatherIndices(m->sp, work, nz, idx, t)); /* the field the zone sees */
  for (PetscInt j = 0; j < nz; j++) t[j] *= cz[j];
  PetscCall(solve(ct, t));
  PetscCall(ZoneScatter(ct, e, nz, idx, t, -1.0));
  PetscCall(SnapSpectralToModes(m->sp, e, ct->mh));
  PetscCall(SnapSpectralModeScale(m->sp, kinv, PETSC_TRUE, ct->mh, yh)); /* yh -= kinv .* F(E_Z w) */
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactMultiplierMoved(SnapContact ct, const PetscReal *af, PetscBool *moved)
{
  const PetscReal r = ct->par.wb_aratio;

  PetscFunctionBegin;
  *moved = ct->rebuild;
  for (PetscInt k = 0; k < ct->nm && !*moved; k++)
    if (ct->a[k] > r * af[k] || af[k] > r * ct->a[k]) *moved = PETSC_TRUE;
  PetscCall(SnapSpectralModesOr(ct->m->sp, moved)); /* this rank's modes only: every rank decides alike */
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactMultiplierChanged(SnapContact ct, const PetscReal *af, PetscBool *changed)
{
  PetscFunctionBegin;
  *changed = PETSC_FALSE;
  for (PetscInt k = 0; k < ct->nm && !*changed; k++)
    if (ct->a[k] != af[k]) *changed = PETSC_TRUE;
  PetscCall(SnapSpectralModesOr(ct->m->sp, changed));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactFactorsStale(SnapContact ct, const PetscReal *af, PetscInt64 applies, PetscBool *stale)
{
  const PetscReal kps = ct->quality >= 0 ? ct->quality : (PetscReal)(applies - 1); /* Krylov iterations per linear solve */
  const PetscReal lim = ct->spd ? ct->par.spd_refactor : ct->par.wb_refactor;

  PetscFunctionBegin;
  if (lim == 0 || kps > lim) *stale = PETSC_TRUE;
  else PetscCall(SnapContactMultiplierMoved(ct, af, stale));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactFourierFallback(SnapContact ct)
{
  PetscFunctionBegin;
  PetscCall(SnapContactFourierSetUp(ct, NULL));
  ct->st.fallbacks++;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactFourierSolve(SnapContact ct, Vec r, Vec y)
{
  PetscFunctionBegin;
  PetscCall(SnapSpectralApply(ct->m->sp, ct->ainv, r, y));
  PetscFunctionReturn(0);
}

/* What SnapContactCheckpoint saves besides the arrays and fields. */
typedef struct {
  char             type[32]; /* -contact_pc_type of the exact operator */
  PetscReal        cbar, quality;
  PetscBool        spd, unprojected, unproj[2];
  SnapContactStats st;
} ContactState;

PetscErrorCode SnapContactCheckpoint(SnapContact ct, SnapCheckpoint ck)
{
  ContactState    cs;
  const size_t    na   = (size_t)ct->nm * sizeof(PetscReal);
  const PetscBool load = SnapCheckpointLoading(ck);

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&cs, sizeof(cs))); /* padding too: the bytes go to the file */
  if (!load) {
    PetscCall(PetscStrncpy(cs.type, ct->pc[0].type, sizeof(cs.type)));
    cs.cbar        = ct->cbar;
    cs.quality     = ct->quality;
    cs.spd         = ct->spd;
    cs.unprojected = ct->unprojected;
    cs.unproj[0]   = ct->pc[0].unproj;
    cs.unproj[1]   = ct->pc[1].unproj;
    cs.st          = ct->st;
  }
  PetscCall(SnapCheckpointBytes(ck, "contact.state", sizeof(cs), &cs));
  if (!load && cs.st.pc_setups == 0) PetscFunctionReturn(0); /* nothing set up yet (gfmd; a checkpoint before the first step) */
  if (load && cs.st.pc_setups == 0) PetscFunctionReturn(0);
  PetscCheck(!cs.spd, PETSC_COMM_WORLD, PETSC_ERR_SUP, "contact checkpoint: only the exact operator's preconditioner (the DAE's) is checkpointed");
  (void)na;
  PetscCall(SnapCheckpointModes(ck, "contact.a", ct->m->sp, ct->a)); /* local modes in 2-D */
  PetscCall(SnapCheckpointModes(ck, "contact.ainv", ct->m->sp, ct->ainv));
  PetscCall(SnapCheckpointModes(ck, "contact.finv", ct->m->sp, ct->finv));
  PetscCall(SnapCheckpointModes(ck, "contact.kinv", ct->m->sp, ct->kinv));
  PetscCall(SnapCheckpointVec(ck, "contact.c", ct->c));
  PetscCall(SnapCheckpointVec(ck, "contact.cpc", ct->cpc));
  Select(ct, 0);
  if (!load) {
    if (ct->ops.checkpoint) PetscCall((*ct->ops.checkpoint)(ct, ck));
    PetscFunctionReturn(0);
  }
  ct->cbar         = cs.cbar;
  ct->unprojected  = cs.unprojected;
  ct->pc[0].unproj = cs.unproj[0];
  ct->pc[1].unproj = cs.unproj[1];
  ct->spd          = PETSC_FALSE;
  {
    PetscBool same;
    PetscCall(PetscStrcmp(cs.type, ct->pc[0].type, &same));
    if (same && ct->ops.checkpoint) PetscCall((*ct->ops.checkpoint)(ct, ck));
    else {
      /* a memoryless set-up (or another type than the checkpoint's): built
       * again from the restored linearisation and multiplier */
      if (!same) PetscCall(PetscInfo(NULL, "contact checkpoint of -contact_pc_type %s restored into %s: set up afresh\n", cs.type, ct->pc[0].type));
      ct->rebuild = ct->pc[0].unproj != ct->unprojected ? PETSC_TRUE : PETSC_FALSE;
      PetscCall((*ct->ops.setup)(ct));
      ct->rebuild = PETSC_FALSE;
    }
  }
  ct->quality = cs.quality;
  ct->st      = cs.st; /* after the set-up: the statistics of the run */
  PetscFunctionReturn(0);
}
