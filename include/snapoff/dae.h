#pragma once
/* The pull-off as a differential-algebraic system F(t, Y, Ydot) = 0
 * (see docs/numerics.md for the derivation).
 *
 * State Y = [u; w_1 .. w_m]: the surface displacement u [length] and the m
 * internal variables of the rheology (include/snapoff/rheology.h), all real-
 * space fields on the grid, held in one distributed Vec whose local block is
 * [u_local | w1_local | ... | wm_local] (local size (1+m) nlocal). m = 0 for an
 * elastic solid: then Y = u.
 *
 * Residual (K = spectral operator of multiplier |q|/2 for q != 0 and 0 at q = 0,
 * <.> = grid mean, g = h(x) + z(t) - u, z(t) = z0 + vp t):
 *   F_u  = eta du/dt + K[a u + sum_i b_i w_i] + k0 <u> - (V'(g) - <V'(g)>)
 *   F_wi = tau_i dw_i/dt - c_i u - d_i w_i
 * eta >= 0 [stress*time/length] is the surface dashpot that regularises
 * snap-off (spec section 9): with eta > 0 every variable is differential; with
 * eta = 0, u is algebraic (index 1).
 *
 * Shifted Jacobian J = alpha dF/dYdot + dF/dY, applied matrix-free with one
 * FFT pair:
 *   J_u  = alpha eta du + K(a du + sum b_i dw_i) + k0 <du> + V''(g) du - <V''(g) du>
 *   J_wi = (alpha tau_i - d_i) dw_i - c_i du
 * Preconditioner: eliminate dw_i = (r_i + c_i du)/(alpha tau_i - d_i); the
 * u block's Schur complement is a contact operator (include/snapoff/contact.h)
 *   A(alpha) du = F^-1[a(q) F du] + P V'' du,
 *   a(q) = alpha eta + (|q|/2) E_eff(alpha)  (q = 0: alpha eta + k0),
 * with right-hand side r_u - K sum_i b_i r_i/(alpha tau_i - d_i), solved by the
 * contact preconditioner: exactly with -contact_pc_type woodbury (the
 * default; 2.5 FFT pairs per apply with m > 0, 2 with m = 0), or with V''
 * replaced by its nonnegative grid mean (fourier: 1.5 and 1 pairs).
 *
 * The object knows nothing about the time integrator; the integrators
 * (include/snapoff/integrator.h) know nothing about the rheology or the
 * cohesive law: they see only this interface. */
#include <snapoff/model.h>
#include <snapoff/contact.h>

typedef struct _p_SnapDAE *SnapDAE;

typedef struct {
  PetscInt64 residual_evals; /* F(t, Y, Ydot) */
  PetscInt64 jac_vecs;       /* J v */
  PetscInt64 pc_setups;
  PetscInt64 pc_solves;
  PetscInt64 pc_refreshes; /* SnapDAEPCRefresh set-ups (not in pc_setups) */
  PetscReal  fft_pairs;    /* transform pairs spent by the four operations above (single transforms / 2) */
} SnapDAECounters;

/* eta < 0 is not allowed; z(t) = z0 + vp t. */
PetscErrorCode SnapDAECreate(SnapModel model, PetscReal z0, PetscReal vp, PetscReal eta, SnapDAE *dae);
PetscErrorCode SnapDAEDestroy(SnapDAE *dae);
/* -help: lists the options of the -dae_ic_ KSP (SnapDAEInitialState with -reg_eta 0). */
PetscErrorCode SnapDAESolverOptionsHelp(MPI_Comm comm);
/* A zeroed state Vec of the block layout. */
PetscErrorCode SnapDAECreateState(SnapDAE dae, Vec *Y);
PetscInt       SnapDAENumInternal(SnapDAE dae); /* m */
PetscReal      SnapDAEEta(SnapDAE dae);
PetscReal      SnapDAEHeight(SnapDAE dae, PetscReal t); /* z(t) */
SnapModel      SnapDAEModel(SnapDAE dae);
/* Typical magnitude of the state [length] (the cohesive range gc): the scale
 * of an integrator's default absolute tolerance. */
PetscReal SnapDAEStateScale(SnapDAE dae);
/* Shortest physical time scale [time]: min(gc/vp, tau_i/(-d_i)), the time to
 * pull through the cohesive range and the relaxation times of the internal
 * variables at fixed u (tau E0/E1 for both forms of the standard solid). */
PetscReal SnapModelPhysicalTimeScale(SnapModel model, PetscReal vp);
PetscReal SnapDAETimeScale(SnapDAE dae);

PetscErrorCode SnapDAEResidual(SnapDAE dae, PetscReal t, Vec Y, Vec Ydot, Vec F);
/* Jv = J(t, Y; alpha) v, with V''(g) evaluated at Y (exact Jacobian). */
PetscErrorCode SnapDAEJacobianApply(SnapDAE dae, PetscReal t, Vec Y, PetscReal alpha, Vec v, Vec Jv);
/* Linearises the contact operator at Y and sets up its preconditioner
 * (include/snapoff/contact.h, -contact_pc_type) for the u block's Schur
 * complement at alpha (internal variables eliminated, below). */
PetscErrorCode SnapDAEPCSetup(SnapDAE dae, PetscReal t, Vec Y, PetscReal alpha);
/* At a Newton iterate Y (IDA's psolve; a no-op for the second and later
 * solves at the same Y): sets the preconditioner up afresh at Y and alpha
 * (SnapContactPCRefresh: V''(g) of this iterate, factors recomputed) when
 * the last linear solve needed k >= kmin Krylov iterations and the
 * refresh costs at most k maxcost (SnapContactPCRefreshCost, units of
 * N log2 N: the more iterations the stale preconditioner took, the more a
 * refresh saves). IDA keeps a preconditioner for several steps; between its
 * set-ups the cohesive zone's curvature moves with every iterate and GMRES
 * pays for the difference (R0 = 8: 1.9 Krylov iterations per Newton
 * iteration, about 1 with the refresh: docs/numerics.md). */
PetscErrorCode SnapDAEPCRefresh(SnapDAE dae, PetscReal t, Vec Y, PetscReal alpha, PetscInt kmin, PetscReal maxcost);
/* z = P(alpha)^-1 r (r and z distinct). */
PetscErrorCode SnapDAEPCApply(SnapDAE dae, PetscReal alpha, Vec r, Vec z);
/* The contact operator (its preconditioner statistics). */
SnapContact SnapDAEContact(SnapDAE dae);
/* id = 1 for differential, 0 for algebraic components. */
PetscErrorCode SnapDAEDifferentialIds(SnapDAE dae, Vec id);
/* Consistent initial values from the relaxed equilibrium u0 at z0:
 * Y = [u0; w_eq u0], Ydot from the equations (eta > 0: 0 exactly; eta = 0:
 * du/dt from the differentiated force balance by a KSP solve, options prefix
 * -dae_ic_). Returns the RMS of F_u(0, Y, Ydot) [stress]. */
PetscErrorCode SnapDAEInitialState(SnapDAE dae, Vec u0, Vec Y, Vec Ydot, PetscReal *rms);
/* Read-only view of the u block of Y as a Vec of the model layout. */
PetscErrorCode SnapDAEGetU(SnapDAE dae, Vec Y, Vec *u);
PetscErrorCode SnapDAERestoreU(SnapDAE dae, Vec Y, Vec *u);
PetscErrorCode SnapDAEGetCounters(SnapDAE dae, SnapDAECounters *c);
/* Saves or restores (SnapCheckpointLoading) what the DAE carries from step to
 * step besides the state: the preconditioner's alpha and multiplier, the
 * marks of its quality report, and the contact operator's linearisation and
 * preconditioner (SnapContactCheckpoint), so that a restarted integration
 * preconditions as the uninterrupted one. The counters above are not
 * restored (the caller adds the run's before the checkpoint). */
PetscErrorCode SnapDAECheckpoint(SnapDAE dae, struct _p_SnapCheckpoint *ck);

/* ------------------------------------------------------------ energies
 * (spec section 6; derivation and checks in docs/robustness.md section 1). Per unit length
 * of the line contact [stress*length^2], with <f, g> = dx sum_i f_i g_i and
 * K the |q|/2 operator (q != 0). The internal-variable form of
 * include/snapoff/rheology.h is the gradient flow of the free energy
 *   E_el = (1/2) <u, K(a u + 2 sum_i b_i w_i)> + (1/2) sum_i C_i <w_i, K w_i>,
 *   C_i = b_i d_i / c_i,
 * with arm viscosities mu_i tau_i K, mu_i = -b_i / c_i > 0: then
 *   sigma = dE_el/du = K(a u + sum b_i w_i),
 *   mu_i tau_i K dw_i/dt = -dE_el/dw_i  <=>  tau_i dw_i/dt = c_i u + d_i w_i,
 * and the rheology dissipates D_visc = sum_i mu_i tau_i <dw_i/dt, K dw_i/dt>.
 * Per type: elastic E_el = (1/2) E0 <u, K u>; Maxwell/Prony
 * E_el = (1/2)[E0 <u,Ku> + sum E_i <u - v_i, K(u - v_i)>],
 * D_visc = sum (E_i/tau_i) <u - v_i, K(u - v_i)>; Kelvin
 * E_el = (1/2)[E1 <u - w, K(u - w)> + E2 <w, K w>], D_visc = E2 tau <w', K w'>.
 * An arm with c_i = 0 is decoupled from u (sls_kelvin with E1 = E0, where w
 * stays 0): it gets C_i = mu_i = 0. The regularisation dashpot dissipates
 * D_reg = eta <du/dt, du/dt>. Along any solution
 *   F vp = d/dt (E_el + E_int) + D_visc + D_reg,  E_int = dx sum V(g),
 * exactly (the force balance dotted with du/dt; <du/dt> = 0). These functions
 * spend FFT pairs of the model's spectral counter (1 + m for the energy, m/2 for
 * the rates), not of the DAE counters above. */
PetscErrorCode SnapDAEStoredEnergy(SnapDAE dae, Vec Y, PetscReal *E_el);
/* Dissipation rates [stress*length^2/time] at (Y, Ydot): the rheology's
 * dashpots (visc) and the regularisation dashpot eta (reg). */
PetscErrorCode SnapDAEDissipationRate(SnapDAE dae, Vec Y, Vec Ydot, PetscReal *visc, PetscReal *reg);
/* The rates with their time derivatives at (Ydot, Yddot) (the state's
 * first and second time derivatives): 1 FFT pair per internal variable. */
PetscErrorCode SnapDAEDissipationRatesAndDerivatives(SnapDAE dae, Vec Ydot, Vec Yddot, PetscReal *visc, PetscReal *reg, PetscReal *dvisc,
                                                     PetscReal *dreg);
/* sigma = K(a u + sum_i b_i w_i): the viscoelastic surface stress of the
 * state Y, q != 0 modes only (mean 0) [stress]; one FFT pair. */
PetscErrorCode SnapDAEStress(SnapDAE dae, Vec Y, Vec sigma);
