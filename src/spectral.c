/* Spectral operator on a 1-D periodic grid (see include/snapoff/spectral.h).
 *
 * The transform is FFTW's r2c/c2r pair on N points, planned once. On several
 * ranks the distributed field is gathered on every rank (VecScatter to all),
 * transformed redundantly, and each rank keeps its own slice of the result:
 * the result is bit-identical to the one-rank result, which is what the MPI
 * test checks. */
#include <petscvec.h>
#include <complex.h> /* before fftw3.h: fftw_complex is then C99 double _Complex */
#include <fftw3.h>
#include <snapoff/spectral.h>

static PetscLogEvent SnapSpectralEvent = 0;

struct _p_SnapSpectral {
  MPI_Comm       comm;
  PetscMPIInt    size;
  PetscInt       N, nmodes, rstart, nlocal;
  PetscReal      L;
  PetscReal     *qabs;
  double        *rbuf;
  fftw_complex  *cbuf;
  fftw_plan      fwd, bwd;
  Vec            layout; /* template distributed Vec */
  Vec            full;   /* gathered copy (only when size > 1) */
  VecScatter     toall;
  PetscInt64     pairs;
  PetscLogEvent  event;
};

PetscErrorCode SnapSpectralCreate(MPI_Comm comm, PetscInt N, PetscReal L, SnapSpectral *out)
{
  SnapSpectral sp;
  PetscClassId cid;

  PetscFunctionBegin;
  PetscCheck(N >= 4 && N % 2 == 0, comm, PETSC_ERR_USER, "grid size N = %" PetscInt_FMT " must be even and >= 4", N);
  PetscCall(PetscNew(&sp));
  sp->comm   = comm;
  sp->N      = N;
  sp->L      = L;
  sp->nmodes = N / 2 + 1;
  PetscCallMPI(MPI_Comm_size(comm, &sp->size));
  PetscCall(PetscMalloc1(sp->nmodes, &sp->qabs));
  for (PetscInt k = 0; k < sp->nmodes; k++) sp->qabs[k] = 2.0 * PETSC_PI * (PetscReal)k / L;
  sp->rbuf = (double *)fftw_malloc(sizeof(double) * (size_t)N);
  sp->cbuf = (fftw_complex *)fftw_malloc(sizeof(fftw_complex) * (size_t)sp->nmodes);
  PetscCheck(sp->rbuf && sp->cbuf, PETSC_COMM_SELF, PETSC_ERR_MEM, "FFTW could not allocate buffers for N = %" PetscInt_FMT, N);
  /* FFTW_ESTIMATE: planning is instant and, for power-of-two N, the plan is as
   * fast as a measured one within a few per cent (bench/bench_spectral). */
  sp->fwd = fftw_plan_dft_r2c_1d((int)N, sp->rbuf, sp->cbuf, FFTW_ESTIMATE);
  sp->bwd = fftw_plan_dft_c2r_1d((int)N, sp->cbuf, sp->rbuf, FFTW_ESTIMATE);
  PetscCheck(sp->fwd && sp->bwd, PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW could not plan a transform of size %" PetscInt_FMT, N);
  PetscCall(VecCreateMPI(comm, PETSC_DECIDE, N, &sp->layout));
  PetscCall(VecGetOwnershipRange(sp->layout, &sp->rstart, NULL));
  PetscCall(VecGetLocalSize(sp->layout, &sp->nlocal));
  if (sp->size > 1) PetscCall(VecScatterCreateToAll(sp->layout, &sp->toall, &sp->full));
  if (!SnapSpectralEvent) {
    PetscCall(PetscClassIdRegister("SnapSpectral", &cid));
    PetscCall(PetscLogEventRegister("SnapFFTPair", cid, &SnapSpectralEvent));
  }
  sp->event = SnapSpectralEvent;
  *out = sp;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralDestroy(SnapSpectral *sp)
{
  PetscFunctionBegin;
  if (!*sp) PetscFunctionReturn(0);
  fftw_destroy_plan((*sp)->fwd);
  fftw_destroy_plan((*sp)->bwd);
  fftw_free((*sp)->rbuf);
  fftw_free((*sp)->cbuf);
  PetscCall(PetscFree((*sp)->qabs));
  PetscCall(VecDestroy(&(*sp)->layout));
  PetscCall(VecDestroy(&(*sp)->full));
  PetscCall(VecScatterDestroy(&(*sp)->toall));
  PetscCall(PetscFree(*sp));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralCreateVec(SnapSpectral sp, Vec *v)
{
  PetscFunctionBegin;
  PetscCall(VecDuplicate(sp->layout, v));
  PetscFunctionReturn(0);
}

PetscInt         SnapSpectralNumModes(SnapSpectral sp) { return sp->nmodes; }
const PetscReal *SnapSpectralAbsQ(SnapSpectral sp) { return sp->qabs; }
PetscInt64       SnapSpectralPairs(SnapSpectral sp) { return sp->pairs; }
PetscInt         SnapSpectralN(SnapSpectral sp) { return sp->N; }
PetscReal        SnapSpectralL(SnapSpectral sp) { return sp->L; }

PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full)
{
  const PetscScalar *xa;

  PetscFunctionBegin;
  if (sp->size == 1) {
    PetscCall(VecGetArrayRead(x, &xa));
    PetscCall(PetscArraycpy(full, xa, sp->N));
    PetscCall(VecRestoreArrayRead(x, &xa));
  } else {
    PetscCall(VecScatterBegin(sp->toall, x, sp->full, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(sp->toall, x, sp->full, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(sp->full, &xa));
    PetscCall(PetscArraycpy(full, xa, sp->N));
    PetscCall(VecRestoreArrayRead(sp->full, &xa));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralApply(SnapSpectral sp, const PetscReal *mult, Vec x, Vec y)
{
  PetscScalar       *ya;
  const double       inv = 1.0 / (double)sp->N;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  PetscCall(SnapSpectralGather(sp, x, sp->rbuf));
  fftw_execute(sp->fwd);
  for (PetscInt k = 0; k < sp->nmodes; k++) sp->cbuf[k] *= mult[k] * inv;
  fftw_execute(sp->bwd);
  PetscCall(VecGetArray(y, &ya));
  PetscCall(PetscArraycpy(ya, sp->rbuf + sp->rstart, sp->nlocal));
  PetscCall(VecRestoreArray(y, &ya));
  sp->pairs++;
  PetscCall(PetscLogFlops(5.0 * sp->N * PetscLog2Real((PetscReal)sp->N) + 2.0 * sp->nmodes));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
