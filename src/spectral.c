/* Spectral operator on a 1-D or 2-D periodic grid (see include/snapoff/spectral.h).
 *
 * The transform is FFTW's r2c/c2r pair on N points (1-D) or on the
 * n x n square grid (2-D, N = n^2, row-major: y slow, x fast), planned once. On several
 * ranks the distributed field is gathered on every rank (VecScatter to all),
 * transformed redundantly, and each rank keeps its own slice of the result:
 * the result is bit-identical to the one-rank result, which is what the MPI
 * test checks. */
#include <petscvec.h>
#include <complex.h> /* before fftw3.h: fftw_complex is then C99 double _Complex */
#include <fftw3.h>
#include <snapoff/spectral.h>
#include <snapoff/reduce.h>
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <stdlib.h>
#include <unistd.h>
#include <sys/stat.h>

static PetscLogEvent SnapSpectralEvent = 0;

struct _p_SnapSpectral {
  MPI_Comm      comm;
  PetscMPIInt   size;
  PetscInt      dim, n; /* interface dimension (1 or 2) and points per side */
  PetscInt      N, nmodes, rstart, nlocal;
  PetscReal     L;
  PetscReal    *qabs;
  double       *rbuf;
  fftw_complex *cbuf, *cbuf2; /* cbuf2: second spectrum of SnapSpectralApply2 */
  fftw_plan     fwd, bwd;
  Vec           layout; /* template distributed Vec */
  Vec           full;   /* gathered copy (only when size > 1) */
  VecScatter    toall;
  PetscInt64    transforms; /* single r2c or c2r transforms */
  PetscLogEvent event;
};

/* -fftw_measure and -fftw_wisdom. The wisdom file's default location is
 * $XDG_CACHE_HOME/snapoff/fftw-wisdom, or ~/.cache/snapoff/fftw-wisdom without
 * XDG_CACHE_HOME; none when neither variable is set. wisdom[0] = 0: no file. */
static PetscErrorCode SpectralOptions(MPI_Comm comm, PetscBool *measure, char wisdom[], size_t len)
{
  char opt[PETSC_MAX_PATH_LEN] = "default";

  PetscFunctionBegin;
  *measure = PETSC_TRUE;
  PetscOptionsBegin(comm, NULL, "Spectral operator (FFTW)", NULL);
  PetscCall(PetscOptionsBool("-fftw_measure", "Plan the transforms with FFTW_MEASURE (faster, timing-based) instead of FFTW_ESTIMATE (deterministic)",
                             NULL, *measure, measure, NULL));
  PetscCall(PetscOptionsString("-fftw_wisdom",
                               "FFTW wisdom file [path] read before and updated after MEASURE planning (not used with -fftw_measure false); "
                               "default: $XDG_CACHE_HOME/snapoff/fftw-wisdom or ~/.cache/snapoff/fftw-wisdom; none: no file",
                               NULL, opt, opt, sizeof(opt), NULL));
  PetscOptionsEnd();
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
  char wisdom[PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  PetscCall(SpectralOptions(comm, measure, wisdom, sizeof(wisdom)));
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

/* Plans of the dimension of sp (rbuf -> cbuf forward, cbuf -> rbuf inverse). */
static fftw_plan PlanFwd(SnapSpectral sp, unsigned flags)
{
  return sp->dim == 1 ? fftw_plan_dft_r2c_1d((int)sp->n, sp->rbuf, sp->cbuf, flags)
                      : fftw_plan_dft_r2c_2d((int)sp->n, (int)sp->n, sp->rbuf, sp->cbuf, flags);
}
static fftw_plan PlanBwd(SnapSpectral sp, unsigned flags)
{
  return sp->dim == 1 ? fftw_plan_dft_c2r_1d((int)sp->n, sp->cbuf, sp->rbuf, flags)
                      : fftw_plan_dft_c2r_2d((int)sp->n, (int)sp->n, sp->cbuf, sp->rbuf, flags);
}

PetscErrorCode SnapSpectralCreateDim(MPI_Comm comm, PetscInt dim, PetscInt n, PetscReal L, SnapSpectral *out)
{
  SnapSpectral sp;
  PetscClassId cid;
  PetscInt     N;

  PetscFunctionBegin;
  PetscCheck(dim == 1 || dim == 2, comm, PETSC_ERR_SUP, "spectral operator: interface dimension %" PetscInt_FMT " not supported (1 or 2)", dim);
  PetscCheck(n >= 4 && n % 2 == 0, comm, PETSC_ERR_USER, "grid size N = %" PetscInt_FMT " must be even and >= 4", n);
  N = dim == 1 ? n : n * n;
  PetscCall(PetscNew(&sp));
  sp->comm   = comm;
  sp->dim    = dim;
  sp->n      = n;
  sp->N      = N;
  sp->L      = L;
  sp->nmodes = dim == 1 ? n / 2 + 1 : n * (n / 2 + 1);
  PetscCallMPI(MPI_Comm_size(comm, &sp->size));
  PetscCall(PetscMalloc1(sp->nmodes, &sp->qabs));
  if (dim == 1) {
    for (PetscInt k = 0; k < sp->nmodes; k++) sp->qabs[k] = 2.0 * PETSC_PI * (PetscReal)k / L;
  } else {
    /* r2c_2d layout: mode (j, i) at j (n/2+1) + i, q_x = 2 pi i/L for
     * i = 0..n/2, q_y = 2 pi j'/L with j' = j for j <= n/2, j - n above. */
    const PetscInt nh = n / 2 + 1;
    for (PetscInt j = 0; j < n; j++) {
      const PetscReal qy = 2.0 * PETSC_PI * (PetscReal)(j <= n / 2 ? j : j - n) / L;
      for (PetscInt i = 0; i < nh; i++) {
        const PetscReal qx   = 2.0 * PETSC_PI * (PetscReal)i / L;
        sp->qabs[j * nh + i] = PetscSqrtReal(qx * qx + qy * qy);
      }
    }
  }
  sp->rbuf  = (double *)fftw_malloc(sizeof(double) * (size_t)N);
  sp->cbuf  = (fftw_complex *)fftw_malloc(sizeof(fftw_complex) * (size_t)sp->nmodes);
  sp->cbuf2 = (fftw_complex *)fftw_malloc(sizeof(fftw_complex) * (size_t)sp->nmodes);
  PetscCheck(sp->rbuf && sp->cbuf && sp->cbuf2, PETSC_COMM_SELF, PETSC_ERR_MEM, "FFTW could not allocate buffers for N = %" PetscInt_FMT, N);
  /* Planner effort (-fftw_planner): FFTW_MEASURE plans run 1.2-1.9x faster
   * than FFTW_ESTIMATE ones for N = 4096..262144 (bench/bench_spectral), at a
   * planning cost of a fraction of a second, once. Rank 0 plans and its
   * wisdom is broadcast, so every rank executes the same algorithm and the
   * redundant transforms agree bit for bit. ESTIMATE is deterministic across
   * runs; MEASURE may pick another algorithm on another run (last-bit
   * differences only), unless the plans come from the same wisdom file
   * (-fftw_wisdom, kept by default in the user's cache: planned once per
   * machine and size, the same plans on every later run). */
  {
    PetscBool   measure;
    PetscMPIInt rank;
    unsigned    flags;
    char        wisdom[PETSC_MAX_PATH_LEN];
    PetscCall(SpectralOptions(comm, &measure, wisdom, sizeof(wisdom)));
    flags = measure ? FFTW_MEASURE : FFTW_ESTIMATE;
    PetscCallMPI(MPI_Comm_rank(comm, &rank));
    if (measure) {
      /* Wisdom file (-fftw_wisdom): rank 0 reads it, plans (instantly for the
       * sizes it knows), writes it back if the plans added wisdom, and sends
       * its wisdom to the other ranks, which plan from it alone. ESTIMATE
       * never touches wisdom: those runs stay bit-reproducible. */
      char *wis = NULL;
      int   len = 0;
      if (!rank) {
        char     *before;
        fftw_plan a, b;
        PetscCall(WisdomRead(wisdom));
        before = fftw_export_wisdom_to_string();
        a      = PlanFwd(sp, flags);
        b      = PlanBwd(sp, flags);
        fftw_destroy_plan(a);
        fftw_destroy_plan(b);
        wis = fftw_export_wisdom_to_string();
        len = (int)strlen(wis) + 1;
        if (!before || strcmp(before, wis)) PetscCall(WisdomWrite(wisdom, wis));
        free(before);
      }
      if (sp->size > 1) {
        PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, comm));
        if (rank) PetscCall(PetscMalloc1(len, &wis));
        PetscCallMPI(MPI_Bcast(wis, len, MPI_CHAR, 0, comm));
        if (rank) {
          PetscCheck(fftw_import_wisdom_from_string(wis), PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW could not import the wisdom of rank 0");
          PetscCall(PetscFree(wis));
          flags = FFTW_WISDOM_ONLY | FFTW_MEASURE;
        }
      }
      if (!rank) free(wis);
    }
    /* planning with MEASURE overwrites the buffers: they hold no data yet */
    sp->fwd = PlanFwd(sp, flags);
    sp->bwd = PlanBwd(sp, flags);
  }
  PetscCheck(sp->fwd && sp->bwd, PETSC_COMM_SELF, PETSC_ERR_LIB, "FFTW could not plan a transform of size %" PetscInt_FMT, N);
  /* chunk-aligned layout with rank-independent reductions (src/reduce.c):
   * every Vec duplicated from it sums in the same order on any number of ranks */
  {
    PetscInt nlocal;
    PetscCall(SnapReduceLocalSize(comm, N, &nlocal));
    PetscCall(VecCreateMPI(comm, nlocal, N, &sp->layout));
    PetscCall(SnapReduceRegister(sp->layout));
  }
  PetscCall(VecGetOwnershipRange(sp->layout, &sp->rstart, NULL));
  PetscCall(VecGetLocalSize(sp->layout, &sp->nlocal));
  if (sp->size > 1) PetscCall(VecScatterCreateToAll(sp->layout, &sp->toall, &sp->full));
  if (!SnapSpectralEvent) {
    PetscCall(PetscClassIdRegister("SnapSpectral", &cid));
    PetscCall(PetscLogEventRegister("SnapFFTPair", cid, &SnapSpectralEvent));
  }
  sp->event = SnapSpectralEvent;
  *out      = sp;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralDestroy(SnapSpectral *sp)
{
  PetscFunctionBegin;
  if (!*sp) PetscFunctionReturn(0);
  fftw_destroy_plan((*sp)->fwd);
  fftw_destroy_plan((*sp)->bwd);
  fftw_free((*sp)->rbuf);
  fftw_free((*sp)->cbuf);
  fftw_free((*sp)->cbuf2);
  PetscCall(PetscFree((*sp)->qabs));
  PetscCall(SnapReduceUnregister((*sp)->layout));
  PetscCall(VecDestroy(&(*sp)->layout));
  PetscCall(VecDestroy(&(*sp)->full));
  PetscCall(VecScatterDestroy(&(*sp)->toall));
  PetscCall(PetscFree(*sp));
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
PetscReal        SnapSpectralPairs(SnapSpectral sp) { return 0.5 * (PetscReal)sp->transforms; }
PetscInt         SnapSpectralN(SnapSpectral sp) { return sp->N; }
PetscReal        SnapSpectralL(SnapSpectral sp) { return sp->L; }
PetscInt         SnapSpectralDim(SnapSpectral sp) { return sp->dim; }
PetscInt         SnapSpectralNSide(SnapSpectral sp) { return sp->n; }
PetscReal        SnapSpectralCellMeasure(SnapSpectral sp)
{
  return sp->dim == 1 ? sp->L / (PetscReal)sp->n : (sp->L / (PetscReal)sp->n) * (sp->L / (PetscReal)sp->n);
}

PetscErrorCode SnapSpectralGather(SnapSpectral sp, Vec x, PetscReal *full)
{
  const PetscScalar *xa;

  PetscFunctionBegin;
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

/* Common tail of the applications: inverse transform of cbuf, this rank's
 * part of the result into y, counters and log (ntrans transforms in all). */
static PetscErrorCode InverseToVec(SnapSpectral sp, Vec y, PetscInt ntrans)
{
  PetscScalar *ya;

  PetscFunctionBegin;
  fftw_execute(sp->bwd);
  PetscCall(VecGetArray(y, &ya));
  PetscCall(PetscArraycpy(ya, sp->rbuf + sp->rstart, sp->nlocal));
  PetscCall(VecRestoreArray(y, &ya));
  sp->transforms += ntrans;
  PetscCall(PetscLogFlops(2.5 * ntrans * sp->N * PetscLog2Real((PetscReal)sp->N) + 2.0 * (ntrans - 1) * sp->nmodes));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralApply(SnapSpectral sp, const PetscReal *mult, Vec x, Vec y)
{
  const double inv = 1.0 / (double)sp->N;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  PetscCall(SnapSpectralGather(sp, x, sp->rbuf));
  fftw_execute(sp->fwd);
  for (PetscInt k = 0; k < sp->nmodes; k++) sp->cbuf[k] *= mult[k] * inv;
  PetscCall(InverseToVec(sp, y, 2));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralApply2(SnapSpectral sp, const PetscReal *m1, Vec x1, const PetscReal *m2, Vec x2, Vec y)
{
  const double inv = 1.0 / (double)sp->N;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  /* the plans were made for rbuf -> cbuf; the second spectrum goes to cbuf2
   * through the new-array interface (same size, same fftw_malloc alignment) */
  PetscCall(SnapSpectralGather(sp, x2, sp->rbuf));
  fftw_execute_dft_r2c(sp->fwd, sp->rbuf, sp->cbuf2);
  PetscCall(SnapSpectralGather(sp, x1, sp->rbuf));
  fftw_execute(sp->fwd);
  for (PetscInt k = 0; k < sp->nmodes; k++) sp->cbuf[k] = (m1[k] * sp->cbuf[k] + m2[k] * sp->cbuf2[k]) * inv;
  PetscCall(InverseToVec(sp, y, 3));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSpectralQuadForm(SnapSpectral sp, const PetscReal *mult, Vec x, PetscReal *val)
{
  const PetscInt nh = sp->dim == 1 ? sp->nmodes : sp->n / 2 + 1; /* modes per row of the half spectrum */
  PetscReal      s  = 0;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(sp->event, 0, 0, 0, 0));
  PetscCall(SnapSpectralGather(sp, x, sp->rbuf));
  fftw_execute(sp->fwd);
  /* Parseval over the half spectrum: the modes 0 < i < n/2 of each row stand for their conjugates too */
  for (PetscInt k = 0; k < sp->nmodes; k++) {
    const PetscInt  i = k % nh;
    const PetscReal a = creal(sp->cbuf[k]), b = cimag(sp->cbuf[k]);
    s += (i == 0 || i == sp->n / 2 ? 1.0 : 2.0) * mult[k] * (a * a + b * b);
  }
  *val = s / (PetscReal)sp->N;
  sp->transforms += 1;
  PetscCall(PetscLogFlops(2.5 * sp->N * PetscLog2Real((PetscReal)sp->N) + 5.0 * sp->nmodes));
  PetscCall(PetscLogEventEnd(sp->event, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}
