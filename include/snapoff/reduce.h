#pragma once
/* Rank-independent reductions over grid fields (src/reduce.c).
 *
 * A sum over a distributed Vec normally adds the ranks' partial sums, so 1
 * and 2 ranks round differently (last bits), and IDA's step sequence, which
 * follows its error norms and Krylov dot products, amplifies that into other
 * step counts. Here every sum over a grid field has one order, fixed by the
 * grid alone: the N grid points are cut into chunks of B points (B a
 * multiple of 8, a function of N only), every rank owns whole chunks (the
 * spectral layout is chunk-aligned), each chunk is summed in a fixed order
 * (over the Vec's blocks, then over its points in 8 interleaved partial
 * sums), the chunk sums are gathered on every rank and added in chunk order.
 * The result is bit-identical for any number of ranks.
 *
 * A Vec of nb blocks (local array [block 0 | block 1 | ...], each block the
 * rank's nlocal grid points: the DAE state) is reduced chunk by chunk over
 * all its blocks, so its order is fixed too.
 *
 * SnapReduceAttach replaces the reductions of a Vec (dot, tdot, mdot, mtdot,
 * norm 1 and 2, dotnorm2, sum and their split-phase "local" forms); the
 * replaced operations are copied by VecDuplicate, so every Krylov, SNES, Tao
 * or IDA work vector duplicated from an attached Vec has them as well.
 * SnapReduceNVector does the same for the reductions nvecpetsc computes
 * itself (WRMS norms, weighted L2 norm). */
#include <petscvec.h>

/* Local size of this rank's part of an N-point grid: whole chunks (of the
 * default size, or of B points). */
PetscErrorCode SnapReduceLocalSize(MPI_Comm comm, PetscInt N, PetscInt *nlocal);
PetscErrorCode SnapReduceLocalSizeChunk(MPI_Comm comm, PetscInt N, PetscInt B, PetscInt *nlocal);
/* Chunk size of an N-point grid stored in rows of `row` points (0: a 1-D
 * grid): the default size when it divides the row (or row = 0), else one
 * row, so that every split into whole rows (FFTW's slabs, any number of
 * ranks) is a split into whole chunks. A function of N and row only. */
PetscInt SnapReduceChunkSize(PetscInt N, PetscInt row);
/* Registers the chunk layout of the N-point grid of layout (any split that
 * gives every rank whole chunks, e.g. SnapReduceLocalSize's; checked) and
 * attaches the reductions to it; one SnapReduceUnregister per
 * SnapReduceRegister. The Chunk form takes the chunk size B (the order of the
 * sums is then a function of N and B alone). */
PetscErrorCode SnapReduceRegister(Vec layout);
PetscErrorCode SnapReduceRegisterChunk(Vec layout, PetscInt B);
PetscErrorCode SnapReduceUnregister(Vec layout);
/* Deterministic reductions for v, a Vec of nb >= 1 grid blocks of a
 * registered grid (an error otherwise). */
PetscErrorCode SnapReduceAttach(Vec v);
/* Deterministic sum of v's entries (what VecSum gives on an attached Vec). */
PetscErrorCode SnapReduceSum(Vec v, PetscScalar *sum);
/* Sets the WRMS and weighted L2 norms of an nvecpetsc N_Vector (a void *
 * to keep SUNDIALS out of this header) whose Vec is attached. */
PetscErrorCode SnapReduceNVector(void *nvector);
