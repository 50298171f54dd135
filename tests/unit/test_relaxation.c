/* Stress relaxation of one Fourier mode under a step strain, through the
 * pull-off DAE (src/dae/dae.c), against the closed-form relaxation modulus,
 * for -rheology sls_maxwell, sls_kelvin and prony.
 *
 * Set-up. No contact: the indenter is far above (z0 = 1, every g >= gc), so
 * V' = V'' = 0. At t = 0 the surface, relaxed and unstrained until then
 * (w_i = 0), is given u = A cos(q x), q = 2 pi n/L, and held there (step
 * strain). The DAE has no external load that could hold u (with contact
 * gone its force balance relaxes u to 0), so u is frozen and only the
 * internal variables are integrated: their equations F_wi = tau_i dw_i/dt -
 * c_i u - d_i w_i are taken from SnapDAEResidual itself, which is affine in
 * Ydot, so with Ydot = 0 and Ydot = 1 (w blocks)
 *   F_w(Y, 0) = -(c u + d w),   F_w(Y, 1) - F_w(Y, 0) = tau,
 *   dw/dt = -F_w(Y, 0) / (F_w(Y, 1) - F_w(Y, 0))   (pointwise),
 * integrated by classical RK4 with fixed step h; the stress is SnapDAEStress
 * (sigma = K(a u + sum b_i w_i)), its cos(q x) amplitude sigma_q(t) by
 * projection. Nothing of the rheology's coefficients is used here.
 *
 * Closed forms (relaxation modulus E(t), sigma_q(t) = (q/2) A E(t)), from the
 * scene parameters E0, E1, tau, E_i, tau_i, not from the code:
 *  - sls_maxwell (spring E0 parallel to a Maxwell arm E1 - E0 with dashpot
 *    time tau_R = tau E0/E1): the arm strain v obeys tau_R dv/dt = u - v,
 *    v(0) = 0, so v = A (1 - exp(-t/tau_R)) and
 *      E(t) = E0 + (E1 - E0) exp(-t/tau_R).
 *  - sls_kelvin (spring E1 in series with a Kelvin-Voigt element E2, dashpot
 *    time tau, 1/E2 = 1/E0 - 1/E1): sigma = (q/2) E1 (u - w), and the Voigt
 *    strain obeys tau dw/dt = (E1/E2)(u - w) - w, w(0) = 0. Its rate is
 *    (1 + E1/E2)/tau = (E1/E0)/tau = 1/tau_R and its limit
 *    w_inf = A (E1/E2)/(1 + E1/E2) = A (1 - E0/E1), so
 *      E(t) = E1 [1 - (1 - E0/E1)(1 - exp(-t/tau_R))] = E0 + (E1 - E0) exp(-t/tau_R):
 *    the same relaxation modulus as the Maxwell form (the two forms are the
 *    same E(omega), spec section 3).
 *  - prony (E0 parallel to Maxwell arms E_i, tau_i): each arm as above,
 *      E(t) = E0 + sum_i E_i exp(-t/tau_i).
 * Checks (relative to sigma_q(t)): at t = 0 sigma_q = (q/2) A E_instant
 * exactly (no step taken); at 40 times up to 6 of the longest relaxation
 * times, |sigma_q - (q/2) A E(t)| <= 1e-6 (q/2) A E(t). The only error is
 * RK4's, O(h^4): with h = tau_min/20 (tau_min the shortest relaxation time
 * at fixed u, tau_i/(-d_i), also read off the residual) it is measured at
 * 6.0e-8 (maxwell, kelvin) and 2.4e-8 (prony), 17-42x below the tolerance;
 * and that this is all there is: halving h cuts the error by 16 (measured
 * order 4.03, checked within [3.5, 4.5]). A wrong term in the residual (a
 * coefficient off by 1e-6 relative) would not converge to zero. */
#include <snapoff/dae.h>
#include <petscsys.h>
#include "snaptest.h"

static const PetscReal Amp   = 0.01;
static const PetscInt  Nmode = 3;

static PetscErrorCode SetScene(const char *rheo, SnapScene *sc)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.0625")); /* N = 64 */
  PetscCall(PetscOptionsSetValue(NULL, "-E1", "10"));
  PetscCall(PetscOptionsSetValue(NULL, "-tau", "1"));
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.05"));
  PetscCall(PetscOptionsSetValue(NULL, "-rheology", rheo));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "3,20"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.5,0.02"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, sc));
  PetscFunctionReturn(0);
}

/* closed-form relaxation modulus of the scene (header comment) */
static PetscReal Modulus(const char *rheo, const SnapScene *sc, PetscReal t)
{
  const PetscReal E[] = {3, 20}, tau[] = {0.5, 0.02};
  if (!strcmp(rheo, "prony")) return sc->E0 + E[0] * PetscExpReal(-t / tau[0]) + E[1] * PetscExpReal(-t / tau[1]);
  return sc->E0 + (sc->E1 - sc->E0) * PetscExpReal(-t / (sc->tau * sc->E0 / sc->E1));
}

typedef struct {
  SnapDAE   dae;
  SnapModel m;
  PetscInt  nb;
  Vec       zero, tau, F, k[4], Ys, sigma;
} Ctx;

/* dw/dt at Y with u frozen: -F_w(Y, 0)/tau; the u block of the rate is 0 */
static PetscErrorCode Rate(Ctx *c, Vec Y, Vec R)
{
  PetscScalar       *r;
  const PetscScalar *f, *tau;

  PetscFunctionBegin;
  PetscCall(SnapDAEResidual(c->dae, 0.0, Y, c->zero, c->F));
  PetscCall(VecGetArray(R, &r));
  PetscCall(VecGetArrayRead(c->F, &f));
  PetscCall(VecGetArrayRead(c->tau, &tau));
  for (PetscInt i = 0; i < c->m->nlocal; i++) r[i] = 0.0;
  for (PetscInt i = c->m->nlocal; i < c->nb * c->m->nlocal; i++) r[i] = -f[i] / tau[i];
  PetscCall(VecRestoreArrayRead(c->tau, &tau));
  PetscCall(VecRestoreArrayRead(c->F, &f));
  PetscCall(VecRestoreArray(R, &r));
  PetscFunctionReturn(0);
}

/* cos(q x) amplitude of the stress: (2/N) sum sigma_i cos(q x_i) */
static PetscErrorCode StressAmplitude(Ctx *c, Vec Y, PetscReal q, PetscReal *amp)
{
  const PetscScalar *s, *x;
  PetscReal          loc = 0.0;

  PetscFunctionBegin;
  PetscCall(SnapDAEStress(c->dae, Y, c->sigma));
  PetscCall(VecGetArrayRead(c->sigma, &s));
  PetscCall(VecGetArrayRead(c->m->x, &x));
  for (PetscInt i = 0; i < c->m->nlocal; i++) loc += PetscRealPart(s[i]) * PetscCosReal(q * PetscRealPart(x[i]));
  PetscCall(VecRestoreArrayRead(c->m->x, &x));
  PetscCall(VecRestoreArrayRead(c->sigma, &s));
  PetscCall(MPIU_Allreduce(&loc, amp, 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
  *amp *= 2.0 / (PetscReal)c->m->N;
  PetscFunctionReturn(0);
}

/* Runs the step strain with step h; returns the largest relative error of
 * sigma_q over the sample times. */
static PetscErrorCode Relax(const char *rheo, const SnapScene *sc, Ctx *c, PetscReal h, PetscInt nsteps, PetscInt every, PetscReal *errmax)
{
  const PetscReal    q = 2 * PETSC_PI * Nmode / sc->L;
  Vec                Y;
  PetscScalar       *y;
  const PetscScalar *x;
  PetscReal          amp;

  PetscFunctionBegin;
  PetscCall(SnapDAECreateState(c->dae, &Y));
  PetscCall(VecGetArray(Y, &y));
  PetscCall(VecGetArrayRead(c->m->x, &x));
  for (PetscInt i = 0; i < c->m->nlocal; i++) y[i] = Amp * PetscCosReal(q * PetscRealPart(x[i])); /* w_i = 0 */
  PetscCall(VecRestoreArrayRead(c->m->x, &x));
  PetscCall(VecRestoreArray(Y, &y));
  PetscCall(StressAmplitude(c, Y, q, &amp));
  SNAP_CHECK_CLOSE(amp, 0.5 * q * Amp * Modulus(rheo, sc, 0.0), 1e-12, 0, "%s: sigma_q(0) = (q/2) A E_instant", rheo);
  *errmax = 0;
  for (PetscInt n = 1; n <= nsteps; n++) {
    /* classical RK4 on dY/dt = Rate(Y) */
    PetscCall(Rate(c, Y, c->k[0]));
    PetscCall(VecWAXPY(c->Ys, 0.5 * h, c->k[0], Y));
    PetscCall(Rate(c, c->Ys, c->k[1]));
    PetscCall(VecWAXPY(c->Ys, 0.5 * h, c->k[1], Y));
    PetscCall(Rate(c, c->Ys, c->k[2]));
    PetscCall(VecWAXPY(c->Ys, h, c->k[2], Y));
    PetscCall(Rate(c, c->Ys, c->k[3]));
    PetscCall(VecAXPY(Y, h / 6, c->k[0]));
    PetscCall(VecAXPY(Y, h / 3, c->k[1]));
    PetscCall(VecAXPY(Y, h / 3, c->k[2]));
    PetscCall(VecAXPY(Y, h / 6, c->k[3]));
    if (n % every == 0) {
      const PetscReal want = 0.5 * q * Amp * Modulus(rheo, sc, n * h);
      PetscCall(StressAmplitude(c, Y, q, &amp));
      *errmax = PetscMax(*errmax, PetscAbsReal(amp - want) / want);
    }
  }
  PetscCall(VecDestroy(&Y));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestRheology(const char *rheo)
{
  SnapScene          sc;
  Ctx                c;
  PetscReal          tmin, tmax, h, e1, e2;
  PetscInt           nsteps;
  PetscScalar       *t;
  const PetscScalar *md;

  PetscFunctionBegin;
  PetscCall(SetScene(rheo, &sc));
  PetscCall(SnapModelCreate(&sc, &c.m));
  PetscCall(SnapDAECreate(c.m, 1.0, 0.1, 0.0, &c.dae)); /* z0 = 1: no contact at any t used here (t = 0) */
  c.nb = 1 + SnapDAENumInternal(c.dae);
  SNAP_CHECK(c.nb == (strcmp(rheo, "prony") ? 2 : 3), "%s: %d blocks", rheo, (int)c.nb);
  PetscCall(SnapDAECreateState(c.dae, &c.zero));
  PetscCall(VecDuplicate(c.zero, &c.tau));
  PetscCall(VecDuplicate(c.zero, &c.F));
  PetscCall(VecDuplicate(c.zero, &c.Ys));
  for (PetscInt k = 0; k < 4; k++) PetscCall(VecDuplicate(c.zero, &c.k[k]));
  PetscCall(SnapSpectralCreateVec(c.m->sp, &c.sigma));
  /* tau = F_w(Y, 1) - F_w(Y, 0) at any Y (here Y = 0, where F(0, 0) = 0);
   * the relaxation times at fixed u, tau_i/(-d_i), with -d_i = F_w(Y = 1 in
   * the w blocks, 0) (for choosing the step and the time span only) */
  PetscCall(VecSet(c.tau, 1.0));
  PetscCall(SnapDAEResidual(c.dae, 0.0, c.zero, c.tau, c.F));
  PetscCall(VecCopy(c.F, c.tau));
  PetscCall(VecSet(c.Ys, 1.0));
  PetscCall(VecGetArray(c.Ys, &t));
  for (PetscInt i = 0; i < c.m->nlocal; i++) t[i] = 0.0; /* u = 0, w_i = 1 */
  PetscCall(VecRestoreArray(c.Ys, &t));
  PetscCall(SnapDAEResidual(c.dae, 0.0, c.Ys, c.zero, c.F));
  PetscCall(VecGetArray(c.tau, &t));
  PetscCall(VecGetArrayRead(c.F, &md));
  tmin = PETSC_MAX_REAL;
  tmax = 0;
  for (PetscInt i = c.m->nlocal; i < c.nb * c.m->nlocal; i++) {
    const PetscReal tr = PetscRealPart(t[i]) / PetscRealPart(md[i]);
    tmin               = PetscMin(tmin, tr);
    tmax               = PetscMax(tmax, tr);
  }
  PetscCall(VecRestoreArrayRead(c.F, &md));
  PetscCall(VecRestoreArray(c.tau, &t));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &tmin, 1, MPIU_REAL, MPIU_MIN, PETSC_COMM_WORLD));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &tmax, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
  SNAP_CHECK(tmin > 0, "%s: relaxation times from the residual must be > 0 (min %g)", rheo, (double)tmin);
  /* h = tau_min/20, up to 6 tau_max, 40 sample times; then h/2 */
  h      = tmin / 20;
  nsteps = 40 * (PetscInt)PetscCeilReal(6 * tmax / h / 40);
  PetscCall(Relax(rheo, &sc, &c, h, nsteps, nsteps / 40, &e1));
  PetscCall(Relax(rheo, &sc, &c, h / 2, 2 * nsteps, nsteps / 20, &e2));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "%s: relaxation times %g..%g, %" PetscInt_FMT " RK4 steps of %g: max rel. error %.3g; at h/2 %.3g (order %.2f)\n", rheo,
                        (double)tmin, (double)tmax, nsteps, (double)h, (double)e1, (double)e2, (double)PetscLog2Real(e1 / e2)));
  SNAP_CHECK_CLOSE(e1, 0.0, 0.0, 1e-6, "%s: step strain, sigma_q(t) vs (q/2) A E(t), largest relative error", rheo);
  SNAP_CHECK(PetscLog2Real(e1 / e2) > 3.5 && PetscLog2Real(e1 / e2) < 4.5, "%s: error order in h %.2f, expected 4 (RK4 only)", rheo,
             (double)PetscLog2Real(e1 / e2));
  PetscCall(VecDestroy(&c.zero));
  PetscCall(VecDestroy(&c.tau));
  PetscCall(VecDestroy(&c.F));
  PetscCall(VecDestroy(&c.Ys));
  for (PetscInt k = 0; k < 4; k++) PetscCall(VecDestroy(&c.k[k]));
  PetscCall(VecDestroy(&c.sigma));
  PetscCall(SnapDAEDestroy(&c.dae));
  PetscCall(SnapModelDestroy(&c.m));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const char *types[] = {"sls_maxwell", "sls_kelvin", "prony"};
  int         status;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  for (int k = 0; k < 3; k++) PetscCall(TestRheology(types[k]));
  status = SnapTestFinish("test_relaxation");
  PetscCall(PetscFinalize());
  return status;
}
