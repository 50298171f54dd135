#pragma once
/* Snapshot writers: the file formats of the "snapshots" observer
 * (src/observe/snapshots.c; -pull_snapshots PREFIX, -pull_snapshots_format
 * LIST, -pull_snapshot_every N; docs/observers.md).
 *
 * The observer decides when a snapshot is taken (t = 0, the force maximum,
 * final rupture; and every N accepted steps for the writers that hold a
 * series) and hands each one to every writer of -pull_snapshots_format. A
 * writer is registered by name in a PetscFunctionList
 * (SnapSnapshotWriterRegisterAll):
 *   csv   PREFIX_t0.csv, PREFIX_tmax.csv, PREFIX_rup.csv: the fields on the
 *         line (2-D: the cut y = 0), one file per snapshot (snapshot_csv.c);
 *   hdf5  PREFIX.h5 with the full fields of every snapshot, written in
 *         parallel through PetscViewerHDF5, and PREFIX.xmf, the XDMF index
 *         that ParaView opens as a time series (snapshot_hdf5.c).
 * Every file is written to a temporary beside it and renamed at close. */
#include <snapoff/observer.h>

#define SNAP_SNAPSHOT_MAXPATHS 4 /* files of one writer (SNAP_SNAPSHOT_MAXFORMATS, the writers of one run: include/snapoff/pull.h) */

typedef struct _p_SnapSnapshotWriter *SnapSnapshotWriter;

/* One snapshot: the state Y (the DAE's layout [u; w_1 .. w_m]) at time t. */
typedef struct {
  const char *label; /* "t0", "tmax", "rup" or "step" */
  Vec         Y;
  PetscReal   t;    /* [time] */
  PetscInt    step; /* accepted steps up to the state (0 at t = 0) */
} SnapSnapshot;

typedef struct {
  /* k-th output file of the prefix into path (len chars), "" past the last */
  PetscErrorCode (*path)(const char prefix[], PetscInt k, char path[], size_t len);
  /* refusals of this format before anything is written (the paths' folders
   * are checked by the caller) */
  PetscErrorCode (*check)(MPI_Comm comm, const char prefix[]);
  PetscErrorCode (*write)(SnapSnapshotWriter, SnapObsCtx, const SnapSnapshot *);
  /* publish: complete the files and rename them into place; else remove the
   * temporaries and leave the earlier files */
  PetscErrorCode (*close)(SnapSnapshotWriter, SnapObsCtx, PetscBool publish);
  PetscErrorCode (*destroy)(SnapSnapshotWriter);
} SnapSnapshotWriterOps;

struct _p_SnapSnapshotWriter {
  char                  type[64];
  char                  prefix[PETSC_MAX_PATH_LEN];
  SnapSnapshotWriterOps ops;
  /* capability: holds any number of snapshots (-pull_snapshot_every);
   * a writer without it takes t0, tmax and rup only */
  PetscBool series;
  void     *data;
};

PetscErrorCode SnapSnapshotWriterRegister(const char name[], PetscErrorCode (*create)(SnapSnapshotWriter));
PetscErrorCode SnapSnapshotWriterRegisterAll(void);
/* Comma-separated names of the registered formats. */
PetscErrorCode SnapSnapshotWriterTypes(char *buf, size_t len);
/* A writer of the format (option: the option that named it, for the error
 * message on an unknown name). */
PetscErrorCode SnapSnapshotWriterCreate(const char option[], const char type[], const char prefix[], SnapSnapshotWriter *w);
PetscErrorCode SnapSnapshotWriterDestroy(SnapSnapshotWriter *w);

/* The fields of a snapshot, shared by the writers: u into ctx->u, and
 * g = h + z(t) - u, sigma_int = V'(g) into the model's g and s; F = dA sum
 * V'(g) [force]. The model's work fields are overwritten: the loaded state
 * of the observers is forgotten (ctx->cur_id). */
PetscErrorCode SnapSnapshotFields(SnapObsCtx ctx, const SnapSnapshot *snap, PetscReal *F);
/* Internal variable i (0-based) of the state Y into w (the model's layout). */
PetscErrorCode SnapSnapshotInternal(SnapObsCtx ctx, Vec Y, PetscInt i, Vec w);

PetscErrorCode SnapSnapshotWriterCreate_CSV(SnapSnapshotWriter);
PetscErrorCode SnapSnapshotWriterCreate_HDF5(SnapSnapshotWriter);
