/* Lean vector operations for the N_Vectors IDA works with (issue 12 item 2,
 * docs/performance.md "Lean steps").
 *
 * nvecpetsc maps each N_Vector operation to one or more PETSc Vec calls (each
 * with its checks, logging and a call of the reference BLAS) and has none of
 * the fused operations enabled, so that IDA's linear combinations (predictor,
 * dense output, history update) become a chain of VecScale and VecAXPY
 * calls. This overlay keeps nvecpetsc's N_Vector (content, clone, destroy:
 * the PETSc Vec stays the state the callbacks see) and replaces its
 * element-wise operations by one loop over the local arrays each, and enables
 * the fused ones: a linear combination of n vectors, the scale-add of several
 * vectors and the vector-array operations in one pass. Clones copy the ops
 * table (N_VCloneEmpty), so every vector IDA and SPGMR make from a lean
 * vector is lean too.
 *
 * The reductions keep their order: the dot products stay VecDot (or what
 * src/reduce.c attaches to the Vecs for rank-independent sums), the WRMS norms
 * add in index order as nvecpetsc's loop does. Summing in another order would
 * change the last bits, and IDA's step sequence amplifies those to the size of
 * the local error (measured at R0 = 1, v_p = 0.1 with four partial sums in the
 * dot products and norms: 641 steps became 544, F_p moved by 1.8e-5).
 *
 * Arithmetic: bit-identical to nvecpetsc. The element-wise operations compute
 * the same expressions (a x + b y, c x, ...); a linear combination of n
 * vectors is summed left to right, as the unfused chain (scale, then one
 * axpy per vector) does. */
#include <nvector/nvector_petsc.h>
#include <petscsys.h>
#include "nvec_lean.h"
#include <snapoff/simd.h>

#define LEAN_N(v) (((N_VectorContent_Petsc)((v)->content))->local_length)
#define LEAN_VEC(v) (((N_VectorContent_Petsc)((v)->content))->pvec)

/* Array access in void callbacks: a PETSc error here is a bug (these Vecs are
 * plain MPI Vecs owned by IDA and the integrator), so it aborts. */
static inline PetscScalar *Wr(N_Vector v)
{
  PetscScalar *a = NULL;
  PetscCallAbort(PETSC_COMM_SELF, VecGetArray(LEAN_VEC(v), &a));
  return a;
}
static inline void               WrEnd(N_Vector v, PetscScalar **a) { PetscCallAbort(PETSC_COMM_SELF, VecRestoreArray(LEAN_VEC(v), a)); }
static inline const PetscScalar *Rd(N_Vector v)
{
  const PetscScalar *a = NULL;
  PetscCallAbort(PETSC_COMM_SELF, VecGetArrayRead(LEAN_VEC(v), &a));
  return a;
}
static inline void RdEnd(N_Vector v, const PetscScalar **a) { PetscCallAbort(PETSC_COMM_SELF, VecRestoreArrayRead(LEAN_VEC(v), a)); }

/* ---------------------------------------------------------------- element-wise */
SNAP_SIMD_CLONES static void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
  const sunindextype n = LEAN_N(z);
  if (z == y && z == x) {
    PetscScalar *zd = Wr(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = a * zd[i] + b * zd[i];
    WrEnd(z, &zd);
  } else if (z == y || z == x) {
    const N_Vector     o  = z == y ? x : y;
    const realtype     co = z == y ? a : b, cz = z == y ? b : a;
    const PetscScalar *od = Rd(o);
    PetscScalar       *zd = Wr(z);
    if (cz == 1.0)
      for (sunindextype i = 0; i < n; i++) zd[i] += co * od[i];
    else if (z == y)
      for (sunindextype i = 0; i < n; i++) zd[i] = co * od[i] + cz * zd[i];
    else
      for (sunindextype i = 0; i < n; i++) zd[i] = cz * zd[i] + co * od[i];
    WrEnd(z, &zd);
    RdEnd(o, &od);
  } else {
    const PetscScalar *xd = Rd(x), *yd = x == y ? xd : Rd(y);
    PetscScalar       *zd = Wr(z);
    for (sunindextype i = 0; i < n; i++) zd[i] = a * xd[i] + b * yd[i];
    WrEnd(z, &zd);
    if (x != y) RdEnd(y, &yd);
    RdEnd(x, &xd);
  }
}

SNAP_SIMD_CLONES static void Const(realtype c, N_Vector z)
{
  const sunindextype n  = LEAN_N(z);
  PetscScalar       *zd = Wr(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
  WrEnd(z, &zd);
}

/* z = f(x, y) element-wise, z may be x or y */
#define LEAN_BINARY(NAME, EXPR)                                                                                                                      \
  SNAP_SIMD_CLONES static void NAME(N_Vector x, N_Vector y, N_Vector z)                                                                              \
  {                                                                                                                                                  \
    const sunindextype n  = LEAN_N(z);                                                                                                               \
    PetscScalar       *zd = Wr(z);                                                                                                                   \
    const PetscScalar *xd = x == z ? zd : Rd(x), *yd = y == z ? zd : (y == x ? xd : Rd(y));                                                          \
    for (sunindextype i = 0; i < n; i++) zd[i] = EXPR;                                                                                               \
    if (y != z && y != x) RdEnd(y, &yd);                                                                                                             \
    if (x != z) RdEnd(x, &xd);                                                                                                                       \
    WrEnd(z, &zd);                                                                                                                                   \
  }
LEAN_BINARY(Prod, xd[i] * yd[i])
LEAN_BINARY(Div, xd[i] / yd[i])

#define LEAN_UNARY(NAME, ARGS, EXPR)                                                                                                                 \
  SNAP_SIMD_CLONES static void NAME ARGS                                                                                                             \
  {                                                                                                                                                  \
    const sunindextype n  = LEAN_N(z);                                                                                                               \
    PetscScalar       *zd = Wr(z);                                                                                                                   \
    const PetscScalar *xd = x == z ? zd : Rd(x);                                                                                                     \
    for (sunindextype i = 0; i < n; i++) zd[i] = EXPR;                                                                                               \
    if (x != z) RdEnd(x, &xd);                                                                                                                       \
    WrEnd(z, &zd);                                                                                                                                   \
  }
LEAN_UNARY(Scale, (realtype c, N_Vector x, N_Vector z), c *xd[i])
LEAN_UNARY(Abs, (N_Vector x, N_Vector z), PetscAbsScalar(xd[i]))
LEAN_UNARY(Inv, (N_Vector x, N_Vector z), 1.0 / xd[i])
LEAN_UNARY(AddConst, (N_Vector x, realtype b, N_Vector z), xd[i] + b)

/* ---------------------------------------------------------------- WRMS norms
 * sqrt(sum_i (x_i w_i)^2 / N) as nvecpetsc's loop computes it (the local
 * terms added in index order, then one MPI_Allreduce): the same numbers, about
 * twice as fast (nvecpetsc's loop costs 13 % of a step at R0 = 1). */
static realtype WSqrSum(N_Vector x, N_Vector w, N_Vector id)
{
  const sunindextype n  = LEAN_N(x);
  const PetscScalar *xd = Rd(x), *wd = Rd(w), *md = id ? Rd(id) : NULL;
  realtype           s = 0, all = 0;
  if (md) {
    for (sunindextype i = 0; i < n; i++)
      if (md[i] > 0) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
    RdEnd(id, &md);
  } else
    for (sunindextype i = 0; i < n; i++) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  RdEnd(w, &wd);
  RdEnd(x, &xd);
  PetscCallAbort(PETSC_COMM_SELF, MPI_Allreduce(&s, &all, 1, MPI_DOUBLE, MPI_SUM, ((N_VectorContent_Petsc)x->content)->comm));
  return all;
}
static realtype WrmsNorm(N_Vector x, N_Vector w)
{
  return PetscSqrtReal(WSqrSum(x, w, NULL) / (realtype)((N_VectorContent_Petsc)x->content)->global_length);
}
static realtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id)
{
  return PetscSqrtReal(WSqrSum(x, w, id) / (realtype)((N_VectorContent_Petsc)x->content)->global_length);
}

/* ---------------------------------------------------------------- fused */
/* z = sum_i c_i X_i in one pass (z may be X_0) */
SNAP_SIMD_CLONES static int LinearCombination(int nvec, realtype *c, N_Vector *X, N_Vector z)
{
  const sunindextype n = LEAN_N(z);
  const PetscScalar *xd[LEAN_MAXVEC];
  PetscScalar       *zd;
  int                i0 = 0;

  if (nvec < 1) return -1;
  if (nvec > LEAN_MAXVEC) {
    /* more vectors than the pass holds: in chunks, left to right */
    if (LinearCombination(LEAN_MAXVEC, c, X, z)) return -1;
    for (int k = LEAN_MAXVEC; k < nvec; k += LEAN_MAXVEC - 1) {
      realtype cc[LEAN_MAXVEC];
      N_Vector XX[LEAN_MAXVEC];
      int      m = PetscMin(LEAN_MAXVEC - 1, nvec - k);
      cc[0]      = 1.0;
      XX[0]      = z;
      for (int j = 0; j < m; j++) {
        cc[1 + j] = c[k + j];
        XX[1 + j] = X[k + j];
      }
      if (LinearCombination(m + 1, cc, XX, z)) return -1;
    }
    return 0;
  }
  zd = Wr(z);
  for (int k = 0; k < nvec; k++) xd[k] = X[k] == z ? zd : Rd(X[k]);
  if (X[0] == z && c[0] == 1.0) i0 = 1; /* z += sum_{i>0} c_i X_i */
  {
    /* s = c_0 x_0 + c_1 x_1 + ... left to right (i0 = 1: s = z + c_1 x_1 + ...),
     * the common lengths written out so that the loop over j vectorises */
    const PetscScalar *const *x = xd;
    const realtype           *a = c;
#define LEAN_T(k) a[k] * x[k][j]
#define LEAN_FIRST (i0 ? zd[j] : LEAN_T(0))
    switch (nvec) {
    case 1:
      if (!i0)
        for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_T(0);
      break;
    case 2:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1);
      break;
    case 3:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1) + LEAN_T(2);
      break;
    case 4:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1) + LEAN_T(2) + LEAN_T(3);
      break;
    case 5:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1) + LEAN_T(2) + LEAN_T(3) + LEAN_T(4);
      break;
    case 6:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1) + LEAN_T(2) + LEAN_T(3) + LEAN_T(4) + LEAN_T(5);
      break;
    case 7:
      for (sunindextype j = 0; j < n; j++) zd[j] = LEAN_FIRST + LEAN_T(1) + LEAN_T(2) + LEAN_T(3) + LEAN_T(4) + LEAN_T(5) + LEAN_T(6);
      break;
    default:
      for (sunindextype j = 0; j < n; j++) {
        realtype s = LEAN_FIRST;
        for (int k = 1; k < nvec; k++) s += LEAN_T(k);
        zd[j] = s;
      }
      break;
    }
#undef LEAN_T
#undef LEAN_FIRST
  }
  for (int k = 0; k < nvec; k++)
    if (X[k] != z) RdEnd(X[k], &xd[k]);
  WrEnd(z, &zd);
  return 0;
}

/* Z_i = a_i x + Y_i */
static int ScaleAddMulti(int nvec, realtype *a, N_Vector x, N_Vector *Y, N_Vector *Z)
{
  for (int k = 0; k < nvec; k++) LinearSum(a[k], x, 1.0, Y[k], Z[k]);
  return 0;
}

static int LinearSumVectorArray(int nvec, realtype a, N_Vector *X, realtype b, N_Vector *Y, N_Vector *Z)
{
  for (int k = 0; k < nvec; k++) LinearSum(a, X[k], b, Y[k], Z[k]);
  return 0;
}

static int ScaleVectorArray(int nvec, realtype *c, N_Vector *X, N_Vector *Z)
{
  for (int k = 0; k < nvec; k++) Scale(c[k], X[k], Z[k]);
  return 0;
}

static int ConstVectorArray(int nvec, realtype c, N_Vector *Z)
{
  for (int k = 0; k < nvec; k++) Const(c, Z[k]);
  return 0;
}

PetscErrorCode SnapNVecLean(N_Vector v)
{
  N_Vector_Ops o = v->ops;

  PetscFunctionBegin;
  PetscCheck(N_VGetVectorID(v) == SUNDIALS_NVEC_PETSC, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SnapNVecLean: not an nvecpetsc vector");
  o->nvlinearsum = LinearSum;
  o->nvconst     = Const;
  o->nvprod      = Prod;
  o->nvdiv       = Div;
  o->nvscale     = Scale;
  o->nvabs       = Abs;
  o->nvinv       = Inv;
  o->nvaddconst  = AddConst;
  /* the WRMS norms only where they are still nvecpetsc's: a replacement made
   * before (src/reduce.c's rank-independent sums, if present) is kept, and
   * one made after replaces these; so the order of the two calls does not matter */
  if (o->nvwrmsnorm == N_VWrmsNorm_Petsc) o->nvwrmsnorm = WrmsNorm;
  if (o->nvwrmsnormmask == N_VWrmsNormMask_Petsc) o->nvwrmsnormmask = WrmsNormMask;
  /* fused and vector-array operations */
  o->nvlinearcombination    = LinearCombination;
  o->nvscaleaddmulti        = ScaleAddMulti;
  o->nvlinearsumvectorarray = LinearSumVectorArray;
  o->nvscalevectorarray     = ScaleVectorArray;
  o->nvconstvectorarray     = ConstVectorArray;
  PetscFunctionReturn(0);
}
