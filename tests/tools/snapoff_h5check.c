/* Reads back the HDF5 snapshots of snapoff (-pull_snapshots_format hdf5;
 * src/observe/snapshot_hdf5.c) through PetscViewerHDF5 and VecLoad, on any
 * number of ranks, for tests/integration/pull_hdf5.sh.
 *
 * Usage: snapoff_h5check FILE.h5 OUTDIR GROUP... [--has DATASET...]
 * Prints the root attributes ("attr NAME = VALUE"), then for each group
 * /snapshots/GROUP one line
 *   snapshot GROUP label L step S t T d D z Z F F Fsum FS gdev E fields K extra_w X
 * with Fsum = dA sum sigma_int (what F must be), gdev = max |g - (h + z - u)|
 * (the gap recomputed from the read u, h and the z attribute), K the number
 * of fields read (u, g, sigma_int, w_1 .. w_m), X = 1 if a w_{m+1} exists (it
 * must not). OUTDIR/GROUP.txt gets the line (2-D: the row iy = n/2, the cut
 * y = 0 of the CSV snapshots) with the columns u g sigma_int w_1 .. w_m,
 * 17 significant digits, for the comparison with PREFIX_LABEL.csv. After
 * --has, each DATASET (a path in the file, e.g. from the XDMF index) gets a
 * line "has DATASET yes|no". */
#include <snapoff/startup.h>
#include <petscvec.h>
#include <petscviewerhdf5.h>
#include <stdio.h>
#include <string.h>

static PetscErrorCode Load(PetscViewer v, const char group[], const char name[], Vec *x)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerHDF5PushGroup(v, group));
  PetscCall(VecCreate(PETSC_COMM_WORLD, x));
  PetscCall(PetscObjectSetName((PetscObject)*x, name));
  PetscCall(VecLoad(*x, v));
  PetscCall(PetscViewerHDF5PopGroup(v));
  PetscFunctionReturn(0);
}

static PetscErrorCode PrintStringAttr(PetscViewer v, const char name[])
{
  char *s = NULL;

  PetscFunctionBegin;
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", name, PETSC_STRING, NULL, &s));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "attr %s = %s\n", name, s));
  PetscCall(PetscFree(s));
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(int argc, char **argv)
{
  PetscViewer v;
  PetscInt    dim, nside, N, m, nsnap;
  PetscReal   dA, L, dx;
  Vec         h;
  const char *strs[]  = {"program", "version", "git_hash", "command_line", "geometry", "czm", "rheology"};
  const char *reals[] = {"L", "dx", "dA", "R0", "E0", "E1", "E_relaxed", "E_instant", "tau", "dgamma", "gc", "vp", "z0"};

  PetscFunctionBegin;
  PetscCheck(argc >= 3, PETSC_COMM_WORLD, PETSC_ERR_USER, "usage: snapoff_h5check FILE.h5 OUTDIR GROUP...");
  PetscCall(PetscViewerHDF5Open(PETSC_COMM_WORLD, argv[1], FILE_MODE_READ, &v));
  for (size_t k = 0; k < sizeof(strs) / sizeof(strs[0]); k++) PetscCall(PrintStringAttr(v, strs[k]));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "dim", PETSC_INT, NULL, &dim));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "nside", PETSC_INT, NULL, &nside));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "N", PETSC_INT, NULL, &N));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "internal_variables", PETSC_INT, NULL, &m));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "snapshots", PETSC_INT, NULL, &nsnap));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "attr dim = %" PetscInt_FMT "\nattr nside = %" PetscInt_FMT "\nattr N = %" PetscInt_FMT
                        "\nattr internal_variables = %" PetscInt_FMT "\nattr snapshots = %" PetscInt_FMT "\n",
                        dim, nside, N, m, nsnap));
  for (size_t k = 0; k < sizeof(reals) / sizeof(reals[0]); k++) {
    PetscReal x;
    PetscCall(PetscViewerHDF5ReadAttribute(v, "/", reals[k], PETSC_REAL, NULL, &x));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "attr %s = %.17g\n", reals[k], (double)x));
  }
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "dA", PETSC_REAL, NULL, &dA));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "L", PETSC_REAL, NULL, &L));
  PetscCall(PetscViewerHDF5ReadAttribute(v, "/", "dx", PETSC_REAL, NULL, &dx));
  PetscCall(Load(v, "/grid", "h", &h));
  {
    PetscInt Nh;
    PetscCall(VecGetSize(h, &Nh));
    PetscCheck(Nh == N, PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "/grid/h has %" PetscInt_FMT " values, N = %" PetscInt_FMT, Nh, N);
  }
  for (int a = 3; a < argc; a++) {
    if (!strcmp(argv[a], "--has")) {
      for (int b = a + 1; b < argc; b++) {
        PetscBool has;
        PetscCall(PetscViewerHDF5HasDataset(v, argv[b], &has));
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "has %s %s\n", argv[b], has ? "yes" : "no"));
      }
      break;
    }
    char        group[256], path[PETSC_MAX_PATH_LEN], *label = NULL, wname[300];
    PetscReal   t, d, z, F, gdev;
    PetscScalar sum;
    PetscInt    step, nf = 3 + m;
    PetscBool   extra;
    Vec         f[3 + 16], r;
    snprintf(group, sizeof(group), "/snapshots/%s", argv[a]);
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "t", PETSC_REAL, NULL, &t));
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "d", PETSC_REAL, NULL, &d));
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "z", PETSC_REAL, NULL, &z));
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "F", PETSC_REAL, NULL, &F));
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "step", PETSC_INT, NULL, &step));
    PetscCall(PetscViewerHDF5ReadAttribute(v, group, "label", PETSC_STRING, NULL, &label));
    PetscCheck(m <= 16, PETSC_COMM_WORLD, PETSC_ERR_SUP, "more than 16 internal variables");
    PetscCall(Load(v, group, "u", &f[0]));
    PetscCall(Load(v, group, "g", &f[1]));
    PetscCall(Load(v, group, "sigma_int", &f[2]));
    for (PetscInt i = 0; i < m; i++) {
      snprintf(wname, sizeof(wname), "w_%" PetscInt_FMT, i + 1);
      PetscCall(Load(v, group, wname, &f[3 + i]));
    }
    snprintf(wname, sizeof(wname), "%s/w_%" PetscInt_FMT, group, m + 1);
    PetscCall(PetscViewerHDF5HasDataset(v, wname, &extra));
    /* gdev = max |g - (h + z - u)| */
    PetscCall(VecDuplicate(f[0], &r));
    PetscCall(VecWAXPY(r, -1.0, f[0], h));
    PetscCall(VecShift(r, z));
    PetscCall(VecAXPY(r, -1.0, f[1]));
    PetscCall(VecNorm(r, NORM_INFINITY, &gdev));
    PetscCall(VecSum(f[2], &sum));
    PetscCall(PetscPrintf(
        PETSC_COMM_WORLD,
        "snapshot %s label %s step %" PetscInt_FMT " t %.17g d %.17g z %.17g F %.17g Fsum %.17g gdev %.3e fields %" PetscInt_FMT " extra_w %d\n",
        argv[a], label, step, (double)t, (double)d, (double)z, (double)F, (double)(dA * PetscRealPart(sum)), (double)gdev, nf, (int)extra));
    /* the cut on rank 0 */
    {
      Vec                z0[3 + 16];
      VecScatter         sc;
      PetscMPIInt        rank;
      const PetscInt     off = dim == 2 ? (nside / 2) * nside : 0;
      const PetscScalar *a0[3 + 16];
      PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
      for (PetscInt k = 0; k < nf; k++) {
        PetscCall(VecScatterCreateToZero(f[k], &sc, &z0[k]));
        PetscCall(VecScatterBegin(sc, f[k], z0[k], INSERT_VALUES, SCATTER_FORWARD));
        PetscCall(VecScatterEnd(sc, f[k], z0[k], INSERT_VALUES, SCATTER_FORWARD));
        PetscCall(VecScatterDestroy(&sc));
        PetscCall(VecGetArrayRead(z0[k], &a0[k]));
      }
      if (rank == 0) {
        FILE *fp;
        snprintf(path, sizeof(path), "%s/%s.txt", argv[2], argv[a]);
        fp = fopen(path, "w");
        PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
        for (PetscInt i = 0; i < nside; i++) {
          for (PetscInt k = 0; k < nf; k++) fprintf(fp, "%s%.17g", k ? " " : "", (double)PetscRealPart(a0[k][off + i]));
          fprintf(fp, "\n");
        }
        PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", path);
      }
      for (PetscInt k = 0; k < nf; k++) {
        PetscCall(VecRestoreArrayRead(z0[k], &a0[k]));
        PetscCall(VecDestroy(&z0[k]));
      }
    }
    for (PetscInt k = 0; k < nf; k++) PetscCall(VecDestroy(&f[k]));
    PetscCall(VecDestroy(&r));
    PetscCall(PetscFree(label));
  }
  (void)L;
  (void)dx;
  PetscCall(VecDestroy(&h));
  PetscCall(PetscViewerDestroy(&v));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  (void)SnapStartupEnvironment(); /* a singleton start without the session folder, as snapoff */
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  ierr = Run(argc, argv);
  if (ierr) {
    PetscCall(PetscFinalize());
    return 1;
  }
  PetscCall(PetscFinalize());
  return 0;
}
