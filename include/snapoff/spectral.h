#pragma once
/* Spectral operator of the elastic half-space on a 1-D periodic grid.
 *
 * Convention (spec section 2): for each mode q = 2 pi n / L, n != 0,
 *     sigma~(q) = m(q) u~(q),
 * with m(q) a real, even multiplier, for the elastic half-space
 * m(q) = |q| E / 2. The field lives in a distributed PETSc Vec; the transform
 * is applied redundantly on every rank to the gathered field (a 1-D
 * transform of at most a few 10^5 points is cheaper to replicate than to
 * distribute: FFTW-MPI has no distributed 1-D r2c transform). FFTW plans are
 * made once, at creation, and reused for every application. */
#include <petscvec.h>

typedef struct _p_SnapSpectral *SnapSpectral;

/* Reads -fftw_measure (planner effort). */
PetscErrorCode SnapSpectralOptions(MPI_Comm comm, PetscBool *measure);
PetscErrorCode SnapSpectralCreate(MPI_Comm comm, PetscInt N, PetscReal L, SnapSpectral *sp);
PetscErrorCode SnapSpectralDestroy(SnapSpectral *sp);
/* A distributed Vec with this operator's layout. */
PetscErrorCode SnapSpectralCreateVec(SnapSpectral sp, Vec *v);
/* Number of non-redundant modes, N/2+1, and |q_k| for k = 0..N/2 [1/length]. */
PetscInt         SnapSpectralNumModes(SnapSpectral sp);
const PetscReal *SnapSpectralAbsQ(SnapSpectral sp);
/* y = F^-1 [ mult(k) F[x] ] for k = 0..N/2 (x and y may be the same Vec). */
PetscErrorCode SnapSpectralApply(SnapSpectral sp, const PetscReal *mult, Vec x, Vec y);
/* y = F^-1 [ m1(k) F[x1] + m2(k) F[x2] ]: two forward transforms and one
 * inverse (1.5 pairs) where two SnapSpectralApply calls would cost 2 pairs.
 * y may be x1 or x2. */
PetscErrorCode SnapSpectralApply2(SnapSpectral sp, const PetscReal *m1, Vec x1, const PetscReal *m2, Vec x2, Vec y);
/* Copies the whole field x (N values, in grid order) into full, on every rank. */
PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full);
/* Transform pairs (one r2c + one c2r) applied so far: single transforms / 2,
 * so SnapSpectralApply2 counts 1.5. */
PetscReal SnapSpectralPairs(SnapSpectral sp);
/* Grid size and cell length. */
PetscInt  SnapSpectralN(SnapSpectral sp);
PetscReal SnapSpectralL(SnapSpectral sp);
