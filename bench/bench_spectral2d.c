/* Benchmark of the 2-D spectral operator on P ranks: one SnapSpectralApply
 * (multiplier |q|/2) on the n x n grid, distributed (-spectral_distributed
 * yes: FFTW-MPI slabs, rows / all-to-all / columns) against replicated (no:
 * the field gathered on every rank, FFTW's serial r2c_2d on each), with the
 * planner of the run (-fftw_measure, wisdom as in snapoff). Each time is the
 * best of NBATCH batches (each at least MIN_BATCH_S of wall time) of the mean
 * wall time per application, the batches synchronised by a barrier (the best
 * batch is the least disturbed by other processes on a shared machine).
 * Also the process's CPU time per application over all batches (rank 0).
 * Usage: mpiexec -n P build/bench/bench_spectral2d [-n "64 128 ..."]
 * Columns: P, n, path, t_wall_us, t_cpu_us (rank 0), speedup of distributed
 * over replicated at this P. */
#include <petscsys.h>
#include <petscvec.h>
#include <petsctime.h>
#include <time.h>
#include <snapoff/spectral.h>

#define NBATCH 7
static const double MIN_BATCH_S = 0.1;

static PetscErrorCode TimeApply(PetscInt n, const char *dist, double *twall, double *tcpu)
{
  SnapSpectral sp;
  PetscReal   *mult;
  Vec          x, y;
  PetscInt     nm, reps = 1;
  double       best = 1e300, cpu = 0;
  long         napp = 0;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-spectral_distributed", dist));
  PetscCall(SnapSpectralCreateDim(PETSC_COMM_WORLD, 2, n, 1.0, &sp));
  PetscCall(PetscOptionsClearValue(NULL, "-spectral_distributed"));
  nm = SnapSpectralNumModes(sp);
  PetscCall(PetscMalloc1(PetscMax(nm, 1), &mult));
  for (PetscInt k = 0; k < nm; k++) mult[k] = 0.5 * SnapSpectralAbsQ(sp)[k];
  if (SnapSpectralMeanMode(sp) >= 0) mult[SnapSpectralMeanMode(sp)] = 1.0;
  PetscCall(SnapSpectralCreateVec(sp, &x));
  PetscCall(VecDuplicate(x, &y));
  PetscCall(VecSetRandom(x, NULL));
  PetscCall(SnapSpectralApply(sp, mult, x, y)); /* warm-up */
  for (int b = 0; b < NBATCH; b++) {
    double t0, t1, c0, c1;
    for (;;) {
      PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
      t0 = MPI_Wtime();
      c0 = (double)clock() / CLOCKS_PER_SEC;
      for (PetscInt r = 0; r < reps; r++) PetscCall(SnapSpectralApply(sp, mult, x, y));
      PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
      t1 = MPI_Wtime();
      c1 = (double)clock() / CLOCKS_PER_SEC;
      PetscCallMPI(MPI_Bcast(&t1, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD));
      PetscCallMPI(MPI_Bcast(&t0, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD));
      if (t1 - t0 >= MIN_BATCH_S) break;
      reps *= 2;
    }
    best = PetscMin(best, (t1 - t0) / (double)reps);
    cpu += c1 - c0;
    napp += reps;
  }
  *twall = best;
  *tcpu  = cpu / (double)napp;
  PetscCall(VecDestroy(&x));
  PetscCall(VecDestroy(&y));
  PetscCall(PetscFree(mult));
  PetscCall(SnapSpectralDestroy(&sp));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscInt    ns[16] = {64, 128, 256, 512, 1024}, nn = 5;
  PetscMPIInt size;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "bench_spectral2d", NULL);
  PetscCall(PetscOptionsIntArray("-n", "Grid sizes n (n x n points) [count]", NULL, ns, &nn, NULL));
  PetscOptionsEnd();
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "# one 2-D SnapSpectralApply, best of %d batches >= %.2g s; cpu: rank 0, mean\n", NBATCH, MIN_BATCH_S));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "P,n,t_dist_wall_us,t_dist_cpu_us,t_repl_wall_us,t_repl_cpu_us,repl_over_dist\n"));
  for (PetscInt i = 0; i < nn; i++) {
    double wd, cd, wr, cr;
    PetscCall(TimeApply(ns[i], "yes", &wd, &cd));
    PetscCall(TimeApply(ns[i], "no", &wr, &cr));
    PetscCall(
        PetscPrintf(PETSC_COMM_WORLD, "%d,%d,%.1f,%.1f,%.1f,%.1f,%.2f\n", (int)size, (int)ns[i], 1e6 * wd, 1e6 * cd, 1e6 * wr, 1e6 * cr, wr / wd));
  }
  PetscCall(PetscFinalize());
  return 0;
}
