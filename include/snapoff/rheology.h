#pragma once
/* Linear viscoelastic rheologies in internal-variable form.
 *
 * Every rheology of the project is written, per Fourier mode q != 0, as
 *   sigma~ = (|q|/2) [ a u~ + sum_i b_i w~_i ]          (stress on the surface)
 *   tau_i dw~_i/dt = c_i u~ + d_i w~_i                   (i = 1..m)
 * with real coefficients that do not depend on q. Because they do not, the
 * internal variables w_i can be held in real space, and one FFT pair applies
 * the whole stress: sigma = K[a u + sum_i b_i w_i], K = |q|/2.
 *   elastic      m = 0, a = E0                         (no internal variables)
 *   sls_maxwell  m = 1, a = E1, b = -(E1-E0), c = 1, d = -1, tau = tau E0/E1
 *   sls_kelvin   m = 1, a = E1, b = -E1, c = E1/E2, d = -(1 + E1/E2), tau = tau,
 *                with 1/E2 = 1/E0 - 1/E1 (w = u2, the Kelvin-Voigt strain)
 *   prony        m arms: a = E0 + sum E_i, b_i = -E_i, c_i = 1, d_i = -1
 * For an implicit step with shift alpha (d/dt -> alpha), eliminating w_i gives
 * the effective modulus E_eff(alpha) = a + sum_i b_i c_i / (alpha tau_i - d_i);
 * E_eff(0) is the relaxed modulus, E_eff(inf) = a the instantaneous one. */
#include <petscsys.h>

#define SNAP_MAX_ARMS 16

typedef struct _p_SnapRheology *SnapRheology;

struct _p_SnapRheology {
  char      type[64];
  PetscInt  m; /* number of internal variables */
  PetscReal a;
  PetscReal b[SNAP_MAX_ARMS], c[SNAP_MAX_ARMS], d[SNAP_MAX_ARMS], tau[SNAP_MAX_ARMS];
  PetscReal w_eq[SNAP_MAX_ARMS];  /* relaxed equilibrium: w_i = w_eq[i] u */
  PetscReal E_relaxed, E_instant; /* [stress] */
  /* for messages: the option that sets the time of internal variable i, and
   * the value given there (sls_*: -tau, prony: -prony_tau) */
  char      time_option[32];
  PetscReal time_value[SNAP_MAX_ARMS];
};

/* Capabilities: what integrators and modes ask instead of the type name. */
/* Number of internal variables m. */
static inline PetscInt SnapRheologyNumInternal(SnapRheology rh) { return rh->m; }
/* Relaxation time at fixed u of internal variable i, tau_i/(-d_i) [time]
 * (PETSC_MAX_REAL if d_i >= 0, i.e. it does not relax). */
static inline PetscReal SnapRheologyRelaxationTime(SnapRheology rh, PetscInt i) { return rh->d[i] < 0 ? rh->tau[i] / (-rh->d[i]) : PETSC_MAX_REAL; }
/* The three-element (standard linear) solid or its elastic limit: at most one
 * internal variable, so one relaxation time tau_R and one creep time
 * tau_R E_instant/E_relaxed, whatever form (Maxwell, Kelvin, one-arm Prony)
 * it is written in. */
static inline PetscBool SnapRheologyIsStandardSolid(SnapRheology rh) { return rh->m <= 1 ? PETSC_TRUE : PETSC_FALSE; }

/* Scene-level parameters the constructors read (spec section 3). */
typedef struct {
  PetscReal E0, E1, tau;
} SnapRheologyParams;

PetscErrorCode SnapRheologyRegisterAll(void);
PetscErrorCode SnapRheologyRegister(const char name[], PetscErrorCode (*create)(SnapRheology, const SnapRheologyParams *));
PetscErrorCode SnapRheologyCreate(const char type[], const SnapRheologyParams *p, SnapRheology *rh);
PetscErrorCode SnapRheologyDestroy(SnapRheology *rh);
PetscErrorCode SnapRheologyTypes(char *buf, size_t len);
/* Effective modulus at shift alpha [1/time]: see above. */
PetscReal SnapRheologyEffectiveModulus(SnapRheology rh, PetscReal alpha);
/* Complex modulus E(omega) = E'(omega) + i E''(omega) (omega [1/time]) from
 * the coefficients (exact for all types; used by the theory module). */
void SnapRheologyComplexModulus(SnapRheology rh, PetscReal omega, PetscReal *Ere, PetscReal *Eim);

PetscErrorCode SnapRheologyCreate_Elastic(SnapRheology, const SnapRheologyParams *);
PetscErrorCode SnapRheologyCreate_SLSMaxwell(SnapRheology, const SnapRheologyParams *);
PetscErrorCode SnapRheologyCreate_SLSKelvin(SnapRheology, const SnapRheologyParams *);
PetscErrorCode SnapRheologyCreate_Prony(SnapRheology, const SnapRheologyParams *);
/* -help: the options blocks of every rheology type that has its own options
 * (registered beside the constructor; today prony's -prony_E, -prony_tau). */
PetscErrorCode SnapRheologyOptionsHelp(MPI_Comm comm);
PetscErrorCode SnapRheologyOptionsHelp_Prony(MPI_Comm comm);
