/* Checkpoint files (include/snapoff/checkpoint.h).
 * Layout: the magic line "snapoff checkpoint 1\n", then records, each a
 * 64-byte name, a uint64 byte count and the bytes; the first record is the
 * fingerprint, the last one is named "end" (a file cut short has none). */
#include <snapoff/checkpoint.h>
#include <snapoff/spectral.h>
#include <snapoff/output.h>
#include <stdio.h>
#include <string.h>
#include <stdint.h>
#include <errno.h>

#define CK_MAGIC "snapoff checkpoint 1\n"
#define CK_NAME 64

typedef struct {
  char     name[CK_NAME];
  uint64_t n;
  char    *data;
} Record;

struct _p_SnapCheckpoint {
  MPI_Comm  comm;
  PetscBool loading;
  char      path[PETSC_MAX_PATH_LEN], option[64];
  Record   *rec;
  PetscInt  nrec, cap;
};

PetscErrorCode SnapCheckpointCreate(MPI_Comm comm, SnapCheckpoint *ck)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(ck));
  (*ck)->comm = comm;
  PetscFunctionReturn(0);
}

PetscBool SnapCheckpointLoading(SnapCheckpoint ck) { return ck->loading; }

static PetscErrorCode Clear(SnapCheckpoint ck)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < ck->nrec; i++) PetscCall(PetscFree(ck->rec[i].data));
  ck->nrec = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointDestroy(SnapCheckpoint *ck)
{
  PetscFunctionBegin;
  if (!*ck) PetscFunctionReturn(0);
  PetscCall(Clear(*ck));
  PetscCall(PetscFree((*ck)->rec));
  PetscCall(PetscFree(*ck));
  PetscFunctionReturn(0);
}

static PetscErrorCode Add(SnapCheckpoint ck, const char name[], size_t n, const void *data)
{
  Record *r;

  PetscFunctionBegin;
  PetscCheck(strlen(name) < CK_NAME, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "checkpoint record name '%s' too long", name);
  if (ck->nrec == ck->cap) {
    Record  *nr;
    PetscInt cap = PetscMax(32, 2 * ck->cap);
    PetscCall(PetscCalloc1(cap, &nr));
    if (ck->nrec) PetscCall(PetscArraycpy(nr, ck->rec, ck->nrec));
    PetscCall(PetscFree(ck->rec));
    ck->rec = nr;
    ck->cap = cap;
  }
  r = &ck->rec[ck->nrec++];
  PetscCall(PetscMemzero(r->name, sizeof(r->name)));
  PetscCall(PetscStrncpy(r->name, name, sizeof(r->name)));
  r->n = (uint64_t)n;
  PetscCall(PetscMalloc1(PetscMax(n, 1), &r->data));
  if (n) PetscCall(PetscMemcpy(r->data, data, n));
  PetscFunctionReturn(0);
}

static PetscErrorCode Find(SnapCheckpoint ck, const char name[], Record **r)
{
  PetscFunctionBegin;
  *r = NULL;
  for (PetscInt i = 0; i < ck->nrec; i++)
    if (!strcmp(ck->rec[i].name, name)) *r = &ck->rec[i];
  PetscCheck(*r, ck->comm, PETSC_ERR_USER, "option %s: '%s' holds no record '%s' (a checkpoint of another snapoff version or set-up)", ck->option,
             ck->path, name);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointBytes(SnapCheckpoint ck, const char name[], size_t n, void *data)
{
  Record *r;

  PetscFunctionBegin;
  if (!ck->loading) {
    PetscCall(Add(ck, name, n, data));
    PetscFunctionReturn(0);
  }
  PetscCall(Find(ck, name, &r));
  PetscCheck(r->n == (uint64_t)n, ck->comm, PETSC_ERR_USER, "option %s: record '%s' of '%s' has %llu bytes, this run needs %llu", ck->option, name,
             ck->path, (unsigned long long)r->n, (unsigned long long)n);
  if (n) PetscCall(PetscMemcpy(data, r->data, n));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointLocal(SnapCheckpoint ck, const char name[], size_t n, void *data)
{
  PetscMPIInt size, rank, mine;
  long long   off = 0, tot = 0, ln = (long long)n;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_size(ck->comm, &size));
  PetscCallMPI(MPI_Comm_rank(ck->comm, &rank));
  PetscCallMPI(MPI_Exscan(&ln, &off, 1, MPI_LONG_LONG, MPI_SUM, ck->comm));
  if (!rank) off = 0; /* MPI_Exscan leaves rank 0's result undefined */
  PetscCallMPI(MPI_Allreduce(&ln, &tot, 1, MPI_LONG_LONG, MPI_SUM, ck->comm));
  if (!ck->loading) {
    char        *all = NULL;
    PetscMPIInt *cnt = NULL, *dsp = NULL;
    PetscCall(PetscMPIIntCast((PetscInt)n, &mine));
    if (!rank) PetscCall(PetscMalloc3(PetscMax(tot, 1), &all, size, &cnt, size, &dsp));
    PetscCallMPI(MPI_Gather(&mine, 1, MPI_INT, cnt, 1, MPI_INT, 0, ck->comm));
    if (!rank) {
      dsp[0] = 0;
      for (PetscMPIInt r = 1; r < size; r++) dsp[r] = dsp[r - 1] + cnt[r - 1];
    }
    PetscCallMPI(MPI_Gatherv(data, mine, MPI_BYTE, all, cnt, dsp, MPI_BYTE, 0, ck->comm));
    PetscCall(Add(ck, name, rank == 0 ? (size_t)tot : 0, all));
    if (!rank) PetscCall(PetscFree3(all, cnt, dsp));
  } else {
    Record *r;
    PetscCall(Find(ck, name, &r));
    PetscCheck(r->n == (uint64_t)tot, ck->comm, PETSC_ERR_USER, "option %s: record '%s' of '%s' has %llu bytes, this run needs %lld", ck->option,
               name, ck->path, (unsigned long long)r->n, tot);
    if (n) PetscCall(PetscMemcpy(data, r->data + off, n));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointModes(SnapCheckpoint ck, const char name[], SnapSpectral sp, PetscReal *data)
{
  const size_t n = (size_t)SnapSpectralNumModes(sp) * sizeof(PetscReal);

  PetscFunctionBegin;
  if (SnapSpectralDistributed(sp)) PetscCall(SnapCheckpointLocal(ck, name, n, data));
  else PetscCall(SnapCheckpointBytes(ck, name, n, data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointVec(SnapCheckpoint ck, const char name[], Vec v)
{
  PetscInt N, lo, hi;

  PetscFunctionBegin;
  PetscCall(VecGetSize(v, &N));
  PetscCall(VecGetOwnershipRange(v, &lo, &hi));
  if (!ck->loading) {
    Vec                z;
    VecScatter         sc;
    const PetscScalar *a;
    PetscMPIInt        rank;
    PetscCall(VecScatterCreateToZero(v, &sc, &z));
    PetscCall(VecScatterBegin(sc, v, z, INSERT_VALUES, SCATTER_FORWARD));
    PetscCall(VecScatterEnd(sc, v, z, INSERT_VALUES, SCATTER_FORWARD));
    PetscCallMPI(MPI_Comm_rank(ck->comm, &rank));
    PetscCall(VecGetArrayRead(z, &a));
    PetscCall(Add(ck, name, rank == 0 ? (size_t)N * sizeof(PetscScalar) : 0, a));
    PetscCall(VecRestoreArrayRead(z, &a));
    PetscCall(VecScatterDestroy(&sc));
    PetscCall(VecDestroy(&z));
  } else {
    Record      *r;
    PetscScalar *a;
    PetscCall(Find(ck, name, &r));
    PetscCheck(r->n == (uint64_t)N * sizeof(PetscScalar), ck->comm, PETSC_ERR_USER,
               "option %s: field '%s' of '%s' has %llu values, this run has %" PetscInt_FMT, ck->option, name, ck->path,
               (unsigned long long)(r->n / sizeof(PetscScalar)), N);
    PetscCall(VecGetArray(v, &a));
    PetscCall(PetscMemcpy(a, r->data + (size_t)lo * sizeof(PetscScalar), (size_t)(hi - lo) * sizeof(PetscScalar)));
    PetscCall(VecRestoreArray(v, &a));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Put(char *buf, size_t *off, const char name[], uint64_t n, const void *data)
{
  PetscFunctionBegin;
  PetscCall(PetscStrncpy(buf + *off, name, CK_NAME));
  *off += CK_NAME;
  memcpy(buf + *off, &n, sizeof(n));
  *off += sizeof(n);
  if (n) memcpy(buf + *off, data, n);
  *off += n;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCheckpointWrite(SnapCheckpoint ck, const char option[], const char path[], const char fp[])
{
  PetscMPIInt    rank;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(ck->comm, &rank));
  if (rank == 0) {
    size_t n = strlen(CK_MAGIC), fl = strlen(fp) + 1, off;
    char  *buf;
    n += 2 * (CK_NAME + sizeof(uint64_t)) + fl;
    for (PetscInt i = 0; i < ck->nrec; i++) n += CK_NAME + sizeof(uint64_t) + ck->rec[i].n;
    PetscCall(PetscCalloc1(n, &buf));
    off = strlen(CK_MAGIC);
    memcpy(buf, CK_MAGIC, off);
    PetscCall(Put(buf, &off, "fingerprint", fl, fp));
    for (PetscInt i = 0; i < ck->nrec; i++) PetscCall(Put(buf, &off, ck->rec[i].name, ck->rec[i].n, ck->rec[i].data));
    PetscCall(Put(buf, &off, "end", 0, NULL));
    ierr = SnapFileWriteAtomic(option, path, buf, off);
    PetscCall(PetscFree(buf));
  }
  PetscCall(Clear(ck));
  {
    int bad = ierr ? 1 : 0;
    PetscCallMPI(MPI_Bcast(&bad, 1, MPI_INT, 0, ck->comm));
    if (rank == 0) PetscCall(ierr);
    PetscCheck(!bad, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "writing the checkpoint failed on rank 0");
  }
  PetscFunctionReturn(0);
}

/* The first line of a that differs from b, as "name = value there, value here". */
static void FirstDifference(const char *a, const char *b, char *out, size_t len)
{
  while (*a || *b) {
    const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
    size_t      la = ea ? (size_t)(ea - a) : strlen(a), lb = eb ? (size_t)(eb - b) : strlen(b);
    if (la != lb || strncmp(a, b, la)) {
      const char *qa = memchr(a, '=', la), *qb = memchr(b, '=', lb);
      if (qa && qb && qa - a == qb - b && !strncmp(a, b, (size_t)(qa - a)))
        snprintf(out, len, "%.*s = %.*s there, %.*s here", (int)(qa - a - 1), a, (int)(la - (size_t)(qa - a) - 2), qa + 2,
                 (int)(lb - (size_t)(qb - b) - 2), qb + 2);
      else snprintf(out, len, "'%.*s' there, '%.*s' here", (int)la, a, (int)lb, b);
      return;
    }
    a += la + (ea ? 1 : 0);
    b += lb + (eb ? 1 : 0);
  }
  snprintf(out, len, "no difference");
}

PetscErrorCode SnapCheckpointRead(MPI_Comm comm, const char option[], const char path[], const char fp[], SnapCheckpoint *out)
{
  SnapCheckpoint ck;
  FILE          *f;
  long           size;
  char          *buf;
  size_t         off, ml = strlen(CK_MAGIC);
  PetscBool      end = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCall(SnapCheckpointCreate(comm, &ck));
  ck->loading = PETSC_TRUE;
  PetscCall(PetscStrncpy(ck->path, path, sizeof(ck->path)));
  PetscCall(PetscStrncpy(ck->option, option, sizeof(ck->option)));
  f = fopen(path, "rb");
  PetscCheck(f, comm, PETSC_ERR_USER, "option %s: cannot read '%s' (%s)", option, path, strerror(errno));
  if (fseek(f, 0, SEEK_END) != 0 || (size = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
    fclose(f);
    SETERRQ(comm, PETSC_ERR_USER, "option %s: cannot read '%s' (not a regular file?)", option, path);
  }
  PetscCall(PetscMalloc1((size_t)size + 1, &buf));
  if (fread(buf, 1, (size_t)size, f) != (size_t)size) {
    fclose(f);
    PetscCall(PetscFree(buf));
    SETERRQ(comm, PETSC_ERR_USER, "option %s: reading '%s' failed", option, path);
  }
  fclose(f);
  PetscCheck((size_t)size >= ml && !memcmp(buf, CK_MAGIC, ml), comm, PETSC_ERR_USER, "option %s: '%s' is not a snapoff checkpoint", option, path);
  for (off = ml; off + CK_NAME + sizeof(uint64_t) <= (size_t)size;) {
    char     name[CK_NAME];
    uint64_t n;
    memcpy(name, buf + off, CK_NAME);
    name[CK_NAME - 1] = 0;
    memcpy(&n, buf + off + CK_NAME, sizeof(n));
    off += CK_NAME + sizeof(n);
    if (n > (uint64_t)size - off) break;
    if (!strcmp(name, "end")) {
      end = PETSC_TRUE;
      break;
    }
    PetscCall(Add(ck, name, (size_t)n, buf + off));
    off += n;
  }
  PetscCall(PetscFree(buf));
  PetscCheck(end, comm, PETSC_ERR_USER, "option %s: '%s' is cut short or damaged (no end record)", option, path);
  {
    Record *r;
    char    diff[512];
    PetscCall(Find(ck, "fingerprint", &r));
    r->data[r->n ? r->n - 1 : 0] = 0;
    if (strcmp(r->data, fp)) {
      FirstDifference(r->data, fp, diff, sizeof(diff));
      SETERRQ(comm, PETSC_ERR_USER, "option %s: '%s' is a checkpoint of another scene or set-up (%s); nothing was written", option, path, diff);
    }
  }
  *out = ck;
  PetscFunctionReturn(0);
}
