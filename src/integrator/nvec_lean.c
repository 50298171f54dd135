/* Lean vector operations for the N_Vectors IDA works with (issue 12 item 2,
 * docs/performance.md "Lean steps").
 *
 * nvecpetsc maps each N_Vector operation to one or more PETSc Vec calls (each
 * with its checks, logging and a BLAS call of the reference library) and has
 * none of the fused operations enabled, so that IDA's linear combinations
 * (predictor, dense output, history update) become a chain of VecScale and
 * VecAXPY calls; its weighted RMS norm, called ~15 times per step, is a
 * single sum through two Vec array accesses. This overlay keeps nvecpetsc's N_Vector (content,
 * clone, destroy: the PETSc Vec stays the state the callbacks see) and
 * replaces the hot operations in its ops table by loops over the local arrays:
 * one pass per operation, the fused operations (linear combination, scale-add
 * of several vectors, several dot products with one reduction, the vector
 * array operations) enabled. Clones
 * copy the ops table (N_VCloneEmpty), so every vector IDA and SPGMR make from
 * a lean vector is lean too.
 *
 * Arithmetic: bit-identical to nvecpetsc with the reference BLAS. The
 * element-wise operations compute the same expressions (a x + b y, c x, ...);
 * a linear combination of n vectors is summed in one pass, left to right, as
 * the unfused chain (scale, then one axpy per vector) does; the reductions add
 * the local terms in index order, as ddot and nvecpetsc's loops do, then one
 * MPI_Allreduce on the vector's communicator. (Four partial sums would make
 * the norms ~4x faster but change the last bits, and IDA's step sequence
 * amplifies those to the size of the local error: measured at R0 = 1,
 * v_p = 0.1, 641 steps became 544 and F_p moved by 1.8e-5, about the
 * run-to-run scatter of FFTW_MEASURE plans; docs/performance.md.) */
#include <nvector/nvector_petsc.h>
#include <petscsys.h>
#include "nvec_lean.h"

#define LEAN_N(v) (((N_VectorContent_Petsc)((v)->content))->local_length)
#define LEAN_VEC(v) (((N_VectorContent_Petsc)((v)->content))->pvec)
#define LEAN_COMM(v) (((N_VectorContent_Petsc)((v)->content))->comm)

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

static realtype AllSum(N_Vector v, realtype s)
{
  realtype r = s;
  PetscCallAbort(PETSC_COMM_SELF, MPI_Allreduce(&s, &r, 1, MPI_DOUBLE, MPI_SUM, LEAN_COMM(v)));
  return r;
}

/* ---------------------------------------------------------------- element-wise */
static void LinearSum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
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

static void Const(realtype c, N_Vector z)
{
  const sunindextype n  = LEAN_N(z);
  PetscScalar       *zd = Wr(z);
  for (sunindextype i = 0; i < n; i++) zd[i] = c;
  WrEnd(z, &zd);
}

/* z = f(x, y) element-wise, z may be x or y */
#define LEAN_BINARY(NAME, EXPR)                                                                                                                      \
  static void NAME(N_Vector x, N_Vector y, N_Vector z)                                                                                               \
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
  static void NAME ARGS                                                                                                                              \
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

/* ---------------------------------------------------------------- reductions */
static realtype DotLocal(N_Vector x, N_Vector y)
{
  const sunindextype n  = LEAN_N(x);
  const PetscScalar *xd = Rd(x), *yd = y == x ? xd : Rd(y);
  realtype           s = 0;
  for (sunindextype i = 0; i < n; i++) s += xd[i] * yd[i];
  if (y != x) RdEnd(y, &yd);
  RdEnd(x, &xd);
  return s;
}
static realtype Dot(N_Vector x, N_Vector y) { return AllSum(x, DotLocal(x, y)); }

static realtype WSqrSumLocal(N_Vector x, N_Vector w)
{
  const sunindextype n  = LEAN_N(x);
  const PetscScalar *xd = Rd(x), *wd = Rd(w);
  realtype           s = 0;
  for (sunindextype i = 0; i < n; i++) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  RdEnd(w, &wd);
  RdEnd(x, &xd);
  return s;
}
static realtype WrmsNorm(N_Vector x, N_Vector w)
{
  return PetscSqrtReal(AllSum(x, WSqrSumLocal(x, w)) / (realtype)((N_VectorContent_Petsc)x->content)->global_length);
}

static realtype WSqrSumMaskLocal(N_Vector x, N_Vector w, N_Vector id)
{
  const sunindextype n  = LEAN_N(x);
  const PetscScalar *xd = Rd(x), *wd = Rd(w), *md = Rd(id);
  realtype           s = 0;
  for (sunindextype i = 0; i < n; i++)
    if (md[i] > 0) s += (xd[i] * wd[i]) * (xd[i] * wd[i]);
  RdEnd(id, &md);
  RdEnd(w, &wd);
  RdEnd(x, &xd);
  return s;
}
static realtype WrmsNormMask(N_Vector x, N_Vector w, N_Vector id)
{
  return PetscSqrtReal(AllSum(x, WSqrSumMaskLocal(x, w, id)) / (realtype)((N_VectorContent_Petsc)x->content)->global_length);
}

/* ---------------------------------------------------------------- fused */
/* z = sum_i c_i X_i in one pass (z may be X_0) */
static int LinearCombination(int nvec, realtype *c, N_Vector *X, N_Vector z)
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

/* d_i = <x, Y_i>, one reduction */
static int DotProdMulti(int nvec, N_Vector x, N_Vector *Y, realtype *d)
{
  realtype loc[LEAN_MAXVEC];
  for (int k0 = 0; k0 < nvec; k0 += LEAN_MAXVEC) {
    const int m = PetscMin(LEAN_MAXVEC, nvec - k0);
    for (int k = 0; k < m; k++) loc[k] = DotLocal(x, Y[k0 + k]);
    PetscCallAbort(PETSC_COMM_SELF, MPI_Allreduce(loc, d + k0, m, MPI_DOUBLE, MPI_SUM, LEAN_COMM(x)));
  }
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

static int WrmsNormVectorArray(int nvec, N_Vector *X, N_Vector *W, realtype *nrm)
{
  realtype loc[LEAN_MAXVEC];
  for (int k0 = 0; k0 < nvec; k0 += LEAN_MAXVEC) {
    const int m = PetscMin(LEAN_MAXVEC, nvec - k0);
    for (int k = 0; k < m; k++) loc[k] = WSqrSumLocal(X[k0 + k], W[k0 + k]);
    PetscCallAbort(PETSC_COMM_SELF, MPI_Allreduce(loc, nrm + k0, m, MPI_DOUBLE, MPI_SUM, LEAN_COMM(X[0])));
  }
  for (int k = 0; k < nvec; k++) nrm[k] = PetscSqrtReal(nrm[k] / (realtype)((N_VectorContent_Petsc)X[0]->content)->global_length);
  return 0;
}

PetscErrorCode SnapNVecLean(N_Vector v)
{
  N_Vector_Ops o = v->ops;

  PetscFunctionBegin;
  PetscCheck(N_VGetVectorID(v) == SUNDIALS_NVEC_PETSC, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SnapNVecLean: not an nvecpetsc vector");
  o->nvlinearsum    = LinearSum;
  o->nvconst        = Const;
  o->nvprod         = Prod;
  o->nvdiv          = Div;
  o->nvscale        = Scale;
  o->nvabs          = Abs;
  o->nvinv          = Inv;
  o->nvaddconst     = AddConst;
  o->nvdotprod      = Dot;
  o->nvdotprodlocal = DotLocal;
  o->nvwrmsnorm     = WrmsNorm;
  o->nvwrmsnormmask = WrmsNormMask;
  o->nvwsqrsumlocal = WSqrSumLocal;
  /* fused and vector-array operations */
  o->nvlinearcombination       = LinearCombination;
  o->nvscaleaddmulti           = ScaleAddMulti;
  o->nvdotprodmulti            = DotProdMulti;
  o->nvlinearsumvectorarray    = LinearSumVectorArray;
  o->nvscalevectorarray        = ScaleVectorArray;
  o->nvconstvectorarray        = ConstVectorArray;
  o->nvwrmsnormvectorarray     = WrmsNormVectorArray;
  o->nvwsqrsummasklocal        = WSqrSumMaskLocal;
  o->nvwrmsnormmaskvectorarray = NULL; /* generic fallback through nvwrmsnormmask */
  PetscFunctionReturn(0);
}
