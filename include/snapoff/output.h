#pragma once
/* Output: CSV series with a provenance header, and a flat JSON summary.
 *
 * CSV: first lines start with '#' (program, version, git hash, the full
 * command line, and the options database), then one header line of column
 * names, then rows. Values are written with 17 significant digits; a
 * non-finite value is never written: the writer raises an error instead.
 * JSON: one flat object.
 * Both are written atomically: to FILE.tmpPID beside FILE, every write and the
 * close checked, then flushed, synced and renamed onto FILE by SnapCSVClose /
 * SnapSummaryWrite. An earlier FILE is therefore replaced only by a complete
 * one; a failed write (full disk) is an error naming the option, and the
 * temporary file is removed. A FILE that exists and is not a regular file
 * (/dev/null, a FIFO) is written directly. Only rank 0 writes. */
#include <petscsys.h>

typedef struct _p_SnapCSV *SnapCSV;

/* option: the option that named path, for the error messages ("-output",
 * "-pull_snapshots"); SnapCSVOpen is SnapCSVOpenOption with "-output". */
PetscErrorCode SnapCSVOpenOption(MPI_Comm comm, const char option[], const char path[], const char *columns[], PetscInt ncol, SnapCSV *csv);
PetscErrorCode SnapCSVOpen(MPI_Comm comm, const char path[], const char *columns[], PetscInt ncol, SnapCSV *csv);
PetscErrorCode SnapCSVRow(SnapCSV csv, const PetscReal *values);
/* Completes the file and renames it into place. */
PetscErrorCode SnapCSVClose(SnapCSV *csv);
/* Drops an unfinished file: its temporary is removed, FILE is untouched. */
PetscErrorCode SnapCSVAbandon(SnapCSV *csv);

typedef struct _p_SnapSummary *SnapSummary;

PetscErrorCode SnapSummaryCreate(SnapSummary *s);
PetscErrorCode SnapSummaryReal(SnapSummary s, const char key[], PetscReal v);
PetscErrorCode SnapSummaryRealArray(SnapSummary s, const char key[], PetscInt n, const PetscReal v[]);
PetscErrorCode SnapSummaryInt(SnapSummary s, const char key[], PetscInt64 v);
PetscErrorCode SnapSummaryString(SnapSummary s, const char key[], const char v[]);
/* Writes to path (if path non-empty) and prints to stdout unless quiet. */
/* Adds "cpu_s": user + system CPU seconds of the process so far (getrusage),
 * summed over the ranks of comm; set-up and FFTW planning included. */
PetscErrorCode SnapSummaryCPU(SnapSummary s, MPI_Comm comm);
/* The same number: user + system CPU seconds so far, summed over the ranks of comm. */
PetscErrorCode SnapCPUSeconds(MPI_Comm comm, PetscReal *cpu);
PetscErrorCode SnapSummaryWrite(SnapSummary s, MPI_Comm comm, const char path[], PetscBool print);
PetscErrorCode SnapSummaryDestroy(SnapSummary *s);

/* One binary file written atomically (the same temporary, checked writes,
 * sync and rename as the CSV); called on one rank. */
PetscErrorCode SnapFileWriteAtomic(const char option[], const char path[], const void *data, size_t n);

/* Files written by another library (the HDF5 snapshots, written by every
 * rank of comm) or published together (an HDF5 file and its XDMF index):
 * the same temporary name PATH.tmpPID (rank 0's process id, on every rank),
 * registered on rank 0 so that a failed or killed run removes it.
 *   SnapTmpReserve  the temporary name of path (collective);
 *   SnapTmpWrite    rank 0 writes data to it (every write, the sync and the
 *                   close checked; the temporary removed on a failure), without
 *                   renaming; an error on rank 0 stops every rank (collective);
 *   SnapTmpPublish  rank 0 syncs the (closed) temporary and renames it onto
 *                   path; an error on rank 0 stops every rank (collective);
 *   SnapTmpDiscard  rank 0 removes the temporary; path is untouched (collective). */
PetscErrorCode SnapTmpReserve(MPI_Comm comm, const char path[], char tmp[], size_t len);
PetscErrorCode SnapTmpWrite(MPI_Comm comm, const char option[], const char tmp[], const void *data, size_t n);
PetscErrorCode SnapTmpPublish(MPI_Comm comm, const char option[], const char tmp[], const char path[]);
PetscErrorCode SnapTmpDiscard(MPI_Comm comm, const char tmp[]);

/* The full command line, as given (set once by main). */
void        SnapSetCommandLine(int argc, char **argv);
const char *SnapCommandLine(void);

/* Temporary files of unfinished outputs. SnapOutputAbandonAll removes them
 * (main() on an error; the handler of SIGTERM, SIGINT, SIGHUP and SIGXCPU
 * installed by SnapOutputInstallSignalHandlers, which then ends the process
 * by the signal): a failed or killed run leaves every earlier file intact and
 * no partial one. SnapOutputRegisterTmp is for writers outside output.c
 * (the -static_state cache). */
PetscErrorCode SnapOutputRegisterTmp(const char tmp[]);
void           SnapOutputUnregisterTmp(const char tmp[]);
void           SnapOutputAbandonAll(void);
void           SnapOutputInstallSignalHandlers(void);
/* With defer, SIGTERM and SIGINT are only recorded (a second one ends the
 * process at once); SnapOutputPendingSignal returns the recorded signal (0:
 * none). SnapOutputEndBySignal removes the temporary files left and ends the
 * process by the signal (exit status 128 + signal) after the caller wrote
 * what it could. */
void SnapOutputDeferSignals(PetscBool defer);
int  SnapOutputPendingSignal(void);
void SnapOutputEndBySignal(int sig);
/* SIGSEGV, SIGBUS, SIGFPE, SIGILL: one line, temporary files removed, then
 * the default action (main() installs it unless -snapoff_traceback). */
void SnapOutputInstallCrashHandlers(void);
