/* Generalised Maxwell solid (Prony series): a spring E0 in parallel with m
 * Maxwell arms (E_i, tau_i), read from -prony_E E_1,...,E_m [stress] and
 * -prony_tau tau_1,...,tau_m [time]:
 *   sigma~ = (|q|/2) [E0 u~ + sum_i E_i (u~ - v~_i)],  tau_i dv~_i/dt = u~ - v~_i.
 * The instantaneous modulus is E0 + sum E_i (the scene's -E1 is not used). */
#include <snapoff/rheology.h>

PetscErrorCode SnapRheologyCreate_Prony(SnapRheology rh, const SnapRheologyParams *p)
{
  /* one slot more than allowed: PETSc stops reading a list silently at the
   * buffer's end, so a full extra slot is how 17 arms are told from 16 */
  PetscReal E[SNAP_MAX_ARMS + 1], tau[SNAP_MAX_ARMS + 1];
  PetscInt  nE = SNAP_MAX_ARMS + 1, nt = SNAP_MAX_ARMS + 1;
  PetscBool fE = PETSC_FALSE, ft = PETSC_FALSE;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "Prony-series rheology (-rheology prony)", NULL);
  PetscCall(PetscOptionsRealArray("-prony_E", "Moduli E_i of the Maxwell arms [stress, units of E0*]", NULL, E, &nE, &fE));
  PetscCall(PetscOptionsRealArray("-prony_tau", "Relaxation times tau_i of the Maxwell arms [time, units of tau]", NULL, tau, &nt, &ft));
  PetscOptionsEnd();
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
    rh->b[i]    = -E[i];
    rh->c[i]    = 1.0;
    rh->d[i]    = -1.0;
    rh->tau[i]  = tau[i];
    rh->w_eq[i] = 1.0;
  }
  PetscFunctionReturn(0);
}
