/* Coarse-space correction for the contact problem (see include/snapoff/deflation.h). */
#include <snapoff/deflation.h>
#include <petscblaslapack.h>

struct _p_SnapDeflation {
  SnapModel     m;
  PetscInt      p;     /* hat half-width in grid spacings */
  PetscInt      nc;    /* number of coarse functions */
  PetscInt      i0;    /* grid index of the first hat's centre */
  PetscInt      ncmax; /* allocated */
  PetscScalar  *E;     /* LU factors, nc x nc, column major */
  PetscBLASInt *piv;
  PetscReal    *zr, *full, *cfull, *w, *T;
  Vec           z0, y0;
};

PetscErrorCode SnapDeflationCreate(SnapModel m, PetscInt p, SnapDeflation *out)
{
  SnapDeflation d;

  PetscFunctionBegin;
  PetscCheck(p >= 1, PETSC_COMM_WORLD, PETSC_ERR_USER, "coarse hat half-width must be >= 1 grid spacing, got %" PetscInt_FMT, p);
  PetscCall(PetscNew(&d));
  d->m = m;
  d->p = p;
  PetscCall(PetscMalloc2(m->N, &d->full, m->N, &d->cfull));
  PetscCall(SnapModelCreateVec(m, &d->z0));
  PetscCall(SnapModelCreateVec(m, &d->y0));
  *out = d;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDeflationDestroy(SnapDeflation *dfl)
{
  SnapDeflation d = *dfl;

  PetscFunctionBegin;
  if (!d) PetscFunctionReturn(0);
  PetscCall(PetscFree2(d->full, d->cfull));
  PetscCall(PetscFree(d->E));
  PetscCall(PetscFree(d->piv));
  PetscCall(PetscFree3(d->zr, d->w, d->T));
  PetscCall(VecDestroy(&d->z0));
  PetscCall(VecDestroy(&d->y0));
  PetscCall(PetscFree(*dfl));
  PetscFunctionReturn(0);
}

PetscInt SnapDeflationSize(SnapDeflation d) { return d->nc; }

static inline PetscReal Hat(PetscInt k, PetscInt p) { return 1.0 - (PetscReal)PetscAbsInt(k) / (PetscReal)p; }

static inline PetscInt Wrap(PetscInt i, PetscInt N) { return ((i % N) + N) % N; }

PetscErrorCode SnapDeflationSetup(SnapDeflation d, Vec c, const PetscReal *kmult, PetscReal shift)
{
  SnapModel      m = d->m;
  const PetscInt N = m->N, p = d->p;
  PetscInt       lo = -1, hi = -1, nc;
  PetscScalar   *za;
  PetscBLASInt   n, info;

  PetscFunctionBegin;
  PetscCall(SnapSpectralGather(m->sp, c, d->cfull));
  for (PetscInt i = 0; i < N; i++)
    if (d->cfull[i] != 0.0) { /* the interacting zone: V'' vanishes exactly where g >= gc */
      if (lo < 0) lo = i;
      hi = i;
    }
  if (lo < 0) {
    d->nc = 0;
    PetscFunctionReturn(0);
  }
  /* zone [lo, hi] plus a margin of two hats, centres on multiples of p */
  lo = PetscMax(lo - 2 * p, 0);
  hi = PetscMin(hi + 2 * p, N - 1);
  lo = (lo / p) * p;
  nc = (hi - lo) / p + 1;
  if (nc * p >= N - p) nc = N / p - 1; /* zone covers (nearly) the cell: no wrap-around overlap */
  d->i0 = lo;
  d->nc = nc;
  if (nc > d->ncmax) {
    PetscCall(PetscFree(d->E));
    PetscCall(PetscFree(d->piv));
    PetscCall(PetscFree3(d->zr, d->w, d->T));
    PetscCall(PetscMalloc1(nc * nc, &d->E));
    PetscCall(PetscMalloc1(nc, &d->piv));
    PetscCall(PetscMalloc3(nc, &d->zr, nc, &d->w, nc, &d->T));
    d->ncmax = nc;
  }
  /* Toeplitz part: T[s] = z_0 . K z_s, from y0 = K z_0 (z_0 centred at index 0) */
  PetscCall(VecSet(d->z0, 0.0));
  PetscCall(VecGetArray(d->z0, &za));
  for (PetscInt k = -p + 1; k < p; k++) {
    PetscInt i = Wrap(k, N) - m->rstart;
    if (i >= 0 && i < m->nlocal) za[i] = Hat(k, p);
  }
  PetscCall(VecRestoreArray(d->z0, &za));
  PetscCall(SnapSpectralApply(m->sp, kmult, d->z0, d->y0));
  PetscCall(SnapSpectralGather(m->sp, d->y0, d->full));
  for (PetscInt s = 0; s < nc; s++) {
    PetscReal t = 0;
    for (PetscInt k = -p + 1; k < p; k++) t += Hat(k, p) * d->full[Wrap(k - s * p, N)];
    d->T[s] = t;
  }
  for (PetscInt j = 0; j < nc; j++)
    for (PetscInt i = 0; i < nc; i++) d->E[i + j * nc] = d->T[PetscAbsInt(i - j)];
  /* The q = 0 row of kmult (k0) makes K z_j carry k0 <z_j>; it is already in T.
   * Local part D = diag(c) + shift, banded, and the rank-one -(1/N) 1 c^T. */
  for (PetscInt j = 0; j < nc; j++) {
    PetscReal tj = 0;
    for (PetscInt k = -p + 1; k < p; k++) tj += d->cfull[Wrap(d->i0 + j * p + k, N)] * Hat(k, p);
    d->w[j] = tj; /* c^T z_j */
    for (PetscInt i = PetscMax(j - 1, 0); i <= PetscMin(j + 1, nc - 1); i++) {
      PetscReal e = 0;
      for (PetscInt k = -p + 1; k < p; k++) {
        PetscInt ki = j * p + k - i * p; /* offset of the point relative to hat i */
        if (ki <= -p || ki >= p) continue;
        e += Hat(k, p) * Hat(ki, p) * (d->cfull[Wrap(d->i0 + j * p + k, N)] + shift);
      }
      d->E[i + j * nc] += e;
    }
  }
  for (PetscInt j = 0; j < nc; j++)
    for (PetscInt i = 0; i < nc; i++) d->E[i + j * nc] -= (PetscReal)p * d->w[j] / (PetscReal)N;
  PetscCall(PetscBLASIntCast(nc, &n));
  PetscCallBLAS("LAPACKgetrf", LAPACKgetrf_(&n, &n, d->E, &n, d->piv, &info));
  PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "coarse matrix of the contact preconditioner is singular (LAPACK getrf info %d)", (int)info);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapDeflationApply(SnapDeflation d, Vec r, Vec y)
{
  SnapModel      m = d->m;
  const PetscInt N = m->N, p = d->p, nc = d->nc;
  PetscScalar   *ya;
  PetscBLASInt   n, one = 1, info;

  PetscFunctionBegin;
  if (!nc) {
    PetscCall(VecSet(y, 0.0));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapSpectralGather(m->sp, r, d->full));
  for (PetscInt j = 0; j < nc; j++) {
    PetscReal t = 0;
    for (PetscInt k = -p + 1; k < p; k++) t += Hat(k, p) * d->full[Wrap(d->i0 + j * p + k, N)];
    d->zr[j] = t;
  }
  PetscCall(PetscBLASIntCast(nc, &n));
  PetscCallBLAS("LAPACKgetrs", LAPACKgetrs_("N", &n, &one, d->E, &n, d->piv, d->zr, &n, &info));
  PetscCheck(info == 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "LAPACK getrs info %d", (int)info);
  PetscCall(VecSet(y, 0.0));
  PetscCall(VecGetArray(y, &ya));
  for (PetscInt j = 0; j < nc; j++)
    for (PetscInt k = -p + 1; k < p; k++) {
      PetscInt i = Wrap(d->i0 + j * p + k, N) - m->rstart;
      if (i >= 0 && i < m->nlocal) ya[i] += Hat(k, p) * d->zr[j];
    }
  PetscCall(VecRestoreArray(y, &ya));
  PetscFunctionReturn(0);
}
