/* Benchmark of the spectral operator: one SnapSpectralApply (multiplier
 * |q|/2, i.e. the elastic stress of E = 1) against a bare FFTW r2c + c2r pair
 * of the same size with the same multiply in between, planned with
 * FFTW_ESTIMATE (what src/spectral.c uses) and with FFTW_MEASURE.
 * The three are timed in turn, batch after batch (NBATCH batches of at least
 * MIN_BATCH_S each); each time is the best over the batches of the mean time
 * per application (the best batch is the least disturbed by other processes). Run on one rank: `make bench` or build/bench/bench_spectral.
 * Columns: N, t_apply_us, t_bare_estimate_us, t_bare_measure_us,
 * ratio = t_apply / t_bare_measure (the price of the wrapper, gather/copy and
 * logging, plus that of not measuring the plan), and t_even_measure_us: the
 * same operator on a field even about x = 0 (a symmetric line contact: the
 * cylinder's states are even to the solver tolerance), held as its N/2 + 1
 * points 0..N/2 and transformed by a pair of FFTW REDFT00 (DCT-I) of that size
 * (MEASURE): the transform time a mirror-symmetric mode would pay. */
#include <petscsys.h>
#include <petscvec.h>
#include <petsctime.h>
#include <complex.h> /* after the PETSc headers, before fftw3.h: fftw_complex is double _Complex */
#include <fftw3.h>
#include <snapoff/spectral.h>

#define NBATCH 9
static const double MIN_BATCH_S = 0.05;

typedef struct {
  fftw_plan     fwd, bwd;
  double       *r;
  fftw_complex *c;
  const double *mult;
  int           N;
} Bare;

static void BarePair(Bare *b)
{
  const double inv = 1.0 / (double)b->N;
  fftw_execute(b->fwd);
  for (int k = 0; k <= b->N / 2; k++) b->c[k] *= b->mult[k] * inv;
  fftw_execute(b->bwd);
}

static PetscErrorCode BareCreate(int N, const double *mult, unsigned flags, Bare *b)
{
  PetscFunctionBegin;
  b->N    = N;
  b->mult = mult;
  b->r    = fftw_malloc(sizeof(double) * (size_t)N);
  b->c    = fftw_malloc(sizeof(fftw_complex) * (size_t)(N / 2 + 1));
  PetscCheck(b->r && b->c, PETSC_COMM_SELF, PETSC_ERR_MEM, "fftw_malloc failed");
  b->fwd = fftw_plan_dft_r2c_1d(N, b->r, b->c, flags);
  b->bwd = fftw_plan_dft_c2r_1d(N, b->c, b->r, flags);
  PetscCheck(b->fwd && b->bwd, PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW planning failed");
  for (int i = 0; i < N; i++) b->r[i] = (double)((i * 7919) % 1013) / 1013.0 - 0.5; /* after planning: MEASURE overwrites */
  PetscFunctionReturn(0);
}

static void BareDestroy(Bare *b)
{
  fftw_destroy_plan(b->fwd);
  fftw_destroy_plan(b->bwd);
  fftw_free(b->r);
  fftw_free(b->c);
}

/* The even field: n = N/2 + 1 points, DCT-I there and back (2(n - 1) = N
 * times the identity), the multiplier between. */
typedef struct {
  fftw_plan     fwd, bwd;
  double       *r, *c;
  const double *mult;
  int           N;
} Even;

static void EvenPair(Even *e)
{
  const double inv = 1.0 / (double)e->N;
  fftw_execute(e->fwd);
  for (int k = 0; k <= e->N / 2; k++) e->c[k] *= e->mult[k] * inv;
  fftw_execute(e->bwd);
}

static PetscErrorCode EvenCreate(int N, const double *mult, Even *e)
{
  const int n = N / 2 + 1;

  PetscFunctionBegin;
  e->N    = N;
  e->mult = mult;
  e->r    = fftw_malloc(sizeof(double) * (size_t)n);
  e->c    = fftw_malloc(sizeof(double) * (size_t)n);
  PetscCheck(e->r && e->c, PETSC_COMM_SELF, PETSC_ERR_MEM, "fftw_malloc failed");
  e->fwd = fftw_plan_r2r_1d(n, e->r, e->c, FFTW_REDFT00, FFTW_MEASURE);
  e->bwd = fftw_plan_r2r_1d(n, e->c, e->r, FFTW_REDFT00, FFTW_MEASURE);
  PetscCheck(e->fwd && e->bwd, PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW planning failed");
  for (int i = 0; i < n; i++) e->r[i] = (double)((i * 7919) % 1013) / 1013.0 - 0.5;
  PetscFunctionReturn(0);
}

static void EvenDestroy(Even *e)
{
  fftw_destroy_plan(e->fwd);
  fftw_destroy_plan(e->bwd);
  fftw_free(e->r);
  fftw_free(e->c);
}

/* What is timed: 0 SnapSpectralApply, 1 bare ESTIMATE pair, 2 bare MEASURE
 * pair, 3 the even field's DCT-I pair (MEASURE). */
#define NSUBJ 4
typedef struct {
  SnapSpectral     sp;
  const PetscReal *mult;
  Vec              x, y;
  Bare             bare[2];
  Even             even;
} Subjects;

static PetscErrorCode Once(Subjects *s, int which, long reps)
{
  PetscFunctionBegin;
  for (long i = 0; i < reps; i++) {
    if (which == 0) PetscCall(SnapSpectralApply(s->sp, s->mult, s->x, s->y));
    else if (which == 3) EvenPair(&s->even);
    else BarePair(&s->bare[which - 1]);
  }
  PetscFunctionReturn(0);
}

/* The subjects are timed in turn, batch after batch, so that a change
 * of machine load affects all alike; each time is the best over the
 * batches of the mean time per call [s]. */
static PetscErrorCode TimeAll(Subjects *s, double best[NSUBJ])
{
  long reps = 1;

  PetscFunctionBegin;
  for (int w = 0; w < NSUBJ; w++) best[w] = 1e300;
  for (;;) { /* calibrate: a batch takes at least MIN_BATCH_S */
    PetscLogDouble t0, t1;
    PetscCall(PetscTime(&t0));
    PetscCall(Once(s, 0, reps));
    PetscCall(PetscTime(&t1));
    if (t1 - t0 >= MIN_BATCH_S) break;
    reps *= 2;
  }
  for (int batch = 0; batch < NBATCH; batch++) {
    for (int w = 0; w < NSUBJ; w++) {
      PetscLogDouble t0, t1;
      PetscCall(PetscTime(&t0));
      PetscCall(Once(s, w, reps));
      PetscCall(PetscTime(&t1));
      if ((t1 - t0) / reps < best[w]) best[w] = (t1 - t0) / reps;
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode BenchOne(PetscInt N, double t[NSUBJ])
{
  const PetscReal L = 4.0;
  Subjects        s;
  PetscReal      *mult;
  PetscRandom     rnd;

  PetscFunctionBegin;
  PetscCall(SnapSpectralCreate(PETSC_COMM_SELF, N, L, &s.sp));
  PetscCall(PetscMalloc1(N / 2 + 1, &mult));
  for (PetscInt k = 0; k <= N / 2; k++) mult[k] = 0.5 * SnapSpectralAbsQ(s.sp)[k];
  s.mult = mult;
  PetscCall(SnapSpectralCreateVec(s.sp, &s.x));
  PetscCall(VecDuplicate(s.x, &s.y));
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(VecSetRandom(s.x, rnd));
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(BareCreate((int)N, mult, FFTW_ESTIMATE, &s.bare[0]));
  PetscCall(BareCreate((int)N, mult, FFTW_MEASURE, &s.bare[1]));
  PetscCall(EvenCreate((int)N, mult, &s.even));
  PetscCall(TimeAll(&s, t));
  EvenDestroy(&s.even);
  BareDestroy(&s.bare[0]);
  BareDestroy(&s.bare[1]);
  PetscCall(VecDestroy(&s.x));
  PetscCall(VecDestroy(&s.y));
  PetscCall(PetscFree(mult));
  PetscCall(SnapSpectralDestroy(&s.sp));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscMPIInt size;
  PetscInt    nonly = 0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "bench_spectral", NULL);
  PetscCall(PetscOptionsInt("-bench_n", "Time only this grid size N (a power of 2 from 4096 to 262144) [points]; 0: all", NULL, nonly, &nonly, NULL));
  PetscOptionsEnd();
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  if (size > 1) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "bench_spectral: runs on one rank; ignoring the other %d\n", size - 1));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "# one SnapSpectralApply (multiplier |q|/2) vs a bare FFTW r2c + multiply + c2r pair; best of %d batches >= %.2g s\n", NBATCH,
                        MIN_BATCH_S));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "# ratio = t_apply / t_bare_measure; t_even_measure_us: the same operator on an even field, N/2 + 1 points, FFTW "
                        "REDFT00 pair (MEASURE)\n"));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%8s %12s %20s %19s %7s %18s\n", "N", "t_apply_us", "t_bare_estimate_us", "t_bare_measure_us", "ratio",
                        "t_even_measure_us"));
  for (PetscInt N = 4096; N <= 262144; N *= 2) {
    double t[NSUBJ];
    if (nonly && N != nonly) continue;
    PetscCall(BenchOne(N, t));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%8" PetscInt_FMT " %12.2f %20.2f %19.2f %7.3f %18.2f\n", N, 1e6 * t[0], 1e6 * t[1], 1e6 * t[2],
                          t[0] / t[2], 1e6 * t[3]));
  }
  PetscCall(PetscFinalize());
  return 0;
}
