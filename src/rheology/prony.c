/* Generalised Maxwell solid (Prony series): a spring E0 in parallel with m
 * Maxwell arms (E_i, tau_i), read from -prony_E E_1,...,E_m [stress] and
 * -prony_tau tau_1,...,tau_m [time]:
 *   sigma~ = (|q|/2) [E0 u~ + sum_i E_i (u~ - v~_i)],  tau_i dv~_i/dt = u~ - v~_i.
 * The instantaneous modulus is E0 + sum E_i (the scene's -E1 is not used). */
#include <snapoff/rheology.h>

/* The type's options block (also walked by -help, SnapRheologyOptionsHelp).
 * E and tau hold SNAP_MAX_ARMS + 1 entries: one slot more than allowed,
 * since PETSc stops reading a list silently at the buffer's end, so a full
 * extra slot is how 17 arms are told from 16. */
static PetscErrorCode PronyOptions(MPI_Comm comm, PetscReal *E, PetscInt *nE, PetscBool *fE, PetscReal *tau, PetscInt *nt, PetscBool *ft)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < SNAP_MAX_ARMS + 1; i++) E[i] = tau[i] = 0; /* no default: -help shows 0 */
  *nE = *nt = SNAP_MAX_ARMS + 1;
  *fE = *ft = PETSC_FALSE;
  PetscOptionsBegin(comm, NULL, "Prony-series rheology (-rheology prony)", NULL);
  PetscCall(PetscOptionsRealArray("-prony_E", "Moduli E_i of the Maxwell arms, comma-separated, 1 to 16 [stress, units of E0*]", NULL, E, nE, fE));
  PetscCall(
      PetscOptionsRealArray("-prony_tau", "Relaxation times tau_i of the Maxwell arms, as many as -prony_E [time, units of tau]", NULL, tau, nt, ft));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyOptionsHelp_Prony(MPI_Comm comm)
{
  PetscReal E[SNAP_MAX_ARMS + 1], tau[SNAP_MAX_ARMS + 1];
  PetscInt  nE, nt;
  PetscBool fE, ft;

  PetscFunctionBegin;
  PetscCall(PronyOptions(comm, E, &nE, &fE, tau, &nt, &ft));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyCreate_Prony(SnapRheology rh, const SnapRheologyParams *p)
{
  PetscReal E[SNAP_MAX_ARMS + 1], tau[SNAP_MAX_ARMS + 1];
  PetscInt  nE, nt;
  PetscBool fE, ft;

  PetscFunctionBegin;
  PetscCall(PronyOptions(PETSC_COMM_WORLD, E, &nE, &fE, tau, &nt, &ft));
  PetscCheck(fE && ft && nE > 0, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -rheology prony: needs -prony_E and -prony_tau (comma-separated, 1 to %d values each)", SNAP_MAX_ARMS);
  PetscCheck(nE <= SNAP_MAX_ARMS, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -prony_E: more than %d values given; at most %d arms are allowed",
             SNAP_MAX_ARMS, SNAP_MAX_ARMS);
  PetscCheck(nt <= SNAP_MAX_ARMS, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -prony_tau: more than %d values given; at most %d arms are allowed",
             SNAP_MAX_ARMS, SNAP_MAX_ARMS);
  PetscCheck(nE == nt, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -prony_tau: %" PetscInt_FMT " values given, but -prony_E has %" PetscInt_FMT "; both must have the same length", nt, nE);
  rh->m = nE;
  rh->a = p->E0;
  for (PetscInt i = 0; i < nE; i++) {
    PetscCheck(!PetscIsInfOrNanReal(E[i]), PETSC_COMM_WORLD, PETSC_ERR_USER, "option -prony_E: value %g at position %" PetscInt_FMT " must be finite",
               (double)E[i], i + 1);
    PetscCheck(!PetscIsInfOrNanReal(tau[i]), PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -prony_tau: value %g at position %" PetscInt_FMT " must be finite", (double)tau[i], i + 1);
    PetscCheck(E[i] > 0, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -prony_E: value %g at position %" PetscInt_FMT " must be > 0", (double)E[i],
               i + 1);
    PetscCheck(tau[i] > 0, PETSC_COMM_WORLD, PETSC_ERR_USER, "option -prony_tau: value %g at position %" PetscInt_FMT " must be > 0", (double)tau[i],
               i + 1);
    rh->a += E[i];
    rh->b[i]          = -E[i];
    rh->c[i]          = 1.0;
    rh->d[i]          = -1.0;
    rh->tau[i]        = tau[i];
    rh->w_eq[i]       = 1.0;
    rh->time_value[i] = tau[i];
  }
  PetscCall(PetscStrncpy(rh->time_option, "-prony_tau", sizeof(rh->time_option)));
  PetscFunctionReturn(0);
}
