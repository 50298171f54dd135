/* The zone box's Green's matrix G_BB by small transforms (include/snapoff/
 * contact.h, nystrom; declared in contact_impl.h).
 *
 * G = K~^-1 is a periodic convolution with the kernel k~ = K~^-1 e_0, so on a
 * box B of n_x x n_y grid points (1-D: n_y = 1)
 *   (G_BB w)_i = sum_j k~(x_i - x_j) w_j,
 * a linear convolution that only needs k~ at the offsets |d| < n per axis.
 * Embedded in a 2n_x x 2n_y circulant (zero padding, the kernel at the
 * signed offsets) it costs one r2c/c2r pair of that size instead of a pair
 * over the whole cell, and it is exact up to rounding: at R0 = 64 the box
 * has 17000 points in a 262144-point cell, so the nystrom basis (r columns
 * G_BB w, r ~ 200) costs 200 pairs of 34000 points instead of 200 of 262144.
 * The kernel values are gathered once per build (one pair on the cell).
 *
 * Also Wᵀ x for the box's cosine basis W (the DCT-II functions, normalised):
 * FFTW's REDFT10 computes Y_k = 2 sum_i x_i cos(pi k (i + 1/2)/n) per axis,
 * so (Wᵀ x)_(kx, ky) = nrm Y/2^d. The plans are made with FFTW_ESTIMATE
 * (deterministic: the same algorithm on every run and rank; the data are
 * replicated on every rank). */
#include "contact_impl.h"
#include <complex.h>
#include <fftw3.h>

struct _p_SnapBoxConv {
  PetscInt      nax[2], M[2], dim; /* box points per axis, transform size per axis */
  double       *buf, *dbuf;        /* M[1] x M[0] reals; DCT buffer nax[1] x nax[0] */
  fftw_complex *cbuf, *kh;         /* M[1] x (M[0]/2 + 1) */
  fftw_plan     fwd, bwd, dct;
};

PetscBool SnapBoxConvWorthIt(SnapModel m, const PetscInt nax[2])
{
  const PetscReal box = (PetscReal)(2 * nax[0]) * (PetscReal)(m->dim == 2 ? 2 * nax[1] : 1);
  return box <= 0.5 * (PetscReal)m->N ? PETSC_TRUE : PETSC_FALSE; /* else the cell's own transform is as cheap */
}

PetscErrorCode SnapBoxConvCreate(SnapModel m, const PetscReal *kinv, const PetscInt nax[2], Vec e, Vec work, SnapBoxConv *out)
{
  SnapBoxConv    bc;
  const PetscInt d = m->dim, n = m->Nside;
  PetscInt       nk = 0, *kidx, nhalf;
  PetscReal     *kval;

  PetscFunctionBegin;
  PetscCall(PetscNew(&bc));
  bc->dim    = d;
  bc->nax[0] = nax[0];
  bc->nax[1] = d == 2 ? nax[1] : 1;
  bc->M[0]   = 2 * bc->nax[0];
  bc->M[1]   = d == 2 ? 2 * bc->nax[1] : 1;
  nhalf      = bc->M[0] / 2 + 1;
  bc->buf    = fftw_alloc_real((size_t)bc->M[0] * (size_t)bc->M[1]);
  bc->dbuf   = fftw_alloc_real((size_t)bc->nax[0] * (size_t)bc->nax[1]);
  bc->cbuf   = fftw_alloc_complex((size_t)nhalf * (size_t)bc->M[1]);
  bc->kh     = fftw_alloc_complex((size_t)nhalf * (size_t)bc->M[1]);
  PetscCheck(bc->buf && bc->dbuf && bc->cbuf && bc->kh, PETSC_COMM_SELF, PETSC_ERR_MEM, "box convolution: FFTW could not allocate buffers");
  if (d == 1) {
    bc->fwd = fftw_plan_dft_r2c_1d((int)bc->M[0], bc->buf, bc->cbuf, FFTW_ESTIMATE);
    bc->bwd = fftw_plan_dft_c2r_1d((int)bc->M[0], bc->cbuf, bc->buf, FFTW_ESTIMATE);
    bc->dct = fftw_plan_r2r_1d((int)bc->nax[0], bc->dbuf, bc->dbuf, FFTW_REDFT10, FFTW_ESTIMATE);
  } else {
    bc->fwd = fftw_plan_dft_r2c_2d((int)bc->M[1], (int)bc->M[0], bc->buf, bc->cbuf, FFTW_ESTIMATE);
    bc->bwd = fftw_plan_dft_c2r_2d((int)bc->M[1], (int)bc->M[0], bc->cbuf, bc->buf, FFTW_ESTIMATE);
    bc->dct = fftw_plan_r2r_2d((int)bc->nax[1], (int)bc->nax[0], bc->dbuf, bc->dbuf, FFTW_REDFT10, FFTW_REDFT10, FFTW_ESTIMATE);
  }
  PetscCheck(bc->fwd && bc->bwd && bc->dct, PETSC_COMM_SELF, PETSC_ERR_LIB, "box convolution: FFTW could not plan");
  /* the kernel k~ = K~^-1 e_0 on the cell (one pair), gathered at the offsets
   * |dx| < nax[0], |dy| < nax[1] (periodic grid indices, unique, ascending) */
  {
    PetscScalar *ea;
    PetscInt     lo0, hi0;
    PetscCall(VecSet(e, 0.0));
    PetscCall(VecGetOwnershipRange(e, &lo0, &hi0));
    PetscCall(VecGetArray(e, &ea));
    if (lo0 == 0 && hi0 > 0) ea[0] = 1.0;
    PetscCall(VecRestoreArray(e, &ea));
    PetscCall(SnapSpectralApply(m->sp, kinv, e, work));
  }
  {
    const PetscInt nx = bc->nax[0], ny = bc->nax[1], side = d == 2 ? n : m->N;
    PetscBool     *need;
    PetscCall(PetscCalloc1(m->N, &need));
    for (PetscInt dy = -(ny - 1); dy <= ny - 1; dy++)
      for (PetscInt dxo = -(nx - 1); dxo <= nx - 1; dxo++) {
        const PetscInt ix = ((dxo % side) + side) % side, iy = d == 2 ? ((dy % n) + n) % n : 0;
        need[iy * (d == 2 ? n : 0) + ix] = PETSC_TRUE;
      }
    for (PetscInt i = 0; i < m->N; i++) nk += need[i] ? 1 : 0;
    PetscCall(PetscMalloc2(nk, &kidx, nk, &kval));
    nk = 0;
    for (PetscInt i = 0; i < m->N; i++)
      if (need[i]) kidx[nk++] = i;
    PetscCall(PetscFree(need));
  }
  PetscCall(SnapSpectralGatherIndices(m->sp, work, nk, kidx, kval));
  {
    /* the circulant's first column: k~ at the signed offsets, zero in between */
    const PetscInt nx = bc->nax[0], ny = bc->nax[1], M0 = bc->M[0], M1 = bc->M[1], side = d == 2 ? n : m->N;
    const double   inv = 1.0 / ((double)M0 * (double)M1);
    for (PetscInt k = 0; k < M0 * M1; k++) bc->buf[k] = 0;
    for (PetscInt dy = -(ny - 1); dy <= ny - 1; dy++)
      for (PetscInt dxo = -(nx - 1); dxo <= nx - 1; dxo++) {
        const PetscInt ix = ((dxo % side) + side) % side, iy = d == 2 ? ((dy % n) + n) % n : 0, g = iy * (d == 2 ? n : 0) + ix;
        const PetscInt mx = (dxo + M0) % M0, my = d == 2 ? (dy + M1) % M1 : 0;
        PetscInt       lo = 0, hi = nk - 1;
        while (lo < hi) { /* kidx ascending: binary search */
          const PetscInt mid = (lo + hi) / 2;
          if (kidx[mid] < g) lo = mid + 1;
          else hi = mid;
        }
        bc->buf[my * M0 + mx] = kval[lo];
      }
    fftw_execute_dft_r2c(bc->fwd, bc->buf, bc->kh);
    for (PetscInt k = 0; k < nhalf * M1; k++) bc->kh[k] *= inv;
  }
  PetscCall(PetscFree2(kidx, kval));
  *out = bc;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapBoxConvApply(SnapBoxConv bc, const PetscReal *w, PetscReal *y)
{
  const PetscInt nx = bc->nax[0], ny = bc->nax[1], M0 = bc->M[0], M1 = bc->M[1], nh = M0 / 2 + 1;

  PetscFunctionBegin;
  for (PetscInt k = 0; k < M0 * M1; k++) bc->buf[k] = 0;
  for (PetscInt j = 0; j < ny; j++)
    for (PetscInt i = 0; i < nx; i++) bc->buf[j * M0 + i] = w[j * nx + i];
  fftw_execute_dft_r2c(bc->fwd, bc->buf, bc->cbuf);
  for (PetscInt k = 0; k < nh * M1; k++) bc->cbuf[k] *= bc->kh[k];
  fftw_execute_dft_c2r(bc->bwd, bc->cbuf, bc->buf);
  for (PetscInt j = 0; j < ny; j++)
    for (PetscInt i = 0; i < nx; i++) y[j * nx + i] = bc->buf[j * M0 + i];
  PetscCall(PetscLogFlops(5.0 * M0 * M1 * PetscLog2Real((PetscReal)(M0 * M1))));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapBoxConvDCT(SnapBoxConv bc, const PetscReal *x, PetscReal *Y)
{
  const PetscInt nb = bc->nax[0] * bc->nax[1];

  PetscFunctionBegin;
  for (PetscInt b = 0; b < nb; b++) bc->dbuf[b] = x[b];
  fftw_execute_r2r(bc->dct, bc->dbuf, bc->dbuf);
  for (PetscInt b = 0; b < nb; b++) Y[b] = bc->dbuf[b];
  PetscFunctionReturn(0);
}

PetscErrorCode SnapBoxConvDestroy(SnapBoxConv *bcp)
{
  SnapBoxConv bc = *bcp;

  PetscFunctionBegin;
  if (!bc) PetscFunctionReturn(0);
  fftw_destroy_plan(bc->fwd);
  fftw_destroy_plan(bc->bwd);
  fftw_destroy_plan(bc->dct);
  fftw_free(bc->buf);
  fftw_free(bc->dbuf);
  fftw_free(bc->cbuf);
  fftw_free(bc->kh);
  PetscCall(PetscFree(*bcp));
  PetscFunctionReturn(0);
}
