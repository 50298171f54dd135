/* Unit test of the pull-off DAE (src/dae/dae.c), for every rheology type and
 * for eta > 0 and eta = 0.
 *
 * 1. Residual on one grid mode without contact (every g >= gc, so V' = V'' = 0):
 *    u = A cos(q_n x), w_i = B_i cos(q_n x), du/dt = A' cos, dw_i/dt = B_i' cos.
 *    Expected (computed here from the equations of include/snapoff/dae.h with
 *    q_n = 2 pi n/L, not from the code): F_u = [eta A' + (q_n/2)(a A + sum b_i B_i)] cos,
 *    F_wi = [tau_i B_i' - c_i A - d_i B_i] cos; and a constant u = C gives
 *    F_u = k0 C (the mean-mode row, k0 = pi E0/L). Tolerance 1e-11 relative.
 * 2. Jacobian action against a central difference of the residual,
 *    J v ~ [F(Y + e v, Ydot + alpha e v) - F(Y - e v, Ydot - alpha e v)]/(2 e),
 *    at a state in contact (V'' varies over the cohesive zone), relative 1e-6
 *    in the 2-norm (difference error O(e^2) plus rounding O(eps/e)).
 * 3. The preconditioner is the exact inverse of J when V'' is uniform:
 *    (a) no contact, V'' = 0; (b) full repulsive contact, every g < 0, where
 *    V'' = (pi/gc)^2 dgamma/2 everywhere: then P^-1 J v = v to 1e-10.
 * 4. FFT pairs: 1 per residual, 1 per J v, 2 per preconditioner solve with
 *    internal variables (1 without).
 * 5. Differential ids: u is differential iff eta > 0; w always. */
#include <snapoff/dae.h>
#include <petscsys.h>
#include "snaptest.h"

static PetscErrorCode SetScene(const char *rheo, SnapScene *sc)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.015625")); /* N = 256 */
  PetscCall(PetscOptionsSetValue(NULL, "-E1", "10"));
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.05"));
  PetscCall(PetscOptionsSetValue(NULL, "-rheology", rheo));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "3,20"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.5,0.02"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, sc));
  PetscFunctionReturn(0);
}

/* Fills block j of the state Y with amp * f(x) for every grid point. */
typedef PetscReal (*Field)(PetscReal x, PetscReal L, PetscInt j);

static PetscErrorCode FillState(SnapModel m, PetscInt nb, Vec Y, Field f, PetscReal L)
{
  PetscScalar       *y;
  const PetscScalar *x;

  PetscFunctionBegin;
  PetscCall(VecGetArray(Y, &y));
  PetscCall(VecGetArrayRead(m->x, &x));
  for (PetscInt j = 0; j < nb; j++)
    for (PetscInt i = 0; i < m->nlocal; i++) y[j * m->nlocal + i] = f(PetscRealPart(x[i]), L, j);
  PetscCall(VecRestoreArrayRead(m->x, &x));
  PetscCall(VecRestoreArray(Y, &y));
  PetscFunctionReturn(0);
}

static const PetscInt  Nmode = 3;
static const PetscReal Amp[] = {0.02, -0.013, 0.007, 0.004}, Rate[] = {0.3, -0.2, 0.5, 0.11};
static PetscReal       ModeY(PetscReal x, PetscReal L, PetscInt j) { return Amp[j] * PetscCosReal(2 * PETSC_PI * Nmode * x / L); }
static PetscReal       ModeYd(PetscReal x, PetscReal L, PetscInt j) { return Rate[j] * PetscCosReal(2 * PETSC_PI * Nmode * x / L); }
static PetscReal       Const(PetscReal x, PetscReal L, PetscInt j)
{
  (void)x;
  (void)L;
  return j == 0 ? 0.01 : 0.0;
}
/* a smooth, non-symmetric state with a cohesive zone of varying V'' */
static PetscReal Bumpy(PetscReal x, PetscReal L, PetscInt j)
{
  (void)L;
  return 0.05 * PetscExpReal(-x * x / 0.02) * (1.0 + 0.3 * j) + 0.002 * PetscSinReal(7 * x + j);
}
static PetscReal Dir(PetscReal x, PetscReal L, PetscInt j)
{
  (void)L;
  return PetscCosReal(3 * x + 0.5 * j) * PetscExpReal(-x * x) + 0.1 * PetscSinReal(40 * x);
}

static PetscErrorCode TestRheology(const char *rheo, PetscReal eta)
{
  SnapScene          sc;
  SnapModel          m;
  SnapDAE            dae;
  SnapRheology       rh;
  Vec                Y, Yd, F, E, v, Jv, z, Yp, Ydp, Fp, Fm;
  PetscInt           nb;
  PetscReal          qn, err, nrm, alpha = 37.0, eps;
  SnapDAECounters    c0, c1;
  PetscScalar       *e;
  const PetscScalar *xa;

  PetscFunctionBegin;
  PetscCall(SetScene(rheo, &sc));
  PetscCall(SnapModelCreate(&sc, &m));
  rh = m->rheo;
  nb = 1 + rh->m;
  qn = 2 * PETSC_PI * Nmode / sc.L;
  /* 1. single mode, no contact: z far above (g >= h + z - max u >= gc) */
  PetscCall(SnapDAECreate(m, 1.0, 0.1, eta, &dae));
  SNAP_CHECK(SnapDAENumInternal(dae) == rh->m, "%s: m = %d", rheo, (int)SnapDAENumInternal(dae));
  PetscCall(SnapDAECreateState(dae, &Y));
  PetscCall(VecDuplicate(Y, &Yd));
  PetscCall(VecDuplicate(Y, &F));
  PetscCall(VecDuplicate(Y, &E));
  PetscCall(FillState(m, nb, Y, ModeY, sc.L));
  PetscCall(FillState(m, nb, Yd, ModeYd, sc.L));
  PetscCall(SnapDAEGetCounters(dae, &c0));
  PetscCall(SnapDAEResidual(dae, 0.0, Y, Yd, F));
  PetscCall(SnapDAEGetCounters(dae, &c1));
  SNAP_CHECK(c1.fft_pairs - c0.fft_pairs == 1 && c1.residual_evals - c0.residual_evals == 1, "%s: residual used %d FFT pairs (expected 1)", rheo,
             (int)(c1.fft_pairs - c0.fft_pairs));
  PetscCall(VecGetArray(E, &e));
  PetscCall(VecGetArrayRead(m->x, &xa));
  for (PetscInt i = 0; i < m->nlocal; i++) {
    const PetscReal cs = PetscCosReal(qn * PetscRealPart(xa[i]));
    PetscReal       su = rh->a * Amp[0];
    for (PetscInt k = 0; k < rh->m; k++) su += rh->b[k] * Amp[1 + k];
    e[i] = (eta * Rate[0] + 0.5 * qn * su) * cs;
    for (PetscInt k = 0; k < rh->m; k++) e[(1 + k) * m->nlocal + i] = (rh->tau[k] * Rate[1 + k] - rh->c[k] * Amp[0] - rh->d[k] * Amp[1 + k]) * cs;
  }
  PetscCall(VecRestoreArrayRead(m->x, &xa));
  PetscCall(VecRestoreArray(E, &e));
  PetscCall(VecNorm(E, NORM_2, &nrm));
  PetscCall(VecAXPY(E, -1.0, F));
  PetscCall(VecNorm(E, NORM_2, &err));
  SNAP_CHECK_CLOSE(err / nrm, 0.0, 0.0, 1e-11, "%s eta=%g: single-mode residual, relative error", rheo, (double)eta);
  /* constant u: only the mean-mode row, F_u = k0 C with k0 = pi E0 / L */
  PetscCall(VecSet(Yd, 0.0));
  PetscCall(FillState(m, nb, Y, Const, sc.L));
  PetscCall(SnapDAEResidual(dae, 0.0, Y, Yd, F));
  {
    Vec       u;
    PetscReal umax, umin;
    PetscCall(SnapDAEGetU(dae, F, &u));
    PetscCall(VecMax(u, NULL, &umax));
    PetscCall(VecMin(u, NULL, &umin));
    PetscCall(SnapDAERestoreU(dae, F, &u));
    SNAP_CHECK_CLOSE(umax, PETSC_PI * sc.E0 / sc.L * 0.01, 1e-12, 0, "%s: mean-mode row max", rheo);
    SNAP_CHECK_CLOSE(umin, PETSC_PI * sc.E0 / sc.L * 0.01, 1e-12, 0, "%s: mean-mode row min", rheo);
  }
  PetscCall(SnapDAEDestroy(&dae));

  /* 5. ids */
  PetscCall(SnapDAECreate(m, 0.0, 0.1, eta, &dae));
  PetscCall(SnapDAEDifferentialIds(dae, F));
  {
    const PetscScalar *ia;
    PetscBool          ok = PETSC_TRUE;
    PetscCall(VecGetArrayRead(F, &ia));
    for (PetscInt i = 0; i < m->nlocal; i++) ok = (ok && ia[i] == (eta > 0 ? 1.0 : 0.0)) ? PETSC_TRUE : PETSC_FALSE;
    for (PetscInt i = m->nlocal; i < nb * m->nlocal; i++) ok = (ok && ia[i] == 1.0) ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(VecRestoreArrayRead(F, &ia));
    SNAP_CHECK(ok, "%s eta=%g: differential ids", rheo, (double)eta);
  }

  /* 2. Jacobian vs central difference, in contact: z = gc/2, u a bump */
  PetscCall(SnapDAEDestroy(&dae));
  PetscCall(SnapDAECreate(m, 0.5 * sc.gc, 0.1, eta, &dae));
  PetscCall(VecDuplicate(Y, &v));
  PetscCall(VecDuplicate(Y, &Jv));
  PetscCall(VecDuplicate(Y, &z));
  PetscCall(VecDuplicate(Y, &Yp));
  PetscCall(VecDuplicate(Y, &Ydp));
  PetscCall(VecDuplicate(Y, &Fp));
  PetscCall(VecDuplicate(Y, &Fm));
  PetscCall(FillState(m, nb, Y, Bumpy, sc.L));
  PetscCall(FillState(m, nb, Yd, ModeYd, sc.L));
  PetscCall(FillState(m, nb, v, Dir, sc.L));
  PetscCall(SnapDAEGetCounters(dae, &c0));
  PetscCall(SnapDAEJacobianApply(dae, 0.3, Y, alpha, v, Jv));
  PetscCall(SnapDAEGetCounters(dae, &c1));
  SNAP_CHECK(c1.fft_pairs - c0.fft_pairs == 1, "%s: J v used %d FFT pairs (expected 1)", rheo, (int)(c1.fft_pairs - c0.fft_pairs));
  {
    /* the state must really be in the cohesive zone somewhere, with V'' varying */
    PetscReal cmin, cmax;
    Vec       u;
    PetscCall(SnapDAEGetU(dae, Y, &u));
    PetscCall(SnapModelInterface(m, SnapDAEHeight(dae, 0.3), u));
    PetscCall(SnapDAERestoreU(dae, Y, &u));
    PetscCall(VecMin(m->c, NULL, &cmin));
    PetscCall(VecMax(m->c, NULL, &cmax));
    SNAP_CHECK(cmin < -0.1 * m->czm->kmax && cmax > 0.1 * m->czm->kmax, "%s: test state has V'' in [%g, %g], not varying enough", rheo, (double)cmin,
               (double)cmax);
  }
  eps = 1e-5 * sc.gc;
  PetscCall(VecWAXPY(Yp, eps, v, Y));
  PetscCall(VecWAXPY(Ydp, alpha * eps, v, Yd));
  PetscCall(SnapDAEResidual(dae, 0.3, Yp, Ydp, Fp));
  PetscCall(VecWAXPY(Yp, -eps, v, Y));
  PetscCall(VecWAXPY(Ydp, -alpha * eps, v, Yd));
  PetscCall(SnapDAEResidual(dae, 0.3, Yp, Ydp, Fm));
  PetscCall(VecAXPY(Fp, -1.0, Fm));
  PetscCall(VecScale(Fp, 1.0 / (2 * eps)));
  PetscCall(VecNorm(Jv, NORM_2, &nrm));
  PetscCall(VecAXPY(Fp, -1.0, Jv));
  PetscCall(VecNorm(Fp, NORM_2, &err));
  SNAP_CHECK_CLOSE(err / nrm, 0.0, 0.0, 1e-6, "%s eta=%g: J v vs central difference, relative error", rheo, (double)eta);

  /* 3. preconditioner exact for uniform V'': (a) z = 1 (no contact), (b) z = -3 (g < 0 everywhere) */
  for (PetscInt pass = 0; pass < 2; pass++) {
    const PetscReal zz = pass == 0 ? 1.0 : -3.0;
    PetscCall(SnapDAEDestroy(&dae));
    PetscCall(SnapDAECreate(m, zz, 0.1, eta, &dae));
    PetscCall(FillState(m, nb, Y, Bumpy, sc.L));
    PetscCall(VecScale(Y, 0.1));
    PetscCall(SnapDAEJacobianApply(dae, 0.0, Y, alpha, v, Jv));
    PetscCall(SnapDAEPCSetup(dae, 0.0, Y, alpha));
    PetscCall(SnapDAEGetCounters(dae, &c0));
    PetscCall(SnapDAEPCApply(dae, alpha, Jv, z));
    PetscCall(SnapDAEGetCounters(dae, &c1));
    /* with internal variables: two forward transforms and one inverse (SnapSpectralApply2) */
    SNAP_CHECK(c1.fft_pairs - c0.fft_pairs == (rh->m > 0 ? 1.5 : 1), "%s: PC used %g FFT pairs", rheo, (double)(c1.fft_pairs - c0.fft_pairs));
    PetscCall(VecNorm(v, NORM_2, &nrm));
    PetscCall(VecAXPY(z, -1.0, v));
    PetscCall(VecNorm(z, NORM_2, &err));
    SNAP_CHECK_CLOSE(err / nrm, 0.0, 0.0, 1e-10, "%s eta=%g: P^-1 J v = v with %s, relative error", rheo, (double)eta,
                     pass == 0 ? "V'' = 0" : "uniform V'' > 0");
  }
  /* 4. the dissipation rates' time derivative (the end-point quadrature of
   * E_diss, -pull_quadrature hermite): the rates are quadratic in Ydot, so
   * the central difference of P along Ydot + s Yddot is exact up to
   * rounding: dP/ds(0) = the derivative of
   * SnapDAEDissipationRatesAndDerivatives(Ydot, Yddot), whose rates are
   * SnapDAEDissipationRate's by a second method (the quadratic form on the
   * field's half spectrum against the orthonormal mode coefficients,
   * Parseval: 1e-12). Yddot has many modes (Bumpy), Ydot one (ModeYd). */
  {
    Vec       Ydd, Yds;
    PetscReal Pv[2], Pr[2], dPv, dPr, h = 1e-3, fdv, fdr, sc_v, sc_r;
    PetscCall(VecDuplicate(Y, &Ydd));
    PetscCall(VecDuplicate(Y, &Yds));
    PetscCall(FillState(m, nb, Yd, ModeYd, sc.L));
    PetscCall(FillState(m, nb, Ydd, Bumpy, sc.L));
    for (PetscInt k = 0; k < 2; k++) {
      PetscCall(VecWAXPY(Yds, k == 0 ? h : -h, Ydd, Yd));
      PetscCall(SnapDAEDissipationRate(dae, Y, Yds, &Pv[k], &Pr[k]));
    }
    {
      PetscReal Pv0, Pr0, Pv1, Pr1;
      PetscCall(SnapDAEDissipationRatesAndDerivatives(dae, Yd, Ydd, &Pv1, &Pr1, &dPv, &dPr));
      PetscCall(SnapDAEDissipationRate(dae, Y, Yd, &Pv0, &Pr0));
      SNAP_CHECK_CLOSE(Pv1, Pv0, 1e-12, 0.0, "%s eta=%g: D_visc of the mode coefficients against the field's quadratic form", rheo, (double)eta);
      SNAP_CHECK_CLOSE(Pr1, Pr0, 1e-12, 0.0, "%s eta=%g: D_reg of both", rheo, (double)eta);
    }
    fdv  = (Pv[0] - Pv[1]) / (2 * h);
    fdr  = (Pr[0] - Pr[1]) / (2 * h);
    sc_v = PetscAbsReal(Pv[0]) + PetscAbsReal(Pv[1]);
    sc_r = PetscAbsReal(Pr[0]) + PetscAbsReal(Pr[1]);
    SNAP_CHECK(rh->m == 0 || PetscAbsReal(dPv) > 1e-3 * sc_v, "%s: dissipation derivative test degenerate (dPvisc %g, Pvisc ~ %g)", rheo, (double)dPv,
               (double)sc_v);
    SNAP_CHECK_CLOSE(dPv, fdv, 1e-7, 1e-12 * sc_v / h, "%s eta=%g: d/dt D_visc against the central difference", rheo, (double)eta);
    SNAP_CHECK_CLOSE(dPr, fdr, 1e-7, 1e-12 * sc_r / h, "%s eta=%g: d/dt D_reg against the central difference", rheo, (double)eta);
    SNAP_CHECK(eta == 0 || PetscAbsReal(dPr) > 0, "%s eta=%g: d/dt D_reg = 0", rheo, (double)eta);
    PetscCall(VecDestroy(&Ydd));
    PetscCall(VecDestroy(&Yds));
  }
  PetscCall(VecDestroy(&Y));
  PetscCall(VecDestroy(&Yd));
  PetscCall(VecDestroy(&F));
  PetscCall(VecDestroy(&E));
  PetscCall(VecDestroy(&v));
  PetscCall(VecDestroy(&Jv));
  PetscCall(VecDestroy(&z));
  PetscCall(VecDestroy(&Yp));
  PetscCall(VecDestroy(&Ydp));
  PetscCall(VecDestroy(&Fp));
  PetscCall(VecDestroy(&Fm));
  PetscCall(SnapDAEDestroy(&dae));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const char *types[] = {"elastic", "sls_maxwell", "sls_kelvin", "prony"};
  int         status;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  for (int k = 0; k < 4; k++) {
    PetscCall(TestRheology(types[k], 0.01));
    PetscCall(TestRheology(types[k], 0.0));
  }
  status = SnapTestFinish("test_dae");
  PetscCall(PetscFinalize());
  return status;
}
