/* Spectral operator on a 1-D or 2-D periodic grid (see include/snapoff/spectral.h).
 *
 * Two ways of transforming, chosen at creation:
 *
 * Replicated (1-D always; 2-D with -spectral_distributed no): FFTW's serial
 * r2c/c2r pair on N points (1-D) or on the n x n grid (r2c_2d), planned once.
 * On several ranks the distributed field is gathered on every rank
 * (VecScatter to all), transformed redundantly, and each rank keeps its own
 * slice of the result: bit-identical to the one-rank result.
 *
 * Distributed (2-D, -spectral_distributed auto or yes): the field lives in
 * FFTW-MPI's slabs (rank r owns the rows local_0_start .. +local_n0 of
 * fftw_mpi_local_size_many_transposed) and is transformed as rows, a global
 * transpose, columns:
 *   1. each local row (n reals) by a serial 1-D r2c of length n -> n/2+1 modes;
 *   2. the n x (n/2+1) complex array transposed by FFTW-MPI's transpose plan
 *      (fftw_mpi_plan_many_transpose: an all-to-all), so that rank r holds
 *      the mode columns i = local_1_start .. +local_n1, each with all n
 *      y-wavenumbers contiguous;
 *   3. each local column by a serial 1-D complex DFT of length n.
 * The multiplier is applied there (the "transposed-out" layout: the spectrum
 * is never transposed back), and the inverse runs the three steps backwards
 * (2 all-to-alls per pair). The 1-D transforms are the same plans (rank 0's
 * wisdom) applied to one row or column at a time, so every mode's value is
 * computed by the same arithmetic on any number of ranks: the result is
 * bit-identical for 1, 2, 3 ... ranks (the reproducibility rule of
 * docs/robustness.md section 10), which FFTW-MPI's own 2-D plans do not
 * promise (they choose their algorithm by the number of processes). The
 * quadratic form adds the modes column by column (8 interleaved partial
 * sums), the column sums gathered and added in column order: also
 * rank-independent. */
#include <petscvec.h>
#include <complex.h> /* before fftw3.h: fftw_complex is then C99 double _Complex */
#include <fftw3.h>
#include <fftw3-mpi.h>
#include <snapoff/spectral.h>
#include <snapoff/reduce.h>
#include <snapoff/simd.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <unistd.h>
#include <sys/stat.h>

static PetscLogEvent SnapSpectralEvent = 0;

struct _p_SnapSpectral {
  MPI_Comm    comm;
  PetscMPIInt size, rank;
  PetscInt    dim, n; /* interface dimension (1 or 2) and points per side */
  PetscInt    N, nmodes, rstart, nlocal;
  PetscInt    mean;   /* local index of the q = 0 mode, -1 when another rank holds it */
  PetscBool   dist;   /* distributed 2-D transform */
  PetscInt   *ranges; /* ownership ranges of the field, size + 1 */
  PetscReal   L;
  PetscReal  *qabs;
  /* replicated */
  double       *rbuf;
  fftw_complex *cbuf, *cbuf2; /* cbuf2: second spectrum of SnapSpectralApply2 */
  fftw_plan     fwd, bwd;
  Vec           full; /* gathered copy (only when size > 1) */
  VecScatter    toall;
  /* distributed: rows [l0s, l0s + ln0) of the field, mode columns [l1s, l1s + ln1) */
  ptrdiff_t     ln0, l0s, ln1, l1s;
  fftw_complex *tbuf, *tbuf2;           /* transposed spectra: column i - l1s, then j = 0..n-1 */
  fftw_plan     rowf, rowb, colf, colb; /* serial 1-D plans: row r2c/c2r (n), column c2c forward/backward (n) */
  fftw_plan     tfwd, tbwd;             /* FFTW-MPI transposes: rows -> columns and back */
  PetscMPIInt  *mcnt, *mdsp;            /* mode columns per rank and offsets (quadratic form) */
  PetscReal    *mcol, *mall;            /* column sums: local, all n/2+1 */
  Vec           layout;                 /* template distributed Vec */
  /* mode space (SnapSpectralCreateModeVec, made on first use) */
  Vec           mlayout; /* template mode Vec: (Re, Im) of the modes [mstart, mstart + mcount) */
  PetscInt      mstart, mcount;
  PetscReal    *mw, *mwinv;    /* weight sqrt(c_k/N) of every mode this rank holds, and 1/(N w_k) */
  PetscMPIInt  *mrcnt, *mrdsp; /* replicated on several ranks: doubles per rank and offsets of the slices */
  PetscInt64    transforms;    /* single r2c or c2r transforms */
  PetscLogEvent event;
};

static const char *const DistChoices[] = {"auto", "yes", "no"};

/* -fftw_measure, -fftw_planner, -fftw_wisdom and -spectral_distributed; effort:
 * FFTW_ESTIMATE, FFTW_MEASURE or FFTW_PATIENT. The wisdom file's
 * default location is $XDG_CACHE_HOME/snapoff/fftw-wisdom, or
 * ~/.cache/snapoff/fftw-wisdom without XDG_CACHE_HOME; none when neither
 * variable is set. wisdom[0] = 0: no file. dist: 0 auto, 1 yes, 2 no. */
static const char *const PlannerChoices[] = {"measure", "patient", "SnapFFTWPlanner", "SNAP_FFTW_", NULL};

static PetscErrorCode SpectralOptions(MPI_Comm comm, unsigned *effort, char wisdom[], size_t len, PetscInt *dist)
{
  PetscBool measure                 = PETSC_TRUE;
  char      opt[PETSC_MAX_PATH_LEN] = "default";
  PetscEnum planner                 = (PetscEnum)0;
  PetscBool planner_set             = PETSC_FALSE;

  PetscFunctionBegin;
  *dist = 0;
  PetscOptionsBegin(comm, NULL, "Spectral operator (FFTW)", NULL);
  PetscCall(PetscOptionsBool("-fftw_measure", "Plan the transforms with FFTW_MEASURE (faster, timing-based) instead of FFTW_ESTIMATE (deterministic)",
                             NULL, measure, &measure, NULL));
  PetscCall(PetscOptionsEnum("-fftw_planner",
                             "Planner effort of the timing-based plans (with -fftw_measure true): measure (FFTW_MEASURE, a fraction of a second "
                             "to plan) or patient (FFTW_PATIENT: minutes to plan at N = 262144, once per machine and size when a wisdom file "
                             "keeps the plans; later measure runs reuse them; docs/performance.md: pairs at N = 262144 5 % faster in an R0 = 64 "
                             "pull, 18-26 % in a loop of pairs alone) [choice]",
                             NULL, PlannerChoices, planner, &planner, &planner_set));
  PetscCall(PetscOptionsString("-fftw_wisdom",
                               "FFTW wisdom file [path] read before and updated after timing-based planning (-fftw_planner measure or patient; not "
                               "used with -fftw_measure false); "
                               "default: $XDG_CACHE_HOME/snapoff/fftw-wisdom or ~/.cache/snapoff/fftw-wisdom; none: no file",
                               NULL, opt, opt, sizeof(opt), NULL));
  PetscCall(PetscOptionsEList("-spectral_distributed",
                              "2-D interfaces: transform the field in FFTW-MPI slabs, rows/all-to-all/columns, no rank holding a whole field "
                              "(yes), or gather it on every rank and transform it redundantly (no); auto: yes (docs/performance.md: the "
                              "crossover) [choice]. Line contacts always gather (no distributed 1-D r2c in FFTW-MPI)",
                              NULL, DistChoices, 3, DistChoices[0], dist, NULL));
  PetscOptionsEnd();
  PetscCheck(measure || !planner_set, comm, PETSC_ERR_USER,
             "option -fftw_planner %s is given with -fftw_measure false (FFTW_ESTIMATE plans, no planner effort to choose): drop one of them",
             PlannerChoices[planner]);
  *effort   = measure ? (planner == 1 ? FFTW_PATIENT : FFTW_MEASURE) : FFTW_ESTIMATE;
  wisdom[0] = 0;
  if (!strcmp(opt, "none")) PetscFunctionReturn(0);
  if (strcmp(opt, "default")) {
    PetscCall(PetscStrncpy(wisdom, opt, len));
    PetscFunctionReturn(0);
  }
  {
    const char *xdg = getenv("XDG_CACHE_HOME"), *home = getenv("HOME");
    if (xdg && xdg[0] == '/') snprintf(wisdom, len, "%s/snapoff/fftw-wisdom", xdg); /* the XDG spec: relative values are ignored */
    else if (home && home[0]) snprintf(wisdom, len, "%s/.cache/snapoff/fftw-wisdom", home);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralOptions(MPI_Comm comm, PetscBool *measure)
{
  char     wisdom[PETSC_MAX_PATH_LEN];
  PetscInt dist;
  unsigned effort;

  PetscFunctionBegin;
  PetscCall(SpectralOptions(comm, &effort, wisdom, sizeof(wisdom), &dist));
  *measure = effort != FFTW_ESTIMATE ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Wisdom file (rank 0 only). Reading: the whole file into FFTW; a missing,
 * unreadable or corrupt file is ignored (PetscInfo), and since a failed import
 * may have taken part of the file, the wisdom is then forgotten. Writing:
 * FILE.tmp.PID, then renamed over FILE, so a reader never sees a partial file
 * and concurrent writers leave one complete file; the file's folder and its
 * parent are created if the grandparent exists.
 * Every failure to write (read-only home, full disk) is silent but for PetscInfo:
 * the cache only saves planning time. */
static PetscErrorCode WisdomRead(const char *path)
{
  PetscFunctionBegin;
  if (!path[0]) PetscFunctionReturn(0);
  if (access(path, R_OK)) {
    PetscCall(PetscInfo(NULL, "FFTW wisdom %s not read (%s)\n", path, strerror(errno)));
  } else if (!fftw_import_wisdom_from_filename(path)) {
    fftw_forget_wisdom();
    PetscCall(PetscInfo(NULL, "FFTW wisdom %s is not valid wisdom: ignored\n", path));
  } else PetscCall(PetscInfo(NULL, "FFTW wisdom read from %s\n", path));
  PetscFunctionReturn(0);
}

static PetscErrorCode WisdomWrite(const char *path, const char *wis)
{
  char   dir[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 32];
  FILE  *fp;
  size_t n = strlen(wis);
  int    ok;

  PetscFunctionBegin;
  if (!path[0]) PetscFunctionReturn(0);
  PetscCall(PetscStrncpy(dir, path, sizeof(dir)));
  { /* the file's folder and its parent (~/.cache/snapoff), never more: a missing home is not created */
    char parent[PETSC_MAX_PATH_LEN], grand[PETSC_MAX_PATH_LEN], *c;
    if ((c = strrchr(dir, '/')) && c != dir) *c = 0; /* dir: the file's folder */
    PetscCall(PetscStrncpy(parent, dir, sizeof(parent)));
    if ((c = strrchr(parent, '/')) && c != parent) *c = 0; /* parent of the folder */
    PetscCall(PetscStrncpy(grand, parent, sizeof(grand)));
    if ((c = strrchr(grand, '/')) && c != grand) *c = 0;
    if (strcmp(parent, dir) && strcmp(grand, parent) && !access(grand, F_OK)) (void)mkdir(parent, 0777);
    if (strcmp(parent, dir)) (void)mkdir(dir, 0777);
  }
  snprintf(tmp, sizeof(tmp), "%s.tmp.%ld", path, (long)getpid());
  fp = fopen(tmp, "w");
  if (!fp) {
    PetscCall(PetscInfo(NULL, "FFTW wisdom not written: cannot create %s (%s)\n", tmp, strerror(errno)));
    PetscFunctionReturn(0);
  }
  ok = fwrite(wis, 1, n, fp) == n;
  ok = (fclose(fp) == 0) && ok;
  if (ok) ok = rename(tmp, path) == 0;
  if (!ok) {
    PetscCall(PetscInfo(NULL, "FFTW wisdom not written to %s (%s)\n", path, strerror(errno)));
    (void)remove(tmp);
  } else PetscCall(PetscInfo(NULL, "FFTW wisdom written to %s\n", path));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralCreate(MPI_Comm comm, PetscInt N, PetscReal L, SnapSpectral *out)
{
  PetscFunctionBegin;
  PetscCall(SnapSpectralCreateDim(comm, 1, N, L, out));
  PetscFunctionReturn(0);
}

/* The serial plans of sp: replicated, p[0] forward and p[1] inverse of the
 * whole field (rbuf <-> cbuf); distributed, p[0], p[1] the row r2c/c2r
 * (rbuf row 0 <-> cbuf row 0) and p[2], p[3] the in-place column c2c
 * forward/backward (tbuf column 0). FFTW_UNALIGNED where a later row or column
 * would not have the alignment of the first (not the case for even n with
 * fftw_malloc's 16-byte alignment; checked, not assumed). */
static void MakePlans(SnapSpectral sp, unsigned flags, fftw_plan p[4])
{
  const int n = (int)sp->n, nh = n / 2 + 1;

  p[2] = p[3] = NULL;
  if (!sp->dist) {
    p[0] = sp->dim == 1 ? fftw_plan_dft_r2c_1d(n, sp->rbuf, sp->cbuf, flags) : fftw_plan_dft_r2c_2d(n, n, sp->rbuf, sp->cbuf, flags);
    p[1] = sp->dim == 1 ? fftw_plan_dft_c2r_1d(n, sp->cbuf, sp->rbuf, flags) : fftw_plan_dft_c2r_2d(n, n, sp->cbuf, sp->rbuf, flags);
    return;
  }
  {
    const unsigned rowal = (fftw_alignment_of(sp->rbuf + n) == fftw_alignment_of(sp->rbuf) &&
                            fftw_alignment_of((double *)(sp->cbuf + nh)) == fftw_alignment_of((double *)sp->cbuf))
                               ? 0
                               : FFTW_UNALIGNED;
    const unsigned colal = fftw_alignment_of((double *)(sp->tbuf + n)) == fftw_alignment_of((double *)sp->tbuf) ? 0 : FFTW_UNALIGNED;
    p[0]                 = fftw_plan_dft_r2c_1d(n, sp->rbuf, sp->cbuf, flags | rowal);
    p[1]                 = fftw_plan_dft_c2r_1d(n, sp->cbuf, sp->rbuf, flags | rowal);
    p[2]                 = fftw_plan_dft_1d(n, sp->tbuf, sp->tbuf, FFTW_FORWARD, flags | colal);
    p[3]                 = fftw_plan_dft_1d(n, sp->tbuf, sp->tbuf, FFTW_BACKWARD, flags | colal);
  }
}

static void DestroyPlans(fftw_plan p[4])
{
  for (int i = 0; i < 4; i++)
    if (p[i]) fftw_destroy_plan(p[i]);
}

/* |q| of every mode this rank holds, and the local index of the mean mode. */
static PetscErrorCode SetModes(SnapSpectral sp)
{
  const PetscInt  n = sp->n, nh = n / 2 + 1;
  const PetscReal L = sp->L;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(PetscMax(sp->nmodes, 1), &sp->qabs));
  sp->mean = 0;
  if (sp->dim == 1) {
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->qabs[k] = 2.0 * PETSC_PI * (PetscReal)k / L;
  } else if (!sp->dist) {
    /* r2c_2d layout: mode (j, i) at j (n/2+1) + i, q_x = 2 pi i/L for
     * i = 0..n/2, q_y = 2 pi j'/L with j' = j for j <= n/2, j - n above. */
    for (PetscInt j = 0; j < n; j++) {
      const PetscReal qy = 2.0 * PETSC_PI * (PetscReal)(j <= n / 2 ? j : j - n) / L;
      for (PetscInt i = 0; i < nh; i++) {
        const PetscReal qx   = 2.0 * PETSC_PI * (PetscReal)i / L;
        sp->qabs[j * nh + i] = PetscSqrtReal(qx * qx + qy * qy);
      }
    }
  } else {
    /* transposed layout: local column c (i = l1s + c), then j = 0..n-1 */
    for (PetscInt c = 0; c < (PetscInt)sp->ln1; c++) {
      const PetscReal qx = 2.0 * PETSC_PI * (PetscReal)(sp->l1s + c) / L;
      for (PetscInt j = 0; j < n; j++) {
        const PetscReal qy  = 2.0 * PETSC_PI * (PetscReal)(j <= n / 2 ? j : j - n) / L;
        sp->qabs[c * n + j] = PetscSqrtReal(qx * qx + qy * qy);
      }
    }
    sp->mean = (sp->l1s == 0 && sp->ln1 > 0) ? 0 : -1;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralCreateDim(MPI_Comm comm, PetscInt dim, PetscInt n, PetscReal L, SnapSpectral *out)
{
  SnapSpectral sp;
  PetscClassId cid;
  PetscInt     N, dist, B;
  PetscBool    measure; /* timing-based plans: effort != FFTW_ESTIMATE */
  unsigned     effort;  /* FFTW_ESTIMATE, FFTW_MEASURE or FFTW_PATIENT (-fftw_measure, -fftw_planner) */
  char         wisdom[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCheck(dim == 1 || dim == 2, comm, PETSC_ERR_SUP, "spectral operator: interface dimension %" PetscInt_FMT " not supported (1 or 2)", dim);
  PetscCheck(n >= 4 && n % 2 == 0, comm, PETSC_ERR_USER, "grid size N = %" PetscInt_FMT " must be even and >= 4", n);
  PetscCall(SpectralOptions(comm, &effort, wisdom, sizeof(wisdom), &dist));
  measure = effort != FFTW_ESTIMATE ? PETSC_TRUE : PETSC_FALSE;
  PetscCheck(dim == 2 || dist != 1, comm, PETSC_ERR_USER,
             "option -spectral_distributed: value yes is not allowed with a line contact (1-D interface); FFTW-MPI has no distributed 1-D "
             "r2c transform (use auto or no)");
  N = dim == 1 ? n : n * n;
  PetscCall(PetscNew(&sp));
  sp->comm = comm;
  sp->dim  = dim;
  sp->n    = n;
  sp->N    = N;
  sp->L    = L;
  sp->dist = (dim == 2 && dist != 2) ? PETSC_TRUE
                                     : PETSC_FALSE; /* auto: distributed for every 2-D grid (a rule of n alone: 1 and P ranks take the same path) */
  PetscCallMPI(MPI_Comm_size(comm, &sp->size));
  PetscCallMPI(MPI_Comm_rank(comm, &sp->rank));
  /* FFTW-MPI's solvers registered in every process, 1-D and 2-D alike: a
   * wisdom file records a signature of the planner's registered solvers and
   * FFTW refuses to import one written under another set. Registering them
   * only for 2-D grids made the line contact's and the sphere's processes
   * refuse each other's files, each replacing the file by its own wisdom: a
   * sphere run wiped the cylinder's N = 262144 plans (measured: 2647 B of
   * wisdom became 1867 B, the next R0 = 64 run planned again, 9 s). The MPI
   * solvers apply only to MPI problems: serial plans are unchanged. */
  {
    static PetscBool fftw_mpi_ready = PETSC_FALSE;
    if (!fftw_mpi_ready) {
      fftw_mpi_init();
      fftw_mpi_ready = PETSC_TRUE;
    }
  }
  if (dim == 2) {
    /* FFTW-MPI's slabs: rows of the n x n field and columns of the n x (n/2+1)
     * spectrum (complex = 2 doubles); used for the Vec layout of both 2-D
     * paths, so that switching the transform changes nothing else */
    const ptrdiff_t dims[2] = {(ptrdiff_t)n, (ptrdiff_t)(n / 2 + 1)};
    ptrdiff_t       alloc;
    alloc =
        fftw_mpi_local_size_many_transposed(2, dims, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK, comm, &sp->ln0, &sp->l0s, &sp->ln1, &sp->l1s);
    sp->nlocal = (PetscInt)sp->ln0 * n;
    if (sp->dist) {
      const size_t nc = (size_t)PetscMax(alloc / 2, PetscMax(n, n / 2 + 1));
      sp->nmodes      = (PetscInt)sp->ln1 * n;
      sp->rbuf        = fftw_alloc_real((size_t)PetscMax(sp->ln0, 1) * (size_t)n);
      sp->cbuf        = fftw_alloc_complex(nc);
      sp->tbuf        = fftw_alloc_complex(nc);
      sp->tbuf2       = fftw_alloc_complex(nc);
      PetscCheck(sp->rbuf && sp->cbuf && sp->tbuf && sp->tbuf2, PETSC_COMM_SELF, PETSC_ERR_MEM,
                 "FFTW could not allocate buffers for n = %" PetscInt_FMT, n);
    }
  } else {
    PetscCall(SnapReduceLocalSize(comm, N, &sp->nlocal));
  }
  if (!sp->dist) {
    sp->nmodes = dim == 1 ? n / 2 + 1 : n * (n / 2 + 1);
    sp->rbuf   = (double *)fftw_malloc(sizeof(double) * (size_t)N);
    sp->cbuf   = (fftw_complex *)fftw_malloc(sizeof(fftw_complex) * (size_t)sp->nmodes);
    sp->cbuf2  = (fftw_complex *)fftw_malloc(sizeof(fftw_complex) * (size_t)sp->nmodes);
    PetscCheck(sp->rbuf && sp->cbuf && sp->cbuf2, PETSC_COMM_SELF, PETSC_ERR_MEM, "FFTW could not allocate buffers for N = %" PetscInt_FMT, N);
  }
  PetscCall(SetModes(sp));
  /* Planner effort (-fftw_planner): FFTW_MEASURE plans run 1.2-1.9x faster
   * than FFTW_ESTIMATE ones for N = 4096..262144 (bench/bench_spectral), at a
   * planning cost of a fraction of a second, once. Rank 0 plans and its
   * wisdom is broadcast, so every rank executes the same algorithm and the
   * redundant (or row/column) transforms agree bit for bit. ESTIMATE is
   * deterministic across runs; MEASURE may pick another algorithm on another
   * run (last-bit differences only), unless the plans come from the same
   * wisdom file (-fftw_wisdom, kept by default in the user's cache: planned
   * once per machine and size, the same plans on every later run).
   * -fftw_planner patient plans with FFTW_PATIENT (minutes at N = 262144,
   * pairs 5 % faster in a pull there, docs/performance.md session 15); its
   * wisdom serves the later MEASURE requests too (FFTW takes the wisdom of
   * a more patient planner), so one patient run per machine and size is
   * enough. */
  {
    unsigned  flags = effort;
    fftw_plan p[4];
    if (measure) {
      /* Wisdom file (-fftw_wisdom): rank 0 reads it, plans (instantly for the
       * sizes it knows), writes it back if the plans added wisdom, and sends
       * its wisdom to the other ranks, which plan from it alone. ESTIMATE
       * never touches wisdom: those runs stay bit-reproducible. */
      char *wis = NULL;
      int   len = 0;
      if (!sp->rank) {
        char *before;
        PetscCall(WisdomRead(wisdom));
        before = fftw_export_wisdom_to_string();
        MakePlans(sp, flags, p);
        DestroyPlans(p);
        wis = fftw_export_wisdom_to_string();
        if (!before || strcmp(before, wis)) {
          /* the file again, merged in before writing: another run may have
           * added its sizes since this one read it (two runs at once, each
           * writing what it had read plus its own plans, lost the other's:
           * seen as a wisdom file that shrank and an R0 = 64 run that
           * planned N = 262144 with MEASURE again); the window left is the
           * moment between this read and the rename */
          if (wisdom[0] && !access(wisdom, R_OK) && fftw_import_wisdom_from_filename(wisdom)) {
            free(wis);
            wis = fftw_export_wisdom_to_string();
          }
          PetscCall(WisdomWrite(wisdom, wis));
        }
        len = (int)strlen(wis) + 1;
        free(before);
      }
      if (sp->size > 1) {
        PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
        if (sp->rank) PetscCall(PetscMalloc1(len, &wis));
        PetscCallMPI(MPI_Bcast(wis, len, MPI_CHAR, 0, comm));
        if (sp->rank) {
          PetscCheck(fftw_import_wisdom_from_string(wis), PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW could not import the wisdom of rank 0");
          PetscCall(PetscFree(wis));
          flags = FFTW_WISDOM_ONLY | effort;
        }
      }
      if (!sp->rank) free(wis);
    }
    /* planning with MEASURE overwrites the buffers: they hold no data yet */
    MakePlans(sp, flags, p);
    if (!sp->dist) {
      sp->fwd = p[0];
      sp->bwd = p[1];
      PetscCheck(sp->fwd && sp->bwd, PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW could not plan a transform of size %" PetscInt_FMT, N);
    } else {
      sp->rowf = p[0];
      sp->rowb = p[1];
      sp->colf = p[2];
      sp->colb = p[3];
      PetscCheck(sp->rowf && sp->rowb && sp->colf && sp->colb, PETSC_COMM_SELF, PETSC_ERR_LIB,
                 "FFTW could not plan the 1-D transforms of length %" PetscInt_FMT, n);
    }
  }
  if (sp->dist) {
    /* the all-to-alls: exact data movement, so the planner (MEASURE with
     * -fftw_measure: FFTW-MPI times them collectively and every rank takes
     * the same plan) changes the speed only, never a bit of the result */
    const ptrdiff_t nn = (ptrdiff_t)n, nh = (ptrdiff_t)(n / 2 + 1);
    const unsigned  tflags = measure ? FFTW_MEASURE : FFTW_ESTIMATE;
    sp->tfwd =
        fftw_mpi_plan_many_transpose(nn, nh, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK, (double *)sp->cbuf, (double *)sp->tbuf, comm, tflags);
    sp->tbwd =
        fftw_mpi_plan_many_transpose(nh, nn, 2, FFTW_MPI_DEFAULT_BLOCK, FFTW_MPI_DEFAULT_BLOCK, (double *)sp->tbuf, (double *)sp->cbuf, comm, tflags);
    PetscCheck(sp->tfwd && sp->tbwd, PETSC_COMM_SELF, PETSC_ERR_LIB,
               "FFTW-MPI could not plan the transposes of the %" PetscInt_FMT " x %" PetscInt_FMT " spectrum", n, n / 2 + 1);
    /* mode columns of every rank, for the quadratic form's ordered sum */
    {
      PetscMPIInt mine[2], *all;
      PetscCall(PetscMPIIntCast((PetscInt)sp->l1s, &mine[0]));
      PetscCall(PetscMPIIntCast((PetscInt)sp->ln1, &mine[1]));
      PetscCall(PetscMalloc1(2 * sp->size, &all));
      PetscCall(PetscMalloc2(sp->size, &sp->mcnt, sp->size, &sp->mdsp));
      PetscCallMPI(MPI_Allgather(mine, 2, MPI_INT, all, 2, MPI_INT, comm));
      for (PetscMPIInt r = 0; r < sp->size; r++) {
        sp->mdsp[r] = all[2 * r];
        sp->mcnt[r] = all[2 * r + 1];
      }
      PetscCall(PetscFree(all));
      PetscCall(PetscMalloc2(PetscMax(sp->ln1, 1), &sp->mcol, n / 2 + 1, &sp->mall));
    }
  }
  /* chunk-aligned layout with rank-independent reductions (src/reduce.c):
   * every Vec duplicated from it sums in the same order on any number of ranks
   * (2-D: chunks of whole rows, so FFTW's slabs are whole chunks) */
  B = SnapReduceChunkSize(N, dim == 2 ? n : 0);
  PetscCall(VecCreateMPI(comm, sp->nlocal, N, &sp->layout));
  PetscCall(SnapReduceRegisterChunk(sp->layout, B));
  PetscCall(VecGetOwnershipRange(sp->layout, &sp->rstart, NULL));
  {
    const PetscInt *rr;
    PetscCall(VecGetOwnershipRanges(sp->layout, &rr));
    PetscCall(PetscMalloc1(sp->size + 1, &sp->ranges));
    PetscCall(PetscArraycpy(sp->ranges, rr, sp->size + 1));
  }
  if (sp->size > 1 && !sp->dist) PetscCall(VecScatterCreateToAll(sp->layout, &sp->toall, &sp->full));
  if (!SnapSpectralEvent) {
    PetscCall(PetscClassIdRegister("SnapSpectral", &cid));
    PetscCall(PetscLogEventRegister("SnapFFTPair", cid, &SnapSpectralEvent));
  }
  sp->event = SnapSpectralEvent;
  *out      = sp;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralDestroy(SnapSpectral *spp)
{
  SnapSpectral sp = *spp;

  PetscFunctionBegin;
  if (!sp) PetscFunctionReturn(0);
  {
    fftw_plan p[4] = {sp->fwd, sp->bwd, sp->rowf, sp->rowb};
    DestroyPlans(p);
    p[0] = sp->colf;
    p[1] = sp->colb;
    p[2] = sp->tfwd;
    p[3] = sp->tbwd;
    DestroyPlans(p);
  }
  fftw_free(sp->rbuf);
  fftw_free(sp->cbuf);
  if (sp->cbuf2) fftw_free(sp->cbuf2);
  if (sp->tbuf) fftw_free(sp->tbuf);
  if (sp->tbuf2) fftw_free(sp->tbuf2);
  if (sp->dist) {
    PetscCall(PetscFree2(sp->mcnt, sp->mdsp));
    PetscCall(PetscFree2(sp->mcol, sp->mall));
  }
  PetscCall(PetscFree(sp->qabs));
  PetscCall(PetscFree(sp->ranges));
  if (sp->mlayout) {
    PetscCall(SnapReduceUnregister(sp->mlayout));
    PetscCall(VecDestroy(&sp->mlayout));
    PetscCall(PetscFree2(sp->mw, sp->mwinv));
    PetscCall(PetscFree2(sp->mrcnt, sp->mrdsp));
  }
  PetscCall(SnapReduceUnregister(sp->layout));
  PetscCall(VecDestroy(&sp->layout));
  PetscCall(VecDestroy(&sp->full));
  PetscCall(VecScatterDestroy(&sp->toall));
  PetscCall(PetscFree(*spp));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralCreateVec(SnapSpectral sp, Vec *v)
{
  PetscFunctionBegin;
  PetscCall(VecDuplicate(sp->layout, v));
  PetscFunctionReturn(0);
}

PetscInt         SnapSpectralNumModes(SnapSpectral sp) { return sp->nmodes; }
const PetscReal *SnapSpectralAbsQ(SnapSpectral sp) { return sp->qabs; }
PetscInt         SnapSpectralMeanMode(SnapSpectral sp) { return sp->mean; }
PetscBool        SnapSpectralDistributed(SnapSpectral sp) { return sp->dist; }
PetscReal        SnapSpectralQ1(SnapSpectral sp) { return 2.0 * PETSC_PI / sp->L; }
PetscReal        SnapSpectralPairs(SnapSpectral sp) { return 0.5 * (PetscReal)sp->transforms; }
PetscInt         SnapSpectralN(SnapSpectral sp) { return sp->N; }
PetscReal        SnapSpectralL(SnapSpectral sp) { return sp->L; }
PetscInt         SnapSpectralDim(SnapSpectral sp) { return sp->dim; }
PetscInt         SnapSpectralNSide(SnapSpectral sp) { return sp->n; }
PetscReal        SnapSpectralCellMeasure(SnapSpectral sp)
{
  return sp->dim == 1 ? sp->L / (PetscReal)sp->n : (sp->L / (PetscReal)sp->n) * (sp->L / (PetscReal)sp->n);
}

PetscErrorCode SnapSpectralModesMin(SnapSpectral sp, PetscReal *v)
{
  PetscFunctionBegin;
  if (sp->dist && sp->size > 1) PetscCall(MPIU_Allreduce(MPI_IN_PLACE, v, 1, MPIU_REAL, MPIU_MIN, sp->comm));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralModesOr(SnapSpectral sp, PetscBool *b)
{
  PetscFunctionBegin;
  if (sp->dist && sp->size > 1) {
    PetscMPIInt v = *b ? 1 : 0;
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &v, 1, MPI_INT, MPI_LOR, sp->comm));
    *b = v ? PETSC_TRUE : PETSC_FALSE;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralMeanValue(SnapSpectral sp, const PetscReal *mult, PetscReal *v)
{
  PetscFunctionBegin;
  if (!sp->dist || sp->size == 1) {
    *v = mult[sp->mean];
    PetscFunctionReturn(0);
  }
  /* column 0 is rank 0's (FFTW's blocks start there and hold >= 1 column) */
  PetscCheck(sp->rank != 0 || sp->mean == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "spectral operator: the mean mode is not on rank 0");
  *v = sp->mean >= 0 ? mult[sp->mean] : 0.0;
  PetscCallMPI(MPI_Bcast(v, 1, MPIU_REAL, 0, sp->comm));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full)
{
  const PetscScalar *xa;

  PetscFunctionBegin;
  PetscCheck(!sp->dist, sp->comm, PETSC_ERR_SUP,
             "spectral operator: a distributed 2-D field is never gathered whole (SnapSpectralGatherRow/Indices/Support gather parts of it; "
             "-spectral_distributed no gathers)");
  if (sp->size == 1) {
    PetscCall(VecGetArrayRead(x, &xa));
    PetscCall(PetscArraycpy(full, xa, sp->N));
    PetscCall(VecRestoreArrayRead(x, &xa));
  } else {
    PetscCall(VecScatterBegin(sp->toall, x, sp->full, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(sp->toall, x, sp->full, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecGetArrayRead(sp->full, &xa));
    PetscCall(PetscArraycpy(full, xa, sp->N));
    PetscCall(VecRestoreArrayRead(sp->full, &xa));
  }
  PetscFunctionReturn(0);
}

/* vals[t] = x[idx[t]] on every rank, idx ascending (so that rank r's
 * entries are one contiguous run, gathered in place by one Allgatherv). */
PetscErrorCode SnapSpectralGatherIndices(SnapSpectral sp, Vec x, PetscInt nidx, const PetscInt idx[], PetscReal vals[])
{
  const PetscScalar *xa;
  PetscMPIInt       *cnt, *dsp;
  PetscInt           r = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(sp->size, &cnt, sp->size, &dsp));
  for (PetscMPIInt q = 0; q < sp->size; q++) cnt[q] = 0;
  for (PetscInt t = 0; t < nidx; t++) {
    PetscCheck(idx[t] >= 0 && idx[t] < sp->N && (t == 0 || idx[t] > idx[t - 1]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "SnapSpectralGatherIndices: indices must ascend within [0, %" PetscInt_FMT ")", sp->N);
    while (idx[t] >= sp->ranges[r + 1]) r++;
    cnt[r]++;
  }
  dsp[0] = 0;
  for (PetscMPIInt q = 1; q < sp->size; q++) dsp[q] = dsp[q - 1] + cnt[q - 1];
  PetscCall(VecGetArrayRead(x, &xa));
  for (PetscMPIInt t = 0; t < cnt[sp->rank]; t++) vals[dsp[sp->rank] + t] = PetscRealPart(xa[idx[dsp[sp->rank] + t] - sp->rstart]);
  PetscCall(VecRestoreArrayRead(x, &xa));
  if (sp->size > 1) PetscCallMPI(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, vals, cnt, dsp, MPIU_REAL, sp->comm));
  PetscCall(PetscFree2(cnt, dsp));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralGatherRow(SnapSpectral sp, Vec x, PetscInt iy, PetscReal row[])
{
  const PetscInt     lo = sp->dim == 1 ? 0 : iy * sp->n, len = sp->dim == 1 ? sp->N : sp->n;
  const PetscScalar *xa;
  PetscMPIInt       *cnt, *dsp;

  PetscFunctionBegin;
  PetscCheck(sp->dim == 1 || (iy >= 0 && iy < sp->n), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapSpectralGatherRow: row %" PetscInt_FMT, iy);
  PetscCall(PetscMalloc2(sp->size, &cnt, sp->size, &dsp));
  for (PetscMPIInt q = 0; q < sp->size; q++) {
    const PetscInt a = PetscMax(lo, sp->ranges[q]), b = PetscMin(lo + len, sp->ranges[q + 1]);
    cnt[q] = (PetscMPIInt)PetscMax(b - a, 0);
    dsp[q] = (PetscMPIInt)(PetscMax(a, lo) - lo);
  }
  PetscCall(VecGetArrayRead(x, &xa));
  for (PetscMPIInt t = 0; t < cnt[sp->rank]; t++) row[dsp[sp->rank] + t] = PetscRealPart(xa[lo + dsp[sp->rank] + t - sp->rstart]);
  PetscCall(VecRestoreArrayRead(x, &xa));
  if (sp->size > 1) {
    for (PetscMPIInt q = 0; q < sp->size; q++)
      if (!cnt[q]) dsp[q] = 0;
    PetscCallMPI(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, row, cnt, dsp, MPIU_REAL, sp->comm));
  }
  PetscCall(PetscFree2(cnt, dsp));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralGatherSupport(SnapSpectral sp, Vec x, PetscInt *nz, PetscInt **idx, PetscReal **val)
{
  const PetscScalar *xa;
  PetscInt           nl = 0, off;
  PetscMPIInt       *cnt, *dsp, mine;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(x, &xa));
  for (PetscInt i = 0; i < sp->nlocal; i++)
    if (PetscRealPart(xa[i]) != 0.0) nl++;
  PetscCall(PetscMalloc2(sp->size, &cnt, sp->size, &dsp));
  PetscCall(PetscMPIIntCast(nl, &mine));
  if (sp->size > 1) PetscCallMPI(MPI_Allgather(&mine, 1, MPI_INT, cnt, 1, MPI_INT, sp->comm));
  else cnt[0] = mine;
  dsp[0] = 0;
  for (PetscMPIInt q = 1; q < sp->size; q++) dsp[q] = dsp[q - 1] + cnt[q - 1];
  *nz = (PetscInt)dsp[sp->size - 1] + cnt[sp->size - 1];
  PetscCall(PetscMalloc2(PetscMax(*nz, 1), idx, PetscMax(*nz, 1), val));
  off = dsp[sp->rank];
  for (PetscInt i = 0; i < sp->nlocal; i++)
    if (PetscRealPart(xa[i]) != 0.0) {
      (*idx)[off] = sp->rstart + i;
      (*val)[off] = PetscRealPart(xa[i]);
      off++;
    }
  PetscCall(VecRestoreArrayRead(x, &xa));
  if (sp->size > 1) {
    PetscCallMPI(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, *idx, cnt, dsp, MPIU_INT, sp->comm));
    PetscCallMPI(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, *val, cnt, dsp, MPIU_REAL, sp->comm));
  }
  PetscCall(PetscFree2(cnt, dsp));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------ distributed 2-D transform */
/* t = the transposed spectrum of the local rows x (t: local column c, j = 0..n-1 at c n + j) */
static PetscErrorCode DistForward(SnapSpectral sp, Vec x, fftw_complex *t)
{
  const PetscInt     n = sp->n, nh = n / 2 + 1;
  const PetscScalar *xa;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(x, &xa));
  if (sp->ln0 > 0 && fftw_alignment_of((double *)xa) == fftw_alignment_of(sp->rbuf)) {
    /* the rows straight from the Vec (out-of-place r2c keeps its input): no copy */
    for (PetscInt r = 0; r < (PetscInt)sp->ln0; r++) fftw_execute_dft_r2c(sp->rowf, (double *)xa + r * n, sp->cbuf + r * nh);
  } else {
    PetscCall(PetscArraycpy(sp->rbuf, xa, sp->nlocal));
    for (PetscInt r = 0; r < (PetscInt)sp->ln0; r++) fftw_execute_dft_r2c(sp->rowf, sp->rbuf + r * n, sp->cbuf + r * nh);
  }
  PetscCall(VecRestoreArrayRead(x, &xa));
  fftw_mpi_execute_r2r(sp->tfwd, (double *)sp->cbuf, (double *)t);
  for (PetscInt c = 0; c < (PetscInt)sp->ln1; c++) fftw_execute_dft(sp->colf, t + c * n, t + c * n);
  PetscFunctionReturn(0);
}

/* y = the local rows of the inverse transform of t (t is overwritten) */
static PetscErrorCode DistInverse(SnapSpectral sp, fftw_complex *t, Vec y)
{
  const PetscInt n = sp->n, nh = n / 2 + 1;
  PetscScalar   *ya;

  PetscFunctionBegin;
  for (PetscInt c = 0; c < (PetscInt)sp->ln1; c++) fftw_execute_dft(sp->colb, t + c * n, t + c * n);
  fftw_mpi_execute_r2r(sp->tbwd, (double *)t, (double *)sp->cbuf);
  PetscCall(VecGetArray(y, &ya));
  if (sp->ln0 > 0 && fftw_alignment_of((double *)ya) == fftw_alignment_of(sp->rbuf)) { /* straight into the Vec */
    for (PetscInt r = 0; r < (PetscInt)sp->ln0; r++) fftw_execute_dft_c2r(sp->rowb, sp->cbuf + r * nh, (double *)ya + r * n);
  } else {
    for (PetscInt r = 0; r < (PetscInt)sp->ln0; r++) fftw_execute_dft_c2r(sp->rowb, sp->cbuf + r * nh, sp->rbuf + r * n);
    PetscCall(PetscArraycpy(ya, sp->rbuf, sp->nlocal));
  }
  PetscCall(VecRestoreArray(y, &ya));
  PetscFunctionReturn(0);
}

/* Common tail of the applications: counters and log (ntrans transforms in all). */
static PetscErrorCode Count(SnapSpectral sp, PetscInt ntrans)
{
  PetscFunctionBegin;
  sp->transforms += ntrans;
  PetscCall(PetscLogFlops(2.5 * ntrans * sp->N * PetscLog2Real((PetscReal)sp->N) + 2.0 * (ntrans - 1) * sp->nmodes));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* Replicated: inverse transform of cbuf, this rank's part of the result into
 * y. On one rank straight into y's array when it has rbuf's alignment (the
 * plan's new-array interface: the same algorithm, the same bits), saving the
 * copy of N values (R0 = 64: 2 MB per transform). */
static PetscErrorCode InverseToVec(SnapSpectral sp, Vec y)
{
  PetscScalar *ya;

  PetscFunctionBegin;
  PetscCall(VecGetArray(y, &ya));
  if (sp->size == 1 && fftw_alignment_of((double *)ya) == fftw_alignment_of(sp->rbuf)) fftw_execute_dft_c2r(sp->bwd, sp->cbuf, (double *)ya);
  else {
    fftw_execute(sp->bwd);
    PetscCall(PetscArraycpy(ya, sp->rbuf + sp->rstart, sp->nlocal));
  }
  PetscCall(VecRestoreArray(y, &ya));
  PetscFunctionReturn(0);
}

/* Replicated: forward transform of the whole field x into out (cbuf or
 * cbuf2). On one rank straight from x's array when it has rbuf's alignment
 * (an out-of-place r2c keeps its input), else gathered into rbuf first. */
static PetscErrorCode ForwardOf(SnapSpectral sp, Vec x, fftw_complex *out)
{
  const PetscScalar *xa;

  PetscFunctionBegin;
  if (sp->size == 1) {
    PetscCall(VecGetArrayRead(x, &xa));
    if (fftw_alignment_of((double *)xa) == fftw_alignment_of(sp->rbuf)) fftw_execute_dft_r2c(sp->fwd, (double *)xa, out);
    else {
      PetscCall(PetscArraycpy(sp->rbuf, xa, sp->N));
      fftw_execute_dft_r2c(sp->fwd, sp->rbuf, out);
    }
    PetscCall(VecRestoreArrayRead(x, &xa));
  } else {
    PetscCall(SnapSpectralGather(sp, x, sp->rbuf));
    fftw_execute_dft_r2c(sp->fwd, sp->rbuf, out);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralApply(SnapSpectral sp, const PetscReal *mult, Vec x, Vec y)
{
  const double inv = 1.0 / (double)sp->N;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  if (sp->dist) {
    PetscCall(DistForward(sp, x, sp->tbuf));
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->tbuf[k] *= mult[k] * inv;
    PetscCall(DistInverse(sp, sp->tbuf, y));
  } else {
    PetscCall(ForwardOf(sp, x, sp->cbuf));
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->cbuf[k] *= mult[k] * inv;
    PetscCall(InverseToVec(sp, y));
  }
  PetscCall(Count(sp, 2));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralApply2(SnapSpectral sp, const PetscReal *m1, Vec x1, const PetscReal *m2, Vec x2, Vec y)
{
  const double inv = 1.0 / (double)sp->N;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  if (sp->dist) {
    PetscCall(DistForward(sp, x2, sp->tbuf2));
    PetscCall(DistForward(sp, x1, sp->tbuf));
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->tbuf[k] = (m1[k] * sp->tbuf[k] + m2[k] * sp->tbuf2[k]) * inv;
    PetscCall(DistInverse(sp, sp->tbuf, y));
  } else {
    /* the plans were made for rbuf -> cbuf; the second spectrum goes to cbuf2
     * through the new-array interface (same size, same fftw_malloc alignment) */
    PetscCall(ForwardOf(sp, x2, sp->cbuf2));
    PetscCall(ForwardOf(sp, x1, sp->cbuf));
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->cbuf[k] = (m1[k] * sp->cbuf[k] + m2[k] * sp->cbuf2[k]) * inv;
    PetscCall(InverseToVec(sp, y));
  }
  PetscCall(Count(sp, 3));
  PetscFunctionReturn(0);
}

/* Sum of w(k) |c_k|^2 mult_k over n consecutive modes, 8 interleaved partial sums (a fixed order) */
static PetscReal ColumnSum(const fftw_complex *c, const PetscReal *mult, PetscInt n)
{
  PetscReal s[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  for (PetscInt j = 0; j < n; j++) {
    const PetscReal a = creal(c[j]), b = cimag(c[j]);
    s[j & 7] += mult[j] * (a * a + b * b);
  }
  return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
}

PetscErrorCode SnapSpectralQuadForm(SnapSpectral sp, const PetscReal *mult, Vec x, PetscReal *val)
{
  const PetscInt nh = sp->dim == 1 ? sp->nmodes : sp->n / 2 + 1; /* modes per row of the half spectrum */
  PetscReal      s  = 0;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  if (sp->dist) {
    /* Parseval column by column (column i: weight 1 for i = 0, n/2, else 2
     * for the conjugate half), the columns added in order on every rank */
    const PetscInt n = sp->n;
    PetscCall(DistForward(sp, x, sp->tbuf));
    for (PetscInt c = 0; c < (PetscInt)sp->ln1; c++) {
      const PetscInt i = (PetscInt)sp->l1s + c;
      sp->mcol[c]      = (i == 0 || i == n / 2 ? 1.0 : 2.0) * ColumnSum(sp->tbuf + c * n, mult + c * n, n);
    }
    if (sp->size > 1) {
      for (PetscInt c = 0; c < (PetscInt)sp->ln1; c++) sp->mall[sp->l1s + c] = sp->mcol[c];
      PetscCallMPI(MPI_Allgatherv(MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, sp->mall, sp->mcnt, sp->mdsp, MPIU_REAL, sp->comm));
    } else PetscCall(PetscArraycpy(sp->mall, sp->mcol, nh));
    for (PetscInt i = 0; i < nh; i++) s += sp->mall[i];
  } else {
    PetscCall(ForwardOf(sp, x, sp->cbuf));
    /* Parseval over the half spectrum: the modes 0 < i < n/2 of each row stand for their conjugates too */
    for (PetscInt k = 0; k < sp->nmodes; k++) {
      const PetscInt  i = k % nh;
      const PetscReal a = creal(sp->cbuf[k]), b = cimag(sp->cbuf[k]);
      s += (i == 0 || i == sp->n / 2 ? 1.0 : 2.0) * mult[k] * (a * a + b * b);
    }
  }
  *val = s / (PetscReal)sp->N;
  sp->transforms += 1;
  PetscCall(PetscLogFlops(2.5 * sp->N * PetscLog2Real((PetscReal)sp->N) + 5.0 * sp->nmodes));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ mode space */
/* Self-conjugate column of the half spectrum (i = 0 or n/2): its modes stand
 * for themselves only; the others for their conjugates too (Parseval weight 2). */
static PetscReal ModeWeight(SnapSpectral sp, PetscInt k)
{
  const PetscInt nh = sp->n / 2 + 1;
  PetscInt       i;
  if (sp->dim == 1) i = k;
  else if (!sp->dist) i = k % nh;
  else i = (PetscInt)sp->l1s + k / sp->n;
  return (i == 0 || 2 * i == sp->n) ? 1.0 : 2.0;
}

static PetscErrorCode ModeLayout(SnapSpectral sp)
{
  const PetscInt M = 2 * (sp->dist ? sp->n * (sp->n / 2 + 1) : sp->nmodes); /* all modes, (Re, Im) each */
  PetscInt       B, nloc;

  PetscFunctionBegin;
  if (sp->mlayout) PetscFunctionReturn(0);
  if (sp->dist) {
    /* FFTW's columns: whole columns of 2n doubles per rank, and chunks of one column */
    B          = SnapReduceChunkSize(M, 2 * sp->n);
    nloc       = 2 * sp->nmodes;
    sp->mstart = 0; /* local indexing: the rank's modes are its multiplier entries */
    sp->mcount = sp->nmodes;
  } else {
    PetscInt lo;
    B = SnapReduceChunkSize(M, 0);
    PetscCall(SnapReduceLocalSizeChunk(sp->comm, M, B, &nloc));
    PetscCheck(nloc % 2 == 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "spectral operator: mode slice of odd length");
    PetscCallMPI(MPI_Scan(&nloc, &lo, 1, MPIU_INT, MPI_SUM, sp->comm));
    sp->mstart = (lo - nloc) / 2;
    sp->mcount = nloc / 2;
  }
  PetscCall(VecCreateMPI(sp->comm, nloc, M, &sp->mlayout));
  PetscCall(SnapReduceRegisterChunk(sp->mlayout, B));
  PetscCall(PetscMalloc2(PetscMax(sp->nmodes, 1), &sp->mw, PetscMax(sp->nmodes, 1), &sp->mwinv));
  for (PetscInt k = 0; k < sp->nmodes; k++) {
    sp->mw[k]    = PetscSqrtReal(ModeWeight(sp, k) / (PetscReal)sp->N);
    sp->mwinv[k] = 1.0 / (sp->mw[k] * (PetscReal)sp->N);
  }
  PetscCall(PetscMalloc2(sp->size, &sp->mrcnt, sp->size, &sp->mrdsp));
  if (!sp->dist && sp->size > 1) {
    PetscMPIInt mine;
    PetscCall(PetscMPIIntCast(nloc, &mine));
    PetscCallMPI(MPI_Allgather(&mine, 1, MPI_INT, sp->mrcnt, 1, MPI_INT, sp->comm));
    sp->mrdsp[0] = 0;
    for (PetscMPIInt r = 1; r < sp->size; r++) sp->mrdsp[r] = sp->mrdsp[r - 1] + sp->mrcnt[r - 1];
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralCreateModeVec(SnapSpectral sp, Vec *v)
{
  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  PetscCall(VecDuplicate(sp->mlayout, v));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralModeRange(SnapSpectral sp, PetscInt *mstart, PetscInt *mcount)
{
  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  if (mstart) *mstart = sp->mstart;
  if (mcount) *mcount = sp->mcount;
  PetscFunctionReturn(0);
}

SNAP_SIMD_CLONES PetscErrorCode SnapSpectralToModes(SnapSpectral sp, Vec x, Vec xh)
{
  const fftw_complex *c;
  PetscScalar        *h;

  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  if (sp->dist) {
    PetscCall(DistForward(sp, x, sp->tbuf));
    c = sp->tbuf;
  } else {
    PetscCall(ForwardOf(sp, x, sp->cbuf));
    c = sp->cbuf;
  }
  PetscCall(VecGetArrayWrite(xh, &h));
  for (PetscInt k = 0; k < sp->mcount; k++) {
    const PetscInt  g = sp->mstart + k;
    const PetscReal w = sp->mw[g];
    h[2 * k]          = w * creal(c[g]);
    h[2 * k + 1]      = w * cimag(c[g]);
  }
  PetscCall(VecRestoreArrayWrite(xh, &h));
  sp->transforms += 1;
  PetscCall(PetscLogFlops(2.5 * sp->N * PetscLog2Real((PetscReal)sp->N) + 2.0 * sp->mcount));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

/* x = F^-1 of the coefficients xh; nomean: with the q = 0 coefficient taken
 * as 0 (the projection P, without a copy of xh) */
SNAP_SIMD_CLONES static PetscErrorCode FromModes(SnapSpectral sp, Vec xh, PetscBool nomean, Vec x)
{
  const PetscScalar *h;
  fftw_complex      *c = sp->dist ? sp->tbuf : sp->cbuf;

  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  PetscCall(VecGetArrayRead(xh, &h));
  if (!sp->dist && sp->size > 1) { /* every rank needs the whole half spectrum: gather the slices */
    PetscCallMPI(MPI_Allgatherv(h, sp->mrcnt[sp->rank], MPIU_REAL, (double *)c, sp->mrcnt, sp->mrdsp, MPIU_REAL, sp->comm));
    for (PetscInt k = 0; k < sp->nmodes; k++) c[k] *= sp->mwinv[k];
  } else {
    for (PetscInt k = 0; k < sp->mcount; k++) c[k] = sp->mwinv[k] * (h[2 * k] + I * h[2 * k + 1]);
  }
  if (nomean && sp->mean >= 0) c[sp->mean] = 0; /* every rank's spectrum here holds the mean mode at sp->mean, if at all */
  PetscCall(VecRestoreArrayRead(xh, &h));
  if (sp->dist) PetscCall(DistInverse(sp, sp->tbuf, x));
  else PetscCall(InverseToVec(sp, x));
  sp->transforms += 1;
  PetscCall(PetscLogFlops(2.5 * sp->N * PetscLog2Real((PetscReal)sp->N) + 2.0 * sp->mcount));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralFromModes(SnapSpectral sp, Vec xh, Vec x)
{
  PetscFunctionBegin;
  PetscCall(FromModes(sp, xh, PETSC_FALSE, x));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralFromModesNoMean(SnapSpectral sp, Vec xh, Vec x)
{
  PetscFunctionBegin;
  PetscCall(FromModes(sp, xh, PETSC_TRUE, x));
  PetscFunctionReturn(0);
}

SNAP_SIMD_CLONES PetscErrorCode SnapSpectralModeScale(SnapSpectral sp, const PetscReal *mult, PetscBool add, Vec xh, Vec yh)
{
  const PetscScalar *h;
  PetscScalar       *y;

  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  if (xh == yh) {
    PetscCheck(!add, PETSC_COMM_SELF, PETSC_ERR_ARG_IDN, "SnapSpectralModeScale: add with x = y");
    PetscCall(VecGetArray(yh, &y));
    for (PetscInt k = 0; k < sp->mcount; k++) {
      y[2 * k] *= mult[sp->mstart + k];
      y[2 * k + 1] *= mult[sp->mstart + k];
    }
    PetscCall(VecRestoreArray(yh, &y));
    PetscFunctionReturn(0);
  }
  PetscCall(VecGetArrayRead(xh, &h));
  PetscCall(VecGetArray(yh, &y));
  for (PetscInt k = 0; k < sp->mcount; k++) {
    const PetscReal mk = mult[sp->mstart + k];
    if (add) {
      y[2 * k] += mk * h[2 * k];
      y[2 * k + 1] += mk * h[2 * k + 1];
    } else {
      y[2 * k]     = mk * h[2 * k];
      y[2 * k + 1] = mk * h[2 * k + 1];
    }
  }
  PetscCall(VecRestoreArray(yh, &y));
  PetscCall(VecRestoreArrayRead(xh, &h));
  PetscCall(PetscLogFlops(2.0 * sp->mcount));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralModeZeroMean(SnapSpectral sp, Vec xh)
{
  PetscScalar *y;

  PetscFunctionBegin;
  PetscCall(ModeLayout(sp));
  if (sp->mean >= 0 && sp->mean >= sp->mstart && sp->mean < sp->mstart + sp->mcount) {
    PetscCall(VecGetArray(xh, &y));
    y[2 * (sp->mean - sp->mstart)]     = 0;
    y[2 * (sp->mean - sp->mstart) + 1] = 0;
    PetscCall(VecRestoreArray(xh, &y));
  }
  PetscFunctionReturn(0);
}
