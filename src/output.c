/* CSV series and JSON summary (see include/snapoff/output.h). */
#include <snapoff/output.h>
#include <snapoff/version.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <errno.h>
#include <signal.h>
#include <unistd.h>
#include <fcntl.h>

static char SnapCmdLine[8192] = "";

void SnapSetCommandLine(int argc, char **argv)
{
  size_t len     = 0;
  SnapCmdLine[0] = 0;
  for (int i = 0; i < argc; i++) {
    size_t n = strlen(argv[i]);
    if (len + n + 2 >= sizeof(SnapCmdLine)) break;
    if (i) SnapCmdLine[len++] = ' ';
    memcpy(SnapCmdLine + len, argv[i], n);
    len += n;
    SnapCmdLine[len] = 0;
  }
}
const char *SnapCommandLine(void) { return SnapCmdLine; }

/* ------------------------------------------------------- atomic files
 * Every output file is written to PATH.tmpPID beside it and renamed onto PATH
 * only once it is complete, flushed and synced, so an earlier PATH survives a
 * failed, killed or out-of-space run. The temporary names in use are kept in
 * a fixed table (no allocation), so that the error path of main() and the
 * signal handler can remove them: a killed run leaves neither a partial PATH
 * nor a stray PATH.tmpPID. A PATH that exists and is not a regular file
 * (/dev/null, /dev/full, a FIFO) cannot be replaced by a rename; it is
 * written directly, with every write checked. */
#define SNAP_MAX_PENDING 32
static char                  SnapPending[SNAP_MAX_PENDING][PETSC_MAX_PATH_LEN + 32];
static volatile sig_atomic_t SnapPendingUsed[SNAP_MAX_PENDING];

PetscErrorCode SnapOutputRegisterTmp(const char tmp[])
{
  PetscFunctionBegin;
  for (int k = 0; k < SNAP_MAX_PENDING; k++) {
    if (SnapPendingUsed[k]) continue;
    PetscCall(PetscStrncpy(SnapPending[k], tmp, sizeof(SnapPending[k])));
    SnapPendingUsed[k] = 1;
    PetscFunctionReturn(0);
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "more than %d output files open at once", SNAP_MAX_PENDING);
}

void SnapOutputUnregisterTmp(const char tmp[])
{
  for (int k = 0; k < SNAP_MAX_PENDING; k++)
    if (SnapPendingUsed[k] && !strcmp(SnapPending[k], tmp)) SnapPendingUsed[k] = 0;
}

void SnapOutputAbandonAll(void)
{
  for (int k = 0; k < SNAP_MAX_PENDING; k++) {
    if (!SnapPendingUsed[k]) continue;
    (void)unlink(SnapPending[k]); /* async-signal-safe */
    SnapPendingUsed[k] = 0;
  }
}

/* Ends the process after a signal: temporary files removed, one line (msg,
 * async-signal-safe write), then the signal's default action (exit status
 * 128 + signal). */
static void DieBySignal(int sig, const char *msg, size_t len)
{
  SnapOutputAbandonAll();
  if (write(STDERR_FILENO, msg, len) < 0) { /* nothing left to report to */
  }
  signal(sig, SIG_DFL);
  raise(sig);
}

/* Deferred: a run that can end cleanly (the pull, between steps) asks for
 * SIGTERM and SIGINT to be recorded instead; it polls SnapOutputPendingSignal,
 * writes its outputs and ends by SnapOutputEndBySignal. A second signal ends
 * the process at once, as without deferral. */
static volatile sig_atomic_t SnapDefer = 0, SnapPendingSig = 0;

static void SnapSignalHandler(int sig)
{
  static const char msg[] = "snapoff: error: stopped by a signal; unfinished output files removed, earlier files left unchanged\n";
  if (SnapDefer && !SnapPendingSig && (sig == SIGTERM || sig == SIGINT)) {
    SnapPendingSig = sig;
    return;
  }
  DieBySignal(sig, msg, sizeof(msg) - 1);
}

void SnapOutputDeferSignals(PetscBool defer) { SnapDefer = defer ? 1 : 0; }
int  SnapOutputPendingSignal(void) { return (int)SnapPendingSig; }

void SnapOutputEndBySignal(int sig)
{
  static const char msg[] = "snapoff: stopped by a signal: the summary says \"status\": \"interrupted\"\n";
  SnapDefer               = 0;
  DieBySignal(sig, msg, sizeof(msg) - 1);
}

/* A crash (a bug). PETSc's own handler would, with the quiet error handler
 * pushed by main(), leave the process waiting in MPI_Abort (seen with a
 * singleton MPI start: the run hung at 0 % CPU). */
static void SnapCrashHandler(int sig)
{
  static const char msg[] = "snapoff: error: internal error (crashed with a fatal signal); unfinished output files removed, earlier files left "
                            "unchanged; rerun with -snapoff_traceback for PETSc's trace, and please report it\n";
  DieBySignal(sig, msg, sizeof(msg) - 1);
}

static void InstallHandler(const int *sigs, size_t n, void (*handler)(int))
{
  for (size_t k = 0; k < n; k++) {
    struct sigaction sa;
    memset(&sa, 0, sizeof(sa));
    sa.sa_handler = handler;
    sigemptyset(&sa.sa_mask);
    (void)sigaction(sigs[k], &sa, NULL);
  }
}

void SnapOutputInstallCrashHandlers(void)
{
  const int sigs[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL};
  InstallHandler(sigs, sizeof(sigs) / sizeof(sigs[0]), SnapCrashHandler);
}

void SnapOutputInstallSignalHandlers(void)
{
  /* replaces PETSc's handlers for the signals that end a run from outside
   * (kill, Ctrl-C, a closed terminal, a CPU limit); PETSc's would print a
   * trace and call MPI_Abort without removing the temporary files */
  const int sigs[] = {SIGTERM, SIGINT, SIGHUP, SIGXCPU};
  InstallHandler(sigs, sizeof(sigs) / sizeof(sigs[0]), SnapSignalHandler);
  /* a file-size limit (ulimit -f) then makes a write fail with EFBIG, which
   * is reported and cleaned up like a full disk, instead of killing the
   * process with a partial temporary file */
  signal(SIGXFSZ, SIG_IGN);
}

struct _p_SnapFile {
  FILE *fp;
  char  option[64];
  char  path[PETSC_MAX_PATH_LEN];
  char  tmp[PETSC_MAX_PATH_LEN + 32]; /* "" when written directly */
};

/* Opens the temporary file of path (or path itself if it is not a regular file). */
static PetscErrorCode SnapFileOpen(const char option[], const char path[], struct _p_SnapFile *f)
{
  struct stat sb;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(f, sizeof(*f)));
  PetscCall(PetscStrncpy(f->option, option, sizeof(f->option)));
  PetscCall(PetscStrncpy(f->path, path, sizeof(f->path)));
  if (stat(path, &sb) == 0 && !S_ISREG(sb.st_mode)) {
    PetscCheck(!S_ISDIR(sb.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option %s: '%s' is a folder; give a file name", option, path);
    f->fp = fopen(path, "w");
    PetscCheck(f->fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option %s: cannot open '%s' for writing (%s)", option, path, strerror(errno));
    PetscFunctionReturn(0);
  }
  snprintf(f->tmp, sizeof(f->tmp), "%s.tmp%d", path, (int)getpid());
  f->fp = fopen(f->tmp, "w");
  PetscCheck(f->fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option %s: cannot create '%s' (%s)", option, f->tmp, strerror(errno));
  PetscCall(SnapOutputRegisterTmp(f->tmp));
  PetscFunctionReturn(0);
}

/* After a failed write: the temporary file is removed, path is left as it was. */
static PetscErrorCode SnapFileFail(struct _p_SnapFile *f, const char what[], int err)
{
  PetscFunctionBegin;
  if (f->fp) (void)fclose(f->fp);
  f->fp = NULL;
  if (f->tmp[0]) {
    (void)unlink(f->tmp);
    SnapOutputUnregisterTmp(f->tmp);
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option %s: %s '%s' failed (%s); %s", f->option, what, f->tmp[0] ? f->tmp : f->path, strerror(err),
          f->tmp[0] ? "the earlier file, if any, is left unchanged" : "the output is incomplete");
}

/* Flushes what was written so far (the file on disk is always current). */
static PetscErrorCode SnapFileFlush(struct _p_SnapFile *f)
{
  PetscFunctionBegin;
  if (ferror(f->fp) || fflush(f->fp) != 0) PetscCall(SnapFileFail(f, "writing", errno ? errno : EIO));
  PetscFunctionReturn(0);
}

/* Flush, sync, close and rename into place. */
static PetscErrorCode SnapFileCommit(struct _p_SnapFile *f)
{
  PetscFunctionBegin;
  PetscCall(SnapFileFlush(f));
  /* fsync: a crash after the rename must not leave an empty PATH; char
   * devices and pipes answer EINVAL, which is no error here */
  if (fsync(fileno(f->fp)) != 0 && errno != EINVAL && errno != EROFS) PetscCall(SnapFileFail(f, "syncing", errno));
  if (fclose(f->fp) != 0) {
    f->fp = NULL;
    PetscCall(SnapFileFail(f, "closing", errno));
  }
  f->fp = NULL;
  if (f->tmp[0]) {
    if (rename(f->tmp, f->path) != 0) {
      const int err = errno;
      (void)unlink(f->tmp);
      SnapOutputUnregisterTmp(f->tmp);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option %s: cannot rename '%s' to '%s' (%s); the earlier file, if any, is left unchanged",
              f->option, f->tmp, f->path, strerror(err));
    }
    SnapOutputUnregisterTmp(f->tmp);
  }
  PetscFunctionReturn(0);
}

/* Drops an unfinished file: the temporary is removed, path is untouched. */
static void SnapFileAbandon(struct _p_SnapFile *f)
{
  if (f->fp) (void)fclose(f->fp);
  f->fp = NULL;
  if (f->tmp[0]) {
    (void)unlink(f->tmp);
    SnapOutputUnregisterTmp(f->tmp);
  }
}

PetscErrorCode SnapFileWriteAtomic(const char option[], const char path[], const void *data, size_t n)
{
  struct _p_SnapFile f;

  PetscFunctionBegin;
  PetscCall(SnapFileOpen(option, path, &f));
  if (n && fwrite(data, 1, n, f.fp) != n) PetscCall(SnapFileFail(&f, "writing", errno ? errno : EIO));
  PetscCall(SnapFileCommit(&f));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------- reserved temporaries */

PetscErrorCode SnapTmpReserve(MPI_Comm comm, const char path[], char tmp[], size_t len)
{
  PetscMPIInt rank;
  int         pid = (int)getpid();

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  /* rank 0's id on every rank: the ranks of one run write one file */
  PetscCallMPI(MPI_Bcast(&pid, 1, MPI_INT, 0, comm));
  PetscCheck((size_t)snprintf(tmp, len, "%s.tmp%d", path, pid) < len, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "path '%s' is too long", path);
  if (rank == 0) PetscCall(SnapOutputRegisterTmp(tmp));
  PetscFunctionReturn(0);
}

static PetscErrorCode TmpWrite(const char option[], const char tmp[], const void *data, size_t n)
{
  struct _p_SnapFile f;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&f, sizeof(f)));
  PetscCall(PetscStrncpy(f.option, option, sizeof(f.option)));
  PetscCall(PetscStrncpy(f.path, tmp, sizeof(f.path)));
  PetscCall(PetscStrncpy(f.tmp, tmp, sizeof(f.tmp)));
  f.fp = fopen(tmp, "w");
  PetscCheck(f.fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option %s: cannot create '%s' (%s)", option, tmp, strerror(errno));
  if (n && fwrite(data, 1, n, f.fp) != n) PetscCall(SnapFileFail(&f, "writing", errno ? errno : EIO));
  PetscCall(SnapFileFlush(&f));
  if (fsync(fileno(f.fp)) != 0) PetscCall(SnapFileFail(&f, "syncing", errno));
  if (fclose(f.fp) != 0) {
    f.fp = NULL;
    PetscCall(SnapFileFail(&f, "closing", errno));
  }
  PetscFunctionReturn(0);
}

/* Rank 0's part of SnapTmpPublish: sync (a crash after the rename must not
 * leave an empty path) and rename; on a failure the temporary is removed. */
static PetscErrorCode TmpPublish(const char option[], const char tmp[], const char path[])
{
  int fd, err = 0;

  PetscFunctionBegin;
  fd = open(tmp, O_RDONLY);
  if (fd < 0 || fsync(fd) != 0) err = errno ? errno : EIO;
  if (fd >= 0) (void)close(fd);
  if (!err && rename(tmp, path) != 0) err = errno;
  if (err) {
    (void)unlink(tmp);
    SnapOutputUnregisterTmp(tmp);
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option %s: cannot sync and rename '%s' to '%s' (%s); the earlier file, if any, is left unchanged",
            option, tmp, path, strerror(err));
  }
  SnapOutputUnregisterTmp(tmp);
  PetscFunctionReturn(0);
}

static PetscErrorCode SnapOutputAgree(MPI_Comm comm, PetscErrorCode ierr);

PetscErrorCode SnapTmpWrite(MPI_Comm comm, const char option[], const char tmp[], const void *data, size_t n)
{
  PetscMPIInt    rank;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) ierr = TmpWrite(option, tmp, data, n);
  PetscCall(SnapOutputAgree(comm, ierr));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTmpPublish(MPI_Comm comm, const char option[], const char tmp[], const char path[])
{
  PetscMPIInt    rank;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) ierr = TmpPublish(option, tmp, path);
  PetscCall(SnapOutputAgree(comm, ierr));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTmpDiscard(MPI_Comm comm, const char tmp[])
{
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    (void)unlink(tmp); /* nothing to report: it may never have been created */
    SnapOutputUnregisterTmp(tmp);
  }
  PetscFunctionReturn(0);
}

/* Only rank 0 writes, but every rank must stop when a write fails there:
 * the others would otherwise wait in the next collective call forever.
 * ierr is rank 0's result (0 elsewhere), deliberately not PetscCall'ed
 * where it arose; every rank calls this. */
static PetscErrorCode SnapOutputAgree(MPI_Comm comm, PetscErrorCode ierr)
{
  PetscMPIInt rank;
  int         bad;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  bad = (rank == 0 && ierr) ? 1 : 0;
  PetscCallMPI(MPI_Bcast(&bad, 1, MPI_INT, 0, comm));
  if (rank == 0) PetscCall(ierr);
  PetscCheck(!bad, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "writing an output file failed on rank 0");
  PetscFunctionReturn(0);
}

struct _p_SnapCSV {
  MPI_Comm           comm;
  struct _p_SnapFile f;
  PetscBool          open; /* rank 0 holds a file */
  PetscInt           ncol;
  char             **names;
};

PetscErrorCode SnapCSVOpenOption(MPI_Comm comm, const char option[], const char path[], const char *columns[], PetscInt ncol, SnapCSV *out)
{
  SnapCSV        csv;
  PetscMPIInt    rank;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCall(PetscNew(&csv));
  csv->ncol = ncol;
  PetscCall(PetscMalloc1(ncol, &csv->names));
  for (PetscInt i = 0; i < ncol; i++) PetscCall(PetscStrallocpy(columns[i], &csv->names[i]));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  csv->comm = comm;
  *out      = csv;
  if (rank == 0) {
    ierr = SnapFileOpen(option, path, &csv->f);
    if (!ierr) {
      csv->open = PETSC_TRUE;
      fprintf(csv->f.fp, "# snapoff %s (git %s)\n# command: %s\n", SNAPOFF_VERSION, SNAPOFF_GIT_HASH, SnapCmdLine);
      for (PetscInt i = 0; i < ncol; i++) fprintf(csv->f.fp, "%s%s", i ? "," : "", columns[i]);
      fprintf(csv->f.fp, "\n");
      /* a full disk (or /dev/full) is found here, before the run */
      ierr = SnapFileFlush(&csv->f);
    }
  }
  PetscCall(SnapOutputAgree(comm, ierr));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVOpen(MPI_Comm comm, const char path[], const char *columns[], PetscInt ncol, SnapCSV *csv)
{
  PetscFunctionBegin;
  PetscCall(SnapCSVOpenOption(comm, "-output", path, columns, ncol, csv));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVRow(SnapCSV csv, const PetscReal *v)
{
  PetscFunctionBegin;
  if (!csv) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < csv->ncol; i++)
    PetscCheck(isfinite(v[i]), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value in CSV column '%s'", csv->names[i]);
  {
    PetscErrorCode ierr = 0;
    if (csv->open && csv->f.fp) {
      for (PetscInt i = 0; i < csv->ncol; i++) fprintf(csv->f.fp, "%s%.17g", i ? "," : "", (double)v[i]);
      fprintf(csv->f.fp, "\n");
      ierr = SnapFileFlush(&csv->f); /* long runs: the series on disk is always current */
    }
    PetscCall(SnapOutputAgree(csv->comm, ierr));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode SnapCSVFree(SnapCSV *csv)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < (*csv)->ncol; i++) PetscCall(PetscFree((*csv)->names[i]));
  PetscCall(PetscFree((*csv)->names));
  PetscCall(PetscFree(*csv));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVClose(SnapCSV *csv)
{
  PetscFunctionBegin;
  if (!*csv) PetscFunctionReturn(0);
  {
    PetscErrorCode ierr = 0;
    MPI_Comm       comm = (*csv)->comm;
    if ((*csv)->open && (*csv)->f.fp) ierr = SnapFileCommit(&(*csv)->f);
    PetscCall(SnapCSVFree(csv));
    PetscCall(SnapOutputAgree(comm, ierr));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVAbandon(SnapCSV *csv)
{
  PetscFunctionBegin;
  if (!*csv) PetscFunctionReturn(0);
  if ((*csv)->open) SnapFileAbandon(&(*csv)->f);
  PetscCall(SnapCSVFree(csv));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------------ JSON */
#define SNAP_SUMMARY_MAX 128
typedef struct {
  char  key[64];
  char *val; /* the JSON text of the value */
} SnapKV;

struct _p_SnapSummary {
  SnapKV   kv[SNAP_SUMMARY_MAX];
  PetscInt n;
};

PetscErrorCode SnapSummaryCreate(SnapSummary *s)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(s));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryDestroy(SnapSummary *s)
{
  PetscFunctionBegin;
  if (!*s) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < (*s)->n; i++) PetscCall(PetscFree((*s)->kv[i].val));
  PetscCall(PetscFree(*s));
  PetscFunctionReturn(0);
}

/* Sets key to the JSON text val (replacing an earlier value of the key). */
static PetscErrorCode SummarySet(SnapSummary s, const char key[], const char *val)
{
  SnapKV *kv = NULL;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < s->n; i++)
    if (!strcmp(s->kv[i].key, key)) kv = &s->kv[i];
  if (!kv) {
    PetscCheck(s->n < SNAP_SUMMARY_MAX, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "summary holds at most %d entries", SNAP_SUMMARY_MAX);
    kv = &s->kv[s->n++];
    PetscCall(PetscStrncpy(kv->key, key, sizeof(kv->key)));
  } else PetscCall(PetscFree(kv->val));
  PetscCall(PetscStrallocpy(val, &kv->val));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryReal(SnapSummary s, const char key[], PetscReal v)
{
  char buf[32];

  PetscFunctionBegin;
  PetscCheck(isfinite(v), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value for summary key '%s'", key);
  snprintf(buf, sizeof(buf), "%.17g", (double)v);
  PetscCall(SummarySet(s, key, buf));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryRealArray(SnapSummary s, const char key[], PetscInt n, const PetscReal v[])
{
  char  *buf;
  size_t len = 0, cap = 32 * (size_t)(n + 1);

  PetscFunctionBegin;
  for (PetscInt k = 0; k < n; k++)
    PetscCheck(isfinite(v[k]), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value for summary key '%s' (element %" PetscInt_FMT ")",
               key, k);
  PetscCall(PetscMalloc1(cap, &buf));
  len += (size_t)snprintf(buf + len, cap - len, "[");
  for (PetscInt k = 0; k < n; k++) len += (size_t)snprintf(buf + len, cap - len, "%s%.17g", k ? ", " : "", (double)v[k]);
  snprintf(buf + len, cap - len, "]");
  PetscCall(SummarySet(s, key, buf));
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryInt(SnapSummary s, const char key[], PetscInt64 v)
{
  char buf[32];

  PetscFunctionBegin;
  snprintf(buf, sizeof(buf), "%lld", (long long)v);
  PetscCall(SummarySet(s, key, buf));
  PetscFunctionReturn(0);
}

/* JSON string: quotes and backslashes escaped, control characters as \u00XX */
PetscErrorCode SnapSummaryString(SnapSummary s, const char key[], const char v[])
{
  char  *buf;
  size_t j = 0, n = strlen(v);

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(6 * n + 3, &buf));
  buf[j++] = '"';
  for (const char *p = v; *p; p++) {
    if (*p == '"' || *p == '\\') {
      buf[j++] = '\\';
      buf[j++] = *p;
    } else if ((unsigned char)*p < 0x20) j += (size_t)snprintf(buf + j, 7, "\\u%04x", (unsigned)(unsigned char)*p);
    else buf[j++] = *p;
  }
  buf[j++] = '"';
  buf[j]   = 0;
  PetscCall(SummarySet(s, key, buf));
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}

static void SummaryPrint(SnapSummary s, FILE *fp)
{
  fprintf(fp, "{\n");
  for (PetscInt i = 0; i < s->n; i++) fprintf(fp, "  \"%s\": %s%s\n", s->kv[i].key, s->kv[i].val, i + 1 < s->n ? "," : "");
  fprintf(fp, "}\n");
}

PetscErrorCode SnapSummaryWrite(SnapSummary s, MPI_Comm comm, const char path[], PetscBool print)
{
  PetscMPIInt    rank;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0 && print) {
    SummaryPrint(s, stdout);
    fflush(stdout);
  }
  if (rank == 0 && path && path[0]) {
    struct _p_SnapFile f;
    ierr = SnapFileOpen("-summary", path, &f);
    if (!ierr) {
      SummaryPrint(s, f.fp);
      ierr = SnapFileCommit(&f);
    }
  }
  PetscCall(SnapOutputAgree(comm, ierr));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCPUSeconds(MPI_Comm comm, PetscReal *cpu)
{
  struct rusage ru;
  PetscReal     mine;

  PetscFunctionBegin;
  PetscCheck(getrusage(RUSAGE_SELF, &ru) == 0, comm, PETSC_ERR_SYS, "getrusage failed: CPU time of the run unavailable");
  mine =
      (PetscReal)ru.ru_utime.tv_sec + 1e-6 * (PetscReal)ru.ru_utime.tv_usec + (PetscReal)ru.ru_stime.tv_sec + 1e-6 * (PetscReal)ru.ru_stime.tv_usec;
  PetscCall(MPIU_Allreduce(&mine, cpu, 1, MPIU_REAL, MPIU_SUM, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryCPU(SnapSummary s, MPI_Comm comm)
{
  PetscReal all;

  PetscFunctionBegin;
  PetscCall(SnapCPUSeconds(comm, &all));
  PetscCall(SnapSummaryReal(s, "cpu_s", all));
  PetscFunctionReturn(0);
}
