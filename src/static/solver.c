/* Quasi-static solver (see include/snapoff/static.h for the equations). */
#include <petscsnes.h>
#include <snapoff/static.h>

struct _p_SnapStatic {
  SnapModel        m;
  SnapStaticParams p;
  SNES             snes;
  Mat              J;
  Vec              r, uprev, cJ, tmp;
  PetscReal        z, shift, cbar, E, atol;
  PetscReal       *kmult, *pcmult;
  PetscInt         newton, krylov, ptc_steps;
  PetscInt         maxit, maxit_probe; /* Newton iterations at most: a solve, a probe inside the pseudo-transient loop */
  PetscLogEvent    ev_solve;
};

PetscErrorCode SnapStaticParamsFromOptions(MPI_Comm comm, SnapStaticParams *p)
{
  PetscFunctionBegin;
  p->dz       = 0;
  p->ztol     = 0;
  p->dmax     = 0;
  p->maxsteps = 100000;
  p->rtol     = 1e-10;
  PetscOptionsBegin(comm, NULL, "Quasi-static solver (-mode static); SNES/KSP options take the prefix -static_", NULL);
  PetscCall(PetscOptionsReal("-static_dz", "Continuation step in indenter height [length]; 0: d_scale/100, d_scale = 2.3 b_c^2/R0", NULL, p->dz, &p->dz, NULL));
  PetscCall(PetscOptionsReal("-static_ztol", "Tolerance in z of the located force maximum [length]; 0: 1e-6 d_scale", NULL, p->ztol, &p->ztol, NULL));
  PetscCall(PetscOptionsReal("-static_dmax", "Stop with an error if not separated after this pulled distance [length]; 0: 20 d_scale", NULL, p->dmax, &p->dmax, NULL));
  PetscCall(PetscOptionsInt("-static_maxsteps", "Maximum number of continuation steps", NULL, p->maxsteps, &p->maxsteps, NULL));
  PetscCall(PetscOptionsReal("-static_rtol", "Equilibrium tolerance: RMS force-balance residual / sigma_c [dimensionless]", NULL, p->rtol, &p->rtol, NULL));
  PetscOptionsEnd();
  PetscCheck(p->dz >= 0, comm, PETSC_ERR_USER, "option -static_dz: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->dz);
  PetscCheck(p->ztol >= 0, comm, PETSC_ERR_USER, "option -static_ztol: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->ztol);
  PetscCheck(p->dmax >= 0, comm, PETSC_ERR_USER, "option -static_dmax: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->dmax);
  PetscCheck(p->maxsteps > 0, comm, PETSC_ERR_USER, "option -static_maxsteps: value %" PetscInt_FMT " is not allowed; must be > 0", p->maxsteps);
  PetscCheck(p->rtol > 0 && p->rtol < 1e-2, comm, PETSC_ERR_USER, "option -static_rtol: value %g is not allowed; must be in (0, 1e-2)", (double)p->rtol);
  PetscFunctionReturn(0);
}

/* R(u) = K u - V'(g) + <V'(g)> + shift (u - uprev) */
static PetscErrorCode FormFunction(SNES snes, Vec u, Vec r, void *ctx)
{
  SnapStatic  st = (SnapStatic)ctx;
  SnapModel   m  = st->m;
  PetscScalar sum;

  PetscFunctionBegin;
  (void)snes;
  PetscCall(SnapModelInterface(m, st->z, u));
  PetscCall(SnapSpectralApply(m->sp, st->kmult, u, r));
  PetscCall(VecSum(m->s, &sum));
  PetscCall(VecAXPY(r, -1.0, m->s));
  PetscCall(VecShift(r, PetscRealPart(sum) / (PetscReal)m->N));
  if (st->shift > 0) {
    PetscCall(VecAXPY(r, st->shift, u));
    PetscCall(VecAXPY(r, -st->shift, st->uprev));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode JacobianMult(Mat J, Vec v, Vec y)
{
  SnapStatic  st;
  SnapModel   m;
  PetscScalar sum;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(J, &st));
  m = st->m;
  PetscCall(SnapSpectralApply(m->sp, st->kmult, v, y));
  PetscCall(VecPointwiseMult(st->tmp, st->cJ, v));
  PetscCall(VecSum(st->tmp, &sum));
  PetscCall(VecAXPY(y, 1.0, st->tmp));
  PetscCall(VecShift(y, -PetscRealPart(sum) / (PetscReal)m->N));
  if (st->shift > 0) PetscCall(VecAXPY(y, st->shift, v));
  PetscFunctionReturn(0);
}

static PetscErrorCode FormJacobian(SNES snes, Vec u, Mat J, Mat P, void *ctx)
{
  SnapStatic  st = (SnapStatic)ctx;
  SnapModel   m  = st->m;
  PetscScalar sum;
  PetscInt    n  = SnapSpectralNumModes(m->sp);

  PetscFunctionBegin;
  (void)snes;
  (void)J;
  (void)P;
  PetscCall(SnapModelInterface(m, st->z, u));
  PetscCall(VecCopy(m->c, st->cJ));
  PetscCall(VecSum(st->cJ, &sum));
  st->cbar = PetscMax(PetscRealPart(sum) / (PetscReal)m->N, 0.0);
  st->pcmult[0] = 1.0 / (st->kmult[0] + st->shift);
  for (PetscInt k = 1; k < n; k++) st->pcmult[k] = 1.0 / (st->kmult[k] + st->cbar + st->shift);
  PetscFunctionReturn(0);
}

/* Preconditioner: inverse of the Fourier-diagonal part, K + mean(V'') + shift. */
static PetscErrorCode PCApplySpectral(PC pc, Vec r, Vec y)
{
  SnapStatic st;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &st));
  PetscCall(SnapSpectralApply(st->m->sp, st->pcmult, r, y));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticCreate(SnapModel m, const SnapStaticParams *p, SnapStatic *out)
{
  SnapStatic  st;
  KSP         ksp;
  PC          pc;
  PetscInt    nmodes = SnapSpectralNumModes(m->sp);
  PetscClassId cid;

  PetscFunctionBegin;
  PetscCall(PetscNew(&st));
  st->m = m;
  st->p = *p;
  st->E = m->rheo->E_relaxed;
  /* 2-norm of the residual over N points: RMS tolerance times sqrt(N) */
  st->atol = p->rtol * m->czm->sigma_c * PetscSqrtReal((PetscReal)m->N);
  PetscCall(PetscMalloc2(nmodes, &st->kmult, nmodes, &st->pcmult));
  PetscCall(SnapModelStiffnessMultiplier(m, st->E, 0.0, st->kmult));
  PetscCall(SnapModelCreateVec(m, &st->r));
  PetscCall(SnapModelCreateVec(m, &st->uprev));
  PetscCall(SnapModelCreateVec(m, &st->cJ));
  PetscCall(SnapModelCreateVec(m, &st->tmp));
  PetscCall(MatCreateShell(PETSC_COMM_WORLD, m->nlocal, m->nlocal, m->N, m->N, st, &st->J));
  PetscCall(MatShellSetOperation(st->J, MATOP_MULT, (void (*)(void))JacobianMult));
  PetscCall(SNESCreate(PETSC_COMM_WORLD, &st->snes));
  PetscCall(SNESSetOptionsPrefix(st->snes, "static_"));
  PetscCall(SNESSetFunction(st->snes, st->r, FormFunction, st));
  PetscCall(SNESSetJacobian(st->snes, st->J, st->J, FormJacobian, st));
  PetscCall(SNESSetTolerances(st->snes, st->atol, 1e-14, 0.0, 12, 10000));
  PetscCall(SNESGetKSP(st->snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 200));
  PetscCall(KSPSetTolerances(ksp, 1e-6, 1e-300, PETSC_DEFAULT, 2000));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, st));
  PetscCall(PCShellSetApply(pc, PCApplySpectral));
  PetscCall(PCShellSetName(pc, "snapoff spectral (K + mean V'')^-1"));
  PetscCall(SNESSetFromOptions(st->snes));
  {
    PetscInt mx;
    PetscCall(SNESGetTolerances(st->snes, NULL, NULL, NULL, &mx, NULL));
    st->maxit       = mx;
    st->maxit_probe = PetscMin(mx, 8);
  }
  PetscCall(PetscClassIdRegister("SnapStatic", &cid));
  PetscCall(PetscLogEventRegister("SnapStaticSolve", cid, &st->ev_solve));
  *out = st;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticDestroy(SnapStatic *st)
{
  PetscFunctionBegin;
  if (!*st) PetscFunctionReturn(0);
  PetscCall(SNESDestroy(&(*st)->snes));
  PetscCall(MatDestroy(&(*st)->J));
  PetscCall(VecDestroy(&(*st)->r));
  PetscCall(VecDestroy(&(*st)->uprev));
  PetscCall(VecDestroy(&(*st)->cJ));
  PetscCall(VecDestroy(&(*st)->tmp));
  PetscCall(PetscFree2((*st)->kmult, (*st)->pcmult));
  PetscCall(PetscFree(*st));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticCounters(SnapStatic st, PetscInt *newton, PetscInt *krylov)
{
  PetscFunctionBegin;
  if (newton) *newton = st->newton;
  if (krylov) *krylov = st->krylov;
  PetscFunctionReturn(0);
}

/* One SNES solve at the current z and shift; u in/out. */
static PetscErrorCode NewtonSolve(SnapStatic st, Vec u, PetscInt maxit, PetscBool *ok)
{
  SNESConvergedReason reason;
  PetscInt            its, lits;

  PetscFunctionBegin;
  PetscCall(SNESSetTolerances(st->snes, st->atol, 1e-14, 0.0, maxit, 10000));
  PetscCall(SNESSolve(st->snes, NULL, u));
  PetscCall(SNESGetConvergedReason(st->snes, &reason));
  PetscCall(SNESGetIterationNumber(st->snes, &its));
  PetscCall(SNESGetLinearSolveIterations(st->snes, &lits));
  st->newton += its;
  st->krylov += lits;
  *ok = (reason > 0) ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* Pseudo-transient continuation: backward-Euler steps of eta du/dt = -R(u)
 * with shift = eta/dt, starting at the largest cohesive curvature (dt below
 * the fastest cohesive time scale) and growing dt by 2 per converged step;
 * after each step plain Newton is tried. This follows the physical (damped)
 * path to the next stable equilibrium, e.g. through a snap. */
static PetscErrorCode PseudoTransient(SnapStatic st, Vec u, PetscBool *ok)
{
  PetscReal shift = st->m->czm->kmax;
  Vec       ubak;
  PetscBool conv;

  PetscFunctionBegin;
  *ok = PETSC_FALSE;
  PetscCall(VecDuplicate(u, &ubak));
  for (PetscInt it = 0; it < 400; it++) {
    PetscCall(VecCopy(u, st->uprev));
    PetscCall(VecCopy(u, ubak));
    st->shift = shift;
    PetscCall(NewtonSolve(st, u, st->maxit, &conv));
    st->ptc_steps++;
    if (!conv) {
      PetscCall(VecCopy(ubak, u));
      shift *= 10.0;
      PetscCheck(shift < 1e12 * st->m->czm->kmax, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: pseudo-transient continuation stalled at z = %g", (double)st->z);
      continue;
    }
    /* try plain Newton from here once the damping is weaker than the cohesion */
    st->shift = 0;
    PetscCall(VecCopy(u, ubak));
    PetscCall(NewtonSolve(st, u, st->maxit_probe, &conv));
    if (conv) {
      *ok = PETSC_TRUE;
      break;
    }
    PetscCall(VecCopy(ubak, u));
    shift *= 0.5;
  }
  st->shift = 0;
  PetscCall(VecDestroy(&ubak));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticSolve(SnapStatic st, PetscReal z, Vec u, PetscBool *converged)
{
  Vec ubak;

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(st->ev_solve, 0, 0, 0, 0));
  st->z     = z;
  st->shift = 0;
  PetscCall(VecDuplicate(u, &ubak));
  PetscCall(VecCopy(u, ubak));
  PetscCall(NewtonSolve(st, u, st->maxit, converged));
  if (!*converged) {
    PetscCall(VecCopy(ubak, u));
    PetscCall(PseudoTransient(st, u, converged));
  }
  PetscCall(VecDestroy(&ubak));
  PetscCall(PetscLogEventEnd(st->ev_solve, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticForceFree(SnapStatic st, Vec u, PetscReal *z0)
{
  SnapModel m = st->m;
  PetscReal z = 0, F, zo, Fo, Fscale, Fb, bb;
  PetscBool ok;

  PetscFunctionBegin;
  PetscCall(m->geo->ops.pulloff_theory(m->geo, st->E, m->scene.dgamma, &Fb, &bb));
  Fscale = Fb;
  /* first contact: the tip touches the mean surface; the damped dynamics pull
   * the surface into adhesive contact */
  PetscCall(VecSet(u, 0.0));
  st->z = z;
  PetscCall(PseudoTransient(st, u, &ok));
  PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no adhesive contact found at z = 0");
  PetscCall(SnapModelForce(m, z, u, &F));
  /* secant iteration on F(z) = 0, each solve continued from the last */
  zo = z;
  Fo = F;
  z  = z - (F > 0 ? -1.0 : 1.0) * 0.1 * m->czm->gc;
  for (PetscInt it = 0; it < 100; it++) {
    PetscReal dz, slope;
    PetscCall(SnapStaticSolve(st, z, u, &ok));
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g while searching the force-free state", (double)z);
    PetscCall(SnapModelForce(m, z, u, &F));
    if (PetscAbsReal(F) < 1e-12 * Fscale) break;
    slope = (F - Fo) / (z - zo);
    PetscCheck(slope > 0, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: F(z) not increasing near z = %g while searching the force-free state", (double)z);
    dz = -F / slope;
    dz = PetscMin(PetscMax(dz, -0.5 * m->czm->gc), 0.5 * m->czm->gc);
    zo = z;
    Fo = F;
    z += dz;
    if (PetscAbsReal(dz) < 1e-15 * (1.0 + PetscAbsReal(z))) break;
  }
  *z0 = z;
  PetscFunctionReturn(0);
}

/* ----------------------------------------------------------- pull-off */

static PetscErrorCode Row(SnapStatic st, SnapCSV csv, PetscReal z, PetscReal z0, Vec u, SnapObservables *o)
{
  PetscReal row[9];

  PetscFunctionBegin;
  PetscCall(SnapModelObserve(st->m, z, u, o));
  row[0] = z - z0;
  row[1] = z;
  row[2] = o->F;
  row[3] = o->x_lc;
  row[4] = o->x_rc;
  row[5] = o->w;
  row[6] = o->E_el;
  row[7] = o->E_int;
  row[8] = (PetscReal)st->newton;
  PetscCall(SnapCSVRow(csv, row));
  PetscFunctionReturn(0);
}

/* Golden-section search for the maximum of F(z) on the continuation branch
 * inside the bracket a < b < c with F(b) >= F(a), F(c). Each solve starts from
 * the solution at the nearest bracket point on its left, as a slow pull would
 * reach it. ua, ub hold the solutions at a and b on entry, and at the final
 * bracket on exit. */
static PetscErrorCode GoldenMax(SnapStatic st, PetscReal a, PetscReal b, PetscReal c, PetscReal Fb, Vec ua, Vec ub, Vec ux, PetscReal ztol, PetscReal *zmax, PetscReal *Fmax)
{
  const PetscReal gr = 0.3819660112501051;
  PetscBool       ok;
  PetscReal       x, Fx;

  PetscFunctionBegin;
  while (c - a > ztol) {
    PetscBool right = (c - b > b - a) ? PETSC_TRUE : PETSC_FALSE;
    x               = right ? b + gr * (c - b) : b - gr * (b - a);
    PetscCall(VecCopy(right ? ub : ua, ux));
    PetscCall(SnapStaticSolve(st, x, ux, &ok));
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g while locating the force maximum", (double)x);
    PetscCall(SnapModelForce(st->m, x, ux, &Fx));
    if (Fx > Fb) {
      if (right) {
        a = b;
        PetscCall(VecCopy(ub, ua));
      } else c = b;
      b  = x;
      Fb = Fx;
      PetscCall(VecCopy(ux, ub));
    } else {
      if (right) c = x;
      else {
        a = x;
        PetscCall(VecCopy(ux, ua));
      }
    }
  }
  *zmax = b;
  *Fmax = Fb;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticPulloff(SnapStatic st, Vec u, PetscReal z0, SnapCSV csv, SnapStaticResult *res)
{
  SnapModel       m = st->m;
  SnapObservables o;
  PetscReal       Fb, bb, dscale, dz, ztol, dmax, z, F, Fprev, Fprev2 = -PETSC_MAX_REAL, zprev, zprev2 = z0, bestF = -PETSC_MAX_REAL;
  PetscReal       ba = 0, bbk = 0, bc = 0, Fbk = 0, W = 0;
  Vec             uold, uold2, ua, ub, ux, du;
  PetscBool       ok, have = PETSC_FALSE;
  PetscInt        snaps0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(res, sizeof(*res)));
  PetscCall(m->geo->ops.pulloff_theory(m->geo, st->E, m->scene.dgamma, &Fb, &bb));
  dscale = 2.3 * bb * bb / m->scene.R0;
  dz     = st->p.dz > 0 ? st->p.dz : dscale / 100.0;
  ztol   = st->p.ztol > 0 ? st->p.ztol : 1e-6 * dscale;
  dmax   = st->p.dmax > 0 ? st->p.dmax : 20.0 * dscale;
  PetscCall(VecDuplicate(u, &uold));
  PetscCall(VecDuplicate(u, &uold2));
  PetscCall(VecDuplicate(u, &ua));
  PetscCall(VecDuplicate(u, &ub));
  PetscCall(VecDuplicate(u, &ux));
  PetscCall(VecDuplicate(u, &du));
  z = z0;
  PetscCall(Row(st, csv, z, z0, u, &o));
  F     = o.F;
  Fprev = F;
  zprev = z;
  PetscCall(VecCopy(u, uold));
  PetscCall(VecCopy(u, uold2));
  snaps0 = st->ptc_steps;
  for (res->steps = 0; res->steps < st->p.maxsteps; res->steps++) {
    PetscInt ptc = st->ptc_steps;
    /* secant predictor along the branch */
    PetscCall(VecWAXPY(du, -1.0, uold2, uold));
    PetscCall(VecCopy(uold, uold2));
    PetscCall(VecCopy(u, uold));
    if (res->steps > 0) PetscCall(VecAXPY(u, 1.0, du));
    z += dz;
    PetscCall(SnapStaticSolve(st, z, u, &ok));
    if (!ok) { /* the predictor may have overshot a snap: restart from the last state */
      PetscCall(VecCopy(uold, u));
      PetscCall(SnapStaticSolve(st, z, u, &ok));
    }
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g (d = %g) during the pull-off", (double)z, (double)(z - z0));
    if (st->ptc_steps > ptc) res->snaps++;
    PetscCall(Row(st, csv, z, z0, u, &o));
    F = o.F;
    W += 0.5 * (F + Fprev) * dz;
    /* a sampled local maximum at zprev: bracket (zprev2, zprev, z) */
    if (Fprev >= Fprev2 && F < Fprev && Fprev > bestF) {
      bestF = Fprev;
      ba    = zprev2;
      bbk   = zprev;
      bc    = z;
      Fbk   = Fprev;
      PetscCall(VecCopy(uold2, ua));
      PetscCall(VecCopy(uold, ub));
      have = PETSC_TRUE;
    }
    Fprev2 = Fprev;
    zprev2 = zprev;
    Fprev  = F;
    zprev  = z;
    if (o.separated) break;
    PetscCheck(z - z0 < dmax, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: not separated after pulling d = %g (-static_dmax); F = %g", (double)(z - z0), (double)F);
  }
  PetscCheck(o.separated, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: not separated after %" PetscInt_FMT " steps (-static_maxsteps)", res->steps);
  PetscCheck(have, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no force maximum found on the pull-off branch; decrease -static_dz");
  (void)snaps0;
  PetscCall(GoldenMax(st, ba, bbk, bc, Fbk, ua, ub, ux, ztol, &res->z_at_Fp, &res->Fp));
  PetscCall(SnapModelObserve(m, res->z_at_Fp, ub, &o));
  res->w_at_Fp   = o.w;
  res->b_at_Fp   = 0.5 * o.w;
  res->d_max     = res->z_at_Fp - z0;
  res->z0        = z0;
  res->d_sep     = z - z0;
  res->W         = W;
  res->separated = PETSC_TRUE;
  res->newton_its = st->newton;
  res->krylov_its = st->krylov;
  PetscCall(VecDestroy(&uold));
  PetscCall(VecDestroy(&uold2));
  PetscCall(VecDestroy(&ua));
  PetscCall(VecDestroy(&ub));
  PetscCall(VecDestroy(&ux));
  PetscCall(VecDestroy(&du));
  PetscFunctionReturn(0);
}
