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
 * fast; rank r owns whole rows (FFTW-MPI's slab: rows local_0_start ..
 * +local_n0, whatever the transform). Index 0 of the field is the grid
 * point (0, 0).
 *
 * Modes are LOCAL: a multiplier array has SnapSpectralNumModes entries, the
 * modes this rank holds, in the operator's own order, and entry k multiplies
 * the mode of wave vector norm SnapSpectralAbsQ(sp)[k]. Callers fill it
 * from |q| alone, and the mean mode (q = 0) at SnapSpectralMeanMode(sp),
 * which is -1 on the ranks that do not hold it. A decision taken over the
 * modes (a minimum, "some mode moved") must be reduced over the ranks
 * (SnapSpectralModesMin/Or) so that every rank takes it alike.
 *  - 1-D, and 2-D with -spectral_distributed no (replicated): every rank
 *    holds all modes; the field is gathered on every rank (VecScatter to all)
 *    and transformed redundantly (a 1-D transform of at most a few 10^5
 *    points is cheaper to replicate than to distribute: FFTW-MPI has no
 *    distributed 1-D r2c transform). 1-D: k = 0..N/2, |q_k| = 2 pi k/L;
 *    2-D: FFTW's r2c_2d half spectrum, mode (j, i) at j (n/2+1) + i with
 *    q_x = 2 pi i/L (i = 0..n/2), q_y = 2 pi j'/L, j' = j (j <= n/2) or
 *    j - n.
 *  - 2-D distributed (the default): rank r holds the columns i =
 *    local_1_start .. +local_n1 of that half spectrum, each with all n
 *    y-wavenumbers: local mode c n + j is (j, local_1_start + c). Rows,
 *    FFTW-MPI all-to-all transpose, columns; no rank ever holds a whole
 *    field, and the result is bit-identical on any number of ranks
 *    (src/spectral.c). Only SnapSpectralGather (refused here) would gather
 *    a whole field; the row, index and support gathers move parts.
 * FFTW plans are made once, at creation, and reused for every application. */
#include <petscvec.h>

typedef struct _p_SnapSpectral *SnapSpectral;

/* Reads -fftw_measure and -fftw_planner (planner effort), -fftw_wisdom (wisdom file) and
 * -spectral_distributed (src/spectral.c). */
PetscErrorCode SnapSpectralOptions(MPI_Comm comm, PetscBool *measure);
/* 1-D operator on N points (the line-contact scenes). */
PetscErrorCode SnapSpectralCreate(MPI_Comm comm, PetscInt N, PetscReal L, SnapSpectral *sp);
/* Operator of interface dimension dim (1 or 2) with n points per side
 * (N = n or n^2 in all) on the periodic cell of side L; dim = 1 is
 * SnapSpectralCreate. Reads -spectral_distributed (2-D: auto = yes, no). */
PetscErrorCode SnapSpectralCreateDim(MPI_Comm comm, PetscInt dim, PetscInt n, PetscReal L, SnapSpectral *sp);
PetscErrorCode SnapSpectralDestroy(SnapSpectral *sp);
/* A distributed Vec with this operator's layout. */
PetscErrorCode SnapSpectralCreateVec(SnapSpectral sp, Vec *v);
/* Number of modes this rank holds (replicated: N/2+1, 2-D n (n/2+1); 2-D
 * distributed: n local_n1), |q_k| for each of them [1/length], and the local
 * index of the mean mode q = 0 (-1 when another rank holds it). */
PetscInt         SnapSpectralNumModes(SnapSpectral sp);
const PetscReal *SnapSpectralAbsQ(SnapSpectral sp);
PetscInt         SnapSpectralMeanMode(SnapSpectral sp);
/* The lowest nonzero wavenumber 2 pi/L [1/length]. */
PetscReal SnapSpectralQ1(SnapSpectral sp);
/* Whether the 2-D transform is distributed (-spectral_distributed). */
PetscBool SnapSpectralDistributed(SnapSpectral sp);
/* A value computed over this rank's modes made global: the minimum over the
 * ranks, the logical or (no communication when every rank holds all modes). */
PetscErrorCode SnapSpectralModesMin(SnapSpectral sp, PetscReal *v);
PetscErrorCode SnapSpectralModesOr(SnapSpectral sp, PetscBool *b);
/* The value of a multiplier array at the mean mode, on every rank (collective). */
PetscErrorCode SnapSpectralMeanValue(SnapSpectral sp, const PetscReal *mult, PetscReal *v);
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
/* Mode space: the half spectrum as a real Vec of (Re, Im) pairs, scaled
 * orthonormally (mode k times sqrt(c_k/N), c_k = 1 for the self-conjugate
 * columns q_x = 0 and q_x = pi/dx, 2 for the others, whose conjugates they
 * stand for), so that the Euclidean dot product of two mode Vecs is the dot
 * product of the fields (Parseval) and F is orthogonal: a Krylov or
 * trust-region method run on the coefficients makes the same iterates as on
 * the field, while a Fourier-diagonal operator costs no transform. The
 * entries are distributed: 2-D distributed, the rank's own mode columns;
 * replicated, a slice [mstart, mstart + mcount) of the modes (every rank
 * transforms the whole field; the inverse gathers the slices). The mode Vec
 * has its own chunked rank-independent reductions (include/snapoff/reduce.h).
 * ToModes and FromModes cost one transform each (half a pair);
 * FromModesNoMean is FromModes with the q = 0 coefficient taken as 0 (the
 * field of P applied to the coefficients, xh untouched). ModeScale:
 * y = mult .* x (add: y += mult .* x), mult a multiplier array of the
 * operator's modes (SnapSpectralNumModes entries). ModeZeroMean: the q = 0
 * coefficient set to 0 (the projection P = I - <.>). ModeRange: the slice of
 * the modes this rank's mode Vec holds (distributed: 0, all local modes). */
PetscErrorCode SnapSpectralCreateModeVec(SnapSpectral sp, Vec *v);
PetscErrorCode SnapSpectralModeRange(SnapSpectral sp, PetscInt *mstart, PetscInt *mcount);
PetscErrorCode SnapSpectralToModes(SnapSpectral sp, Vec x, Vec xh);
PetscErrorCode SnapSpectralFromModes(SnapSpectral sp, Vec xh, Vec x);
PetscErrorCode SnapSpectralFromModesNoMean(SnapSpectral sp, Vec xh, Vec x);
PetscErrorCode SnapSpectralModeScale(SnapSpectral sp, const PetscReal *mult, PetscBool add, Vec xh, Vec yh);
PetscErrorCode SnapSpectralModeZeroMean(SnapSpectral sp, Vec xh);
/* Copies the whole field x (all N values, in grid order) into full, on
 * every rank: the replicated path only (an error for a distributed 2-D
 * operator, where no rank holds a whole field). */
PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full);
/* Parts of a field on every rank (collective, any path): the row iy (n
 * values; 1-D: the whole field, iy ignored), the values at nidx global
 * indices idx (ascending, the same list on every rank), and the support of x
 * (its nonzero entries: *nz of them, global indices ascending and values,
 * allocated here, PetscFree2(*idx, *val)). */
PetscErrorCode SnapSpectralGatherRow(SnapSpectral sp, Vec x, PetscInt iy, PetscReal row[]);
PetscErrorCode SnapSpectralGatherIndices(SnapSpectral sp, Vec x, PetscInt nidx, const PetscInt idx[], PetscReal vals[]);
PetscErrorCode SnapSpectralGatherSupport(SnapSpectral sp, Vec x, PetscInt *nz, PetscInt **idx, PetscReal **val);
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
