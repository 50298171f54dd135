/* Rank-independent reductions over grid fields (include/snapoff/reduce.h). */
#include <petsc/private/vecimpl.h>
#include <nvector/nvector_petsc.h>
#include <snapoff/reduce.h>
#include <snapoff/simd.h>

/* One registered grid: N points in nchunks chunks of B (the last one may be
 * shorter); this rank owns chunks c0 .. c0+nc-1, i.e. nlocal points. A grid
 * belongs to one communicator (PETSc's inner one, shared by every object
 * made on the same user communicator). */
typedef struct {
  PetscInt     N, B, nchunks, c0, nc, nlocal, refs;
  MPI_Comm     comm;
  PetscMPIInt  size;
  PetscMPIInt *cnt, *dsp, *rcnt, *rdsp; /* chunks per rank and offsets; scaled by nv */
  PetscReal   *part, *all;              /* nv*nc and nv*nchunks */
  PetscInt     cap;                     /* nv the workspaces hold */
} Grid;

#define SNAP_REDUCE_MAX_GRIDS 16
static Grid           grids[SNAP_REDUCE_MAX_GRIDS];
static struct _VecOps orig; /* VECMPI's own operations, for the infinity norm */
static PetscBool      have_orig = PETSC_FALSE;

/* Chunk size: a multiple of 8, at least 64, at most ~N/512 chunks. */
static PetscInt ChunkSize(PetscInt N)
{
  PetscInt B = (N + 511) / 512;
  return PetscMax(64, ((B + 7) / 8) * 8);
}

static void ChunkRange(PetscInt nchunks, PetscMPIInt size, PetscMPIInt r, PetscInt *c0, PetscInt *nc)
{
  const PetscInt q = nchunks / size, rem = nchunks % size;
  *nc = q + (r < rem ? 1 : 0);
  *c0 = r * q + PetscMin((PetscInt)r, rem);
}

PetscErrorCode SnapReduceLocalSize(MPI_Comm comm, PetscInt N, PetscInt *nlocal)
{
  PetscFunctionBegin;
  PetscCall(SnapReduceLocalSizeChunk(comm, N, ChunkSize(N), nlocal));
  PetscFunctionReturn(0);
}

/* The grid of v (and its number of blocks), or NULL: the same answer on
 * every rank for an attached Vec (checked by SnapReduceAttach). A grid of
 * the Vec's own size first, then one the Vec holds whole blocks of (with
 * several grid sizes at once, as in the unit tests, a Vec of blocks can be
 * mistaken for one of a larger grid: its sums stay correct, their order may
 * then depend on the ranks; snapoff itself has one grid). */
static Grid *FindGrid(Vec v, PetscInt *nb)
{
  PetscInt n = v->map->n, G = v->map->N;
  for (int pass = 0; pass < 2; pass++)
    for (int i = 0; i < SNAP_REDUCE_MAX_GRIDS; i++) {
      Grid *g = &grids[i];
      if (g->refs > 0 && g->comm == PetscObjectComm((PetscObject)v) && (pass ? G % g->N == 0 : G == g->N) && n == (G / g->N) * g->nlocal) {
        *nb = G / g->N;
        return g;
      }
    }
  *nb = 1;
  return NULL;
}

static PetscErrorCode GridWork(Grid *g, PetscInt nv)
{
  PetscFunctionBegin;
  if (nv <= g->cap) PetscFunctionReturn(0);
  PetscCall(PetscFree2(g->part, g->all));
  g->cap = PetscMax(nv, 2 * g->cap);
  PetscCall(PetscMalloc2(g->cap * PetscMax(g->nc, 1), &g->part, g->cap * g->nchunks, &g->all));
  PetscFunctionReturn(0);
}

typedef enum {
  K_SUM,     /* a */
  K_ABS,     /* |a| */
  K_SQR,     /* a^2 */
  K_DOT,     /* a b[v] */
  K_WSQR,    /* (a b)^2 */
  K_WSQRMASK /* (a b)^2 where c > 0 */
} Kernel;

/* Sum of the chunk c (points i0..i1-1 of each of the nb blocks of length nl)
 * of TERM(q), q the local index: 8 interleaved partial sums, fixed order. */
#define CHUNK_SUM(TERM, RESULT)                                                                                                                      \
  do {                                                                                                                                               \
    PetscReal s_[8] = {0, 0, 0, 0, 0, 0, 0, 0};                                                                                                      \
    for (PetscInt j_ = 0; j_ < nb; j_++) {                                                                                                           \
      const PetscInt o_ = j_ * nl;                                                                                                                   \
      PetscInt       i_ = i0;                                                                                                                        \
      for (; i_ + 8 <= i1; i_ += 8)                                                                                                                  \
        for (int k_ = 0; k_ < 8; k_++) {                                                                                                             \
          const PetscInt q = o_ + i_ + k_;                                                                                                           \
          s_[k_] += (TERM);                                                                                                                          \
        }                                                                                                                                            \
      for (; i_ < i1; i_++) {                                                                                                                        \
        const PetscInt q = o_ + i_;                                                                                                                  \
        s_[(i_ - i0) & 7] += (TERM);                                                                                                                 \
      }                                                                                                                                              \
    }                                                                                                                                                \
    RESULT = ((s_[0] + s_[1]) + (s_[2] + s_[3])) + ((s_[4] + s_[5]) + (s_[6] + s_[7]));                                                              \
  } while (0)

/* The chunk sums of K_DOT (a b) and K_SQR (b == NULL: a a) on a grid, the
 * same numbers as CHUNK_SUM: lane k of the eight partial sums of a chunk
 * takes the points i0 + 8m + k in order, the tail's points lanes 0, 1, ...,
 * and the lanes are added in CHUNK_SUM's order. The eight lanes are two
 * four-double vectors held in registers (a product, then an add, per term:
 * the AVX2 clone enables no FMA), where CHUNK_SUM's indexed array kept them in
 * memory: that loop cost 3.5 instructions per point and was 18 % of a static
 * R0 = 1 solve (five dot products per trust-region CG iteration at N = 4096). */
/* lanes k = 0..3 (lo) and 4..7 (hi) += x_k y_k: eight points */
static inline __attribute__((always_inline)) void Dot8(const PetscReal *x, const PetscReal *y, SnapV4 *lo, SnapV4 *hi)
{
  SnapV4 x0, x1, y0, y1;
  SNAP_V4_LOAD(x0, x);
  SNAP_V4_LOAD(x1, x + 4);
  SNAP_V4_LOAD(y0, y);
  SNAP_V4_LOAD(y1, y + 4);
  *lo = *lo + x0 * y0;
  *hi = *hi + x1 * y1;
}

SNAP_SIMD_CLONES static void ChunkDots(PetscInt nb, PetscInt nl, PetscInt B, PetscInt nc, const PetscReal *a, const PetscReal *b, PetscInt stride,
                                       PetscReal *part)
{
  for (PetscInt cc = 0; cc < nc; cc++) {
    const PetscInt i0 = cc * B, i1 = PetscMin(i0 + B, nl);
    SnapV4         lo = {0, 0, 0, 0}, hi = {0, 0, 0, 0};
    PetscReal      s[8];
    if (nb == 1 && (i1 - i0) % 8 == 0) { /* one block, no tail: every chunk but perhaps the last */
      const PetscReal *x = a, *y = b ? b : a;
      for (PetscInt i = i0; i < i1; i += 8) {
        Dot8(x + i, y + i, &lo, &hi);
      }
    } else
      for (PetscInt j = 0; j < nb; j++) {
        const PetscReal *x = a + j * nl, *y = (b ? b : a) + j * nl;
        PetscInt         i = i0;
        for (; i + 8 <= i1; i += 8) {
          Dot8(x + i, y + i, &lo, &hi);
        }
        if (i < i1) { /* the tail: lanes 0 .. i1 - i - 1 */
          PetscReal t[8] = {0, 0, 0, 0, 0, 0, 0, 0};
          for (PetscInt k = 0; i + k < i1; k++) t[k] = x[i + k] * y[i + k];
          for (PetscInt k = 0; i + k < i1; k++) {
            if (k < 4) lo[k] = lo[k] + t[k];
            else hi[k - 4] = hi[k - 4] + t[k];
          }
        }
      }
    for (int k = 0; k < 4; k++) {
      s[k]     = lo[k];
      s[k + 4] = hi[k];
    }
    part[cc * stride] = ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
  }
}

/* out[v] = sum over the whole Vec of the kernel (v < nv; nv > 1 only for
 * K_DOT). With a grid: chunk sums, gathered, added in chunk order, on every
 * rank. Without (a Vec of no registered grid): the rank's sum, and with
 * global the MPI sum of those, as PETSc does. */
SNAP_SIMD_CLONES static PetscErrorCode Reduce(Vec x, Kernel k, PetscInt nv, const PetscScalar *a, const PetscScalar *const *b, const PetscScalar *c,
                                              PetscBool global, PetscReal out[])
{
  PetscInt nb;
  Grid    *g = FindGrid(x, &nb);

  PetscFunctionBegin;
  if (!g) {
    const PetscInt n = x->map->n, i0 = 0, i1 = n, nl = n;
    nb = 1;
    for (PetscInt v = 0; v < nv; v++) {
      switch (k) {
      case K_SUM:
        CHUNK_SUM(PetscRealPart(a[q]), out[v]);
        break;
      case K_ABS:
        CHUNK_SUM(PetscAbsScalar(a[q]), out[v]);
        break;
      case K_SQR:
        CHUNK_SUM(PetscRealPart(a[q] * a[q]), out[v]);
        break;
      case K_DOT:
        CHUNK_SUM(PetscRealPart(a[q] * b[v][q]), out[v]);
        break;
      case K_WSQR:
        CHUNK_SUM(PetscSqr(PetscAbsScalar(a[q] * b[0][q])), out[v]);
        break;
      case K_WSQRMASK:
        CHUNK_SUM(PetscRealPart(c[q]) > 0 ? PetscSqr(PetscAbsScalar(a[q] * b[0][q])) : 0.0, out[v]);
        break;
      }
    }
    if (global) PetscCall(MPIU_Allreduce(MPI_IN_PLACE, out, (PetscMPIInt)nv, MPIU_REAL, MPIU_SUM, PetscObjectComm((PetscObject)x)));
    PetscFunctionReturn(0);
  }
  PetscCall(GridWork(g, nv));
  {
    const PetscInt nl = g->nlocal;
    for (PetscInt v = 0; v < nv; v++) {
      if (k == K_DOT || k == K_SQR) { /* the common kernels, in registers (the same numbers) */
        ChunkDots(nb, nl, g->B, g->nc, a, k == K_DOT ? b[v] : NULL, nv, &g->part[v]);
        continue;
      }
      for (PetscInt cc = 0; cc < g->nc; cc++) {
        const PetscInt i0 = cc * g->B, i1 = PetscMin(i0 + g->B, nl);
        PetscReal     *r = &g->part[cc * nv + v];
        switch (k) {
        case K_SUM:
          CHUNK_SUM(PetscRealPart(a[q]), *r);
          break;
        case K_ABS:
          CHUNK_SUM(PetscAbsScalar(a[q]), *r);
          break;
        case K_SQR:
          CHUNK_SUM(PetscRealPart(a[q] * a[q]), *r);
          break;
        case K_DOT:
          CHUNK_SUM(PetscRealPart(a[q] * b[v][q]), *r);
          break;
        case K_WSQR:
          CHUNK_SUM(PetscSqr(PetscAbsScalar(a[q] * b[0][q])), *r);
          break;
        case K_WSQRMASK:
          CHUNK_SUM(PetscRealPart(c[q]) > 0 ? PetscSqr(PetscAbsScalar(a[q] * b[0][q])) : 0.0, *r);
          break;
        }
      }
    }
  }
  if (g->size > 1) {
    for (PetscMPIInt r = 0; r < g->size; r++) {
      g->rcnt[r] = g->cnt[r] * (PetscMPIInt)nv;
      g->rdsp[r] = g->dsp[r] * (PetscMPIInt)nv;
    }
    PetscCallMPI(MPI_Allgatherv(g->part, (PetscMPIInt)(g->nc * nv), MPIU_REAL, g->all, g->rcnt, g->rdsp, MPIU_REAL, g->comm));
  } else PetscCall(PetscArraycpy(g->all, g->part, g->nchunks * nv));
  for (PetscInt v = 0; v < nv; v++) {
    PetscReal s = 0;
    for (PetscInt cc = 0; cc < g->nchunks; cc++) s += g->all[cc * nv + v];
    out[v] = s;
  }
  (void)global; /* with a grid the result is always the global one */
  PetscFunctionReturn(0);
}

/* On a grid Vec the "local" forms (split-phase VecDotBegin/VecNormBegin, which
 * add the ranks' values with MPI) return the whole deterministic value on
 * rank 0 and 0 on the others: adding zeros is exact. */
static PetscErrorCode LocalShare(Vec x, PetscInt n, PetscReal z[])
{
  PetscInt    nb;
  PetscMPIInt rank;

  PetscFunctionBegin;
  if (!FindGrid(x, &nb)) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)x), &rank));
  if (rank)
    for (PetscInt i = 0; i < n; i++) z[i] = 0;
  PetscFunctionReturn(0);
}

static PetscErrorCode DotAny(Vec x, Vec y, PetscScalar *z, PetscBool global)
{
  const PetscScalar *a, *b;
  PetscReal          r;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(x, &a));
  PetscCall(VecGetArrayRead(y, &b));
  PetscCall(Reduce(x, K_DOT, 1, a, &b, NULL, global, &r));
  PetscCall(VecRestoreArrayRead(y, &b));
  PetscCall(VecRestoreArrayRead(x, &a));
  PetscCall(PetscLogFlops(2.0 * x->map->n));
  *z = r;
  PetscFunctionReturn(0);
}

static PetscErrorCode Dot(Vec x, Vec y, PetscScalar *z)
{
  PetscFunctionBegin;
  PetscCall(DotAny(x, y, z, PETSC_TRUE));
  PetscFunctionReturn(0);
}

static PetscErrorCode DotLocal(Vec x, Vec y, PetscScalar *z)
{
  PetscReal r;

  PetscFunctionBegin;
  PetscCall(DotAny(x, y, z, PETSC_FALSE));
  r = PetscRealPart(*z);
  PetscCall(LocalShare(x, 1, &r));
  *z = r;
  PetscFunctionReturn(0);
}

static PetscErrorCode MDotAny(Vec x, PetscInt nv, const Vec y[], PetscScalar *z, PetscBool global)
{
  const PetscScalar *a, **b;
  PetscReal         *r;

  PetscFunctionBegin;
  if (nv <= 0) PetscFunctionReturn(0);
  PetscCall(PetscMalloc2(nv, &b, nv, &r));
  PetscCall(VecGetArrayRead(x, &a));
  for (PetscInt v = 0; v < nv; v++) PetscCall(VecGetArrayRead(y[v], &b[v]));
  PetscCall(Reduce(x, K_DOT, nv, a, b, NULL, global, r));
  for (PetscInt v = 0; v < nv; v++) PetscCall(VecRestoreArrayRead(y[v], &b[v]));
  PetscCall(VecRestoreArrayRead(x, &a));
  for (PetscInt v = 0; v < nv; v++) z[v] = r[v];
  PetscCall(PetscFree2(b, r));
  PetscCall(PetscLogFlops(2.0 * nv * x->map->n));
  PetscFunctionReturn(0);
}

static PetscErrorCode MDot(Vec x, PetscInt nv, const Vec y[], PetscScalar *z)
{
  PetscFunctionBegin;
  PetscCall(MDotAny(x, nv, y, z, PETSC_TRUE));
  PetscFunctionReturn(0);
}

static PetscErrorCode MDotLocal(Vec x, PetscInt nv, const Vec y[], PetscScalar *z)
{
  PetscInt    nb;
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCall(MDotAny(x, nv, y, z, PETSC_FALSE));
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)x), &rank));
  if (FindGrid(x, &nb) && rank)
    for (PetscInt v = 0; v < nv; v++) z[v] = 0;
  PetscFunctionReturn(0);
}

static PetscErrorCode NormAny(Vec x, NormType t, PetscReal *z, PetscBool global)
{
  const PetscScalar *a;
  PetscReal          r;

  PetscFunctionBegin;
  if (t == NORM_INFINITY) { /* a maximum: the same in any order */
    if (global) PetscCall(orig.norm(x, t, z));
    else PetscCall(orig.norm_local(x, t, z));
    PetscFunctionReturn(0);
  }
  PetscCall(VecGetArrayRead(x, &a));
  if (t == NORM_1 || t == NORM_1_AND_2) {
    PetscCall(Reduce(x, K_ABS, 1, a, NULL, NULL, global, &r));
    z[0] = r;
  }
  if (t == NORM_2 || t == NORM_FROBENIUS || t == NORM_1_AND_2) {
    PetscCall(Reduce(x, K_SQR, 1, a, NULL, NULL, global, &r));
    z[t == NORM_1_AND_2 ? 1 : 0] = PetscSqrtReal(r);
  }
  PetscCall(VecRestoreArrayRead(x, &a));
  PetscCall(PetscLogFlops(2.0 * x->map->n));
  PetscFunctionReturn(0);
}

static PetscErrorCode Norm(Vec x, NormType t, PetscReal *z)
{
  PetscFunctionBegin;
  PetscCall(NormAny(x, t, z, PETSC_TRUE));
  PetscFunctionReturn(0);
}

static PetscErrorCode NormLocal(Vec x, NormType t, PetscReal *z)
{
  PetscFunctionBegin;
  PetscCall(NormAny(x, t, z, PETSC_FALSE));
  if (t != NORM_INFINITY) PetscCall(LocalShare(x, t == NORM_1_AND_2 ? 2 : 1, z));
  PetscFunctionReturn(0);
}

static PetscErrorCode DotNorm2(Vec s, Vec t, PetscScalar *dp, PetscScalar *nm)
{
  PetscFunctionBegin;
  PetscCall(Dot(s, t, dp));
  PetscCall(Dot(t, t, nm));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapReduceSum(Vec v, PetscScalar *sum)
{
  const PetscScalar *a;
  PetscReal          r;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(v, &a));
  PetscCall(Reduce(v, K_SUM, 1, a, NULL, NULL, PETSC_TRUE, &r));
  PetscCall(VecRestoreArrayRead(v, &a));
  *sum = r;
  PetscFunctionReturn(0);
}

/* VecSum adds the ranks' values of ops->sum with MPI: the local form */
/* y += alpha x on a grid Vec: PETSc's VECMPI calls the reference BLAS daxpy,
 * a scalar loop (3.8 instructions per point; 7 % of a static R0 = 1 solve,
 * whose trust-region CG makes two axpys per iteration). The same operation
 * per element, y_i + alpha x_i (a product, then an add: the AVX2 clone enables
 * no FMA), so the same numbers; VecAXPY has returned already for alpha = 0,
 * as daxpy would, and refuses x = y. */
SNAP_SIMD_CLONES static void AxpyKernel(PetscInt n, PetscScalar alpha, const PetscScalar *x, PetscScalar *y)
{
  for (PetscInt i = 0; i < n; i++) y[i] = y[i] + alpha * x[i];
}

static PetscErrorCode AXPY(Vec y, PetscScalar alpha, Vec x)
{
  const PetscScalar *xa;
  PetscScalar       *ya;

  PetscFunctionBegin;
  if (alpha == (PetscScalar)0.0) PetscFunctionReturn(0);
  PetscCall(VecGetArrayRead(x, &xa));
  PetscCall(VecGetArray(y, &ya));
  AxpyKernel(y->map->n, alpha, xa, ya);
  PetscCall(VecRestoreArray(y, &ya));
  PetscCall(VecRestoreArrayRead(x, &xa));
  PetscCall(PetscLogFlops(2.0 * y->map->n));
  PetscFunctionReturn(0);
}

static PetscErrorCode SumLocal(Vec v, PetscScalar *sum)
{
  PetscReal r;

  PetscFunctionBegin;
  PetscCall(SnapReduceSum(v, sum));
  r = PetscRealPart(*sum);
  PetscCall(LocalShare(v, 1, &r));
  *sum = r;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapReduceAttach(Vec v)
{
  PetscBool mpi;
  PetscInt  nb, id[2], idmax[2];
  Grid     *g;

  PetscFunctionBegin;
  PetscCall(PetscObjectTypeCompare((PetscObject)v, VECMPI, &mpi));
  PetscCheck(mpi, PetscObjectComm((PetscObject)v), PETSC_ERR_SUP, "deterministic reductions: Vec of type %s, not %s", ((PetscObject)v)->type_name,
             VECMPI);
  g     = FindGrid(v, &nb);
  id[0] = g ? (PetscInt)(g - grids) : -1;
  id[1] = nb;
  PetscCall(MPIU_Allreduce(id, idmax, 2, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)v)));
  id[0] = -id[0];
  id[1] = -id[1];
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, id, 2, MPIU_INT, MPI_MAX, PetscObjectComm((PetscObject)v)));
  PetscCheck(g && idmax[0] == -id[0] && idmax[1] == -id[1], PetscObjectComm((PetscObject)v), PETSC_ERR_PLIB,
             "deterministic reductions: Vec of size %" PetscInt_FMT " is not made of blocks of a registered grid on every rank", v->map->N);
  if (!have_orig) {
    orig      = *v->ops;
    have_orig = PETSC_TRUE;
  }
  v->ops->dot         = Dot;
  v->ops->tdot        = Dot;
  v->ops->mdot        = MDot;
  v->ops->mtdot       = MDot;
  v->ops->norm        = Norm;
  v->ops->dot_local   = DotLocal;
  v->ops->tdot_local  = DotLocal;
  v->ops->mdot_local  = MDotLocal;
  v->ops->mtdot_local = MDotLocal;
  v->ops->norm_local  = NormLocal;
  v->ops->dotnorm2    = DotNorm2;
  v->ops->sum         = SumLocal;
  v->ops->axpy        = AXPY; /* not a reduction: the same numbers as VECMPI's, faster (above) */
  PetscFunctionReturn(0);
}

PetscInt SnapReduceChunkSize(PetscInt N, PetscInt row)
{
  const PetscInt B = ChunkSize(N);
  if (row <= 0 || row % B == 0) return B; /* 1-D, or chunks that never straddle a row (n <= 512 powers of two: the order of before) */
  return row;                             /* one row per chunk: any split into whole rows is chunk-aligned */
}

PetscErrorCode SnapReduceLocalSizeChunk(MPI_Comm comm, PetscInt N, PetscInt B, PetscInt *nlocal)
{
  PetscMPIInt size, rank;
  PetscInt    c0, nc;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  ChunkRange((N + B - 1) / B, size, rank, &c0, &nc);
  *nlocal = PetscMin(N, (c0 + nc) * B) - PetscMin(N, c0 * B);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapReduceRegister(Vec layout)
{
  PetscFunctionBegin;
  PetscCall(SnapReduceRegisterChunk(layout, ChunkSize(layout->map->N)));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapReduceRegisterChunk(Vec layout, PetscInt B)
{
  MPI_Comm    comm = PetscObjectComm((PetscObject)layout);
  PetscInt    N = layout->map->N, nlocal = layout->map->n, rstart = layout->map->rstart;
  PetscMPIInt rank;
  PetscInt    aligned;
  Grid       *g = NULL;

  PetscFunctionBegin;
  PetscCheck(B >= 1, comm, PETSC_ERR_ARG_OUTOFRANGE, "deterministic reductions: chunk size %" PetscInt_FMT " must be >= 1", B);
  /* whole chunks on every rank: the first point on a chunk boundary, the last
   * one too (or the end of the grid) */
  aligned = (rstart % B == 0 && ((rstart + nlocal) % B == 0 || rstart + nlocal == N)) || nlocal == 0 ? 1 : 0;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &aligned, 1, MPIU_INT, MPI_MIN, comm));
  PetscCheck(aligned, comm, PETSC_ERR_PLIB, "deterministic reductions: layout of %" PetscInt_FMT " points not aligned with chunks of %" PetscInt_FMT,
             N, B);
  for (int i = 0; i < SNAP_REDUCE_MAX_GRIDS && !g; i++)
    if (grids[i].refs > 0 && grids[i].N == N && grids[i].comm == comm && grids[i].B == B) {
      PetscCheck(grids[i].nlocal == nlocal && (nlocal == 0 || grids[i].c0 * B == rstart), PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "deterministic reductions: two layouts of one grid size");
      g = &grids[i];
      g->refs++;
    }
  if (!g) {
    for (int i = 0; i < SNAP_REDUCE_MAX_GRIDS && !g; i++)
      if (grids[i].refs <= 0) g = &grids[i];
    PetscCheck(g, comm, PETSC_ERR_SUP, "deterministic reductions: more than %d grid sizes at once", SNAP_REDUCE_MAX_GRIDS);
    PetscCall(PetscMemzero(g, sizeof(*g)));
    g->comm    = comm;
    g->N       = N;
    g->B       = B;
    g->nchunks = (N + g->B - 1) / g->B;
    g->nlocal  = nlocal;
    g->c0      = rstart / B;
    g->nc      = (nlocal + B - 1) / B;
    PetscCallMPI(MPI_Comm_size(comm, &g->size));
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    PetscCall(PetscMalloc4(g->size, &g->cnt, g->size, &g->dsp, g->size, &g->rcnt, g->size, &g->rdsp));
    { /* the chunk ranges of every rank, from the layout itself (any chunk-aligned split: the spectral operator's FFTW slabs) */
      PetscMPIInt  mine[2];
      PetscMPIInt *all;
      PetscCall(PetscMPIIntCast(g->c0, &mine[0]));
      PetscCall(PetscMPIIntCast(g->nc, &mine[1]));
      PetscCall(PetscMalloc1(2 * g->size, &all));
      PetscCallMPI(MPI_Allgather(mine, 2, MPI_INT, all, 2, MPI_INT, comm));
      for (PetscMPIInt r = 0; r < g->size; r++) {
        g->dsp[r] = all[2 * r];
        g->cnt[r] = all[2 * r + 1];
      }
      PetscCall(PetscFree(all));
    }
    g->refs = 1;
    PetscCall(GridWork(g, 4));
  }
  PetscCall(SnapReduceAttach(layout));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapReduceUnregister(Vec layout)
{
  PetscFunctionBegin;
  for (int i = 0; i < SNAP_REDUCE_MAX_GRIDS; i++) {
    Grid *g = &grids[i];
    /* a rank without points (its rstart is the end of the grid, not a chunk
     * boundary when the last chunk is partial) matches by size alone */
    if (g->refs > 0 && g->comm == PetscObjectComm((PetscObject)layout) && g->N == layout->map->N && g->nlocal == layout->map->n &&
        (layout->map->n == 0 || g->c0 * g->B == layout->map->rstart)) {
      if (--g->refs > 0) break;
      PetscCall(PetscFree4(g->cnt, g->dsp, g->rcnt, g->rdsp));
      PetscCall(PetscFree2(g->part, g->all));
      g->cap = 0;
      break;
    }
  }
  PetscFunctionReturn(0);
}

/* ------------------------------------------------ nvecpetsc's own reductions */
static PetscReal WSqr(N_Vector x, N_Vector w, N_Vector id)
{
  Vec                xv = N_VGetVector_Petsc(x), wv = N_VGetVector_Petsc(w), iv = id ? N_VGetVector_Petsc(id) : NULL;
  const PetscScalar *a, *b, *c                                                  = NULL;
  PetscReal          r;
  MPI_Comm           comm = PetscObjectComm((PetscObject)xv);

  PetscCallAbort(comm, VecGetArrayRead(xv, &a));
  PetscCallAbort(comm, VecGetArrayRead(wv, &b));
  if (iv) PetscCallAbort(comm, VecGetArrayRead(iv, &c));
  PetscCallAbort(comm, Reduce(xv, iv ? K_WSQRMASK : K_WSQR, 1, a, &b, c, PETSC_TRUE, &r));
  if (iv) PetscCallAbort(comm, VecRestoreArrayRead(iv, &c));
  PetscCallAbort(comm, VecRestoreArrayRead(wv, &b));
  PetscCallAbort(comm, VecRestoreArrayRead(xv, &a));
  return r;
}

static realtype NWrmsNorm(N_Vector x, N_Vector w) { return PetscSqrtReal(WSqr(x, w, NULL) / (PetscReal)N_VGetVector_Petsc(x)->map->N); }

static realtype NWrmsNormMask(N_Vector x, N_Vector w, N_Vector id)
{
  return PetscSqrtReal(WSqr(x, w, id) / (PetscReal)N_VGetVector_Petsc(x)->map->N);
}

static realtype NWL2Norm(N_Vector x, N_Vector w) { return PetscSqrtReal(WSqr(x, w, NULL)); }

PetscErrorCode SnapReduceNVector(void *nvector)
{
  N_Vector v = (N_Vector)nvector;

  PetscFunctionBegin;
  PetscCheck(v && N_VGetVectorID(v) == SUNDIALS_NVEC_PETSC, PETSC_COMM_WORLD, PETSC_ERR_SUP, "deterministic reductions: not an nvecpetsc N_Vector");
  PetscCall(SnapReduceAttach(N_VGetVector_Petsc(v)));
  v->ops->nvwrmsnorm     = NWrmsNorm;
  v->ops->nvwrmsnormmask = NWrmsNormMask;
  v->ops->nvwl2norm      = NWL2Norm;
  PetscFunctionReturn(0);
}
