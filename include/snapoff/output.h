#pragma once
/* Output: CSV series with a provenance header, and a flat JSON summary.
 *
 * CSV: first lines start with '#' (program, version, git hash, the full
 * command line, and the options database), then one header line of column
 * names, then rows. Values are written with 17 significant digits; a
 * non-finite value is never written: the writer raises an error instead.
 * JSON: one flat object; written to FILE.tmp and renamed, so an existing file
 * is replaced only by a complete one. Only rank 0 writes. */
#include <petscsys.h>

typedef struct _p_SnapCSV *SnapCSV;

PetscErrorCode SnapCSVOpen(MPI_Comm comm, const char path[], const char *columns[], PetscInt ncol, SnapCSV *csv);
PetscErrorCode SnapCSVRow(SnapCSV csv, const PetscReal *values);
PetscErrorCode SnapCSVClose(SnapCSV *csv);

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
PetscErrorCode SnapSummaryWrite(SnapSummary s, MPI_Comm comm, const char path[], PetscBool print);
PetscErrorCode SnapSummaryDestroy(SnapSummary *s);

/* The full command line, as given (set once by main). */
void        SnapSetCommandLine(int argc, char **argv);
const char *SnapCommandLine(void);
