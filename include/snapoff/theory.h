#pragma once
/* Theory evaluated for comparison (spec section 7; never a simulation result).
 * See docs/theory.md for the equations and their derivations.
 *
 * Persson-Brener (paper eqs. for q_c and I; supplement "Analytical solution for
 * the three-element model"):
 *   I(w)   = (2/pi) int_0^1 dx sqrt(1-x^2)/x Im{E0/E(x w)},  E0 = E_relaxed,
 *   q_c(v) = q0 [1 - I(v q_c(v))],
 *   G(v)/G0 = q0/q_c(v),   F_p(v)/F_p(0) = (G(v)/G0)^(2/3)  (cylinder).
 * E(w) is SnapRheologyComplexModulus (time dependence exp(-i w t), so
 * Im{E0/E} >= 0 for every passive rheology). For the three-element model
 *   I(w) = (1 - E0/E1) (sqrt(1 + (w tau)^2) - 1)/(w tau),
 * tau the creep (Kelvin) time.
 *
 * Static continuum pull-off forces (spec section 7) and the cohesive bound.
 *
 * Units are the spec's: stress E0*, time tau, length R0. Argument errors are
 * PETSC_ERR_ARG_OUTOFRANGE naming the argument; option errors (in the mode)
 * are PETSC_ERR_USER naming the option. */
#include <snapoff/rheology.h>
#include <snapoff/scene.h>

typedef enum {
  SNAP_THEORY_QUADRATURE  = 0, /* adaptive Gauss-Legendre, any rheology */
  SNAP_THEORY_CLOSED_FORM = 1  /* three-element model only (one internal variable) */
} SnapTheoryMethod;
/* Names for PetscOptionsEnum: "quadrature", "closed_form". */
extern const char *const SnapTheoryMethods[];

/* I(omega), omega >= 0 [1/time]. QUADRATURE: relative accuracy about 1e-13.
 * CLOSED_FORM: PETSC_ERR_SUP unless SnapTheoryHasClosedForm(rh). */
PetscErrorCode SnapTheoryI(SnapRheology rh, PetscReal omega, SnapTheoryMethod method, PetscReal *Ival);
/* True if the rheology is a three-element model (at most one internal
 * variable: elastic, sls_maxwell, sls_kelvin, one-arm prony), for which the
 * closed form holds. */
PetscErrorCode SnapTheoryHasClosedForm(SnapRheology rh, PetscBool *has);
/* Creep (retardation) time of a one-internal-variable rheology, derived from
 * its coefficients: the pole of 1/E(omega), tau_c = a tau_1/(b c - a d)
 * (sls_kelvin: tau; sls_maxwell: tau_R E1/E0). */
PetscErrorCode SnapTheoryCreepTime(SnapRheology rh, PetscReal *tau_c);
/* Small-omega slope c1 of I(omega) ~ c1 omega, from the coefficients:
 * c1 = (1/2) d/dw Im{E0/E(w)}|_0 = -(1/(2 E0)) sum_i b_i c_i tau_i/d_i^2
 * (three-element model: (1 - E0/E1) tau/2). */
PetscErrorCode SnapTheoryISlope(SnapRheology rh, PetscReal *c1);

/* Self-consistent cut-off q_c(v) in [q0 E_relaxed/E_instant, q0] for a
 * crack-tip speed v >= 0 [length/time] and q0 > 0 [1/length]; the root is
 * unique (docs/theory.md) and found by bracketing + Brent. v = 0 gives q0. */
PetscErrorCode SnapTheoryQc(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *qc);
/* G(v)/G0 = q0/q_c(v). */
PetscErrorCode SnapTheoryGRatio(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *G_over_G0);
/* F_p(v)/F_p(0) = (G(v)/G0)^(2/3) (cylinder, spec section 7). */
PetscErrorCode SnapTheoryFpRatio(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *Fp_ratio);
/* Large-v plateau of G/G0: E_instant/E_relaxed. */
PetscErrorCode SnapTheoryGPlateau(SnapRheology rh, PetscReal *G_plateau);

/* Fit of q0 to small-v data: v[i] > 0 crack-tip speeds, y[i] = F_p,i/F_p(0) - 1.
 * Solves sum_i v_i [Fp_ratio(v_i; q0) - 1] = sum_i v_i y_i for q0, i.e. the
 * least-squares slope through the origin of the theory curve sampled at the
 * data speeds equals that of the data (unique: the theory depends on v q0 only
 * and increases with it). q0_linear (may be NULL) is the linear-response
 * estimate q0 = 3 s/(2 c1), s the data slope. */
PetscErrorCode SnapTheoryFitQ0(SnapRheology rh, SnapTheoryMethod method, PetscInt n, const PetscReal v[], const PetscReal y[], PetscReal *q0,
                               PetscReal *q0_linear);

/* a0 = 2 pi/q0 and a0 = pi/q0 (the paper does not state its convention). */
PetscErrorCode SnapTheoryA0FromQ0(PetscReal q0, PetscReal *a0_2pi, PetscReal *a0_pi);

/* Static continuum pull-off forces (spec section 7). Per unit length for the
 * line contacts. */
/* Cylinder: F_p(0) = (27 pi dgamma^2 E* R0/16)^(1/3), b_c = (2 dgamma R0^2/(pi E*))^(1/3). */
PetscErrorCode SnapTheoryCylinderPulloff(PetscReal Estar, PetscReal dgamma, PetscReal R0, PetscReal *Fp, PetscReal *b_c);
/* Sphere (JKR): F_p = (3/2) pi dgamma R0. */
PetscErrorCode SnapTheorySpherePulloff(PetscReal dgamma, PetscReal R0, PetscReal *Fp);
/* Line flat punch of half-width a: F_p = sqrt(2 pi E* dgamma a). */
PetscErrorCode SnapTheoryLinePunchPulloff(PetscReal Estar, PetscReal dgamma, PetscReal a, PetscReal *Fp);
/* Circular flat punch of radius rho0: F_p = sqrt(8 pi E* dgamma rho0^3). */
PetscErrorCode SnapTheoryCircularPunchPulloff(PetscReal Estar, PetscReal dgamma, PetscReal rho0, PetscReal *Fp);
/* Cohesive (quasi-uniform bond breaking) bound: F <= sigma_c w. */
PetscErrorCode SnapTheoryCohesiveBound(PetscReal sigma_c, PetscReal w, PetscReal *Fmax);

/* -mode theory options (prefix -theory_): see SnapTheoryParamsFromOptions. */
#define SNAP_THEORY_MAX_V 256
typedef struct {
  PetscReal        q0;                   /* [1/length] */
  PetscBool        q0_set;               /* -theory_q0 given */
  PetscInt         nv;                   /* number of crack-tip speeds */
  PetscReal        v[SNAP_THEORY_MAX_V]; /* [length/time] */
  SnapTheoryMethod method;
  PetscBool        method_set;
  PetscInt         nfit; /* fit data (0: no fit) */
  PetscReal        fit_v[SNAP_THEORY_MAX_V], fit_Fp_ratio[SNAP_THEORY_MAX_V];
} SnapTheoryParams;
/* Reads and validates the -theory_* options (method default: closed_form for
 * sls_maxwell/sls_kelvin, quadrature otherwise; rh is used to validate it). */
PetscErrorCode SnapTheoryParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapRheology rh, SnapTheoryParams *p);
/* Lists the -theory_* options under -help (for SnapAllOptionsHelp). */
PetscErrorCode SnapTheoryOptionsHelp(const SnapScene *scene);
