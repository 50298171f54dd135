#pragma once
/* Spectral operator of the elastic half-space on a 1-D periodic grid (line
 * contacts) or a 2-D periodic square grid (n x n points, sphere scene).
 *
 * Convention (spec section 2): for each mode q = 2 pi n / L, n != 0 (2-D:
 * q = 2 pi (n_x, n_y) / L),
 *     sigma~(q) = m(q) u~(q),
 * with m(q) a real, even multiplier, for the elastic half-space
 * m(q) = |q| E / 2, |q| the norm of the wave vector.
 *
 * The operator knows its dimension; the rest of the code asks it for the
 * number of modes, the |q| array (one multiplier per entry) and the measure
 * of one grid cell (dx or dx^2) instead of branching on the dimension.
 * 2-D layout: the field is row-major, point (ix, iy) at index iy n + ix, x
 * fast; the modes are FFTW's r2c_2d half spectrum, mode (j, i) at index
 * j (n/2+1) + i with q_x = 2 pi i/L (i = 0..n/2) and q_y = 2 pi j'/L,
 * j' = j (j <= n/2) or j - n. Index 0 is the mean mode in both dimensions.
 *
 * The field lives in a distributed PETSc Vec; the transform is applied
 * redundantly on every rank to the gathered field (a 1-D
 * transform of at most a few 10^5 points is cheaper to replicate than to
 * distribute: FFTW-MPI has no distributed 1-D r2c transform). FFTW plans are
 * made once, at creation, and reused for every application. */
#include <petscvec.h>

typedef struct _p_SnapSpectral *SnapSpectral;

/* Reads -fftw_measure (planner effort) and -fftw_wisdom (wisdom file, src/spectral.c). */
PetscErrorCode SnapSpectralOptions(MPI_Comm comm, PetscBool *measure);
/* 1-D operator on N points (the line-contact scenes). */
PetscErrorCode SnapSpectralCreate(MPI_Comm comm, PetscInt N, PetscReal L, SnapSpectral *sp);
/* Operator of interface dimension dim (1 or 2) with n points per side
 * (N = n or n^2 in all) on the periodic cell of side L; dim = 1 is
 * SnapSpectralCreate. */
PetscErrorCode SnapSpectralCreateDim(MPI_Comm comm, PetscInt dim, PetscInt n, PetscReal L, SnapSpectral *sp);
PetscErrorCode SnapSpectralDestroy(SnapSpectral *sp);
/* A distributed Vec with this operator's layout. */
PetscErrorCode SnapSpectralCreateVec(SnapSpectral sp, Vec *v);
/* Number of non-redundant modes, N/2+1 (2-D: n (n/2+1)), and |q_k| for each
 * of them [1/length] (1-D: k = 0..N/2, |q_k| = 2 pi k/L). */
PetscInt         SnapSpectralNumModes(SnapSpectral sp);
const PetscReal *SnapSpectralAbsQ(SnapSpectral sp);
/* y = F^-1 [ mult(k) F[x] ] for k = 0..N/2 (x and y may be the same Vec). */
PetscErrorCode SnapSpectralApply(SnapSpectral sp, const PetscReal *mult, Vec x, Vec y);
/* y = F^-1 [ m1(k) F[x1] + m2(k) F[x2] ]: two forward transforms and one
 * inverse (1.5 pairs) where two SnapSpectralApply calls would cost 2 pairs.
 * y may be x1 or x2. */
PetscErrorCode SnapSpectralApply2(SnapSpectral sp, const PetscReal *m1, Vec x1, const PetscReal *m2, Vec x2, Vec y);
/* val = <x, F^-1[mult F x]> = sum_i x_i y_i with y = SnapSpectralApply(mult, x),
 * from the forward transform alone by Parseval (half a pair; the same value
 * on every rank, up to rounding the same as SnapSpectralApply and VecDot). */
PetscErrorCode SnapSpectralQuadForm(SnapSpectral sp, const PetscReal *mult, Vec x, PetscReal *val);
/* Copies the whole field x (all N values, in grid order) into full, on every rank. */
PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full);
/* Transform pairs (one r2c + one c2r) applied so far: single transforms / 2,
 * so SnapSpectralApply2 counts 1.5. */
PetscReal SnapSpectralPairs(SnapSpectral sp);
/* Grid size (all points: n or n^2) and cell length. */
PetscInt  SnapSpectralN(SnapSpectral sp);
PetscReal SnapSpectralL(SnapSpectral sp);
/* Interface dimension (1 or 2), points per side n, and the measure of one grid
 * cell, (L/n)^dim: the weight of a grid point in an integral over the
 * interface (force = sum V'(g) times it). */
PetscInt  SnapSpectralDim(SnapSpectral sp);
PetscInt  SnapSpectralNSide(SnapSpectral sp);
PetscReal SnapSpectralCellMeasure(SnapSpectral sp);
