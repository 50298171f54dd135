#pragma once
/* Checkpoints of a pull (-pull_checkpoint FILE, -pull_restart FILE;
 * docs/robustness.md): named records of bytes and of Vecs, written
 * atomically (FILE.tmpPID, every write checked, synced, renamed) by rank 0,
 * read by every rank. The same call saves or restores a record, so each
 * component writes one function for both directions:
 *   PetscCall(SnapCheckpointBytes(ck, "observer.force", sizeof(d), &d));
 * copies d into the checkpoint when writing, and d from it when loading (a
 * missing record or one of another size is a PETSC_ERR_USER error naming the
 * file). A Vec is stored in the global order of its layout; a checkpoint is
 * restored only on the number of ranks that wrote it (the fingerprint holds
 * it). The fingerprint is a text of "name = value" lines; a file whose
 * fingerprint differs from the run's is refused with one line naming the
 * first difference. */
#include <petscvec.h>

typedef struct _p_SnapCheckpoint *SnapCheckpoint;
struct _p_SnapSpectral; /* include/snapoff/spectral.h */

PetscErrorCode SnapCheckpointCreate(MPI_Comm comm, SnapCheckpoint *ck);
/* Reads FILE (the option naming it, for messages) and checks its
 * fingerprint against fp; the checkpoint is then in loading mode. */
PetscErrorCode SnapCheckpointRead(MPI_Comm comm, const char option[], const char path[], const char fp[], SnapCheckpoint *ck);
PetscBool      SnapCheckpointLoading(SnapCheckpoint ck);
PetscErrorCode SnapCheckpointBytes(SnapCheckpoint ck, const char name[], size_t n, void *data);
PetscErrorCode SnapCheckpointVec(SnapCheckpoint ck, const char name[], Vec v);
/* A per-rank array (n bytes on this rank, different on each rank: the local
 * modes of a distributed 2-D spectral operator), stored as the ranks' parts
 * in rank order (gathered to rank 0) and given back to each rank (the same
 * number of ranks: the fingerprint). */
PetscErrorCode SnapCheckpointLocal(SnapCheckpoint ck, const char name[], size_t n, void *data);
/* A multiplier array of the spectral operator sp (SnapSpectralNumModes
 * values): SnapCheckpointBytes when every rank holds every mode (1-D,
 * replicated 2-D), else SnapCheckpointLocal. */
PetscErrorCode SnapCheckpointModes(SnapCheckpoint ck, const char name[], struct _p_SnapSpectral *sp, PetscReal *data);
/* Writes the records and the fingerprint fp to path atomically; the records
 * are then dropped (the checkpoint can be filled again). */
PetscErrorCode SnapCheckpointWrite(SnapCheckpoint ck, const char option[], const char path[], const char fp[]);
PetscErrorCode SnapCheckpointDestroy(SnapCheckpoint *ck);
