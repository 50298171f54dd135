/* -contact_pc_type nystrom: the Woodbury inverse of the contact Newton matrix
 * A = F_a + P C (include/snapoff/contact.h) with the zone Green's matrix G
 * replaced by a low-rank Nystrom approximation, so that neither set-up nor
 * apply costs more than O(n_Z r) + O(r^3) beyond two FFT pairs.
 *
 * Why it works. A^-1 r = y - K~^-1 E_Z w, (I + C_Z G) w = C_Z y_Z,
 * y = F_a^-1 r. G = E_Z^T K~^-1 E_Z has the eigenvalues of 1/a(q) on the
 * zone: with a(q) ~ |q| E/2, the k-th is ~ 2 W/(pi E k) for a zone of width
 * W. Only the eigenvalues with kmax lambda_k > eps matter for the
 * preconditioner (kmax = max |V''|): the rest perturbs I + C G by less than
 * eps. Their number is the number of zone modes with a(q) < kmax/eps,
 * r ~ q* W/pi per axis: 10-50 for the viscoelastic pull (E_eff = E1 >> E0)
 * at R0 = 1 ... 64, a few hundred for the relaxed static problem at R0 = 1.
 *
 * Construction. B = the zone's bounding box (grid-aligned, with a margin),
 * W0 = products of cosines cos(pi k (i - i0 + 1/2)/n_B) on it with
 * |q_k| <= q* (q* the smallest |q| with a(q) >= kmax/eps), normalised (the
 * DCT-II basis: orthogonal already); U_B = G_BB W (r FFT pairs),
 * S = W^T U_B (r x r).
 * Nystrom: G_BB ~ U_B S^-1 U_B^T, so G_ZZ ~ U S^-1 U^T with U the zone rows
 * of U_B, and by Woodbury once more
 *   (I + C U S^-1 U^T)^-1 = I - C U (S + U^T C U)^-1 U^T.
 * The box basis (U_B, S) depends only on the box and a(q): it is kept while
 * the zone stays inside the box (and covers at least half its width) and a(q)
 * moves by less than -contact_woodbury_aratio (a uniform factor only
 * rescales it: TryRescale); the r x r matrix T = S + U^T C U depends on C
 * and is refactorised at set-ups under the same quality rule as woodbury's
 * factors, U^T C U summed from blocks of box rows of which only those whose
 * zone points or curvatures changed are recomputed (Factorise). r is capped by
 * -contact_nystrom_rmax (eps raised until it fits). A zone larger than
 * -contact_nystrom_max_fraction of the cell at the operator's first set-up
 * with a zone (the widest contact of the run) leaves the whole run to
 * fourier (each set-up counted as a fallback): there the grid mean of V'' is
 * a good stand-in and the extra FFT pair of the zone correction does not pay
 * (measured at R0 = 1, where the zone is about a quarter of the cell:
 * docs/numerics.md). */
#include "contact_impl.h"
#include <petscblaslapack.h>
#include <snapoff/simd.h>

typedef struct {
  /* box basis */
  PetscInt   lo[2], hi[2]; /* box, grid indices per axis (inclusive) */
  PetscInt   nb, r;        /* box points, rank */
  PetscInt   ra;           /* rank in use: the leading ra basis functions (RankInUse), ra <= r */
  PetscInt   rac;          /* the rank in use of the cached blocks */
  PetscInt  *bidx;         /* box points: global indices */
  PetscReal *UB;           /* G_BB W as built, nb x r, column major (the basis in use is s UB) */
  PetscReal *S;            /* W^T G_BB W as built, r x r (in use: s S) */
  PetscReal  s;            /* scale since the build (TryRescale): G_BB -> s G_BB */
  /* the reduced matrix by blocks of box rows (Factorise): M_b = sum over the
   * block's zone points of c_i u_i u_i^T (u_i the row of UB), kept with the
   * block's zone list (rows and c) and recomputed only where that changed */
  PetscInt   bsz, nblk;          /* box rows per block, blocks */
  PetscReal *Mb;                 /* nblk x r x r */
  PetscInt  *boff, *boffc;       /* block offsets into the zone lists: current, cached (nblk + 1 each) */
  PetscInt  *zrowc, nzc, nzccap; /* cached zone rows and curvatures (nzc of them, -1: nothing cached; room for nzccap) */
  PetscReal *czc;
  PetscReal *af, *afinv, *kfinv;
  PetscReal  afinv0; /* afinv at the mean mode, on every rank */
  PetscBool  basis_valid;
  PetscReal  delta; /* SPD surrogate: bound on the largest eigenvalue of G_BB - U_B S^-1 U_B^T (0: not computed) */
  /* zone factorisation */
  PetscInt   nz, nzmax;
  PetscInt  *zrow; /* zone point -> row of UB */
  PetscInt  *zidx; /* zone point -> global index */
  PetscReal *cz;   /* C_Z */
  /* U: the zone rows of UB, nz x r, column major; in single precision (Uzf,
   * -contact_nystrom_single, the default) or double (Uzd). C U is not stored:
   * the apply forms C (U v). The apply is memory-bound at large zones (R0 = 64:
   * 15000 x 196, 23.5 MB in double): the float copy halves its traffic. */
  float        *Uzf;
  float        *Uzr; /* single: the same numbers row by row (nz x ra, row major) for the apply's U^T t (ZoneProductT) */
  PetscReal    *Uzd;
  PetscBool     single;
  PetscReal    *T; /* LU of S + U^T C U, r x r */
  PetscBLASInt *piv;
  PetscReal    *t, *zw, *v; /* work: nz, nz, r */
  PetscBool     factored, fallback, spd_f;
  PetscBool     decided, fourier_only; /* the max_fraction rule, applied once */
  PetscInt64    applies;
  PetscReal     eps;  /* -contact_nystrom_eps */
  PetscInt      rmax; /* -contact_nystrom_rmax */
  PetscInt      nsup; /* support of the curvature at the last set-up (gathered: the zone only, never a whole field) */
  PetscInt     *sidx;
  PetscReal    *sval;
  Vec           e, yv;
} Nystrom;

/* 2-D basis function (kx, ky) of the box: its wavenumber (pi kx/(n_x dx),
 * pi ky/(n_y dx)) inside the disk |q| <= qstar (+ half a box mode, so that
 * the axes' last functions count) */
static PetscBool InDisk(PetscInt kx, PetscInt ky, const PetscInt nax[2], PetscReal dx, PetscReal qstar)
{
  const PetscReal qx = PETSC_PI * kx / (nax[0] * dx), qy = PETSC_PI * ky / (nax[1] * dx);
  if (qstar == PETSC_MAX_REAL) return PETSC_TRUE;
  return (qx * qx + qy * qy <= qstar * qstar + PETSC_PI * PETSC_PI / (dx * dx * nax[0] * nax[1])) ? PETSC_TRUE : PETSC_FALSE;
}

/* The SPD surrogate must be positive definite (STCG refuses an indefinite
 * preconditioner). With G~ = U S^-1 U^T <= G (a Nystrom approximation never
 * exceeds G), M = F^-1 - F^-1 E (C^-1 + G~)^-1 E^T F^-1 is positive definite
 * iff C^-1 + G~ - G > 0 on the zone, which fails where the residual G - G~
 * exceeds 1/c in the contact core (measured at R0 = 8: every trust-region
 * step refused). The surrogate therefore uses C_d = (C^-1 + delta)^-1, i.e.
 * c/(1 + delta c), with delta >= lambda_max(G_BB - G~_BB) (the zone's
 * principal submatrix has no larger eigenvalue): M is then the Woodbury
 * inverse for C_d and positive definite. delta: 12 power iterations on the
 * box (one FFT pair each), the Rayleigh quotient (a lower bound) times 2. */
static PetscErrorCode ResidualBound(SnapContact ct, Nystrom *ny, SnapBoxConv bc)
{
  SnapModel      m  = ct->m;
  const PetscInt nb = ny->nb, r = ny->r;
  PetscReal     *x, *y, *Sf, *sv, lam = 0;
  PetscBLASInt  *spiv, br, bn, inc = 1, one_i = 1, info;

  PetscFunctionBegin;
  PetscCall(PetscMalloc5(nb, &x, nb, &y, (size_t)r * (size_t)r, &Sf, r, &sv, r, &spiv));
  PetscCall(PetscBLASIntCast(r, &br));
  PetscCall(PetscBLASIntCast(nb, &bn));
  for (PetscInt k = 0; k < r * r; k++) Sf[k] = ny->S[k];
  PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&br, &br, Sf, &br, spiv, &info));
  PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "contact preconditioner (nystrom): S singular (LAPACK getrf info %d)", (int)info);
  for (PetscInt b = 0; b < nb; b++) x[b] = 1.0 + 0.5 * PetscSinReal(0.7 * b); /* deterministic start with every frequency */
  for (PetscInt it = 0; it < 12; it++) {
    PetscReal    nx = 0, xy = 0;
    PetscScalar *ea;
    for (PetscInt b = 0; b < nb; b++) nx += x[b] * x[b];
    nx = PetscSqrtReal(nx);
    for (PetscInt b = 0; b < nb; b++) x[b] /= nx;
    /* y = G_BB x: one FFT pair (of the box's size when that is smaller) */
    if (bc) PetscCall(SnapBoxConvApply(bc, x, y));
    else {
      PetscCall(VecSet(ny->e, 0.0));
      PetscCall(VecGetArray(ny->e, &ea));
      for (PetscInt b = 0; b < nb; b++) {
        const PetscInt i = ny->bidx[b] - m->rstart;
        if (i >= 0 && i < m->nlocal) ea[i] = x[b];
      }
      PetscCall(VecRestoreArray(ny->e, &ea));
      PetscCall(SnapSpectralApply(m->sp, ny->kfinv, ny->e, ny->yv));
      PetscCall(SnapSpectralGatherIndices(m->sp, ny->yv, nb, ny->bidx, y));
    }
    /* y -= U_B S^-1 U_B^T x */
    {
      const PetscScalar one = 1.0, zero = 0.0, mone = -1.0;
      PetscCallBLAS("BLASgemv", BLASgemv_("T", &bn, &br, &one, ny->UB, &bn, x, &inc, &zero, sv, &inc));
      PetscCallBLAS("LAPACKgetrs", LAPACKgetrs_("N", &br, &one_i, Sf, &br, spiv, sv, &br, &info));
      PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "contact preconditioner (nystrom): LAPACK getrs info %d", (int)info);
      PetscCallBLAS("BLASgemv", BLASgemv_("N", &bn, &br, &mone, ny->UB, &bn, sv, &inc, &one, y, &inc));
    }
    for (PetscInt b = 0; b < nb; b++) xy += x[b] * y[b];
    lam = PetscMax(lam, xy);
    for (PetscInt b = 0; b < nb; b++) x[b] = y[b];
  }
  ny->delta = 2.0 * lam;
  PetscCall(PetscFree5(x, y, Sf, sv, spiv));
  PetscFunctionReturn(0);
}

/* Box basis for the zone box lo..hi and the multiplier ct->a: W, U_B, S. */
/* The rank of the box basis for the current multiplier a(q): the box modes
 * with a(q) < kmax/eps, eps raised until r <= rmax; kcap the largest mode
 * per axis, qstar the threshold. */
static PetscErrorCode BasisRank(SnapContact ct, Nystrom *ny, const PetscInt nax[2], PetscInt *rout, PetscInt kcap[2], PetscReal *qout)
{
  SnapModel        m  = ct->m;
  const PetscInt   d  = m->dim;
  const PetscReal *q  = SnapSpectralAbsQ(m->sp);
  const PetscReal  dx = m->dx, kmax = m->czm->kmax;
  PetscReal        eps = ny->eps, qstar = 0;
  PetscInt         r = 0;

  PetscFunctionBegin;
  /* rank: modes of the box with a(q) < kmax/eps; eps raised until r <= rmax */
  for (;;) {
    qstar = PETSC_MAX_REAL;
    for (PetscInt k = 0; k < ct->nm; k++)
      if (k != SnapSpectralMeanMode(m->sp) && ct->a[k] >= kmax / eps && q[k] < qstar) qstar = q[k];
    PetscCall(SnapSpectralModesMin(m->sp, &qstar)); /* over every rank's modes */
    /* every mode short of the threshold: full rank */
    r = 0;
    for (PetscInt a = 0; a < d; a++)
      kcap[a] = qstar == PETSC_MAX_REAL ? nax[a] - 1 : PetscMin((PetscInt)PetscCeilReal(qstar * nax[a] * dx / PETSC_PI), nax[a] - 1);
    if (d == 1) r = kcap[0] + 1;
    else
      for (PetscInt ky = 0; ky <= kcap[1]; ky++)
        for (PetscInt kx = 0; kx <= kcap[0]; kx++)
          if (InDisk(kx, ky, nax, dx, qstar)) r++;
    if (r <= ny->rmax || eps > 1e6) break;
    eps *= 1.25;
  }
  *rout = r;
  *qout = qstar;
  PetscFunctionReturn(0);
}

/* The block cache of Factorise for the current basis (nb, r): blocks of at
 * least 64 box rows, at most 128 of them (memory 128 r^2 doubles: 41 MB at
 * r = 200); nothing cached. */
static PetscErrorCode BlocksAlloc(Nystrom *ny)
{
  PetscFunctionBegin;
  PetscCall(PetscFree3(ny->Mb, ny->boff, ny->boffc));
  ny->bsz  = PetscMax(64, (ny->nb + 127) / 128);
  ny->nblk = (ny->nb + ny->bsz - 1) / ny->bsz;
  PetscCall(PetscMalloc3((size_t)ny->nblk * (size_t)ny->r * (size_t)ny->r, &ny->Mb, ny->nblk + 1, &ny->boff, ny->nblk + 1, &ny->boffc));
  ny->nzc = -1;
  PetscFunctionReturn(0);
}

static PetscErrorCode BuildBasis(SnapContact ct, Nystrom *ny)
{
  SnapModel       m = ct->m;
  const PetscInt  d = m->dim, n = m->Nside;
  const PetscReal dx     = m->dx;
  PetscInt        nax[2] = {1, 1}, kcap[2] = {0, 0}, r = 0, nb;
  PetscReal       qstar = 0;
  PetscReal      *W, *nrmc;
  PetscInt       *dctc; /* column c's coefficient in the box's DCT (ky nax[0] + kx) */
  SnapBoxConv     bc = NULL;

  PetscFunctionBegin;
  for (PetscInt a = 0; a < d; a++) nax[a] = ny->hi[a] - ny->lo[a] + 1;
  nb = nax[0] * (d == 2 ? nax[1] : 1);
  PetscCall(BasisRank(ct, ny, nax, &r, kcap, &qstar));
  r = PetscMin(r, nb);
  /* (re)allocate */
  PetscCall(PetscFree3(ny->bidx, ny->UB, ny->S));
  PetscCall(PetscMalloc3(nb, &ny->bidx, (size_t)nb * (size_t)r, &ny->UB, (size_t)r * (size_t)r, &ny->S));
  PetscCall(PetscFree3(ny->T, ny->piv, ny->v));
  PetscCall(PetscMalloc3((size_t)r * (size_t)r, &ny->T, r, &ny->piv, r, &ny->v));
  ny->nzmax = 0; /* Uz depends on r */
  ny->nb    = nb;
  ny->r     = r;
  ny->s     = 1.0;
  PetscCall(BlocksAlloc(ny));
  for (PetscInt j = 0, b = 0; j < (d == 2 ? nax[1] : 1); j++)
    for (PetscInt i = 0; i < nax[0]; i++, b++) {
      const PetscInt gi = (d == 2) ? (ny->lo[1] + j) * n + (ny->lo[0] + i) : ny->lo[0] + i;
      ny->bidx[b]       = gi; /* ascending: rows of the box in order */
    }
  /* W: cosine products (normalised below) */
  PetscCall(PetscMalloc3((size_t)nb * (size_t)r, &W, r, &nrmc, r, &dctc));
  {
    PetscInt col = 0;
    for (PetscInt ky = 0; ky <= (d == 2 ? kcap[1] : 0) && col < r; ky++)
      for (PetscInt kx = 0; kx <= kcap[0] && col < r; kx++) {
        if (d == 2 && !InDisk(kx, ky, nax, dx, qstar)) continue;
        dctc[col] = ky * nax[0] + kx;
        for (PetscInt j = 0, b = 0; j < (d == 2 ? nax[1] : 1); j++)
          for (PetscInt i = 0; i < nax[0]; i++, b++) {
            PetscReal v = PetscCosReal(PETSC_PI * kx * (i + 0.5) / nax[0]);
            if (d == 2) v *= PetscCosReal(PETSC_PI * ky * (j + 0.5) / nax[1]);
            W[b + col * nb] = v;
          }
        col++;
      }
    r = col;
  }
  ny->r = r;
  /* Orthonormal already up to the norms: the cosines cos(pi k (i + 1/2)/n),
   * k = 0 .. n-1, are the DCT-II basis, mutually orthogonal over the n box
   * points with sum cos^2 = n (k = 0) or n/2, and so are their products on a
   * 2-D box (any subset of them). Until session 8 a Householder QR
   * (geqrf/orgqr, 4 nb r^2 flops) did the same up to the signs of the
   * columns, which U S^-1 U^T does not see. */
  {
    PetscInt col = 0;
    for (PetscInt ky = 0; ky <= (d == 2 ? kcap[1] : 0) && col < r; ky++)
      for (PetscInt kx = 0; kx <= kcap[0] && col < r; kx++) {
        PetscReal nrm;
        if (d == 2 && !InDisk(kx, ky, nax, dx, qstar)) continue;
        nrm = PetscSqrtReal((kx == 0 ? 1.0 : 2.0) / nax[0]) * (d == 2 ? PetscSqrtReal((ky == 0 ? 1.0 : 2.0) / nax[1]) : 1.0);
        for (PetscInt b = 0; b < nb; b++) W[b + col * nb] *= nrm;
        nrmc[col] = nrm;
        col++;
      }
  }
  /* U_B = G_BB W: one FFT pair per column (K~^-1 of the zero-padded column) */
  for (PetscInt k = 0; k < ct->nm; k++) {
    ny->af[k]    = ct->a[k];
    ny->afinv[k] = ct->ainv[k];
    ny->kfinv[k] = ct->kinv[k];
  }
  PetscCall(SnapSpectralMeanValue(m->sp, ny->afinv, &ny->afinv0));
  /* G_BB by transforms of the box's size where that is cheaper than the
   * cell's (src/contact/boxconv.c: R0 = 64, 34000 against 262144 points) */
  if (SnapBoxConvWorthIt(m, nax)) PetscCall(SnapBoxConvCreate(m, ny->kfinv, nax, ny->e, ny->yv, &bc));
  for (PetscInt c = 0; c < r && bc; c++) PetscCall(SnapBoxConvApply(bc, W + c * nb, ny->UB + c * nb));
  for (PetscInt c = 0; c < r && !bc; c++) {
    PetscScalar *ea;
    PetscCall(VecSet(ny->e, 0.0));
    PetscCall(VecGetArray(ny->e, &ea));
    for (PetscInt b = 0; b < nb; b++) {
      const PetscInt i = ny->bidx[b] - m->rstart;
      if (i >= 0 && i < m->nlocal) ea[i] = W[b + c * nb];
    }
    PetscCall(VecRestoreArray(ny->e, &ea));
    PetscCall(SnapSpectralApply(m->sp, ny->kfinv, ny->e, ny->yv));
    PetscCall(SnapSpectralGatherIndices(m->sp, ny->yv, nb, ny->bidx, ny->UB + c * nb)); /* the box's values only */
  }
  /* -contact_nystrom_single: the basis rounded to single precision. Any basis gives a Nystrom
   * approximation U S^-1 U^T of G; with S, the reduced matrix, the SPD bound
   * and the apply all computed from the rounded U (exactly representable in
   * float), the preconditioner is the exact Woodbury inverse of that
   * approximation, and the zone products read floats (half the memory
   * traffic of the apply, which is memory-bound at R0 = 64). Rounding only in
   * the apply (a float copy of a double basis) left the correction
   * inconsistent with T and cost 30 % more Krylov iterations (session 9). */
  if (ny->single)
    for (size_t k = 0; k < (size_t)nb * (size_t)r; k++) ny->UB[k] = (PetscReal)(float)ny->UB[k];
  /* S = W^T U_B (symmetric positive definite): W^T x is the box's DCT-II
   * of x at the basis' wavenumbers, times the normalisation / 2^d (a DCT of
   * n_B log n_B per column instead of the n_B r^2 of a product) */
  if (bc) {
    PetscReal *Y, scale = d == 2 ? 0.25 : 0.5;
    PetscCall(PetscMalloc1(nb, &Y));
    for (PetscInt c = 0; c < r; c++) {
      PetscCall(SnapBoxConvDCT(bc, ny->UB + c * nb, Y));
      for (PetscInt k = 0; k < r; k++) ny->S[k + c * r] = nrmc[k] * scale * Y[dctc[k]];
    }
    PetscCall(PetscFree(Y));
  } else { /* dgemm("T", "N") by GramTNRows, the same bits, from a row-major copy of W */
    PetscReal *Wr;
    PetscCall(PetscMalloc1((size_t)nb * (size_t)r, &Wr));
    for (PetscInt c = 0; c < r; c++)
      for (PetscInt b = 0; b < nb; b++) Wr[(size_t)b * (size_t)r + c] = W[b + c * nb];
    SnapGramTNRows(nb, r, r, Wr, ny->UB, ny->S);
    PetscCall(PetscFree(Wr));
  }
  PetscCall(PetscFree3(W, nrmc, dctc));
  ny->delta = 0;
  if (ct->spd) PetscCall(ResidualBound(ct, ny, bc));
  PetscCall(SnapBoxConvDestroy(&bc));
  ny->basis_valid = PETSC_TRUE;
  ny->factored    = PETSC_FALSE;
  ny->ra          = r;
  ct->st.basis_builds++;
  ct->st.rank = r;
  PetscFunctionReturn(0);
}

/* T = S + U^T C U for the current zone, LU-factorised; U and C U kept. */
/* The row-major copy of the nz x r column-major U (ZoneProductT's layout) */
static void RowMajor(PetscInt nz, PetscInt r, const float *U, float *Ur)
{
  for (PetscInt c = 0; c < r; c++)
    for (PetscInt j = 0; j < nz; j++) Ur[(size_t)j * (size_t)r + c] = U[j + (size_t)c * (size_t)nz];
}

static PetscErrorCode Factorise(SnapContact ct, Nystrom *ny)
{
  const PetscInt nz = ny->nz, r = ny->ra, nb = ny->nb, rs = ny->r; /* rs: the stride of S */
  PetscBLASInt   bz, br, info;

  PetscFunctionBegin;
  PetscReal *Ub, *CUb; /* one block's zone rows of U and C U (double, for gemm) */
  if (nz > ny->nzmax) {
    PetscCall(PetscFree2(ny->Uzf, ny->Uzr));
    PetscCall(PetscFree(ny->Uzd));
    if (ny->single)
      PetscCall(PetscMalloc2((size_t)nz * (size_t)rs, &ny->Uzf, (size_t)nz * (size_t)rs, &ny->Uzr)); /* room for every column: ra may grow to r */
    else PetscCall(PetscMalloc1((size_t)nz * (size_t)rs, &ny->Uzd));
    ny->nzmax = nz;
  }
  for (PetscInt c = 0; c < r; c++)
    for (PetscInt j = 0; j < nz; j++) {
      if (ny->single) ny->Uzf[j + c * nz] = (float)ny->UB[ny->zrow[j] + c * nb]; /* exact: UB is float-rounded */
      else ny->Uzd[j + c * nz] = ny->UB[ny->zrow[j] + c * nb];
    }
  if (ny->single) RowMajor(nz, r, ny->Uzf, ny->Uzr);
  PetscCall(PetscBLASIntCast(nz, &bz));
  PetscCall(PetscBLASIntCast(r, &br));
  /* T = s S + s^2 U^T C U with U^T C U = sum_b M_b over the blocks of box
   * rows in order: a block whose zone list (rows, c) is the cached one keeps
   * its M_b (the contact core, c = kmax, rarely changes; the cohesive zones
   * do), so a factorisation costs the changed blocks, not n_Z r^2 (R0 = 64,
   * v_p = 0.01: 15000 zone points, much of them cohesive; 765 blocks kept,
   * 2129 recomputed in a pull, most of these after the 17 rebuilds of the
   * basis). Each M_b is a function of the
   * basis and its block's list alone, so T does not depend on the history of
   * set-ups (a restart that recomputes every block gets the same bits). */
  for (PetscInt b = 0; b <= ny->nblk; b++) ny->boff[b] = 0;
  for (PetscInt j = 0; j < nz; j++) ny->boff[ny->zrow[j] / ny->bsz + 1]++;
  for (PetscInt b = 0; b < ny->nblk; b++) ny->boff[b + 1] += ny->boff[b];
  for (PetscInt k = 0; k < r * r; k++) ny->T[k] = 0;
  if (ny->rac != r) ny->nzc = -1; /* the cached blocks are of another rank in use */
  PetscCall(PetscMalloc2((size_t)ny->bsz * (size_t)r, &Ub, (size_t)ny->bsz * (size_t)r, &CUb));
  for (PetscInt b = 0; b < ny->nblk; b++) {
    const PetscInt j0 = ny->boff[b], nj = ny->boff[b + 1] - j0;
    PetscReal     *M = ny->Mb + (size_t)b * (size_t)r * (size_t)r;
    PetscBool      same;
    if (nj == 0) continue;
    same = ny->nzc >= 0 && ny->boffc[b + 1] - ny->boffc[b] == nj ? PETSC_TRUE : PETSC_FALSE;
    if (same) {
      const PetscInt jc = ny->boffc[b];
      for (PetscInt j = 0; j < nj && same; j++)
        if (ny->zrow[j0 + j] != ny->zrowc[jc + j] || ny->cz[j0 + j] != ny->czc[jc + j]) same = PETSC_FALSE;
    }
    if (!same) {
      for (PetscInt c = 0; c < r; c++)
        for (PetscInt j = 0; j < nj; j++) {
          const PetscReal u = ny->UB[ny->zrow[j0 + j] + c * nb];
          Ub[j * r + c]     = u; /* row major (GramTNRows) */
          CUb[j + c * nj]   = ny->cz[j0 + j] * u;
        }
      SnapGramTNRows(nj, r, r, Ub, CUb, M);
      ct->st.blocks_recomputed++;
    } else ct->st.blocks_reused++;
    for (PetscInt k = 0; k < r * r; k++) ny->T[k] += M[k];
  }
  PetscCall(PetscFree2(Ub, CUb));
  for (PetscInt c = 0; c < r; c++)
    for (PetscInt k = 0; k < r; k++) ny->T[k + c * r] = ny->s * ny->S[k + c * rs] + ny->s * ny->s * ny->T[k + c * r];
  /* the cache: this zone's lists */
  if (nz > ny->nzccap) {
    PetscCall(PetscFree2(ny->zrowc, ny->czc));
    PetscCall(PetscMalloc2(nz, &ny->zrowc, nz, &ny->czc));
    ny->nzccap = nz;
  }
  PetscCall(PetscArraycpy(ny->zrowc, ny->zrow, nz));
  PetscCall(PetscArraycpy(ny->czc, ny->cz, nz));
  PetscCall(PetscArraycpy(ny->boffc, ny->boff, ny->nblk + 1));
  ny->nzc = nz;
  ny->rac = r;
  PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&br, &br, ny->T, &br, ny->piv, &info));
  PetscCheck(info >= 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "contact preconditioner (nystrom): LAPACK getrf info %d", (int)info);
  if (info > 0) { /* singular reduced matrix (on a fold): fourier for this set-up */
    PetscCall(SnapContactFourierFallback(ct));
    ny->fallback = PETSC_TRUE;
    ny->factored = PETSC_FALSE;
    PetscFunctionReturn(0);
  }
  ny->factored = PETSC_TRUE;
  ny->spd_f    = ct->spd;
  ct->st.factorisations++;
  PetscFunctionReturn(0);
}

/* a(q) moved by more than -contact_woodbury_aratio since the basis was
 * built. In the pull's DAE a(q) = E_eff(alpha)|q|/2 + alpha eta moves with
 * IDA's alpha = c_j, and where alpha eta << E_eff |q|/2 it moves by one
 * factor rho on every mode q != 0 (measured at R0 = 64, v_p = 0.01: each of
 * 43 rebuilds of a pull a uniform factor 0.25-4.6, spread < 1e-3). Then
 * G_BB -> G_BB/rho exactly, so U_B = G_BB W and S = W^T U_B scale by 1/rho
 * (the scale factor s; the stored U_B, S and Factorise's blocks stay as
 * built) and the basis need not be rebuilt (r FFT pairs saved: at R0 = 64
 * r = 180, n_B = 17000); the reduced matrix is refactorised. Rebuilt
 * instead when the factor is not uniform to 1 %, or when the new a(q) asks
 * for more than 10 % more basis functions. */
static PetscErrorCode TryRescale(SnapContact ct, Nystrom *ny, PetscBool rank_short_ok, PetscBool *rebuild)
{
  SnapModel      m    = ct->m;
  const PetscInt mean = SnapSpectralMeanMode(m->sp), d = m->dim;
  PetscInt       nax[2] = {1, 1}, kcap[2], rn;
  PetscReal      lo = PETSC_MAX_REAL, nhi = PETSC_MAX_REAL, rho, qstar;

  PetscFunctionBegin;
  *rebuild = PETSC_TRUE;
  for (PetscInt k = 0; k < ct->nm; k++) {
    if (k == mean || !(ny->af[k] > 0)) continue;
    lo  = PetscMin(lo, ct->a[k] / ny->af[k]);
    nhi = PetscMin(nhi, -ct->a[k] / ny->af[k]);
  }
  PetscCall(SnapSpectralModesMin(m->sp, &lo)); /* over every rank's modes: every rank decides alike */
  PetscCall(SnapSpectralModesMin(m->sp, &nhi));
  if (!(lo > 0 && -nhi <= 1.01 * lo)) PetscFunctionReturn(0);
  for (PetscInt a = 0; a < d; a++) nax[a] = ny->hi[a] - ny->lo[a] + 1;
  PetscCall(BasisRank(ct, ny, nax, &rn, kcap, &qstar));
  /* more basis functions wanted: rebuilt only beyond 10 % more (a rank that
   * creeps up, 196 -> 199 at R0 = 64, is not worth a build of r FFT pairs;
   * the functions left out are the least important, eigenvalues near eps) */
  if (!rank_short_ok && PetscMin(rn, ny->nb) > ny->r + ny->r / 10) PetscFunctionReturn(0);
  rho = PetscSqrtReal(-lo * nhi);
  ny->s /= rho;     /* U_B and S in use scale by 1/rho (the stored ones stay as built: Factorise's blocks stay valid) */
  ny->delta /= rho; /* the SPD bound scales with G */
  for (PetscInt k = 0; k < ct->nm; k++) {
    ny->af[k]    = ct->a[k];
    ny->afinv[k] = ct->ainv[k];
    ny->kfinv[k] = ct->kinv[k];
  }
  PetscCall(SnapSpectralMeanValue(m->sp, ny->afinv, &ny->afinv0));
  ny->factored = PETSC_FALSE;
  ct->st.basis_rescales++;
  *rebuild = PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* The rank in use for the current a(q) (-contact_nystrom_trim): the basis
 * is kept while a(q) moves (TryRescale), and its rank is the largest any
 * earlier a(q) asked for (a rebuild is for more functions, never fewer). In
 * the pull's DAE a long step (small alpha: E_eff near the relaxed E0) asks
 * for ~3x the functions a short one does (R0 = 8, v_p = 0.01: r ~ 80 kept
 * where ~28 are wanted), and every factorisation (n_Z r^2) and apply (2 n_Z r)
 * pays for them. On a line the basis functions are the box's cosines in
 * ascending wavenumber, so the wanted ones are the leading ra columns: U_B's
 * first ra columns and S's leading ra x ra block are exactly the basis the
 * rank ra would build (the Nystrom approximation of that basis), at no cost.
 * The rank in use follows the wanted rank when that grows (up to r) and when
 * it falls below 4/5 of the rank in use; the SPD surrogate keeps every function (its
 * bound delta is of the whole basis), and so does a 2-D box (functions
 * ordered by row, not by |q|). */
static PetscErrorCode RankInUse(SnapContact ct, Nystrom *ny)
{
  PetscInt  nax[2] = {1, 1}, kcap[2], rn;
  PetscReal qstar;

  PetscFunctionBegin;
  if (ct->spd || ct->m->dim != 1 || !ct->par.ny_trim) {
    ny->ra = ny->r;
    PetscFunctionReturn(0);
  }
  nax[0] = ny->hi[0] - ny->lo[0] + 1;
  PetscCall(BasisRank(ct, ny, nax, &rn, kcap, &qstar));
  rn = PetscMax(1, PetscMin(rn, ny->r));
  if (rn > ny->ra || 4 * ny->ra > 5 * rn) ny->ra = rn;
  ct->st.rank = ny->ra;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp_Nystrom(SnapContact ct)
{
  Nystrom         *ny = (Nystrom *)ct->data;
  SnapModel        m  = ct->m;
  const PetscInt   N = m->N, d = m->dim, n = m->Nside;
  PetscInt         nz = 0, lo[2] = {PETSC_MAX_INT, PETSC_MAX_INT}, hi[2] = {-1, -1};
  PetscBool        rebuild = PETSC_FALSE, refactor = PETSC_FALSE;
  const PetscInt64 applies = ny->applies;

  PetscFunctionBegin;
  ny->applies = 0;
  /* the interacting zone (V'' != 0) with its values, on every rank */
  PetscCall(PetscFree2(ny->sidx, ny->sval));
  PetscCall(SnapSpectralGatherSupport(m->sp, ct->cpc, &ny->nsup, &ny->sidx, &ny->sval));
  for (PetscInt t = 0; t < ny->nsup; t++) {
    const PetscInt i = ny->sidx[t], ix = d == 2 ? i % n : i, iy = d == 2 ? i / n : 0;
    nz++;
    lo[0] = PetscMin(lo[0], ix);
    hi[0] = PetscMax(hi[0], ix);
    lo[1] = PetscMin(lo[1], iy);
    hi[1] = PetscMax(hi[1], iy);
  }
  ct->st.zone_last = nz;
  ct->st.zone_max  = PetscMax(ct->st.zone_max, nz);
  if (!ny->decided && nz > 0) {
    /* once, at the first set-up with a zone (the widest contact of a static
     * solve or a pull): a zone this large a share of the cell leaves the grid
     * mean of V'' undiluted, and fourier is good enough at less cost (R0 = 1);
     * deciding once keeps such runs on fourier throughout, as before. The
     * exact operator (the DAE's) ignores the rule unless it was asked for:
     * refreshed at Newton iterates, nystrom beats fourier there too */
    ny->decided      = PETSC_TRUE;
    ny->fourier_only = nz > (ct->spd ? ct->par.ny_maxfrac : ct->par.ny_maxfrac_exact) * N ? PETSC_TRUE : PETSC_FALSE;
  }
  if (ny->fourier_only) {
    PetscCall(SnapContactFourierFallback(ct));
    ny->fallback = PETSC_TRUE;
    PetscFunctionReturn(0);
  }
  ny->fallback = PETSC_FALSE;
  if (nz == 0) {
    ny->nz       = 0;
    ny->factored = PETSC_TRUE;
    for (PetscInt k = 0; k < ct->nm; k++) ny->afinv[k] = ct->ainv[k];
    PetscCall(SnapSpectralMeanValue(m->sp, ny->afinv, &ny->afinv0));
    PetscFunctionReturn(0);
  }
  /* the box basis: rebuilt when the zone leaves the box, covers less than
   * half of it along an axis, or a(q) moved by more than aratio */
  if (!ny->basis_valid) rebuild = PETSC_TRUE;
  for (PetscInt a = 0; a < d && !rebuild; a++)
    if (lo[a] < ny->lo[a] || hi[a] > ny->hi[a] || 2 * (hi[a] - lo[a] + 1) < ny->hi[a] - ny->lo[a] + 1) rebuild = PETSC_TRUE;
  if (!rebuild && ct->rebuild) rebuild = PETSC_TRUE;
  if (!rebuild) {
    PetscBool moved;
    PetscCall(SnapContactMultiplierMoved(ct, ny->af, &moved));
    if (moved) PetscCall(TryRescale(ct, ny, PETSC_FALSE, &rebuild));
    else if (ct->refreshing) {
      /* a refresh takes a free rescale to the current a(q) (IDA's alpha moves
       * at every step, within aratio most of the time: the Fourier stage and
       * the zone's G of a stale alpha cost Krylov iterations), also where
       * the new a(q) would want a few more basis functions (a smaller
       * alpha: a rebuild follows the usual rule when a moved beyond aratio);
       * where a(q) moved non-uniformly the basis of a nearby a(q) is kept */
      PetscBool changed, rb;
      PetscCall(SnapContactMultiplierChanged(ct, ny->af, &changed));
      if (changed) PetscCall(TryRescale(ct, ny, PETSC_TRUE, &rb));
    }
  }
  if (rebuild) {
    const PetscInt nside = d == 2 ? n : N;
    for (PetscInt a = 0; a < d; a++) { /* margin: a tenth of the width, at least 4 points, each side */
      const PetscInt w = hi[a] - lo[a] + 1, mg = PetscMax(4, w / 10);
      ny->lo[a] = PetscMax(0, lo[a] - mg);
      ny->hi[a] = PetscMin(nside - 1, hi[a] + mg);
    }
    PetscCall(BuildBasis(ct, ny));
  }
  if (rebuild || !ny->factored) refactor = PETSC_TRUE;
  else PetscCall(SnapContactFactorsStale(ct, ny->af, applies, &refactor));
  if (!refactor && PetscAbsInt(nz - ny->nz) > PetscMax(nz, ny->nz) / 10) refactor = PETSC_TRUE;
  if (!refactor) PetscFunctionReturn(0);
  if (nz > ny->nzmax || !ny->zrow) {
    PetscCall(PetscFree3(ny->zrow, ny->zidx, ny->cz));
    PetscCall(PetscFree2(ny->t, ny->zw));
    PetscCall(PetscMalloc3(nz, &ny->zrow, nz, &ny->zidx, nz, &ny->cz));
    PetscCall(PetscMalloc2(nz, &ny->t, nz, &ny->zw));
    ny->nzmax = 0; /* Uz reallocated in Factorise */
  }
  ny->nz = 0;
  for (PetscInt t = 0; t < ny->nsup; t++) {
    const PetscInt  i = ny->sidx[t], ix = d == 2 ? i % n : i, iy = d == 2 ? i / n : 0;
    const PetscReal c = ny->sval[t];
    ny->zidx[ny->nz]  = i;
    ny->zrow[ny->nz]  = (iy - (d == 2 ? ny->lo[1] : 0)) * (ny->hi[0] - ny->lo[0] + 1) + (ix - ny->lo[0]); /* row in the box */
    ny->cz[ny->nz]    = ct->spd ? c / (1.0 + ny->delta * c) : c;                                          /* SPD: C_d (ResidualBound) */
    ny->nz++;
  }
  PetscCall(RankInUse(ct, ny));
  PetscCall(Factorise(ct, ny));
  PetscFunctionReturn(0);
}

/* v_k = (U^T t)_k for k0 <= k < r, the float basis accumulated in double,
 * from the row-major copy: for each zone point j, v += t_j U_j (U_j its row
 * of r floats). Each v_k is the sum over j in point order, a product and an
 * add per term, so the numbers are those of the column-by-column dot
 * products of session 12 (chains of scalar adds: R0 = 8 static, 18 % of the
 * run in ZoneSolve), but the loop over k is a vector loop. The baseline form
 * and the tail of the AVX2 one below. */
static void ZoneProductTRows(PetscInt nz, PetscInt k0, PetscInt r, const float *Ur, const PetscReal *t, PetscReal *v)
{
  for (PetscInt k = k0; k < r; k++) v[k] = 0;
  for (PetscInt j = 0; j < nz && k0 < r; j++) {
    const float    *u  = Ur + (size_t)j * (size_t)r;
    const PetscReal tj = t[j];
    for (PetscInt k = k0; k < r; k++) v[k] = v[k] + u[k] * tj;
  }
}

#ifdef SNAP_SIMD_X86
#include <immintrin.h>
/* The AVX2 form: sixteen entries of v in four registers over every point (v
 * no longer loaded and stored per point), then four, then the rest as
 * above. v_k + u_jk t_j per term (an add of the product: AVX2 without FMA),
 * in point order from 0: the same numbers. GCC's vector extensions split
 * the float-to-double conversions here, hence the intrinsics. */
__attribute__((target("avx2"))) static void ZoneProductTAVX2(PetscInt nz, PetscInt r, const float *Ur, const PetscReal *t, PetscReal *v)
{
  PetscInt k0 = 0;
  for (; k0 + 16 <= r; k0 += 16) {
    __m256d a0 = _mm256_setzero_pd(), a1 = a0, a2 = a0, a3 = a0;
    for (PetscInt j = 0; j < nz; j++) {
      const float  *u  = Ur + (size_t)j * (size_t)r + k0;
      const __m256d tj = _mm256_set1_pd(t[j]);
      a0               = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(u)), tj));
      a1               = _mm256_add_pd(a1, _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(u + 4)), tj));
      a2               = _mm256_add_pd(a2, _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(u + 8)), tj));
      a3               = _mm256_add_pd(a3, _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(u + 12)), tj));
    }
    _mm256_storeu_pd(v + k0, a0);
    _mm256_storeu_pd(v + k0 + 4, a1);
    _mm256_storeu_pd(v + k0 + 8, a2);
    _mm256_storeu_pd(v + k0 + 12, a3);
  }
  for (; k0 + 4 <= r; k0 += 4) {
    __m256d a0 = _mm256_setzero_pd();
    for (PetscInt j = 0; j < nz; j++)
      a0 = _mm256_add_pd(a0, _mm256_mul_pd(_mm256_cvtps_pd(_mm_loadu_ps(Ur + (size_t)j * (size_t)r + k0)), _mm256_set1_pd(t[j])));
    _mm256_storeu_pd(v + k0, a0);
  }
  ZoneProductTRows(nz, k0, r, Ur, t, v);
}
#endif

static void ZoneProductT(PetscInt nz, PetscInt r, const float *Ur, const PetscReal *t, PetscReal *v)
{
#ifdef SNAP_SIMD_X86
  static int avx2 = -1;
  if (avx2 < 0) avx2 = __builtin_cpu_supports("avx2") ? 1 : 0;
  if (avx2) {
    ZoneProductTAVX2(nz, r, Ur, t, v);
    return;
  }
#endif
  ZoneProductTRows(nz, 0, r, Ur, t, v);
}

/* t -= C (U v): w = U v by four columns at a time (w, nz doubles, in cache),
 * then t_j -= c_j w_j */
SNAP_SIMD_CLONES static void ZoneProductC(PetscInt nz, PetscInt r, const float *U, const PetscReal *c, const PetscReal *v, PetscReal *w, PetscReal *t)
{
  PetscInt k = 0;
  for (PetscInt j = 0; j < nz; j++) w[j] = 0;
  for (; k + 4 <= r; k += 4) {
    const float    *u0 = U + (size_t)k * nz, *u1 = u0 + nz, *u2 = u1 + nz, *u3 = u2 + nz;
    const PetscReal v0 = v[k], v1 = v[k + 1], v2 = v[k + 2], v3 = v[k + 3];
    for (PetscInt j = 0; j < nz; j++) w[j] += ((u0[j] * v0 + u1[j] * v1) + (u2[j] * v2 + u3[j] * v3));
  }
  for (; k < r; k++) {
    const float    *u0 = U + (size_t)k * nz;
    const PetscReal v0 = v[k];
    for (PetscInt j = 0; j < nz; j++) w[j] += u0[j] * v0;
  }
  for (PetscInt j = 0; j < nz; j++) t[j] -= c[j] * w[j];
}

/* The zone solve in place: t -> w = t - C U T^-1 U^T t */
static PetscErrorCode ZoneSolve(SnapContact ct, PetscReal *t)
{
  Nystrom          *ny  = (Nystrom *)ct->data;
  const PetscInt    nz  = ny->nz;
  const PetscScalar one = 1.0, zero = 0.0;
  PetscBLASInt      bz, br, inc = 1;

  PetscFunctionBegin;
  PetscCall(PetscBLASIntCast(nz, &bz));
  PetscCall(PetscBLASIntCast(ny->ra, &br));
  if (ny->single) ZoneProductT(nz, ny->ra, ny->Uzr, t, ny->v); /* v = U^T t (U as built) */
  else PetscCallBLAS("BLASgemv", BLASgemv_("T", &bz, &br, &one, ny->Uzd, &bz, t, &inc, &zero, ny->v, &inc));
  for (PetscInt k = 0; k < ny->ra; k++) ny->v[k] *= ny->s; /* the basis in use is s U */
  PetscCall(SnapLUSolve(ny->ra, ny->T, ny->piv, ny->v));
  for (PetscInt k = 0; k < ny->ra; k++) ny->v[k] *= ny->s;
  if (ny->single) ZoneProductC(nz, ny->ra, ny->Uzf, ny->cz, ny->v, ny->zw, t); /* t -= C U v */
  else {
    PetscCallBLAS("BLASgemv", BLASgemv_("N", &bz, &br, &one, ny->Uzd, &bz, ny->v, &inc, &zero, ny->zw, &inc));
    for (PetscInt j = 0; j < nz; j++) t[j] -= ny->cz[j] * ny->zw[j];
  }
  PetscFunctionReturn(0);
}

/* y -= K~^-1 E_Z w,  w = t - C U T^-1 U^T t,  t = C (y_Z - shift) */
static PetscErrorCode ZoneCorrect(SnapContact ct, Nystrom *ny, PetscReal shift, Vec y)
{
  const PetscInt nz = ny->nz;

  PetscFunctionBegin;
  PetscCall(SnapSpectralGatherIndices(ct->m->sp, y, nz, ny->zidx, ny->t)); /* y on the zone */
  for (PetscInt j = 0; j < nz; j++) ny->t[j] = ny->cz[j] * (ny->t[j] - shift);
  PetscCall(ZoneSolve(ct, ny->t));
  PetscCall(SnapContactZoneCorrect(ct, nz, ny->zidx, ny->t, ny->kfinv, ny->e, ny->yv, y));
  PetscFunctionReturn(0);
}

/* On mode-space coefficients (the static minimiser): one FFT pair, not three */
static PetscErrorCode ApplyModes_Nystrom(SnapContact ct, Vec rh, Vec yh)
{
  Nystrom *ny = (Nystrom *)ct->data;

  PetscFunctionBegin;
  ny->applies++;
  if (ny->fallback) {
    PetscCall(SnapSpectralModeScale(ct->m->sp, ct->finv, PETSC_FALSE, rh, yh));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapContactZoneApplyModes(ct, rh, yh, ny->afinv, ny->kfinv, ny->spd_f && !ct->unprojected ? PETSC_TRUE : PETSC_FALSE, ny->nz, ny->zidx,
                                      ny->cz, ny->t, ZoneSolve, ny->e, ny->yv));
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply_Nystrom(SnapContact ct, Vec r, Vec y)
{
  Nystrom  *ny    = (Nystrom *)ct->data;
  PetscReal shift = 0;

  PetscFunctionBegin;
  ny->applies++;
  if (ny->fallback) {
    PetscCall(SnapSpectralApply(ct->m->sp, ct->finv, r, y));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapSpectralApply(ct->m->sp, ny->afinv, r, y));
  if (ny->nz == 0) PetscFunctionReturn(0);
  if (ny->spd_f && !ct->unprojected) { /* symmetric surrogate: the zone sees K~^-1 r = y - <r>/a(0) (woodbury.c) */
    PetscScalar rsum;
    PetscCall(VecSum(r, &rsum));
    shift = PetscRealPart(rsum) / (PetscReal)ct->m->N * ny->afinv0;
  }
  PetscCall(ZoneCorrect(ct, ny, shift, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode Apply2_Nystrom(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y)
{
  Nystrom *ny = (Nystrom *)ct->data;

  PetscFunctionBegin;
  PetscCheck(!ny->spd_f, PETSC_COMM_SELF, PETSC_ERR_SUP, "contact preconditioner (nystrom): fused apply of the SPD surrogate");
  ny->applies++;
  if (ny->fallback) {
    for (PetscInt k = 0; k < ct->nm; k++) ct->mbuf[k] = -ct->finv[k] * m2[k];
    PetscCall(SnapSpectralApply2(ct->m->sp, ct->finv, r, ct->mbuf, x2, y));
    PetscFunctionReturn(0);
  }
  for (PetscInt k = 0; k < ct->nm; k++) ct->mbuf[k] = -ny->afinv[k] * m2[k];
  PetscCall(SnapSpectralApply2(ct->m->sp, ny->afinv, r, ct->mbuf, x2, y));
  if (ny->nz == 0) PetscFunctionReturn(0);
  PetscCall(ZoneCorrect(ct, ny, 0.0, y));
  PetscFunctionReturn(0);
}

/* A refresh recomputes the reduced matrix's changed blocks, n_Z r^2
 * multiply-adds at most (the cohesive zone's curvature changes in every
 * Newton iteration, and so does the contact core's where g > 0), and
 * refactorises it (r^3/3). */
static PetscErrorCode RefreshCost_Nystrom(SnapContact ct, PetscReal *cost)
{
  Nystrom        *ny = (Nystrom *)ct->data;
  const PetscReal N = (PetscReal)ct->m->N, r = (PetscReal)ny->ra;

  PetscFunctionBegin;
  *cost = PETSC_MAX_REAL;
  if (ny->fallback || ny->fourier_only || !ny->factored || ny->nz == 0 || ct->spd) PetscFunctionReturn(0);
  *cost = ((PetscReal)ny->nz * r * r + r * r * r / 3.0) / (N * PetscLog2Real(N));
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_Nystrom(SnapContact ct)
{
  Nystrom *ny = (Nystrom *)ct->data;

  PetscFunctionBegin;
  PetscCall(PetscFree3(ny->bidx, ny->UB, ny->S));
  PetscCall(PetscFree3(ny->T, ny->piv, ny->v));
  PetscCall(PetscFree3(ny->zrow, ny->zidx, ny->cz));
  PetscCall(PetscFree2(ny->t, ny->zw));
  PetscCall(PetscFree2(ny->Uzf, ny->Uzr));
  PetscCall(PetscFree(ny->Uzd));
  PetscCall(PetscFree3(ny->Mb, ny->boff, ny->boffc));
  PetscCall(PetscFree2(ny->zrowc, ny->czc));
  PetscCall(PetscFree3(ny->af, ny->afinv, ny->kfinv));
  PetscCall(PetscFree2(ny->sidx, ny->sval));
  PetscCall(VecDestroy(&ny->e));
  PetscCall(VecDestroy(&ny->yv));
  PetscCall(PetscFree(ct->data));
  PetscFunctionReturn(0);
}

/* The scalars of the preconditioner's state (SnapContactCheckpoint). */
typedef struct {
  PetscInt   lo[2], hi[2], nb, r, ra, nz, nzmax, nzcap;
  PetscReal  delta, afinv0, s;
  PetscBool  basis_valid, factored, fallback, spd_f, decided, fourier_only, single;
  PetscInt64 applies;
} NystromState;

/* Checkpoint: the box basis (U_B, S and the multiplier it was built for),
 * the zone factors (U in the precision in use, the LU of T with its pivots), the once-per-run
 * fourier decision and the reuse counters: the set-ups after a restart then
 * reuse, rebuild and refactorise exactly as the uninterrupted run's. The data
 * are replicated on every rank (rank 0's are written, every rank reads). */
static PetscErrorCode Checkpoint_Nystrom(SnapContact ct, SnapCheckpoint ck)
{
  Nystrom        *ny   = (Nystrom *)ct->data;
  const PetscBool load = SnapCheckpointLoading(ck);
  NystromState    st;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&st, sizeof(st)));
  if (!load) {
    for (PetscInt a = 0; a < 2; a++) {
      st.lo[a] = ny->lo[a];
      st.hi[a] = ny->hi[a];
    }
    st.nb           = ny->bidx ? ny->nb : 0;
    st.r            = ny->bidx ? ny->r : 0;
    st.ra           = ny->bidx ? ny->ra : 0;
    st.nz           = ny->nz;
    st.nzmax        = ny->nzmax;
    st.nzcap        = ny->zrow ? PetscMax(ny->nz, ny->nzmax) : 0; /* the zone arrays hold at least this many */
    st.delta        = ny->delta;
    st.afinv0       = ny->afinv0;
    st.s            = ny->s;
    st.basis_valid  = ny->basis_valid;
    st.factored     = ny->factored;
    st.fallback     = ny->fallback;
    st.spd_f        = ny->spd_f;
    st.decided      = ny->decided;
    st.fourier_only = ny->fourier_only;
    st.applies      = ny->applies;
    st.single       = ny->single;
  }
  PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.state", sizeof(st), &st));
  if (load) {
    PetscCheck(st.single == ny->single, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "checkpoint: its nystrom preconditioner kept the zone basis in %s precision; restart with -contact_nystrom_single %s",
               st.single ? "single" : "double", st.single ? "true" : "false");
    for (PetscInt a = 0; a < 2; a++) {
      ny->lo[a] = st.lo[a];
      ny->hi[a] = st.hi[a];
    }
    ny->nb           = st.nb;
    ny->r            = st.r;
    ny->ra           = st.ra;
    ny->nz           = st.nz;
    ny->nzmax        = st.nzmax;
    ny->delta        = st.delta;
    ny->afinv0       = st.afinv0;
    ny->s            = st.s;
    ny->basis_valid  = st.basis_valid;
    ny->factored     = st.factored;
    ny->fallback     = st.fallback;
    ny->spd_f        = st.spd_f;
    ny->decided      = st.decided;
    ny->fourier_only = st.fourier_only;
    ny->applies      = st.applies;
    /* the arrays, as BuildBasis, SetUp_Nystrom and Factorise allocate them */
    PetscCall(PetscFree3(ny->bidx, ny->UB, ny->S));
    PetscCall(PetscFree3(ny->T, ny->piv, ny->v));
    PetscCall(PetscFree3(ny->zrow, ny->zidx, ny->cz));
    PetscCall(PetscFree2(ny->t, ny->zw));
    PetscCall(PetscFree2(ny->Uzf, ny->Uzr));
    PetscCall(PetscFree(ny->Uzd));
    if (st.nb > 0) {
      PetscCall(PetscMalloc3(st.nb, &ny->bidx, (size_t)st.nb * (size_t)st.r, &ny->UB, (size_t)st.r * (size_t)st.r, &ny->S));
      PetscCall(PetscMalloc3((size_t)st.r * (size_t)st.r, &ny->T, st.r, &ny->piv, st.r, &ny->v));
      PetscCall(BlocksAlloc(ny)); /* nothing cached: the next factorisation computes every block, the same numbers */
    }
    if (st.nzcap > 0) {
      PetscCall(PetscMalloc3(st.nzcap, &ny->zrow, st.nzcap, &ny->zidx, st.nzcap, &ny->cz));
      PetscCall(PetscMalloc2(st.nzcap, &ny->t, st.nzcap, &ny->zw));
    }
    if (st.nzmax > 0 && ny->single) PetscCall(PetscMalloc2((size_t)st.nzmax * (size_t)st.r, &ny->Uzf, (size_t)st.nzmax * (size_t)st.r, &ny->Uzr));
    if (st.nzmax > 0 && !ny->single) PetscCall(PetscMalloc1((size_t)st.nzmax * (size_t)st.r, &ny->Uzd));
  }
  /* (the zone's box rows are computed from lo/hi; the support is gathered afresh at every set-up) */
  PetscCall(SnapCheckpointModes(ck, "contact.nystrom.af", ct->m->sp, ny->af)); /* local modes in 2-D */
  PetscCall(SnapCheckpointModes(ck, "contact.nystrom.afinv", ct->m->sp, ny->afinv));
  PetscCall(SnapCheckpointModes(ck, "contact.nystrom.kfinv", ct->m->sp, ny->kfinv));
  if (st.nb > 0) {
    const size_t r = (size_t)st.r;
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.bidx", (size_t)st.nb * sizeof(PetscInt), ny->bidx));
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.UB", (size_t)st.nb * r * sizeof(PetscReal), ny->UB));
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.S", r * r * sizeof(PetscReal), ny->S));
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.T", (size_t)st.ra * (size_t)st.ra * sizeof(PetscReal), ny->T)); /* the LU in use: ra x ra */
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.piv", (size_t)st.ra * sizeof(PetscBLASInt), ny->piv));
  }
  if (st.nzcap > 0) { /* the zone of the last factorisation (nz points; the capacity may be larger) */
    const size_t nz = (size_t)PetscMin(st.nz, st.nzcap);
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.zrow", nz * sizeof(PetscInt), ny->zrow));
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.zidx", nz * sizeof(PetscInt), ny->zidx));
    PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.cz", nz * sizeof(PetscReal), ny->cz));
  }
  if (st.nzmax > 0) { /* nz x ra (the columns in use), leading dimension nz */
    const size_t nzr = (size_t)PetscMin(st.nz, st.nzmax) * (size_t)st.ra;
    if (ny->single) {
      PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.Uzf", nzr * sizeof(float), ny->Uzf));
      if (load) RowMajor(PetscMin(st.nz, st.nzmax), st.ra, ny->Uzf, ny->Uzr); /* not stored: the same numbers */
    } else PetscCall(SnapCheckpointBytes(ck, "contact.nystrom.Uzd", nzr * sizeof(PetscReal), ny->Uzd));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapContactPCCreate_Nystrom(SnapContact ct)
{
  Nystrom *ny;

  PetscFunctionBegin;
  PetscCall(PetscNew(&ny));
  ny->eps    = ct->par.ny_eps;
  ny->rmax   = ct->par.ny_rmax;
  ny->single = ct->par.ny_single;
  PetscCall(PetscMalloc3(ct->nm, &ny->af, ct->nm, &ny->afinv, ct->nm, &ny->kfinv));
  PetscCall(SnapModelCreateVec(ct->m, &ny->e));
  PetscCall(SnapModelCreateVec(ct->m, &ny->yv));
  ct->data             = ny;
  ct->ops.setup        = SetUp_Nystrom;
  ct->ops.apply        = Apply_Nystrom;
  ct->ops.apply2       = Apply2_Nystrom;
  ct->ops.apply_modes  = ApplyModes_Nystrom;
  ct->ops.destroy      = Destroy_Nystrom;
  ct->ops.checkpoint   = Checkpoint_Nystrom;
  ct->ops.refresh_cost = RefreshCost_Nystrom;
  PetscFunctionReturn(0);
}
