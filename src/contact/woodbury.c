/* -contact_pc_type woodbury: the exact inverse of the contact Newton matrix
 * A = F_a + P C by the Sherman-Morrison-Woodbury identity on the interacting
 * zone Z = {i : c_i != 0} (c = V''(g) vanishes exactly where g >= gc):
 *   A^-1 r = y - K~^-1 E_Z w,   y = F_a^-1 r,   (I + C_Z G) w = C_Z y_Z,
 *   G_ij = k~(x_i - x_j),  k~ = K~^-1 e_0  (multiplier 1/a(q), 0 at q = 0).
 * Derivation in include/snapoff/contact.h. G is Toeplitz (1-D) or
 * block-Toeplitz (2-D): its entries are read off one transformed column.
 * The n_Z x n_Z zone matrix is dense and nonsymmetric (C_Z is indefinite in
 * the cohesive zones), factorised by LAPACK getrf, replicated on every rank
 * (so every rank takes the same decisions and the same steps).
 *
 * Reuse. A factorisation is the exact inverse of A_f = F_{a_f} + P C_f for
 * the multiplier a_f and curvature C_f it was built with; applied to a
 * nearby A it is a preconditioner whose defect has the rank of the change
 * (a few cohesive-zone points between Newton iterations), which GMRES
 * removes in a few iterations. It is rebuilt at a set-up when the linear
 * solves since the previous set-up needed more than -contact_woodbury_refactor
 * Krylov iterations each (as the caller measured, SnapContactPCSetQuality), when
 * the zone changed by more than a tenth of its points, or when a(q) changed
 * by more than the factor -contact_woodbury_aratio in some mode (the DAE's
 * alpha).
 *
 * SPD surrogate (SnapContactPCSetUpSPD, for the trust-region minimiser's
 * symmetric Hessian K + P C P): C_+ = max(C, 0) and the symmetric form
 * F_a + P E_Z C_+ E_Z^T P, whose Woodbury inverse is the same with y_Z
 * replaced by (K~^-1 r)_Z = y_Z - <r>/a(0); symmetric positive definite. */
#include "contact_impl.h"
#include <petscblaslapack.h>

/* The factorisation. One object serves one role (the contact operator keeps
 * separate preconditioners for the exact operator and the SPD surrogate),
 * so spd is fixed after the first set-up. */
typedef struct {
  PetscInt      nz, nzmax; /* zone size, allocated */
  PetscInt     *idx;       /* zone: global grid indices, ascending */
  PetscReal    *cz;        /* C_Z of the factorisation */
  PetscReal    *w;         /* zone work */
  PetscScalar  *M;         /* LU factors of I + C_Z G, column major */
  PetscBLASInt *piv;
  PetscReal    *af, *afinv, *kfinv; /* a_f, 1/a_f, 1/a_f with 0 at q = 0 (this rank's modes) */
  PetscReal     afinv0;             /* 1/a_f at q = 0, on every rank */
  PetscBool     factored, fallback, spd;
  PetscInt64    applies; /* applies since the previous set-up */
} Slot;

typedef struct {
  Slot       slot;
  PetscReal *gk;            /* kernel at the zone's offsets: noff[1] x noff[0] */
  PetscInt   w[2], noff[2]; /* zone box width per axis; distinct offsets mod n per axis */
  PetscInt  *off[2], *p[2]; /* the offsets (ascending); position of offset d + w - 1 */
  Vec        e, yv;
} Woodbury;

/* The kernel entries the zone matrix needs, and only those (the zone is
 * small; the kernel field is never gathered whole): with the zone's bounding
 * box of wx x wy points, the offsets d = -(w-1) .. w-1 per axis, taken
 * mod n. rows[]/cols[]: the distinct offsets mod n per axis, ascending;
 * the kernel is gathered at rows[a] n + cols[b] (1-D: cols only, n = N),
 * ascending, into wb->gk (nrows x ncols); wb->px/py map an offset
 * d + (w-1) to its column/row position. */
static PetscErrorCode KernelOffsets(SnapContact ct, Woodbury *wb, Slot *sl)
{
  SnapModel      m = ct->m;
  const PetscInt d = m->dim, n = d == 2 ? m->Nside : m->N;
  PetscInt       lo[2] = {PETSC_MAX_INT, PETSC_MAX_INT}, hi[2] = {-1, -1};

  PetscFunctionBegin;
  for (PetscInt t = 0; t < sl->nz; t++) {
    const PetscInt i = sl->idx[t], ix = d == 2 ? i % n : i, iy = d == 2 ? i / n : 0;
    lo[0] = PetscMin(lo[0], ix);
    hi[0] = PetscMax(hi[0], ix);
    lo[1] = PetscMin(lo[1], iy);
    hi[1] = PetscMax(hi[1], iy);
  }
  for (PetscInt a = 0; a < 2; a++) {
    const PetscInt w = a < d ? hi[a] - lo[a] + 1 : 1, no = 2 * w - 1;
    PetscInt      *v, nv                                 = no;
    wb->w[a] = w;
    PetscCall(PetscFree2(wb->off[a], wb->p[a]));
    PetscCall(PetscMalloc2(no, &wb->off[a], no, &wb->p[a]));
    v = wb->off[a];
    for (PetscInt k = 0; k < no; k++) v[k] = ((k - (w - 1)) % n + n) % n;
    PetscCall(PetscSortRemoveDupsInt(&nv, v));
    wb->noff[a] = nv;
    for (PetscInt k = 0; k < no; k++) { /* position of offset k - (w-1) in the sorted list */
      const PetscInt o = ((k - (w - 1)) % n + n) % n;
      PetscInt       loc;
      PetscCall(PetscFindInt(o, nv, v, &loc));
      wb->p[a][k] = loc;
    }
  }
  {
    const PetscInt nk = wb->noff[0] * wb->noff[1];
    PetscInt      *kidx;
    PetscCall(PetscFree(wb->gk));
    PetscCall(PetscMalloc1(nk, &wb->gk));
    PetscCall(PetscMalloc1(nk, &kidx));
    for (PetscInt b = 0; b < wb->noff[1]; b++)
      for (PetscInt a = 0; a < wb->noff[0]; a++) kidx[b * wb->noff[0] + a] = (d == 2 ? wb->off[1][b] * n : 0) + wb->off[0][a];
    PetscCall(SnapSpectralGatherIndices(m->sp, wb->yv, nk, kidx, wb->gk));
    PetscCall(PetscFree(kidx));
  }
  PetscFunctionReturn(0);
}

/* kernel k~ at the offset of zone point i relative to zone point j (the
 * kernel is even, so the sign convention does not matter) */
static inline PetscReal Kernel(const Woodbury *wb, PetscInt dim, PetscInt n, PetscInt i, PetscInt j)
{
  const PetscInt dx = dim == 2 ? i % n - j % n : i - j, dy = dim == 2 ? i / n - j / n : 0;
  return wb->gk[wb->p[1][dy + wb->w[1] - 1] * wb->noff[0] + wb->p[0][dx + wb->w[0] - 1]];
}

static PetscErrorCode Factorise(SnapContact ct, Woodbury *wb, Slot *sl)
{
  SnapModel      m  = ct->m;
  const PetscInt nz = sl->nz;
  PetscScalar   *ea;
  PetscBLASInt   n, info;

  PetscFunctionBegin;
  /* kernel column k~ = K~^-1 e_0 (one FFT pair), read at the zone's offsets */
  PetscCall(VecSet(wb->e, 0.0));
  if (m->rstart == 0 && m->nlocal > 0) {
    PetscCall(VecGetArray(wb->e, &ea));
    ea[0] = 1.0;
    PetscCall(VecRestoreArray(wb->e, &ea));
  }
  PetscCall(SnapSpectralApply(m->sp, sl->kfinv, wb->e, wb->yv));
  PetscCall(KernelOffsets(ct, wb, sl));
  for (PetscInt j = 0; j < nz; j++)
    for (PetscInt i = 0; i < nz; i++) sl->M[i + j * nz] = (i == j ? 1.0 : 0.0) + sl->cz[i] * Kernel(wb, m->dim, m->Nside, sl->idx[i], sl->idx[j]);
  PetscCall(PetscBLASIntCast(nz, &n));
  PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&n, &n, sl->M, &n, sl->piv, &info));
  PetscCheck(info >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "contact preconditioner (woodbury): LAPACK getrf info %d", (int)info);
  if (info > 0) {
    /* exactly singular: the Newton matrix itself is singular at this state
     * (on a fold); this set-up is handed to the fourier type */
    PetscCall(
        PetscInfo(NULL, "woodbury: zone matrix of %" PetscInt_FMT " points singular (getrf info %d); fourier for this set-up\n", nz, (int)info));
    PetscCall(SnapContactFourierFallback(ct));
    sl->fallback = PETSC_TRUE;
    sl->factored = PETSC_FALSE;
    PetscFunctionReturn(0);
  }
  sl->factored = PETSC_TRUE;
  ct->st.factorisations++;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp_Woodbury(SnapContact ct)
{
  Woodbury  *wb = (Woodbury *)ct->data;
  Slot      *sl = &wb->slot;
  SnapModel  m  = ct->m;
  PetscInt   nz = 0, common = 0, *sidx;
  PetscReal *sval;
  PetscBool  refactor = PETSC_FALSE;
  PetscInt64 applies  = sl->applies;

  PetscFunctionBegin;
  sl->applies = 0;
  sl->spd     = ct->spd;
  /* the interacting zone with its curvature, on every rank (the zone only) */
  PetscCall(SnapSpectralGatherSupport(m->sp, ct->cpc, &nz, &sidx, &sval));
  ct->st.zone_last = nz;
  ct->st.zone_max  = PetscMax(ct->st.zone_max, nz);
  if (nz > ct->par.wb_max) { /* too large for the dense path */
    PetscCall(PetscFree2(sidx, sval));
    PetscCall(SnapContactFourierFallback(ct));
    sl->fallback = PETSC_TRUE;
    sl->factored = PETSC_FALSE;
    PetscFunctionReturn(0);
  }
  sl->fallback = PETSC_FALSE;
  if (!sl->factored) refactor = PETSC_TRUE;
  else PetscCall(SnapContactFactorsStale(ct, sl->af, applies, &refactor));
  if (!refactor) { /* zone moved? (both lists ascending) */
    for (PetscInt i = 0, j = 0; i < nz && j < sl->nz;) {
      if (sidx[i] == sl->idx[j]) {
        common++;
        i++;
        j++;
      } else if (sidx[i] < sl->idx[j]) i++;
      else j++;
    }
    if ((nz - common) + (sl->nz - common) > PetscMax(nz, sl->nz) / 10) refactor = PETSC_TRUE;
  }
  if (!refactor) {
    PetscCall(PetscFree2(sidx, sval));
    PetscFunctionReturn(0);
  }
  if (nz > sl->nzmax) {
    PetscCall(PetscFree(sl->M));
    PetscCall(PetscFree(sl->piv));
    PetscCall(PetscFree3(sl->idx, sl->cz, sl->w));
    PetscCall(PetscMalloc1((size_t)nz * (size_t)nz, &sl->M));
    PetscCall(PetscMalloc1(nz, &sl->piv));
    PetscCall(PetscMalloc3(nz, &sl->idx, nz, &sl->cz, nz, &sl->w));
    sl->nzmax = nz;
  }
  sl->nz = nz;
  for (PetscInt i = 0; i < nz; i++) {
    sl->idx[i] = sidx[i];
    sl->cz[i]  = sval[i];
  }
  PetscCall(PetscFree2(sidx, sval));
  for (PetscInt k = 0; k < ct->nm; k++) {
    sl->af[k]    = ct->a[k];
    sl->afinv[k] = ct->ainv[k];
    sl->kfinv[k] = ct->kinv[k];
  }
  PetscCall(SnapSpectralMeanValue(m->sp, sl->afinv, &sl->afinv0));
  if (nz == 0) {
    sl->factored = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  PetscCall(Factorise(ct, wb, sl));
  PetscFunctionReturn(0);
}

/* The zone solve in place: t -> w, (I + C_Z G) w = t */
static PetscErrorCode ZoneSolve(SnapContact ct, PetscReal *t)
{
  Slot *sl = &((Woodbury *)ct->data)->slot;

  PetscFunctionBegin;
  PetscCall(SnapLUSolve(sl->nz, sl->M, sl->piv, t));
  PetscFunctionReturn(0);
}

/* y -= K~^-1 E_Z w, (I + C_Z G) w = C_Z (y_Z - shift): the zone correction
 * of the first stage y = F_{a_f}^-1 rhs (shift = 0 for the exact operator,
 * <rhs>/a(0) for the SPD surrogate). One FFT pair. */
static PetscErrorCode ZoneCorrect(SnapContact ct, Woodbury *wb, Slot *sl, PetscReal shift, Vec y)
{
  SnapModel      m  = ct->m;
  const PetscInt nz = sl->nz;

  PetscFunctionBegin;
  PetscCall(SnapSpectralGatherIndices(m->sp, y, nz, sl->idx, sl->w)); /* y on the zone */
  for (PetscInt j = 0; j < nz; j++) sl->w[j] = sl->cz[j] * (sl->w[j] - shift);
  PetscCall(ZoneSolve(ct, sl->w));
  PetscCall(SnapContactZoneCorrect(ct, nz, sl->idx, sl->w, sl->kfinv, wb->e, wb->yv, y));
  PetscFunctionReturn(0);
}

/* On mode-space coefficients (the static minimiser): one FFT pair, not three */
static PetscErrorCode ApplyModes_Woodbury(SnapContact ct, Vec rh, Vec yh)
{
  Woodbury *wb = (Woodbury *)ct->data;
  Slot     *sl = &wb->slot;

  PetscFunctionBegin;
  PetscCheck(sl->factored || sl->fallback, PETSC_COMM_SELF, PETSC_ERR_ORDER, "contact preconditioner (woodbury): applied before set-up");
  sl->applies++;
  if (sl->fallback) {
    PetscCall(SnapSpectralModeScale(ct->m->sp, ct->finv, PETSC_FALSE, rh, yh));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapContactZoneApplyModes(ct, rh, yh, sl->afinv, sl->kfinv, sl->spd && !ct->unprojected ? PETSC_TRUE : PETSC_FALSE, sl->nz, sl->idx,
                                      sl->cz, sl->w, ZoneSolve, wb->e, wb->yv));
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply_Woodbury(SnapContact ct, Vec r, Vec y)
{
  Woodbury *wb    = (Woodbury *)ct->data;
  Slot     *sl    = &wb->slot;
  PetscReal shift = 0;

  PetscFunctionBegin;
  PetscCheck(sl->factored || sl->fallback, PETSC_COMM_SELF, PETSC_ERR_ORDER, "contact preconditioner (woodbury): applied before set-up");
  sl->applies++;
  if (sl->fallback) {
    PetscCall(SnapSpectralApply(ct->m->sp, ct->finv, r, y));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapSpectralApply(ct->m->sp, sl->afinv, r, y));
  if (sl->nz == 0) PetscFunctionReturn(0);
  if (sl->spd && !ct->unprojected) { /* symmetric surrogate F_a + P C_+ P: the zone sees K~^-1 r = y - <r>/a(0) */
    PetscScalar rsum;
    PetscCall(VecSum(r, &rsum));
    shift = PetscRealPart(rsum) / (PetscReal)ct->m->N * sl->afinv0;
  }
  PetscCall(ZoneCorrect(ct, wb, sl, shift, y));
  PetscFunctionReturn(0);
}

/* y = A^-1 (r - F^-1[m2 F x2]): first stage fused, 1.5 + 1 FFT pairs */
static PetscErrorCode Apply2_Woodbury(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y)
{
  Woodbury *wb = (Woodbury *)ct->data;
  Slot     *sl = &wb->slot;

  PetscFunctionBegin;
  PetscCheck(sl->factored || sl->fallback, PETSC_COMM_SELF, PETSC_ERR_ORDER, "contact preconditioner (woodbury): applied before set-up");
  PetscCheck(!sl->spd, PETSC_COMM_SELF, PETSC_ERR_SUP, "contact preconditioner (woodbury): fused apply of the SPD surrogate");
  sl->applies++;
  if (sl->fallback) {
    for (PetscInt k = 0; k < ct->nm; k++) ct->mbuf[k] = -ct->finv[k] * m2[k];
    PetscCall(SnapSpectralApply2(ct->m->sp, ct->finv, r, ct->mbuf, x2, y));
    PetscFunctionReturn(0);
  }
  for (PetscInt k = 0; k < ct->nm; k++) ct->mbuf[k] = -sl->afinv[k] * m2[k];
  PetscCall(SnapSpectralApply2(ct->m->sp, sl->afinv, r, ct->mbuf, x2, y));
  if (sl->nz == 0) PetscFunctionReturn(0);
  PetscCall(ZoneCorrect(ct, wb, sl, 0.0, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Woodbury(SnapContact ct)
{
  Woodbury *wb = (Woodbury *)ct->data;

  PetscFunctionBegin;
  {
    Slot *sl = &wb->slot;
    PetscCall(PetscFree(sl->M));
    PetscCall(PetscFree(sl->piv));
    PetscCall(PetscFree3(sl->idx, sl->cz, sl->w));
    PetscCall(PetscFree3(sl->af, sl->afinv, sl->kfinv));
  }
  PetscCall(PetscFree(wb->gk));
  for (PetscInt a = 0; a < 2; a++) PetscCall(PetscFree2(wb->off[a], wb->p[a]));
  PetscCall(VecDestroy(&wb->e));
  PetscCall(VecDestroy(&wb->yv));
  PetscCall(PetscFree(ct->data));
  PetscFunctionReturn(0);
}

/* The scalars of the factorisation (SnapContactCheckpoint). */
typedef struct {
  PetscInt   nz, nzmax;
  PetscBool  factored, fallback, spd;
  PetscInt64 applies;
  PetscReal  afinv0;
} WoodburyState;

/* Checkpoint: the factorisation (zone, C_Z, LU factors and pivots, the
 * multiplier it was built for) and its reuse counter, so that the set-ups
 * after a restart reuse and refactorise as the uninterrupted run's. The data
 * are replicated on every rank. */
static PetscErrorCode Checkpoint_Woodbury(SnapContact ct, SnapCheckpoint ck)
{
  Woodbury       *wb   = (Woodbury *)ct->data;
  Slot           *sl   = &wb->slot;
  const PetscBool load = SnapCheckpointLoading(ck);
  const size_t    na   = (size_t)ct->nm * sizeof(PetscReal);
  WoodburyState   st;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&st, sizeof(st)));
  if (!load) {
    st.nz       = sl->nz;
    st.nzmax    = sl->nzmax;
    st.factored = sl->factored;
    st.fallback = sl->fallback;
    st.spd      = sl->spd;
    st.applies  = sl->applies;
    st.afinv0   = sl->afinv0;
  }
  PetscCall(SnapCheckpointBytes(ck, "contact.woodbury.state", sizeof(st), &st));
  if (load) {
    sl->nz       = st.nz;
    sl->factored = st.factored;
    sl->fallback = st.fallback;
    sl->spd      = st.spd;
    sl->applies  = st.applies;
    sl->afinv0   = st.afinv0;
    if (st.nzmax > sl->nzmax) { /* as SetUp_Woodbury allocates */
      PetscCall(PetscFree(sl->M));
      PetscCall(PetscFree(sl->piv));
      PetscCall(PetscFree3(sl->idx, sl->cz, sl->w));
      PetscCall(PetscMalloc1((size_t)st.nzmax * (size_t)st.nzmax, &sl->M));
      PetscCall(PetscMalloc1(st.nzmax, &sl->piv));
      PetscCall(PetscMalloc3(st.nzmax, &sl->idx, st.nzmax, &sl->cz, st.nzmax, &sl->w));
      sl->nzmax = st.nzmax;
    }
  }
  (void)na;
  PetscCall(SnapCheckpointModes(ck, "contact.woodbury.af", ct->m->sp, sl->af)); /* local modes in 2-D */
  PetscCall(SnapCheckpointModes(ck, "contact.woodbury.afinv", ct->m->sp, sl->afinv));
  PetscCall(SnapCheckpointModes(ck, "contact.woodbury.kfinv", ct->m->sp, sl->kfinv));
  if (st.nzmax > 0 && st.nz > 0) {
    const size_t nz = (size_t)st.nz;
    PetscCall(SnapCheckpointBytes(ck, "contact.woodbury.idx", nz * sizeof(PetscInt), sl->idx));
    PetscCall(SnapCheckpointBytes(ck, "contact.woodbury.cz", nz * sizeof(PetscReal), sl->cz));
    PetscCall(SnapCheckpointBytes(ck, "contact.woodbury.M", nz * nz * sizeof(PetscScalar), sl->M));
    PetscCall(SnapCheckpointBytes(ck, "contact.woodbury.piv", nz * sizeof(PetscBLASInt), sl->piv));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCCreate_Woodbury(SnapContact ct)
{
  Woodbury *wb;

  PetscFunctionBegin;
  PetscCall(PetscNew(&wb));
  PetscCall(PetscMalloc3(ct->nm, &wb->slot.af, ct->nm, &wb->slot.afinv, ct->nm, &wb->slot.kfinv));
  PetscCall(SnapModelCreateVec(ct->m, &wb->e));
  PetscCall(SnapModelCreateVec(ct->m, &wb->yv));
  ct->data            = wb;
  ct->ops.setup       = SetUp_Woodbury;
  ct->ops.apply       = Apply_Woodbury;
  ct->ops.apply2      = Apply2_Woodbury;
  ct->ops.apply_modes = ApplyModes_Woodbury;
  ct->ops.destroy     = Destroy_Woodbury;
  ct->ops.checkpoint  = Checkpoint_Woodbury;
  PetscFunctionReturn(0);
}
