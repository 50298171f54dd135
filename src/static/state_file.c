/* Cache of the relaxed force-free state (u0, z0) in a PETSc binary file
 * (-static_state FILE; include/snapoff/static.h).
 *
 * Why: the force-free state depends only on the tip, the grid, the relaxed
 * modulus, the cohesive law and the equilibrium tolerance, not on E1, tau or
 * v_p; at R0 = 64 it costs minutes, so a velocity sweep computes it once.
 *
 * Layout: a header of SNAP_STATE_NREAL reals (magic, format version, and the
 * fingerprint below, then z0), the geometry and cohesive-law type names
 * (2 x SNAP_STATE_NAME chars), then u as a PETSc Vec (VecView), all through
 * one binary viewer (rank 0 reads and broadcasts, so any number of ranks can
 * load a file written by any other number). The file is written under a
 * temporary name and renamed, so an interrupted run never leaves a truncated
 * cache behind. A file made for another scene is refused with a message that
 * names the first parameter that differs. */
#include <snapoff/static.h>
#include <snapoff/output.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <sys/stat.h>

#define SNAP_STATE_MAGIC 20261213.0
#define SNAP_STATE_VERSION 1.0
#define SNAP_STATE_NREAL 12
#define SNAP_STATE_NAME 64

typedef struct {
  const char *name;
  PetscReal   value;
} Field;

/* fingerprint: every parameter the force-free state depends on */
static void Fingerprint(SnapModel m, PetscReal E_relaxed, PetscReal rtol, Field f[9])
{
  f[0] = (Field){"N", (PetscReal)m->N};
  f[1] = (Field){"L", m->scene.L};
  f[2] = (Field){"dx", m->scene.dx};
  f[3] = (Field){"R0", m->scene.R0};
  f[4] = (Field){"relaxed modulus E0", E_relaxed};
  f[5] = (Field){"dgamma", m->scene.dgamma};
  f[6] = (Field){"gc", m->czm->gc};
  f[7] = (Field){"static_rtol", rtol};
  f[8] = (Field){"(unused)", 0.0};
}

static PetscErrorCode OpenViewer(const char *path, PetscFileMode mode, PetscViewer *v)
{
  PetscFunctionBegin;
  PetscCall(PetscViewerCreate(PETSC_COMM_WORLD, v));
  PetscCall(PetscViewerSetType(*v, PETSCVIEWERBINARY));
  PetscCall(PetscViewerBinarySetSkipInfo(*v, PETSC_TRUE));
  PetscCall(PetscViewerFileSetMode(*v, mode));
  PetscCall(PetscViewerFileSetName(*v, path));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticStateLoad(SnapModel m, PetscReal E_relaxed, PetscReal rtol, const char *path, Vec u, PetscReal *z0, PetscBool *found)
{
  PetscViewer v;
  PetscReal   hdr[SNAP_STATE_NREAL];
  char        names[2 * SNAP_STATE_NAME];
  Field       f[9];
  PetscMPIInt rank;
  int         exists = 0;

  PetscFunctionBegin;
  *found = PETSC_FALSE;
  if (!path || !path[0]) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  if (rank == 0) {
    struct stat sb;
    /* 1: absent; 2: unreadable; 3: too short to hold the header; 0: fine */
    if (stat(path, &sb) != 0) exists = 1;
    else if (access(path, R_OK) != 0) exists = 2;
    else if ((size_t)sb.st_size < SNAP_STATE_NREAL * sizeof(PetscReal) + 2 * SNAP_STATE_NAME) exists = 3;
  }
  PetscCallMPI(MPI_Bcast(&exists, 1, MPI_INT, 0, PETSC_COMM_WORLD));
  if (exists == 1) PetscFunctionReturn(0);
  PetscCheck(exists != 2, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -static_state: file '%s' exists but cannot be read", path);
  PetscCheck(exists != 3, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_state: '%s' is too short to be a snapoff force-free state file; remove it or name another file", path);
  {
    /* complete: the header, the names, then VecView's class id and length
     * (two 4-byte ints) and the N values; a file cut short (or padded) would
     * fail inside VecLoad with a message that names no option */
    struct stat sb;
    long long   want = (long long)(SNAP_STATE_NREAL * sizeof(PetscReal) + 2 * SNAP_STATE_NAME + 2 * sizeof(int)) +
                     (long long)m->N * (long long)sizeof(PetscReal),
              have = -1;
    if (rank == 0 && stat(path, &sb) == 0) have = (long long)sb.st_size;
    PetscCallMPI(MPI_Bcast(&have, 1, MPI_LONG_LONG, 0, PETSC_COMM_WORLD));
    PetscCheck(have == want, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -static_state: '%s' has %lld bytes, a complete state file of this scene (N = %" PetscInt_FMT ") has %lld: it is cut short or "
               "damaged; remove it (it is recomputed) or name another file",
               path, have, m->N, want);
  }
  PetscCall(OpenViewer(path, FILE_MODE_READ, &v));
  PetscCall(PetscViewerBinaryRead(v, hdr, SNAP_STATE_NREAL, NULL, PETSC_REAL));
  PetscCheck(hdr[0] == SNAP_STATE_MAGIC && hdr[1] == SNAP_STATE_VERSION, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_state: '%s' is not a snapoff force-free state file (or of another format version); remove it or name another file",
             path);
  Fingerprint(m, E_relaxed, rtol, f);
  for (int k = 0; k < 8; k++)
    PetscCheck(hdr[2 + k] == f[k].value, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -static_state: '%s' holds the force-free state of another scene (%s = %.17g there, %.17g here); remove it or name another "
               "file",
               path, f[k].name, (double)hdr[2 + k], (double)f[k].value);
  PetscCall(PetscViewerBinaryRead(v, names, 2 * SNAP_STATE_NAME, NULL, PETSC_CHAR));
  names[SNAP_STATE_NAME - 1] = names[2 * SNAP_STATE_NAME - 1] = 0;
  PetscCheck(!strcmp(names, m->geo->type), PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_state: '%s' holds the force-free state of another scene (geometry %s there, %s here); remove it or name another file",
             path, names, m->geo->type);
  PetscCheck(!strcmp(names + SNAP_STATE_NAME, m->czm->type), PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_state: '%s' holds the force-free state of another scene (czm %s there, %s here); remove it or name another file", path,
             names + SNAP_STATE_NAME, m->czm->type);
  {
    /* finite: a NaN in the cache would reach the integrator and end the run
     * after -output was opened. u = NULL (the check at set-up): the values are
     * read into a scratch Vec, a few MB at most. */
    Vec       w = u;
    PetscReal nrm;
    if (!u) PetscCall(SnapModelCreateVec(m, &w));
    PetscCall(VecLoad(w, v));
    PetscCall(VecNorm(w, NORM_1, &nrm));
    if (!u) PetscCall(VecDestroy(&w));
    PetscCheck(!PetscIsInfOrNanReal(nrm) && !PetscIsInfOrNanReal(hdr[11]), PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -static_state: '%s' holds a non-finite value (damaged file); remove it (it is recomputed) or name another file", path);
  }
  PetscCall(PetscViewerDestroy(&v));
  *z0    = hdr[11];
  *found = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticStateSave(SnapModel m, PetscReal E_relaxed, PetscReal rtol, const char *path, Vec u, PetscReal z0)
{
  PetscViewer v;
  PetscReal   hdr[SNAP_STATE_NREAL] = {0};
  char        names[2 * SNAP_STATE_NAME];
  char        tmp[PETSC_MAX_PATH_LEN + 32];
  Field       f[9];
  PetscMPIInt rank;

  PetscFunctionBegin;
  if (!path || !path[0]) PetscFunctionReturn(0);
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  Fingerprint(m, E_relaxed, rtol, f);
  hdr[0] = SNAP_STATE_MAGIC;
  hdr[1] = SNAP_STATE_VERSION;
  for (int k = 0; k < 8; k++) hdr[2 + k] = f[k].value;
  hdr[11] = z0;
  PetscCall(PetscMemzero(names, sizeof(names)));
  PetscCall(PetscStrncpy(names, m->geo->type, SNAP_STATE_NAME));
  PetscCall(PetscStrncpy(names + SNAP_STATE_NAME, m->czm->type, SNAP_STATE_NAME));
  PetscCheck(strlen(path) + 16 < sizeof(tmp), PETSC_COMM_WORLD, PETSC_ERR_USER, "option -static_state: path '%s' is too long", path);
  snprintf(tmp, sizeof(tmp), "%s.tmp%d", path, (int)getpid());
  PetscCallMPI(MPI_Bcast(tmp, (int)sizeof(tmp), MPI_CHAR, 0, PETSC_COMM_WORLD));
  if (rank == 0) PetscCall(SnapOutputRegisterTmp(tmp)); /* removed if the run is killed or fails before the rename */
  PetscCall(OpenViewer(tmp, FILE_MODE_WRITE, &v));
  PetscCall(PetscViewerBinaryWrite(v, hdr, SNAP_STATE_NREAL, PETSC_REAL));
  PetscCall(PetscViewerBinaryWrite(v, names, 2 * SNAP_STATE_NAME, PETSC_CHAR));
  PetscCall(VecView(u, v));
  PetscCall(PetscViewerDestroy(&v));
  if (rank == 0) {
    PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option -static_state: cannot rename '%s' to '%s'", tmp, path);
    SnapOutputUnregisterTmp(tmp);
  }
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}
