/* CSV series and JSON summary (see include/snapoff/output.h). */
#include <snapoff/output.h>
#include <snapoff/version.h>
#include <stdio.h>
#include <string.h>
#include <math.h>
#include <sys/resource.h>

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

struct _p_SnapCSV {
  FILE    *fp;
  PetscInt ncol;
  char   **names;
};

PetscErrorCode SnapCSVOpen(MPI_Comm comm, const char path[], const char *columns[], PetscInt ncol, SnapCSV *out)
{
  SnapCSV     csv;
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCall(PetscNew(&csv));
  csv->ncol = ncol;
  PetscCall(PetscMalloc1(ncol, &csv->names));
  for (PetscInt i = 0; i < ncol; i++) PetscCall(PetscStrallocpy(columns[i], &csv->names[i]));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    csv->fp = fopen(path, "w");
    PetscCheck(csv->fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option -output: cannot create '%s'", path);
    fprintf(csv->fp, "# snapoff %s (git %s)\n# command: %s\n", SNAPOFF_VERSION, SNAPOFF_GIT_HASH, SnapCmdLine);
    for (PetscInt i = 0; i < ncol; i++) fprintf(csv->fp, "%s%s", i ? "," : "", columns[i]);
    fprintf(csv->fp, "\n");
  }
  *out = csv;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVRow(SnapCSV csv, const PetscReal *v)
{
  PetscFunctionBegin;
  if (!csv) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < csv->ncol; i++)
    PetscCheck(isfinite(v[i]), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value in CSV column '%s'", csv->names[i]);
  if (csv->fp) {
    for (PetscInt i = 0; i < csv->ncol; i++) fprintf(csv->fp, "%s%.17g", i ? "," : "", (double)v[i]);
    fprintf(csv->fp, "\n");
    fflush(csv->fp); /* long runs: the series on disk is always current */
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCSVClose(SnapCSV *csv)
{
  PetscFunctionBegin;
  if (!*csv) PetscFunctionReturn(0);
  if ((*csv)->fp) {
    PetscCheck(fclose((*csv)->fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "error closing the CSV output");
  }
  for (PetscInt i = 0; i < (*csv)->ncol; i++) PetscCall(PetscFree((*csv)->names[i]));
  PetscCall(PetscFree((*csv)->names));
  PetscCall(PetscFree(*csv));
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
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank) PetscFunctionReturn(0);
  if (print) {
    SummaryPrint(s, stdout);
    fflush(stdout);
  }
  if (path && path[0]) {
    char  tmp[PETSC_MAX_PATH_LEN + 8];
    FILE *fp;
    snprintf(tmp, sizeof(tmp), "%s.tmp", path);
    fp = fopen(tmp, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option -summary: cannot create '%s'", tmp);
    SummaryPrint(s, fp);
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option -summary: error writing '%s'", tmp);
    PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option -summary: cannot rename '%s' to '%s'", tmp, path);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSummaryCPU(SnapSummary s, MPI_Comm comm)
{
  struct rusage ru;
  PetscReal     mine, all;

  PetscFunctionBegin;
  PetscCheck(getrusage(RUSAGE_SELF, &ru) == 0, comm, PETSC_ERR_SYS, "getrusage failed: CPU time of the run unavailable");
  mine =
      (PetscReal)ru.ru_utime.tv_sec + 1e-6 * (PetscReal)ru.ru_utime.tv_usec + (PetscReal)ru.ru_stime.tv_sec + 1e-6 * (PetscReal)ru.ru_stime.tv_usec;
  PetscCall(MPIU_Allreduce(&mine, &all, 1, MPIU_REAL, MPIU_SUM, comm));
  PetscCall(SnapSummaryReal(s, "cpu_s", all));
  PetscFunctionReturn(0);
}
