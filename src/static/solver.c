/* Quasi-static solver (see include/snapoff/static.h for the equations). */
#include <petscsnes.h>
#include <petsctao.h>
#include <snapoff/static.h>
#include <snapoff/contact.h>
#include <string.h>

struct _p_SnapStatic {
  SnapModel        m;
  SnapStaticParams p;
  SNES             snes;
  Mat              J;
  Vec              r, uprev, tmp, mask;
  Vec              ubak, ubak_ptc; /* state backups of SnapStaticSolve and of the pseudo-transient loop */
  SnapContact      ct;             /* interface residual, Newton-matrix action, preconditioner (contact.h) */
  Tao              tao;            /* trust-region energy minimiser for snaps */
  Mat              H;              /* its Hessian (shell) */
  Vec              Pv;
  Vec              uh, vh; /* -static_tao_modes: the minimiser's solution and a work vector in mode space */
  PetscReal        z, shift, E, atol;
  PetscReal       *kmult, *amult, *kinv; /* |q| E/2 (k0 at q = 0); the same + shift; 1/kmult */
  /* Load control at F = 0 (the force-free search, ForceFreeLoadControl):
   * the unknown is w = u - z, g = h - w, with no mean-mode stiffness, so the
   * mean row of the force balance is <V'(g)> = 0, i.e. F = 0, and <w> = -z. */
  PetscBool  lc;
  PetscReal *kmult_lc, *amult_lc; /* kmult with 0 at q = 0; the same + shift */
  PetscInt   newton, krylov, ptc_steps;
  PetscInt   newton_failed, krylov_failed, tao_its, tao_krylov; /* of newton/krylov: in failed Newton solves (folds), in the minimiser */
  PetscInt   scan_predictions;                                  /* fine-scan points started from the edge-shift prediction */
  PetscInt   golden_predictions;                                /* golden-section trials started from it */
  PetscBool  ff_loaded;                                         /* last force-free state came from -static_state */
  PetscInt   maxit, maxit_probe;                                /* Newton iterations at most: a solve, a probe inside the pseudo-transient loop */
  PetscReal  fnorm_prev;                                        /* residual norm of the previous Newton iteration (stall test) */
  PetscInt   stalled;                                           /* consecutive non-contracting Newton iterations */
  PetscInt   tao_cap, tao_maxit; /* iteration cap of the next minimisation (0: -static_tao_max_it), that option's value */
  PetscBool  tao_capped;         /* the last minimisation stopped at tao_cap */
  PetscBool  snapped;            /* the last solve needed the minimiser (it crossed a fold) */
  /* the final snap's in-solve test (TaoConvergedSlide): armed for one
   * continuation step with the contact length of the last state and its
   * last narrowing; fired: the minimiser stopped mid-slide */
  PetscBool     sc_armed, sc_fired;
  PetscReal     sc_w_k, sc_dw, sc_w_check; /* [length]; sc_w_check < 0: no check yet */
  PetscInt      sc_last_it;
  Vec           sc_u, sc_g; /* scratch: the iterate as a field, its gap */
  PetscLogEvent ev_solve;
  /* -static_progress: what the solves are for (a phase name), how many so
   * far, the wall clock at the start and at the last line [s] */
  const char    *phase;
  PetscInt       solves;
  PetscLogDouble t_start, t_line;
};

PetscErrorCode SnapStaticParamsFromOptions(MPI_Comm comm, SnapStaticParams *p)
{
  PetscFunctionBegin;
  p->dz             = 0;
  p->ztol           = 0;
  p->dmax           = 0;
  p->maxsteps       = 100000;
  p->rtol           = 1e-10;
  p->ptc_shift0     = 0.1;
  p->snap_tao       = PETSC_TRUE;
  p->fold_predict   = PETSC_TRUE;
  p->tao_modes      = PETSC_TRUE;
  p->shift_predict  = PETSC_TRUE;
  p->shift_margin   = 1;
  p->scan_predict   = PETSC_TRUE;
  p->golden_predict = PETSC_TRUE;
  p->sep_shortcut   = PETSC_TRUE;
  p->fine_n         = 16;
  p->newton_stall   = 0; /* off: see NewtonConverged */
  p->state[0]       = 0;
  p->start          = SNAP_STATIC_START_FORCEFREE;
  p->start_b        = 1.1;
  p->stop_drop      = 0.005;
  p->forcefree      = SNAP_STATIC_FORCEFREE_AUTO;
  p->ff_conforming  = PETSC_FALSE;
  p->progress       = 5;
  PetscOptionsBegin(comm, NULL, "Quasi-static solver (-mode static); SNES/KSP options take the prefix -static_", NULL);
  PetscCall(PetscOptionsReal("-static_dz",
                             "Continuation step in indenter height [length]; 0: d_scale/40, d_scale = 2.3 b_c^2/R0 (continuum b_c; flat punches: "
                             "the continuum pulled distance to F_p)",
                             NULL, p->dz, &p->dz, NULL));
  PetscCall(PetscOptionsReal("-static_ztol", "Tolerance in z of the located force maximum [length]; 0: 1e-6 d_scale", NULL, p->ztol, &p->ztol, NULL));
  PetscCall(PetscOptionsReal("-static_dmax", "Stop with an error if not separated after this pulled distance [length]; 0: 20 d_scale", NULL, p->dmax,
                             &p->dmax, NULL));
  PetscCall(PetscOptionsInt("-static_maxsteps", "Maximum number of continuation steps", NULL, p->maxsteps, &p->maxsteps, NULL));
  PetscCall(PetscOptionsReal("-static_rtol", "Equilibrium tolerance: RMS force-balance residual / sigma_c, in [1e-12, 1e-2) [dimensionless]", NULL,
                             p->rtol, &p->rtol, NULL));
  PetscCall(PetscOptionsReal("-static_ptc_shift0", "First pseudo-transient shift, in units of the largest cohesive curvature kmax [dimensionless]",
                             NULL, p->ptc_shift0, &p->ptc_shift0, NULL));
  PetscCall(PetscOptionsBool("-static_snap_tao",
                             "Follow snaps by trust-region energy minimisation (TAO, prefix -static_tao_); false: pseudo-transient continuation",
                             NULL, p->snap_tao, &p->snap_tao, NULL));
  PetscCall(PetscOptionsBool("-static_fold_predict",
                             "After a solve that crossed a fold, start the next one with the trust-region minimiser instead of a Newton "
                             "attempt that would fail at the next fold (R0 = 1: 39 percent of the Newton iterations were such failures)",
                             NULL, p->fold_predict, &p->fold_predict, NULL));
  PetscCall(PetscOptionsBool("-static_tao_modes",
                             "Run the trust-region minimiser on the orthonormal Fourier coefficients of the field instead of the field itself: the "
                             "same iterates up to rounding, and the Fourier-diagonal preconditioner costs no transform there (one FFT pair per "
                             "CG iteration instead of two)",
                             NULL, p->tao_modes, &p->tao_modes, NULL));
  PetscCall(PetscOptionsBool("-static_shift_predict",
                             "Line contacts: predict the next continuation state by moving each contact edge's gap profile by the whole number "
                             "of cells it moved in the last step (less -static_shift_margin), instead of the secant alone, which leaves the edges "
                             "where they were and lets the minimiser slide them across every lattice well",
                             NULL, p->shift_predict, &p->shift_predict, NULL));
  PetscCall(PetscOptionsBool("-static_golden_predict",
                             "-static_shift_predict in the golden section of the maximum too: start a trial from the edge-shift prediction, the "
                             "edges moved at their rate between the bracket's states times the distance in z, less -static_shift_margin",
                             NULL, p->golden_predict, &p->golden_predict, NULL));
  PetscCall(PetscOptionsBool("-static_scan_predict",
                             "-static_shift_predict in the fine scan of the maximum too: start a scan point from the edge-shift prediction where "
                             "both edges moved by more than -static_shift_margin cells over the last scan interval (R0 = 64: about 3 cells per "
                             "interval); false: from the last scan state",
                             NULL, p->scan_predict, &p->scan_predict, NULL));
  PetscCall(PetscOptionsInt("-static_shift_margin",
                            "-static_shift_predict: move the edges this many cells less than in the last step, so that the prediction keeps "
                            "more contact than the branch and the solve ends on the branch's outermost trapped state [cells]",
                            NULL, p->shift_margin, &p->shift_margin, NULL));
  PetscCall(PetscOptionsBool("-static_separated_shortcut",
                             "At the final snap, once the minimiser has slid the contact edges well past the branch and the undeformed surface "
                             "is out of the cohesive range, take the separated state (u = 0, exact) instead of sliding on across every lattice well",
                             NULL, p->sep_shortcut, &p->sep_shortcut, NULL));
  PetscCall(PetscOptionsInt("-static_fine_n",
                            "Points of the fine scan across the bracket of the maximum, fitted by a parabola (saw-tooth average F_p; 16, 32 and 64 "
                            "points agree to 1e-4 relative, docs/model.md) [count]",
                            NULL, p->fine_n, &p->fine_n, NULL));
  PetscCall(PetscOptionsReal("-static_progress",
                             "Seconds between progress lines on stderr while the static solver works: the force-free state, and in -mode "
                             "static the continuation, the golden section of the maximum and the fine scan (a line names the phase, z, the "
                             "equilibria solved, trust-region and CG iterations, FFT pairs and the time so far); 0: none; -quiet silences "
                             "them too [s]",
                             NULL, p->progress, &p->progress, NULL));
  PetscCall(PetscOptionsInt("-static_newton_stall",
                            "Hand a solve to the trust-region minimiser after this many consecutive Newton iterations that reduce the residual "
                            "by less than 2x (a fold: no root nearby) [count]; 0: only after -static_snes_max_it. 3 saves 6-13 percent of the work "
                            "(R0 = 1, 8), but the branch followed becomes sensitive to rounding (docs/numerics.md)",
                            NULL, p->newton_stall, &p->newton_stall, NULL));
  PetscCall(PetscOptionsString("-static_state",
                               "Force-free state cache FILE (PETSc binary): loaded if it exists and was made for this scene (N, L, dx, R0, E0, "
                               "dgamma, gc, static_rtol, geometry, czm), else computed and saved there; E1, tau and vp do not enter",
                               NULL, p->state, p->state, sizeof(p->state), NULL));
  {
    const char *starts[] = {"forcefree", "near_max"};
    PetscCall(PetscOptionsEList(
        "-static_start",
        "-mode static only: where the quasi-static continuation starts; forcefree: the force-free state z0 (spec section 5), "
        "continued to separation; near_max: an equilibrium on the rising branch just before the maximum (relaxed continuum JKR state of half-width "
        "-static_start_b x b_c; cylinder only), continued only across the maximum (z0, d_max, W not computed)",
        NULL, starts, 2, starts[p->start], &p->start, NULL));
  }
  {
    const char *ff[] = {"auto", "load", "bracket"};
    PetscCall(
        PetscOptionsEList("-static_forcefree",
                          "How the force-free state is found: load (one solve under load control at F = 0 from the continuum JKR state, a "
                          "minimum of the energy over the surface and the height together), bracket (displacement control, F(z) = 0 by "
                          "bracketing and regula falsi), auto (load for the cylinder, bracket for the sphere: docs/numerics.md; the flat punches' "
                          "state is exact, u = 0 at z = 0, and needs no search: docs/punch.md)",
                          NULL, ff, 3, ff[p->forcefree], &p->forcefree, NULL));
  }
  PetscCall(PetscOptionsBool("-static_forcefree_conforming",
                             "load: start from the surface conforming to the tip over the zero-load half-width even for the cylinder, whose "
                             "start is otherwise the continuum JKR field at F = 0 (closer: only the cohesive zones relax)",
                             NULL, p->ff_conforming, &p->ff_conforming, NULL));
  PetscCall(PetscOptionsReal("-static_start_b",
                             "near_max: half-width of the JKR start in units of the continuum b_c [dimensionless]; must lie before the maximum "
                             "(> 1); moved back by 1.25x automatically if F does not rise after it",
                             NULL, p->start_b, &p->start_b, NULL));
  PetscCall(PetscOptionsReal("-static_stop_drop",
                             "near_max: stop the continuation once F has fallen this fraction below its best sample [dimensionless]", NULL,
                             p->stop_drop, &p->stop_drop, NULL));
  PetscOptionsEnd();
  PetscCheck(p->start_b > 1.0 && p->start_b < 2.5, comm, PETSC_ERR_USER,
             "option -static_start_b: value %g is not allowed; must be in (1, 2.5) (the start lies between the maximum and the force-free state)",
             (double)p->start_b);
  PetscCheck(p->stop_drop > 0 && p->stop_drop < 0.5, comm, PETSC_ERR_USER, "option -static_stop_drop: value %g is not allowed; must be in (0, 0.5)",
             (double)p->stop_drop);
  if (p->state[0]) PetscCall(SnapCheckWritable("-static_state", p->state));
  PetscCheck(p->shift_margin >= 0, comm, PETSC_ERR_USER, "option -static_shift_margin: value %" PetscInt_FMT " is not allowed; must be >= 0",
             p->shift_margin);
  PetscCheck(p->progress >= 0 && p->progress < PETSC_MAX_REAL, comm, PETSC_ERR_USER, "option -static_progress: value %g is not allowed; must be >= 0",
             (double)p->progress);
  PetscCheck(p->fine_n >= 8, comm, PETSC_ERR_USER, "option -static_fine_n: value %" PetscInt_FMT " is not allowed; must be >= 8", p->fine_n);
  PetscCheck(p->newton_stall >= 0, comm, PETSC_ERR_USER, "option -static_newton_stall: value %" PetscInt_FMT " is not allowed; must be >= 0",
             p->newton_stall);
  PetscCheck(p->ptc_shift0 > 0, comm, PETSC_ERR_USER, "option -static_ptc_shift0: value %g is not allowed; must be > 0", (double)p->ptc_shift0);
  PetscCheck(p->dz >= 0, comm, PETSC_ERR_USER, "option -static_dz: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->dz);
  PetscCheck(p->ztol >= 0, comm, PETSC_ERR_USER, "option -static_ztol: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->ztol);
  PetscCheck(p->dmax >= 0, comm, PETSC_ERR_USER, "option -static_dmax: value %g is not allowed; must be >= 0 (0 = automatic)", (double)p->dmax);
  PetscCheck(p->maxsteps > 0, comm, PETSC_ERR_USER, "option -static_maxsteps: value %" PetscInt_FMT " is not allowed; must be > 0", p->maxsteps);
  /* below ~1e-13 the RMS residual is at the rounding level of the force
   * balance (R0 = 1: 1e-13 converges, 1e-14 does not), so Newton could never
   * meet it and the run would end in a solver failure naming no option */
  PetscCheck(p->rtol >= 1e-12 && p->rtol < 1e-2, comm, PETSC_ERR_USER,
             "option -static_rtol: value %g is not allowed; must be in [1e-12, 1e-2) (smaller is below the rounding level of the force balance)",
             (double)p->rtol);
  PetscFunctionReturn(0);
}

/* R(u) = K u - V'(g) + <V'(g)> + shift (u - uprev) */
static PetscErrorCode FormFunction(SNES snes, Vec u, Vec r, void *ctx)
{
  SnapStatic st = (SnapStatic)ctx;

  PetscFunctionBegin;
  (void)snes;
  PetscCall(SnapSpectralApply(st->m->sp, st->lc ? st->kmult_lc : st->kmult, u, r));
  PetscCall(SnapContactInterfaceResidual(st->ct, st->z, u, PETSC_TRUE, r));
  if (st->lc) { /* the mean row: -<V'>, i.e. -F/L (SnapContactInterfaceResidual removed it) */
    PetscScalar sum;
    PetscCall(VecSum(st->m->s, &sum));
    PetscCall(VecShift(r, -PetscRealPart(sum) / (PetscReal)st->m->N));
  }
  if (st->shift > 0) {
    PetscCall(VecAXPY(r, st->shift, u));
    PetscCall(VecAXPY(r, -st->shift, st->uprev));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode JacobianMult(Mat J, Vec v, Vec y)
{
  SnapStatic st;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(J, &st));
  if (st->lc) {
    PetscCall(SnapContactApply(st->ct, st->amult_lc, v, y));
    PetscCall(SnapContactCurvatureMeanAdd(st->ct, v, y));      /* + <C v>: C v in full, not projected */
  } else PetscCall(SnapContactApply(st->ct, st->amult, v, y)); /* amult = kmult + shift */
  PetscFunctionReturn(0);
}

/* Linearisation at the gap of u: the curvature V''(g) for the Jacobian or
 * Hessian action and the contact preconditioner of K + shift + P V''
 * (exact operator for Newton; SPD surrogate for the trust-region solver). */
static PetscErrorCode Linearise(SnapStatic st, Vec u, PetscBool spd)
{
  PetscInt n = SnapSpectralNumModes(st->m->sp);

  PetscFunctionBegin;
  for (PetscInt k = 0; k < n; k++) st->amult[k] = st->kmult[k] + st->shift;
  PetscCall(SnapContactLinearise(st->ct, st->z, u));
  if (st->lc) {
    /* The operator K' + C (+ shift) has no stiffness in the mean mode; the
     * preconditioners (unprojected form, SnapContactSetUnprojected) get
     * a(0) = k0 as a positive stand-in: a rank-one difference, which costs
     * the Krylov solver about one iteration, since k0 << <V''>. */
    for (PetscInt k = 0; k < n; k++) st->amult_lc[k] = st->kmult_lc[k] + st->shift;
  }
  if (spd) PetscCall(SnapContactPCSetUpSPD(st->ct, st->amult));
  else PetscCall(SnapContactPCSetUp(st->ct, st->amult));
  PetscFunctionReturn(0);
}

/* Newton convergence test: PETSc's default, plus a stall test. Across a fold
 * (a lattice hop or the final snap) Newton has no root nearby and, left to
 * run, spends its full iteration budget with near-singular Krylov solves
 * (GMRES up to its cap each) before the trust-region minimiser takes over
 * (6-13 % of the work at R0 = 1 and 8; the trust-region solves themselves
 * dominate, 85 % of the time at R0 = 64). Iterations that do not halve the
 * residual norm are counted; after newton_stall of them in a row the solve
 * is declared diverged (SNES_DIVERGED_LOCAL_MIN, "stagnated") and handed on.
 * Off by default: a damped Newton step of length 1/2 reduces the residual by
 * almost exactly 2x, so the decision can flip with rounding (FFTW plans
 * chosen by measurement differ between runs), and Newton and the minimiser
 * can then end on different lattice-trapped equilibria: F differs at the
 * 1e-7 level (measured at R0 = 1, dx = 1/256: 1 run in 5), which breaks the
 * bit-level reproducibility the 1-vs-2-rank test relies on. */
static PetscErrorCode NewtonConverged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal snorm, PetscReal fnorm, SNESConvergedReason *reason,
                                      void *ctx)
{
  SnapStatic st = (SnapStatic)ctx;

  PetscFunctionBegin;
  PetscCall(SNESConvergedDefault(snes, it, xnorm, snorm, fnorm, reason, NULL));
  if (it == 0) st->stalled = 0;
  else if (*reason == SNES_CONVERGED_ITERATING && (st->p.newton_stall > 0 || st->lc)) {
    /* load control (the force-free solve, one per run): two stalled
     * iterations hand it on; the minimiser's landing point did not depend
     * on where Newton stopped (R0 = 8: same state after 3, 4 or 12
     * iterations) */
    const PetscInt stall = st->lc ? 2 : st->p.newton_stall;
    st->stalled          = (fnorm > 0.5 * st->fnorm_prev) ? st->stalled + 1 : 0;
    if (st->stalled >= stall) *reason = SNES_DIVERGED_LOCAL_MIN;
  }
  st->fnorm_prev = fnorm;
  PetscFunctionReturn(0);
}

static PetscErrorCode FormJacobian(SNES snes, Vec u, Mat J, Mat P, void *ctx)
{
  SnapStatic st = (SnapStatic)ctx;

  PetscFunctionBegin;
  (void)snes;
  (void)J;
  (void)P;
  PetscCall(Linearise(st, u, PETSC_FALSE));
  PetscFunctionReturn(0);
}

/* Preconditioner of the Newton matrix and of the trust-region Hessian: the
 * contact operator's (-contact_pc_type, include/snapoff/contact.h). */
static PetscErrorCode PCApplyContact(PC pc, Vec r, Vec y)
{
  SnapStatic st;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &st));
  PetscCall(SnapContactPCApply(st->ct, r, y));
  PetscFunctionReturn(0);
}

/* ---- energy minimisation (TAO): used where Newton on the force balance finds
 * no nearby root, i.e. after a fold (a lattice-trapping snap or the final
 * snap). Objective per grid point (multiply by dx for energy per length):
 *   f(u) = 1/2 u.K u + sum_i V(h_i + z - (P u)_i),  P = I - <.>,
 * with K including the k0 row, so that f is minimal at <u> = 0; its gradient
 * K u - P V'(g) is the residual R above and its Hessian K + P diag(V'') P is
 * symmetric, as the trust-region Krylov method (STCG) needs. */
/* sum_i V(g_i) over the grid at the gap m->g of the last SnapModelInterface
 * (the interface part of the objective; st->tmp is scratch) */
static PetscErrorCode InterfaceEnergy(SnapStatic st, PetscScalar *sum)
{
  SnapModel          m = st->m;
  const PetscScalar *ga;
  PetscScalar       *va;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(m->g, &ga));
  PetscCall(VecGetArray(st->tmp, &va));
  SnapCZMEval(m->czm, m->nlocal, ga, va, NULL, NULL);
  PetscCall(VecRestoreArray(st->tmp, &va));
  PetscCall(VecRestoreArrayRead(m->g, &ga));
  PetscCall(VecSum(st->tmp, sum));
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoFG(Tao tao, Vec u, PetscReal *f, Vec grad, void *ctx)
{
  SnapStatic  st = (SnapStatic)ctx;
  SnapModel   m  = st->m;
  PetscScalar sum, mean, uKu;

  PetscFunctionBegin;
  (void)tao;
  PetscCall(VecCopy(u, st->Pv));
  if (!st->lc) { /* load control: the gap uses w in full (its mean is -z) */
    PetscCall(VecSum(u, &mean));
    PetscCall(VecShift(st->Pv, -PetscRealPart(mean) / (PetscReal)m->N));
  }
  PetscCall(SnapModelInterface(m, st->z, st->Pv));
  PetscCall(SnapSpectralApply(m->sp, st->lc ? st->kmult_lc : st->kmult, u, grad));
  PetscCall(VecDot(grad, u, &uKu));
  PetscCall(InterfaceEnergy(st, &sum));
  *f = 0.5 * PetscRealPart(uKu) + PetscRealPart(sum);
  PetscCall(VecSum(m->s, &sum));
  PetscCall(VecAXPY(grad, -1.0, m->s));
  if (!st->lc) PetscCall(VecShift(grad, PetscRealPart(sum) / (PetscReal)m->N));
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoHessMult(Mat H, Vec v, Vec y)
{
  SnapStatic  st;
  SnapModel   m;
  PetscScalar mean;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(H, &st));
  m = st->m;
  if (st->lc) { /* K' v + C v */
    PetscCall(SnapContactApply(st->ct, st->kmult_lc, v, y));
    PetscCall(SnapContactCurvatureMeanAdd(st->ct, v, y));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapSpectralApply(m->sp, st->kmult, v, y));
  PetscCall(VecSum(v, &mean));
  PetscCall(VecCopy(v, st->Pv));
  PetscCall(VecShift(st->Pv, -PetscRealPart(mean) / (PetscReal)m->N));
  PetscCall(SnapContactCurvatureAdd(st->ct, st->Pv, y)); /* + P C P v */
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoHessian(Tao tao, Vec u, Mat H, Mat P, void *ctx)
{
  SnapStatic  st = (SnapStatic)ctx;
  PetscScalar sum;

  PetscFunctionBegin;
  (void)tao;
  (void)H;
  (void)P;
  if (st->lc) {
    PetscCall(Linearise(st, u, PETSC_TRUE));
    PetscFunctionReturn(0);
  }
  PetscCall(VecSum(u, &sum)); /* the objective's gap uses P u */
  PetscCall(VecCopy(u, st->Pv));
  PetscCall(VecShift(st->Pv, -PetscRealPart(sum) / (PetscReal)st->m->N));
  PetscCall(Linearise(st, st->Pv, PETSC_TRUE));
  PetscFunctionReturn(0);
}

/* ---- the same minimiser on mode-space coefficients (-static_tao_modes):
 * uh = F u with F orthogonal (SnapSpectralToModes), so that the objective,
 * its gradient F (K u - P V'), the Hessian F (K + P C P) F^T and every dot
 * product and norm TAO and STCG form are those of the field version: the same
 * iterates up to rounding. K is diagonal there, P zeroes the q = 0
 * coefficient, and so is the fourier preconditioner: a CG iteration costs
 * the Hessian's pair only. */
static PetscErrorCode FieldOfModes(SnapStatic st, Vec uh, Vec u)
{
  PetscFunctionBegin;
  if (st->lc) PetscCall(SnapSpectralFromModes(st->m->sp, uh, u)); /* load control: w in full */
  else PetscCall(SnapSpectralFromModesNoMean(st->m->sp, uh, u));  /* P u */
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoFGModes(Tao tao, Vec uh, PetscReal *f, Vec gh, void *ctx)
{
  SnapStatic       st = (SnapStatic)ctx;
  SnapModel        m  = st->m;
  const PetscReal *km = st->lc ? st->kmult_lc : st->kmult;
  PetscScalar      sum, uKu;

  PetscFunctionBegin;
  (void)tao;
  PetscCall(FieldOfModes(st, uh, st->Pv));
  PetscCall(SnapModelInterface(m, st->z, st->Pv));
  PetscCall(SnapSpectralModeScale(m->sp, km, PETSC_FALSE, uh, gh));
  PetscCall(VecDot(gh, uh, &uKu));
  PetscCall(InterfaceEnergy(st, &sum));
  *f = 0.5 * PetscRealPart(uKu) + PetscRealPart(sum);
  PetscCall(SnapSpectralToModes(m->sp, m->s, st->vh)); /* F V'(g) */
  if (!st->lc) PetscCall(SnapSpectralModeZeroMean(m->sp, st->vh));
  PetscCall(VecAXPY(gh, -1.0, st->vh));
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoHessMultModes(Mat H, Vec vh, Vec yh)
{
  SnapStatic st;
  SnapModel  m;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(H, &st));
  m = st->m;
  PetscCall(FieldOfModes(st, vh, st->Pv));
  PetscCall(SnapContactCurvatureMult(st->ct, st->Pv, st->tmp));
  PetscCall(SnapSpectralToModes(m->sp, st->tmp, yh));
  if (!st->lc) PetscCall(SnapSpectralModeZeroMean(m->sp, yh));
  PetscCall(SnapSpectralModeScale(m->sp, st->lc ? st->kmult_lc : st->kmult, PETSC_TRUE, vh, yh));
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoHessianModes(Tao tao, Vec uh, Mat H, Mat P, void *ctx)
{
  SnapStatic st = (SnapStatic)ctx;

  PetscFunctionBegin;
  (void)tao;
  (void)H;
  (void)P;
  PetscCall(FieldOfModes(st, uh, st->Pv));
  PetscCall(Linearise(st, st->Pv, PETSC_TRUE));
  PetscFunctionReturn(0);
}

static PetscErrorCode PCApplyContactModes(PC pc, Vec rh, Vec yh)
{
  SnapStatic st;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &st));
  PetscCall(SnapContactPCApplyModes(st->ct, rh, yh));
  PetscFunctionReturn(0);
}

/* The final snap, tested inside the minimiser (-static_separated_shortcut).
 * TAO's own test first; then, every 10 accepted iterations of an armed
 * solve, the contact length A of the iterate (cells with g < g_peak, times
 * dx; the contact area, cells times dA, for the sphere). Past the end of the branch the minimiser slides both edges inward,
 * well by well, down to separation (R0 = 64: 762 iterations from A = 4);
 * a step that ends on the branch narrows the contact by less than
 * 1/(sqrt 2 - 1) = 2.41 times the last step's narrowing dw (on a fold
 * w = w_f + c sqrt(z_f - z), equal steps: the largest ratio of successive
 * narrowings is that of the last step before the fold to the one before).
 * So once the iterate has narrowed by more than 3 dw from the last state
 * and is still narrowing (by more than 2 cells since the previous check),
 * it has left the branch, and the minimiser stops with TAO_CONVERGED_USER
 * and sc_fired: the caller takes the separated state (u = 0, an exact
 * equilibrium where h + z >= g_c everywhere, checked before arming). */
static PetscErrorCode TaoConvergedSlide(Tao tao, void *ctx)
{
  SnapStatic         st = (SnapStatic)ctx;
  SnapModel          m  = st->m;
  TaoConvergedReason reason;
  PetscInt           it;
  Vec                x;
  PetscReal          A;

  PetscFunctionBegin;
  PetscCall(TaoDefaultConvergenceTest(tao, NULL));
  if (!st->sc_armed) PetscFunctionReturn(0);
  PetscCall(TaoGetConvergedReason(tao, &reason));
  PetscCall(TaoGetIterationNumber(tao, &it));
  if (reason != TAO_CONTINUE_ITERATING || it == 0 || it % 10 || it == st->sc_last_it) PetscFunctionReturn(0); /* a rejected step keeps the count */
  st->sc_last_it = it;
  PetscCall(TaoGetSolution(tao, &x));
  if (st->p.tao_modes) PetscCall(FieldOfModes(st, x, st->sc_u));
  else PetscCall(VecCopy(x, st->sc_u));
  PetscCall(SnapModelGap(m, st->z, st->sc_u, st->sc_g));
  PetscCall(SnapModelContactArea(m, st->sc_g, m->czm->g_peak, &A));
  if (st->sc_w_check >= 0 && st->sc_w_k - A > 3.0 * st->sc_dw && st->sc_w_check - A > 2.0 * m->dA) { /* dA: a cell of contact, in 1-D dx */
    st->sc_fired = PETSC_TRUE;
    PetscCall(TaoSetConvergedReason(tao, TAO_CONVERGED_USER));
  }
  st->sc_w_check = A;
  PetscFunctionReturn(0);
}

static PetscErrorCode TaoMinimise(SnapStatic st, Vec u, PetscBool *ok)
{
  TaoConvergedReason reason;
  PetscInt           its, lits;

  PetscFunctionBegin;
  st->sc_last_it = -1;
  if (st->p.tao_modes) {
    PetscCall(SnapSpectralToModes(st->m->sp, u, st->uh));
    PetscCall(TaoSetSolution(st->tao, st->uh));
  } else PetscCall(TaoSetSolution(st->tao, u));
  PetscCall(TaoSetMaximumIterations(st->tao, st->tao_cap > 0 ? PetscMin(st->tao_cap, st->tao_maxit) : st->tao_maxit));
  PetscCall(TaoSolve(st->tao));
  if (st->p.tao_modes) PetscCall(SnapSpectralFromModes(st->m->sp, st->uh, u));
  if (st->sc_fired) PetscCall(VecSet(u, 0.0)); /* the separated state; the caller's Newton polish confirms it */
  PetscCall(TaoGetConvergedReason(st->tao, &reason));
  PetscCall(TaoGetIterationNumber(st->tao, &its));
  PetscCall(TaoGetLinearSolveIterations(st->tao, &lits));
  st->newton += its;
  st->krylov += lits;
  st->ptc_steps += its;
  st->tao_its += its;
  st->tao_krylov += lits;
  *ok            = (reason > 0) ? PETSC_TRUE : PETSC_FALSE;
  st->tao_capped = (reason == TAO_DIVERGED_MAXITS && st->tao_cap > 0 && st->tao_cap < st->tao_maxit) ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticCreate(SnapModel m, const SnapStaticParams *p, SnapStatic *out)
{
  SnapStatic   st;
  KSP          ksp;
  PC           pc;
  PetscInt     nmodes = SnapSpectralNumModes(m->sp);
  PetscClassId cid;

  PetscFunctionBegin;
  PetscCall(PetscNew(&st));
  st->m = m;
  st->p = *p;
  st->E = m->rheo->E_relaxed;
  if (p->state[0]) { /* a cache of another scene is refused now, before any output file is opened */
    PetscReal z0;
    PetscBool found;
    PetscCall(SnapStaticStateLoad(m, st->E, p->rtol, p->state, NULL, &z0, &found));
  }
  /* 2-norm of the residual over N points: RMS tolerance times sqrt(N) */
  st->atol = p->rtol * m->czm->sigma_c * PetscSqrtReal((PetscReal)m->N);
  PetscCall(PetscMalloc3(nmodes, &st->kmult, nmodes, &st->amult, nmodes, &st->kinv));
  PetscCall(PetscMalloc2(nmodes, &st->kmult_lc, nmodes, &st->amult_lc));
  PetscCall(SnapModelStiffnessMultiplier(m, st->E, 0.0, st->kmult));
  for (PetscInt k = 0; k < nmodes; k++) st->kinv[k] = 1.0 / st->kmult[k];
  for (PetscInt k = 0; k < nmodes; k++) st->kmult_lc[k] = k == SnapSpectralMeanMode(m->sp) ? 0.0 : st->kmult[k];
  /* Default of the static solver: fourier (-contact_pc_type, when given,
   * overrides it). The zone preconditioners do not pay in the relaxed static
   * problem (measured, session 6): with E0 the Nystrom rank hits its cap of
   * 200, so every set-up is a dense rank-200 factorisation, and the folds,
   * not the linear solves, dominate: R0 = 8 force-free state 0.42 s against
   * 0.92 s, the same state (z0 identical); -mode static 135 s against 147 s,
   * F_p(0) the same to 1e-10. */
  PetscCall(SnapContactCreate(m, "fourier", &st->ct));
  PetscCall(SnapModelCreateVec(m, &st->r));
  PetscCall(SnapModelCreateVec(m, &st->uprev));
  PetscCall(SnapModelCreateVec(m, &st->tmp));
  PetscCall(SnapModelCreateVec(m, &st->mask));
  PetscCall(SnapModelCreateVec(m, &st->ubak));
  PetscCall(SnapModelCreateVec(m, &st->ubak_ptc));
  PetscCall(SnapModelCreateVec(m, &st->sc_u));
  PetscCall(SnapModelCreateVec(m, &st->sc_g));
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
  PetscCall(PCShellSetApply(pc, PCApplyContact));
  PetscCall(PCShellSetName(pc, "snapoff contact preconditioner (-contact_pc_type)"));
  /* Eisenstat-Walker inexact Newton: loose Krylov solves far from the root;
   * measured on the R0 = 1 scene: 2.3x fewer Krylov iterations, F_p changed
   * by 5e-10 relative (-static_snes_ksp_ew false restores fixed rtol) */
  PetscCall(SNESKSPSetUseEW(st->snes, PETSC_TRUE));
  PetscCall(SNESSetConvergenceTest(st->snes, NewtonConverged, st, NULL));
  PetscCall(SNESSetFromOptions(st->snes));
  {
    PetscInt mx;
    PetscCall(SNESGetTolerances(st->snes, NULL, NULL, NULL, &mx, NULL));
    st->maxit       = mx;
    st->maxit_probe = PetscMin(mx, 8);
  }
  {
    KSP tksp;
    PC  tpc;
    PetscCall(SnapModelCreateVec(m, &st->Pv));
    if (p->tao_modes) {
      PetscInt nl, ng;
      PetscCall(SnapSpectralCreateModeVec(m->sp, &st->uh));
      PetscCall(VecDuplicate(st->uh, &st->vh));
      PetscCall(VecGetLocalSize(st->uh, &nl));
      PetscCall(VecGetSize(st->uh, &ng));
      PetscCall(MatCreateShell(PETSC_COMM_WORLD, nl, nl, ng, ng, st, &st->H));
      PetscCall(MatShellSetOperation(st->H, MATOP_MULT, (void (*)(void))TaoHessMultModes));
    } else {
      PetscCall(MatCreateShell(PETSC_COMM_WORLD, m->nlocal, m->nlocal, m->N, m->N, st, &st->H));
      PetscCall(MatShellSetOperation(st->H, MATOP_MULT, (void (*)(void))TaoHessMult));
    }
    PetscCall(MatSetOption(st->H, MAT_SYMMETRIC, PETSC_TRUE));
    PetscCall(TaoCreate(PETSC_COMM_WORLD, &st->tao));
    PetscCall(TaoSetType(st->tao, TAONTR));
    PetscCall(TaoSetOptionsPrefix(st->tao, "static_"));
    PetscCall(TaoSetObjectiveAndGradient(st->tao, NULL, p->tao_modes ? TaoFGModes : TaoFG, st));
    PetscCall(TaoSetHessian(st->tao, st->H, st->H, p->tao_modes ? TaoHessianModes : TaoHessian, st));
    PetscCall(TaoSetTolerances(st->tao, st->atol, 0.0, 0.0));
    PetscCall(TaoSetMaximumIterations(st->tao, 5000));
    PetscCall(TaoGetKSP(st->tao, &tksp));
    PetscCall(KSPSetOptionsPrefix(tksp, "static_tao_")); /* -static_tao_ksp_*, apart from the SNES's -static_ksp_* */
    PetscCall(KSPSetType(tksp, KSPSTCG));
    /* loose trust-region steps: the snap only has to reach the basin of the
     * next equilibrium, where Newton polishes (R0 = 1: 1.4x faster than the
     * default 1e-5, same F_p to 1e-10) */
    PetscCall(KSPSetTolerances(tksp, 1e-2, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
    PetscCall(KSPGetPC(tksp, &tpc));
    PetscCall(PCSetType(tpc, PCSHELL));
    PetscCall(PCShellSetContext(tpc, st));
    PetscCall(PCShellSetApply(tpc, p->tao_modes ? PCApplyContactModes : PCApplyContact));
    PetscCall(PCShellSetName(tpc, "snapoff contact preconditioner, SPD surrogate (-contact_pc_type)"));
    PetscCall(TaoSetFromOptions(st->tao));
    PetscCall(TaoSetConvergenceTest(st->tao, TaoConvergedSlide, st));
    PetscCall(TaoGetMaximumIterations(st->tao, &st->tao_maxit));
  }
  PetscCall(PetscClassIdRegister("SnapStatic", &cid));
  PetscCall(PetscLogEventRegister("SnapStaticSolve", cid, &st->ev_solve));
  st->phase = "force-free state";
  PetscCall(PetscTime(&st->t_start));
  st->t_line = st->t_start;
  *out       = st;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticDestroy(SnapStatic *st)
{
  PetscFunctionBegin;
  if (!*st) PetscFunctionReturn(0);
  PetscCall(SNESDestroy(&(*st)->snes));
  PetscCall(TaoDestroy(&(*st)->tao));
  PetscCall(MatDestroy(&(*st)->H));
  PetscCall(VecDestroy(&(*st)->Pv));
  PetscCall(VecDestroy(&(*st)->uh));
  PetscCall(VecDestroy(&(*st)->vh));
  PetscCall(MatDestroy(&(*st)->J));
  PetscCall(VecDestroy(&(*st)->r));
  PetscCall(VecDestroy(&(*st)->uprev));
  PetscCall(VecDestroy(&(*st)->tmp));
  PetscCall(VecDestroy(&(*st)->mask));
  PetscCall(VecDestroy(&(*st)->ubak));
  PetscCall(VecDestroy(&(*st)->ubak_ptc));
  PetscCall(VecDestroy(&(*st)->sc_u));
  PetscCall(VecDestroy(&(*st)->sc_g));
  PetscCall(SnapContactDestroy(&(*st)->ct));
  PetscCall(PetscFree3((*st)->kmult, (*st)->amult, (*st)->kinv));
  PetscCall(PetscFree2((*st)->kmult_lc, (*st)->amult_lc));
  PetscCall(PetscFree(*st));
  PetscFunctionReturn(0);
}

SnapContact SnapStaticContact(SnapStatic st) { return st->ct; }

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
  if (!*ok) {
    st->newton_failed += its;
    st->krylov_failed += lits;
  }
  PetscFunctionReturn(0);
}

/* Pseudo-transient continuation: backward-Euler steps of eta du/dt = -R(u)
 * with shift = eta/dt, starting at the largest cohesive curvature (dt below
 * the fastest cohesive time scale) and growing dt by 2 per converged step;
 * after each step plain Newton is tried. This follows the physical (damped)
 * path to the next stable equilibrium, e.g. through a snap. */
static PetscErrorCode PseudoTransient(SnapStatic st, Vec u, PetscBool *ok)
{
  PetscReal shift = st->p.ptc_shift0 * st->m->czm->kmax, dumax;
  Vec       ubak  = st->ubak_ptc; /* work vector owned by st: no allocation per snap */
  PetscBool conv;

  PetscFunctionBegin;
  *ok = PETSC_FALSE;
  for (PetscInt it = 0; it < 2000; it++) {
    PetscCall(VecCopy(u, st->uprev));
    st->shift = shift;
    PetscCall(NewtonSolve(st, u, st->maxit_probe, &conv));
    st->ptc_steps++;
    if (!conv) {
      PetscCall(VecCopy(st->uprev, u));
      shift *= 4.0;
      PetscCheck(shift < 1e12 * st->m->czm->kmax, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED,
                 "static solver: pseudo-transient continuation stalled at z = %g", (double)st->z);
      continue;
    }
    /* the pseudo-time step grows while the motion slows down; plain Newton is
     * tried once the state moves by less than 1% of gc per step */
    PetscCall(VecWAXPY(ubak, -1.0, st->uprev, u));
    PetscCall(VecNorm(ubak, NORM_INFINITY, &dumax));
    shift *= 0.6;
    if (dumax > 1e-2 * st->m->czm->gc) continue;
    st->shift = 0;
    PetscCall(VecCopy(u, ubak));
    PetscCall(NewtonSolve(st, u, st->maxit_probe, &conv));
    if (conv) {
      *ok = PETSC_TRUE;
      break;
    }
    PetscCall(VecCopy(ubak, u));
  }
  st->shift = 0;
  PetscFunctionReturn(0);
}

/* -static_progress: a line on stderr once the last is that many seconds old.
 * It reads counters only (no transform, no field), so the solves and their
 * results are the same with and without it (test static_progress). */
static PetscErrorCode Progress(SnapStatic st)
{
  PetscLogDouble now;

  PetscFunctionBegin;
  if (st->p.progress <= 0 || st->m->scene.quiet) PetscFunctionReturn(0);
  PetscCall(PetscTime(&now));
  if (now - st->t_line < st->p.progress) PetscFunctionReturn(0);
  st->t_line = now;
  PetscCall(PetscFPrintf(
      PETSC_COMM_WORLD, stderr,
      "static: %s  z = %.9g  equilibria %" PetscInt_FMT "  trust-region iterations %" PetscInt_FMT "  CG %" PetscInt_FMT "  FFT pairs %.0f  %.1f s\n",
      st->phase, (double)st->z, st->solves, st->tao_its, st->tao_krylov, (double)SnapSpectralPairs(st->m->sp), (double)(now - st->t_start)));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticSolve(SnapStatic st, PetscReal z, Vec u, PetscBool *converged)
{
  Vec ubak = st->ubak; /* work vector owned by st: no allocation per solve */

  PetscFunctionBegin;
  PetscCall(PetscLogEventBegin(st->ev_solve, 0, 0, 0, 0));
  st->z     = z;
  st->shift = 0;
  PetscCall(VecCopy(u, ubak));
  /* Fold prediction: on the pull-off branch the tips hop cell by cell, so a
   * solve that crossed a fold is mostly followed by one that crosses the
   * next. The minimiser starts from the same point (ubak) whether or not a
   * Newton attempt failed first, so skipping the attempt changes nothing
   * where it would have failed; where it would have converged, the
   * minimiser descends into the same nearby minimum and Newton polishes it. */
  if (st->p.snap_tao && st->p.fold_predict && st->snapped) *converged = PETSC_FALSE;
  else PetscCall(NewtonSolve(st, u, st->maxit, converged));
  st->snapped = PETSC_FALSE;
  if (!*converged) {
    PetscCall(VecCopy(ubak, u));
    if (st->p.snap_tao) {
      PetscCall(TaoMinimise(st, u, converged));
      if (*converged) PetscCall(NewtonSolve(st, u, st->maxit, converged)); /* polish to the SNES tolerance */
      st->snapped = PETSC_TRUE;
    } else PetscCall(PseudoTransient(st, u, converged));
  }
  st->solves++;
  PetscCall(Progress(st));
  PetscCall(PetscLogEventEnd(st->ev_solve, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

static PetscErrorCode ForceFreeSolve(SnapStatic st, Vec u, PetscReal *z0);
static PetscErrorCode JKRGuess(SnapStatic st, PetscReal b, Vec u, PetscReal *z);

PetscErrorCode SnapStaticForceFree(SnapStatic st, Vec u, PetscReal *z0)
{
  PetscFunctionBegin;
  PetscCall(SnapStaticStateLoad(st->m, st->E, st->p.rtol, st->p.state, u, z0, &st->ff_loaded));
  if (st->ff_loaded) PetscFunctionReturn(0);
  st->phase = "force-free state";
  PetscCall(ForceFreeSolve(st, u, z0));
  PetscCall(SnapStaticStateSave(st->m, st->E, st->p.rtol, st->p.state, u, *z0));
  PetscFunctionReturn(0);
}

PetscBool SnapStaticForceFreeLoaded(SnapStatic st) { return st->ff_loaded; }

PetscErrorCode SnapStaticSetStart(SnapStatic st, PetscInt start)
{
  PetscFunctionBegin;
  st->p.start = start;
  PetscFunctionReturn(0);
}

/* First contact, common to both methods (where the load method has no JKR
 * start): starting from a flat surface, the
 * contact would zip open one grid point (one lattice snap) at a time; instead
 * start from the surface conforming to the tip, u = h, over the continuum
 * zero-load contact half-width b with F(b) = 0: b^3 = 32 dgamma R0^2/(pi E)
 * (spec section 7's F(b)), the rest flat, mean removed; the solve then only
 * adjusts the edges. The sphere gets the same line-contact b (not its own
 * zero-load radius): kept as it was, since another start moves the
 * lattice-trapped state it ends in. */
static PetscErrorCode ForceFreeGuess(SnapStatic st, Vec u, PetscReal *z)
{
  SnapModel          m = st->m;
  const PetscReal    b = PetscCbrtReal(32.0 * m->scene.dgamma * m->scene.R0 * m->scene.R0 / (PETSC_PI * st->E));
  const PetscScalar *xa, *ha;
  PetscScalar       *ua, mean;
  PetscReal          hb = 0.5 * b * b / m->scene.R0;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(m->x, &xa));
  PetscCall(VecGetArrayRead(m->h, &ha));
  PetscCall(VecGetArray(u, &ua));
  for (PetscInt i = 0; i < m->nlocal; i++) ua[i] = (PetscAbsReal(xa[i]) < b) ? ha[i] - hb : 0.0;
  PetscCall(VecRestoreArray(u, &ua));
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecRestoreArrayRead(m->x, &xa));
  PetscCall(VecSum(u, &mean));
  PetscCall(VecShift(u, -PetscRealPart(mean) / (PetscReal)m->N));
  *z = -hb - PetscRealPart(mean) / (PetscReal)m->N;
  PetscFunctionReturn(0);
}

/* Whether the tip has the line-contact JKR state as a start */
static PetscBool JKRStart(SnapStatic st) { return st->m->geo->line_jkr_state; }

/* -static_forcefree load (include/snapoff/static.h). ok false: no minimum
 * found under load control (u, z0 then undefined). */
static PetscErrorCode ForceFreeLoadControl(SnapStatic st, Vec u, PetscReal *z0, PetscBool *ok)
{
  PetscReal   z;
  PetscScalar mean;

  PetscFunctionBegin;
  if (JKRStart(st) && !st->p.ff_conforming) {
    /* the continuum JKR state at F = 0 (b0^3 = 32 dgamma R0^2/(pi E)): only the cohesive zones to relax */
    PetscReal b0;
    PetscCall(st->m->geo->ops.zeroload_theory(st->m->geo, st->E, st->m->scene.dgamma, &b0));
    PetscCall(JKRGuess(st, b0, u, &z));
  } else PetscCall(ForceFreeGuess(st, u, &z));
  PetscCall(VecShift(u, -z)); /* w = u - z */
  st->lc = PETSC_TRUE;
  PetscCall(SnapContactSetUnprojected(st->ct, PETSC_TRUE));
  PetscCall(SnapStaticSolve(st, 0.0, u, ok));
  PetscCall(SnapContactSetUnprojected(st->ct, PETSC_FALSE));
  st->lc = PETSC_FALSE;
  if (!*ok) PetscFunctionReturn(0);
  PetscCall(VecSum(u, &mean));
  z = -PetscRealPart(mean) / (PetscReal)st->m->N;
  PetscCall(VecShift(u, z)); /* u = w + z, mean free */
  /* the same state under displacement control at z: polish to that
   * residual (the mean row aside, the two residuals are the same) */
  PetscCall(SnapStaticSolve(st, z, u, ok));
  *z0 = z;
  PetscFunctionReturn(0);
}

static PetscErrorCode ForceFreeBracket(SnapStatic st, Vec u, PetscReal *z0);

static PetscErrorCode ForceFreeSolve(SnapStatic st, Vec u, PetscReal *z0)
{
  PetscBool ok   = PETSC_FALSE;
  PetscBool load = st->p.forcefree == SNAP_STATIC_FORCEFREE_LOAD ? PETSC_TRUE : PETSC_FALSE;

  PetscFunctionBegin;
  if (st->m->geo->flat_face) {
    /* flat punch: the undeformed surface touching the face, u = 0 at z = 0,
     * is the force-free equilibrium exactly (g = 0 on the face, V'(0) = 0;
     * g = wall height >= gc outside); the solve only confirms it (zero
     * residual, no iteration) */
    PetscCheck(st->p.forcefree == SNAP_STATIC_FORCEFREE_AUTO, PETSC_COMM_WORLD, PETSC_ERR_USER,
               "option -static_forcefree: load and bracket search the force-free state of a curved tip; the state of -geometry %s is exact "
               "(u = 0 at z = 0): use auto",
               st->m->scene.geometry);
    PetscCall(VecSet(u, 0.0));
    PetscCall(SnapStaticSolve(st, 0.0, u, &ok));
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: the flat punch's undeformed state is not an equilibrium");
    *z0 = 0.0;
    PetscFunctionReturn(0);
  }
  if (st->p.forcefree == SNAP_STATIC_FORCEFREE_AUTO) load = JKRStart(st);
  if (load) {
    PetscCall(ForceFreeLoadControl(st, u, z0, &ok));
    if (ok) PetscFunctionReturn(0);
    PetscCall(PetscInfo(NULL, "force-free state: no minimum under load control, falling back to the bracket in z\n"));
  }
  PetscCall(ForceFreeBracket(st, u, z0));
  PetscFunctionReturn(0);
}

static PetscErrorCode ForceFreeBracket(SnapStatic st, Vec u, PetscReal *z0)
{
  SnapModel m = st->m;
  PetscReal z = 0, F, Fscale, Fb, bb;
  PetscBool ok;

  PetscFunctionBegin;
  PetscCall(m->geo->ops.pulloff_theory(m->geo, st->E, m->scene.dgamma, &Fb, &bb));
  Fscale = Fb;
  PetscCall(ForceFreeGuess(st, u, &z));
  PetscCall(SnapStaticSolve(st, z, u, &ok));
  PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no adhesive contact found at z = %g", (double)z);
  PetscCall(SnapModelForce(m, z, u, &F));
  /* Root of F(z) by bracketing and the Illinois variant of regula falsi, each
   * solve continued from the last state. A bracket rather than a plain secant:
   * on coarse grids F(z) is a saw-tooth (lattice trapping) whose local slope
   * can have either sign; where F jumps across 0 the iteration stops at the
   * side with the smaller |F|, within 1e-13 R0 in z. */
  {
    PetscReal zlo, zhi, Flo, Fhi, step = 0.1 * m->czm->gc, zbest = z, Fbest = F;
    Vec       ubest;
    PetscInt  side = 0;
    PetscCall(VecDuplicate(u, &ubest));
    PetscCall(VecCopy(u, ubest));
    zlo = zhi = z;
    Flo = Fhi = F;
    for (PetscInt it = 0; it < 60 && (Flo > 0) == (Fhi > 0); it++) { /* expand until F changes sign */
      if (F > 0) z -= step;
      else z += step;
      step *= 1.6;
      PetscCall(SnapStaticSolve(st, z, u, &ok));
      PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g while searching the force-free state",
                 (double)z);
      PetscCall(SnapModelForce(m, z, u, &F));
      if (F > 0) {
        zhi = z;
        Fhi = F;
      } else {
        zlo = z;
        Flo = F;
      }
    }
    PetscCheck((Flo > 0) != (Fhi > 0), PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED,
               "static solver: no sign change of F(z) found while searching the force-free state");
    for (PetscInt it = 0; it < 200; it++) {
      if (PetscAbsReal(F) < PetscAbsReal(Fbest) || it == 0) {
        Fbest = F;
        zbest = z;
        PetscCall(VecCopy(u, ubest));
      }
      if (PetscAbsReal(Fbest) < 1e-12 * Fscale || zhi - zlo < 1e-13 * m->scene.R0 + 1e-15 * PetscAbsReal(zhi) ||
          PetscAbsReal(zhi - zlo) < 1e-13 * m->scene.R0)
        break;
      z = (zlo * Fhi - zhi * Flo) / (Fhi - Flo);
      if (!(z > PetscMin(zlo, zhi) && z < PetscMax(zlo, zhi))) z = 0.5 * (zlo + zhi);
      PetscCall(SnapStaticSolve(st, z, u, &ok));
      PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g while searching the force-free state",
                 (double)z);
      PetscCall(SnapModelForce(m, z, u, &F));
      if (F > 0) {
        zhi = z;
        Fhi = F;
        if (side == 1) Flo *= 0.5;
        side = 1;
      } else {
        zlo = z;
        Flo = F;
        if (side == -1) Fhi *= 0.5;
        side = -1;
      }
    }
    z = zbest;
    PetscCall(VecCopy(ubest, u));
    PetscCall(VecDestroy(&ubest));
  }
  *z0 = z;
  PetscFunctionReturn(0);
}

/* Near-maximum start. On the receding branch under displacement control each
 * contact edge stays on its grid site until that site becomes unstable and
 * then hops; the state at a given z therefore does not depend on where the
 * continuation began once each edge has hopped (docs/static-pulloff.md, where
 * this is checked against the full continuation from z0). So the continuation
 * can begin at any equilibrium on the rising branch a few hops before the
 * maximum. Initial guess: the continuum JKR state of contact half-width
 * b = s b_c (spec section 7's F(b)): contact pressure
 *   p(x) = (E/2R) sqrt(b^2 - x^2) - P_F / (pi sqrt(b^2 - x^2)),  P_F = sqrt(2 pi E b dgamma),
 * averaged over each grid cell (exact integrals, so the edge singularity is
 * integrable), mean removed, u = K^-1 (-p) by one spectral solve, and z the
 * mean of u - h over the inner contact |x| < b/2 (where the gap is 0). Only
 * the contact edges then need relaxing. A surface conforming to the tip with
 * a flat outside (the force-free start) would not do: at R0 = 1 it relaxes
 * to b = 2.2 b_c whatever its width. */
static PetscReal CellIntSqrt(PetscReal b, PetscReal x) /* int_0^x sqrt(b^2 - t^2) dt */
{
  x = PetscMax(-b, PetscMin(b, x));
  return 0.5 * (x * PetscSqrtReal(PetscMax(b * b - x * x, 0.0)) + b * b * PetscAsinReal(x / b));
}
static PetscReal CellIntInvSqrt(PetscReal b, PetscReal x) /* int_0^x dt / sqrt(b^2 - t^2) */
{
  x = PetscMax(-b, PetscMin(b, x));
  return PetscAsinReal(x / b);
}

/* The continuum JKR state of half-width b as a surface field u (mean free)
 * and height z: see the comment above. Line contact of a parabolic tip. */
static PetscErrorCode JKRGuess(SnapStatic st, PetscReal b, Vec u, PetscReal *zout)
{
  SnapModel          m = st->m;
  const PetscReal    E = st->E, R = m->scene.R0, dx = m->scene.dx;
  const PetscReal    PF = PetscSqrtReal(2.0 * PETSC_PI * E * b * m->scene.dgamma);
  const PetscScalar *xa, *ha;
  PetscScalar       *sa, *ma, *ua, mean, zsum, cnt;

  PetscFunctionBegin;
  /* surface stress (tensile positive) = -p, cell averages */
  PetscCall(VecGetArrayRead(m->x, &xa));
  PetscCall(VecGetArray(st->tmp, &sa));
  PetscCall(VecGetArray(st->mask, &ma));
  for (PetscInt i = 0; i < m->nlocal; i++) {
    const PetscReal xl = xa[i] - 0.5 * dx, xr = xa[i] + 0.5 * dx;
    PetscReal       p = 0;
    if (xr > -b && xl < b)
      p = (E / (2.0 * R)) * (CellIntSqrt(b, xr) - CellIntSqrt(b, xl)) - (PF / PETSC_PI) * (CellIntInvSqrt(b, xr) - CellIntInvSqrt(b, xl));
    sa[i] = -p / dx;
    ma[i] = (PetscAbsReal(xa[i]) < 0.5 * b) ? 1.0 : 0.0;
  }
  PetscCall(VecRestoreArray(st->mask, &ma));
  PetscCall(VecRestoreArray(st->tmp, &sa));
  PetscCall(VecRestoreArrayRead(m->x, &xa));
  PetscCall(VecSum(st->tmp, &mean));
  PetscCall(VecShift(st->tmp, -PetscRealPart(mean) / (PetscReal)m->N));
  PetscCall(SnapSpectralApply(m->sp, st->kinv, st->tmp, u)); /* u = K^-1 (-p) */
  /* z = mean of u - h over the inner contact */
  PetscCall(VecGetArrayRead(m->h, &ha));
  PetscCall(VecGetArrayRead(u, (const PetscScalar **)&ua));
  PetscCall(VecGetArray(st->mask, &ma));
  PetscCall(VecGetArray(st->tmp, &sa));
  for (PetscInt i = 0; i < m->nlocal; i++) sa[i] = ma[i] * (ua[i] - ha[i]);
  PetscCall(VecRestoreArray(st->tmp, &sa));
  PetscCall(VecRestoreArray(st->mask, &ma));
  PetscCall(VecRestoreArrayRead(u, (const PetscScalar **)&ua));
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecSum(st->tmp, &zsum));
  PetscCall(VecSum(st->mask, &cnt));
  *zout = PetscRealPart(zsum) / PetscRealPart(cnt);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticNearMaxStart(SnapStatic st, PetscReal s, Vec u, PetscReal *z_start, PetscReal *b_start, PetscReal *F_start, PetscBool *ok)
{
  SnapModel       m = st->m;
  PetscReal       Fb, bc, z;
  SnapObservables o;
  PetscBool       conv;

  PetscFunctionBegin;
  PetscCall(m->geo->ops.pulloff_theory(m->geo, st->E, m->scene.dgamma, &Fb, &bc));
  PetscCall(JKRGuess(st, s * bc, u, &z));
  st->phase = "near_max start";
  PetscCall(SnapStaticSolve(st, z, u, &conv));
  PetscCheck(conv, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at the near-maximum start z = %g", (double)z);
  PetscCall(SnapModelObserve(m, z, u, &o));
  *z_start = z;
  *b_start = 0.5 * o.w;
  *F_start = o.F;
  *ok      = (o.contact && 0.5 * o.w > bc) ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* ----------------------------------------------------------- pull-off */

/* The observables of a continuation point, handed to the monitor (-mode
 * static feeds them to the observers, include/snapoff/observer.h). */
static PetscErrorCode Row(SnapStatic st, const SnapStaticMonitor *mon, PetscReal z, PetscReal z0, Vec u, SnapObservables *o)
{
  PetscFunctionBegin;
  PetscCall(SnapModelObserve(st->m, z, u, o));
  if (mon && mon->fn) PetscCall(mon->fn(mon->ctx, z, z0, o, st->newton));
  PetscFunctionReturn(0);
}

static PetscErrorCode ShiftPredictor(SnapStatic st, const PetscReal *gk, PetscReal znew, PetscReal xmid, PetscInt nl, PetscInt nr, Vec u);

/* The contact edges of state u at z (line contacts), as SnapModelObserve
 * finds them (the crack tips of the gap), without its energies' transform:
 * what the predictors of the golden section and the fine scan need. */
static PetscErrorCode ContactEdges(SnapModel m, PetscReal z, Vec u, PetscBool *contact, PetscReal *xl, PetscReal *xr)
{
  SnapCrackTipInfo tips;

  PetscFunctionBegin;
  PetscCall(SnapModelGap(m, z, u, m->g));
  PetscCall(SnapSpectralGatherRow(m->sp, m->g, SnapModelCutRow(m), m->full));
  SnapCrackTips(m->full, NULL, m->Nside, m->dx, m->L, m->czm->g_peak, &tips);
  *contact = tips.contact;
  *xl      = tips.xl;
  *xr      = tips.xr;
  PetscFunctionReturn(0);
}

/* Golden-section search for the maximum of F(z) on the continuation branch
 * inside the bracket a < b < c with F(b) >= F(a), F(c). Each solve starts from
 * the solution at the nearest bracket point on its left, as a slow pull would
 * reach it. ua, ub hold the solutions at a and b on entry, and at the final
 * bracket on exit. */
static PetscErrorCode GoldenMax(SnapStatic st, PetscReal a, PetscReal b, PetscReal c, PetscReal Fb, Vec ua, Vec ub, Vec ux, PetscReal ztol,
                                PetscReal *zmax, PetscReal *Fmax)
{
  const PetscReal gr      = 0.3819660112501051;
  SnapModel       m       = st->m;
  const PetscBool predict = (st->p.golden_predict && st->p.shift_predict && m->dim == 1 && !m->geo->flat_face) ? PETSC_TRUE : PETSC_FALSE;
  PetscBool       ok;
  PetscReal       x, Fx, *gk = NULL;

  PetscFunctionBegin;
  if (predict) PetscCall(PetscMalloc1(m->N, &gk));
  while (c - a > ztol) {
    PetscBool right = (c - b > b - a) ? PETSC_TRUE : PETSC_FALSE, predicted = PETSC_FALSE;
    x = right ? b + gr * (c - b) : b - gr * (b - a);
    PetscCall(VecCopy(right ? ub : ua, ux));
    if (predict) {
      /* edge-shift prediction from the start state (at zs = b or a): each
       * edge moved at the rate it moved between the bracket's states a and
       * b, times x - zs, less the margin; with the bracket's secant for the
       * far field (ShiftPredictor). The first trials lie ~1/3 of a
       * continuation step from their start (R0 = 64: ~30 cells per edge,
       * a 100-iteration slide without this). */
      const PetscReal zs = right ? b : a;
      PetscBool       ca, cb;
      PetscReal       xla, xra, xlb, xrb;
      PetscCall(ContactEdges(m, a, ua, &ca, &xla, &xra));
      PetscCall(ContactEdges(m, b, ub, &cb, &xlb, &xrb));
      if (ca && cb && b > a) {
        const PetscReal t  = (x - zs) / (b - a);
        const PetscInt  nl = (PetscInt)PetscFloorReal(t * (xlb - xla) / m->dx + 0.5) - st->p.shift_margin;
        const PetscInt  nr = (PetscInt)PetscFloorReal(t * (xrb - xra) / m->dx + 0.5) + st->p.shift_margin;
        if (nl > 0 && nr < 0) {
          PetscCall(SnapModelGap(m, zs, ux, m->g));
          PetscCall(SnapSpectralGather(m->sp, m->g, gk));
          PetscCall(VecAXPBYPCZ(ux, t, -t, 1.0, ub, ua)); /* the secant u_s + t (u_b - u_a) */
          PetscCall(ShiftPredictor(st, gk, x, right ? 0.5 * (xlb + xrb) : 0.5 * (xla + xra), nl, nr, ux));
          predicted = PETSC_TRUE;
          st->golden_predictions++;
        }
      }
    }
    PetscCall(SnapStaticSolve(st, x, ux, &ok));
    if (!ok && predicted) { /* from the start state instead */
      PetscCall(VecCopy(right ? ub : ua, ux));
      PetscCall(SnapStaticSolve(st, x, ux, &ok));
    }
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
  PetscCall(PetscFree(gk));
  PetscFunctionReturn(0);
}

/* Saw-tooth envelope of F(z) around the maximum (spec section 9: at
 * dx = 1/1024 the static F(z) is a saw-tooth of lattice-trapping hops, so the
 * maximum is defined only to the tooth height). A fine continuation scan of n
 * points across the bracket [a, c] (several teeth), from the state u at a,
 * and a least-squares parabola through it: its maximum is the saw-tooth
 * average F_p (the smooth envelope a continuum would give), the residuals'
 * range is the tooth height. */
static PetscErrorCode SawtoothEnvelope(SnapStatic st, PetscReal a, PetscReal c, Vec u, SnapStaticResult *res)
{
  const PetscInt n    = st->p.fine_n;
  PetscReal      S[5] = {0, 0, 0, 0, 0}, T[3] = {0, 0, 0}, zc = 0.5 * (a + c), hw = 0.5 * (c - a), *zs, *Fs, c0, c1, c2, det, lo = PETSC_MAX_REAL,
            hi = -PETSC_MAX_REAL;
  PetscBool       ok;
  SnapModel       m          = st->m;
  const PetscBool scan_shift = (st->p.scan_predict && st->p.shift_predict && m->dim == 1 && !m->geo->flat_face) ? PETSC_TRUE : PETSC_FALSE;
  Vec             ulast = NULL, ulast2 = NULL; /* the last two scan states */
  PetscReal      *gk = NULL, xl = 0, xr = 0, xl_prev = 0, xr_prev = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(n, &zs, n, &Fs));
  if (scan_shift) {
    PetscCall(VecDuplicate(u, &ulast));
    PetscCall(VecDuplicate(u, &ulast2));
    PetscCall(PetscMalloc1(m->N, &gk));
  }
  for (PetscInt k = 0; k < n; k++) {
    PetscReal x;
    PetscBool predicted = PETSC_FALSE;
    zs[k]               = a + (c - a) * (PetscReal)k / (PetscReal)(n - 1);
    /* edge-shift prediction between scan points (ShiftPredictor), only
     * where both edges moved by more than the margin over the last interval */
    if (scan_shift && k >= 2) {
      const PetscInt nl = (PetscInt)PetscFloorReal((xl - xl_prev) / m->dx + 0.5) - st->p.shift_margin;
      const PetscInt nr = (PetscInt)PetscFloorReal((xr - xr_prev) / m->dx + 0.5) + st->p.shift_margin;
      if (nl > 0 && nr < 0) {
        PetscCall(SnapModelGap(m, zs[k - 1], u, m->g));
        PetscCall(SnapSpectralGather(m->sp, m->g, gk));
        PetscCall(VecAXPBY(u, -1.0, 2.0, ulast2)); /* the secant u_{k-1} + (u_{k-1} - u_{k-2}); u = u_{k-1} on entry */
        PetscCall(ShiftPredictor(st, gk, zs[k], 0.5 * (xl + xr), nl, nr, u));
        predicted = PETSC_TRUE;
        st->scan_predictions++;
      }
    }
    PetscCall(SnapStaticSolve(st, zs[k], u, &ok));
    if (!ok && predicted) { /* as in the continuation: from the last state instead */
      PetscCall(VecCopy(ulast, u));
      PetscCall(SnapStaticSolve(st, zs[k], u, &ok));
    }
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g in the fine scan of the maximum",
               (double)zs[k]);
    PetscCall(SnapModelForce(st->m, zs[k], u, &Fs[k]));
    if (scan_shift) {
      PetscBool contact;
      Vec       t = ulast2;
      xl_prev     = xl;
      xr_prev     = xr;
      PetscCall(ContactEdges(m, zs[k], u, &contact, &xl, &xr));
      if (!contact) xl = xr = 0;
      ulast2 = ulast; /* the last two states: rotate the handles, copy u once */
      ulast  = t;
      PetscCall(VecCopy(u, ulast));
    }
    x = (zs[k] - zc) / hw; /* scaled to [-1, 1] for a well-conditioned fit */
    for (PetscInt j = 0; j < 5; j++) S[j] += PetscPowRealInt(x, j);
    for (PetscInt j = 0; j < 3; j++) T[j] += Fs[k] * PetscPowRealInt(x, j);
  }
  /* normal equations of F = c0 + c1 x + c2 x^2 (Cramer's rule, 3x3) */
  det = S[0] * (S[2] * S[4] - S[3] * S[3]) - S[1] * (S[1] * S[4] - S[3] * S[2]) + S[2] * (S[1] * S[3] - S[2] * S[2]);
  c0  = (T[0] * (S[2] * S[4] - S[3] * S[3]) - S[1] * (T[1] * S[4] - S[3] * T[2]) + S[2] * (T[1] * S[3] - S[2] * T[2])) / det;
  c1  = (S[0] * (T[1] * S[4] - S[3] * T[2]) - T[0] * (S[1] * S[4] - S[3] * S[2]) + S[2] * (S[1] * T[2] - T[1] * S[2])) / det;
  c2  = (S[0] * (S[2] * T[2] - T[1] * S[3]) - S[1] * (S[1] * T[2] - T[1] * S[2]) + T[0] * (S[1] * S[3] - S[2] * S[2])) / det;
  if (c2 < 0 && PetscAbsReal(c1 / (2 * c2)) <= 1.0) {
    res->Fp_envelope = c0 - c1 * c1 / (4 * c2);
    res->z_envelope  = zc - hw * c1 / (2 * c2);
  } else { /* vertex outside the window: the larger end of the fit */
    PetscReal Fm = c0 - c1 + c2, Fq = c0 + c1 + c2;
    res->Fp_envelope = PetscMax(Fm, Fq);
    res->z_envelope  = Fm > Fq ? a : c;
  }
  for (PetscInt k = 0; k < n; k++) {
    PetscReal x = (zs[k] - zc) / hw, r = Fs[k] - (c0 + c1 * x + c2 * x * x);
    lo            = PetscMin(lo, r);
    hi            = PetscMax(hi, r);
    res->Fp_tooth = PetscMax(res->Fp_tooth, Fs[k]);
  }
  res->tooth_height = hi - lo;
  PetscCall(PetscFree2(zs, Fs));
  PetscCall(PetscFree(gk));
  PetscCall(VecDestroy(&ulast));
  PetscCall(VecDestroy(&ulast2));
  PetscFunctionReturn(0);
}

/* The fold past a flat punch's maximum (see the caller): u holds the state
 * at za (on the branch, force Fa), zb is past the fold; adds the work along
 * the branch from za to the fold to *W and returns the fold's height. */
static PetscErrorCode FoldWork(SnapStatic st, PetscReal za, PetscReal zb, PetscReal Fa, Vec u, Vec ux, PetscReal ztol, PetscReal *W, PetscReal *zfold)
{
  PetscReal zl = za, Fl = Fa, zr = zb, Fx;
  PetscBool ok;

  PetscFunctionBegin;
  while (zr - zl > ztol) {
    const PetscReal x = 0.5 * (zl + zr);
    PetscCall(VecCopy(u, ux));
    PetscCall(SnapStaticSolve(st, x, ux, &ok));
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g while locating the snap-off", (double)x);
    PetscCall(SnapModelForce(st->m, x, ux, &Fx));
    if (Fx >= 0.5 * Fa) { /* still on the branch */
      *W += 0.5 * (Fl + Fx) * (x - zl);
      zl = x;
      Fl = Fx;
      PetscCall(VecCopy(ux, u));
    } else zr = x;
  }
  *zfold = zl;
  PetscFunctionReturn(0);
}

/* First two steps of a flat punch's pull from its undeformed start (before
 * the secant predictor has two states): lift the face
 * points' displacement with the punch (mean removed), so that the face's gaps
 * stay where they were. Without it, a step dz beyond g_c/2 (at small g_c)
 * starts Newton with every face point past the cohesive stress peak, where
 * it fails and the minimiser slides to the separated state (measured: g_c =
 * 0.0044, dz = 0.73 g_c, "F_p" found after one step). */
static PetscErrorCode FacePredictor(SnapStatic st, PetscReal dz, Vec u)
{
  SnapModel          m = st->m;
  const PetscScalar *ha;
  PetscScalar       *ua, mean;

  PetscFunctionBegin;
  PetscCall(VecGetArrayRead(m->h, &ha));
  PetscCall(VecGetArray(u, &ua));
  for (PetscInt i = 0; i < m->nlocal; i++)
    if (PetscRealPart(ha[i]) == 0.0) ua[i] += dz;
  PetscCall(VecRestoreArray(u, &ua));
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecSum(u, &mean));
  PetscCall(VecShift(u, -PetscRealPart(mean) / (PetscReal)m->N));
  PetscFunctionReturn(0);
}

/* The final snap. Past the end of the branch the minimiser slides the
 * contact edges inward across every lattice well down to separation (R0 = 8:
 * ~370 trust-region iterations, a fifth of the whole continuation). Where
 * the indenter is then high enough for the undeformed surface to be out of
 * range (h + z >= g_c everywhere: V' = 0, u = 0 is an exact equilibrium with
 * zero energy) and the slide has narrowed the contact by more than three
 * times the last step's narrowing dw_prev in all, and by more than dw_prev
 * since the previous cap (so it has left the branch, whose edges move ~10
 * cells per step at R0 = 8, and is still sliding, ~4 cells per iteration),
 * the separated state is taken at once. Never at the first cap (w_cap < 0
 * on entry): a step on the branch that needs more iterations than the cap
 * does not both pass the cap twice and keep narrowing this fast. Updates
 * *w_cap to the width now; returns whether the shortcut was taken. */
static PetscErrorCode SeparatedShortcut(SnapStatic st, PetscReal z, PetscReal w_prev, PetscReal dw_prev, PetscReal *w_cap, Vec u, PetscBool *taken)
{
  SnapModel       m = st->m;
  SnapObservables o;
  PetscReal       hmin, w_last = *w_cap, dw = PetscMax(dw_prev, m->dx);
  PetscBool       ok;

  PetscFunctionBegin;
  *taken = PETSC_FALSE;
  PetscCall(VecMin(m->h, NULL, &hmin));
  if (hmin + z < m->czm->gc) PetscFunctionReturn(0);
  PetscCall(SnapModelObserve(m, z, u, &o));
  *w_cap = o.contact ? o.w : 0;
  /* still sliding: narrowed by more than a whole step's narrowing since the
   * last cap too (never at the first cap: w_last < 0 there) */
  if (o.contact && (w_last < 0 || w_last - o.w <= dw || w_prev - o.w <= 3.0 * dw)) PetscFunctionReturn(0);
  PetscCall(VecCopy(u, st->ubak));
  PetscCall(VecSet(u, 0.0));
  PetscCall(NewtonSolve(st, u, st->maxit, &ok));
  if (ok) *taken = PETSC_TRUE;
  else PetscCall(VecCopy(st->ubak, u));
  PetscFunctionReturn(0);
}

/* Edge-shift predictor (-static_shift_predict; line contacts). On the
 * receding branch each contact edge sits in a lattice well until it becomes
 * unstable and hops; in one continuation step it moves ~10 cells (R0 = 8).
 * The secant u_k + (u_k - u_{k-1}) leaves the edges where they were (the
 * difference of two edge profiles ten cells apart is not a moved profile),
 * so the minimiser then slides each edge across every well, one per
 * iteration. Here the gap profile of state k is moved instead: on each side
 * of the contact's centre, g(x) = g_k(x - n dx) with n the whole number of
 * cells that edge moved in the last step, less the margin (the prediction
 * keeps a little more contact than the branch, so that the solve slides
 * inward to the outermost trapped state, the one displacement control
 * reaches). Where either that or the secant's gap exceeds 2 g_c the secant
 * is blended in (fully beyond 4 g_c, where V = 0): far from the edges the
 * field changes smoothly and the secant is the better guess. gk is the
 * gathered gap of state k at zk; u holds the secant prediction on entry. */
static PetscErrorCode ShiftPredictor(SnapStatic st, const PetscReal *gk, PetscReal znew, PetscReal xmid, PetscInt nl, PetscInt nr, Vec u)
{
  SnapModel          m  = st->m;
  const PetscReal    gc = m->czm->gc;
  const PetscScalar *ha, *ga;
  PetscScalar       *ua, mean;
  const PetscInt     jmid = (PetscInt)PetscFloorReal((xmid + 0.5 * m->L) / m->dx);

  PetscFunctionBegin;
  PetscCall(SnapModelGap(m, znew, u, m->g)); /* the secant's gap */
  PetscCall(VecGetArrayRead(m->h, &ha));
  PetscCall(VecGetArrayRead(m->g, &ga));
  PetscCall(VecGetArray(u, &ua));
  for (PetscInt i = 0; i < m->nlocal; i++) {
    const PetscInt  j = m->rstart + i, n = (j <= jmid) ? nl : nr, js = PetscMin(PetscMax(j - n, 0), m->N - 1);
    const PetscReal gs = gk[js], gsec = PetscRealPart(ga[i]), gmn = PetscMin(gs, gsec);
    const PetscReal w = gmn <= 2 * gc ? 1.0 : (gmn >= 4 * gc ? 0.0 : (4 * gc - gmn) / (2 * gc));
    const PetscReal g = w * gs + (1 - w) * gsec;
    ua[i]             = PetscRealPart(ha[i]) + znew - g;
  }
  PetscCall(VecRestoreArray(u, &ua));
  PetscCall(VecRestoreArrayRead(m->g, &ga));
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecSum(u, &mean)); /* <u> = 0 (the q = 0 row); the gap moves by the mean, ~1e-4 g_c */
  PetscCall(VecShift(u, -PetscRealPart(mean) / (PetscReal)m->N));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapStaticPulloff(SnapStatic st, Vec u, PetscReal z0, const SnapStaticMonitor *monitor, SnapStaticResult *res)
{
  SnapModel       m = st->m;
  SnapObservables o;
  PetscReal       dscale, dz, ztol, dmax, z, F, Fprev, Fprev2 = -PETSC_MAX_REAL, zprev, zprev2 = z0, bestF = -PETSC_MAX_REAL;
  PetscReal       ba = 0, bbk = 0, bc = 0, Fbk = 0, W = 0, W_ba = 0, F_ba = 0;
  Vec             uold, uold2, ua, ub, ux, du;
  PetscBool       ok, have = PETSC_FALSE, near = (st->p.start == SNAP_STATIC_START_NEAR_MAX) ? PETSC_TRUE : PETSC_FALSE, o_sep_at_bc, shift;
  PetscInt        tao_step_max = 0, tao0;
  PetscReal       w_prev       = 0, w_cap; /* contact width of the state before the last one; at the last cap */
  PetscReal       A_prev       = 0;        /* contact length (area) of the state before the last one */
  PetscReal       hmin;                    /* the indenter's lowest point: h + z >= g_c everywhere makes u = 0 an exact equilibrium */
  PetscReal      *gk = NULL, xl = 0, xr = 0, xl_prev = 0, xr_prev = 0; /* -static_shift_predict: gap and edges of the last state, edges before */
  PetscInt        snaps0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(res, sizeof(*res)));
  /* -contact_spd_pc_type auto: the continuation's trust-region steps with
   * the nystrom zone inverse (the force-free state before it with fourier);
   * once, so that a second continuation keeps the factorisation */
  if (SnapContactSPDAuto(st->ct) && strcmp(SnapContactSPDPCType(st->ct), "nystrom")) PetscCall(SnapContactSetSPDPCType(st->ct, "nystrom"));
  PetscCall(SnapGeometryDScale(m->geo, st->E, m->scene.dgamma, &dscale));
  dz   = st->p.dz > 0 ? st->p.dz : dscale / 40.0;
  ztol = st->p.ztol > 0 ? st->p.ztol : 1e-6 * dscale;
  dmax = st->p.dmax > 0 ? st->p.dmax : 20.0 * dscale;
  PetscCall(VecDuplicate(u, &uold));
  PetscCall(VecDuplicate(u, &uold2));
  PetscCall(VecDuplicate(u, &ua));
  PetscCall(VecDuplicate(u, &ub));
  PetscCall(VecDuplicate(u, &ux));
  PetscCall(VecDuplicate(u, &du));
  z         = z0;
  st->phase = "continuation";
  PetscCall(VecMin(m->h, NULL, &hmin));
  PetscCall(Row(st, monitor, z, z0, u, &o));
  shift = st->p.shift_predict && m->dim == 1 && !m->geo->flat_face;
  if (shift) {
    PetscCall(PetscMalloc1(m->N, &gk));
    PetscCall(SnapModelGap(m, z, u, m->g));
    PetscCall(SnapSpectralGather(m->sp, m->g, gk));
    xl_prev = xl = o.x_lc;
    xr_prev = xr = o.x_rc;
  }
  F            = o.F;
  Fprev        = F;
  zprev        = z;
  res->F_start = F;
  PetscCall(VecCopy(u, uold));
  PetscCall(VecCopy(u, uold2));
  snaps0 = st->ptc_steps;
  for (res->steps = 0; res->steps < st->p.maxsteps; res->steps++) {
    PetscInt ptc = st->ptc_steps;
    /* secant predictor along the branch */
    PetscCall(VecWAXPY(du, -1.0, uold2, uold));
    PetscCall(VecCopy(uold, uold2));
    PetscCall(VecCopy(u, uold));
    if (res->steps > 1 || (res->steps == 1 && !m->geo->flat_face)) PetscCall(VecAXPY(u, 1.0, du));
    else if (m->geo->flat_face) PetscCall(FacePredictor(st, dz, u)); /* steps 0, 1: the secant has no history yet (du = 0 at step 1) */
    if (shift && res->steps >= 1 && o.contact) {                     /* step 1: the motion of step 0, on no secant (it has no history yet) */
      const PetscInt nl = (PetscInt)PetscFloorReal((xl - xl_prev) / m->dx + 0.5) - st->p.shift_margin;
      const PetscInt nr = (PetscInt)PetscFloorReal((xr - xr_prev) / m->dx + 0.5) + st->p.shift_margin;
      if (nl > 0 && nr < 0) PetscCall(ShiftPredictor(st, gk, z + dz, 0.5 * (xl + xr), nl, nr, u));
    } else if (shift && near && res->steps == 0 && o.contact && JKRStart(st)) {
      /* near_max, step 0: no motion to go by yet; the continuum JKR branch's
       * db/dz (two JKR states, half-widths b and 0.95 b), 0.7 of it, so that
       * the prediction stays outside the branch's edges (measured at the
       * start: JKR 19.6 cells against 16.3 at R0 = 8). Not from the
       * force-free state (-static_start forcefree), whose first step is
       * not on the receding branch yet: there it ends on another trapped
       * state (R0 = 1: W_static -4.4e-5). */
      PetscReal b = 0.5 * o.w, za, zb, dzdb;
      PetscCall(JKRGuess(st, b, st->sc_u, &za));
      PetscCall(JKRGuess(st, 0.95 * b, st->sc_u, &zb));
      dzdb = (za - zb) / (0.05 * b);
      if (dzdb < 0) {
        const PetscInt n = (PetscInt)PetscFloorReal(0.7 * (dz / -dzdb) / m->dx) - st->p.shift_margin;
        if (n > 0) PetscCall(ShiftPredictor(st, gk, z + dz, 0.5 * (xl + xr), n, -n, u));
      }
    }
    z += dz;
    /* a cap on the minimiser, for the final snap (SeparatedShortcut): twice
     * the most any earlier step needed, and at least 40 */
    st->tao_cap = (st->p.sep_shortcut && res->steps > 1) ? PetscMax(40, 2 * tao_step_max) : 0;
    tao0        = st->tao_its;
    /* arm the final snap's in-solve test (TaoConvergedSlide) for this step */
    st->sc_armed   = (st->p.sep_shortcut && res->steps > 1 && o.contact && !m->geo->flat_face && hmin + z >= m->czm->gc) ? PETSC_TRUE : PETSC_FALSE;
    st->sc_fired   = PETSC_FALSE;
    st->sc_w_k     = o.area;
    st->sc_dw      = PetscMax(A_prev - o.area, m->dA);
    st->sc_w_check = -1;
    PetscCall(SnapStaticSolve(st, z, u, &ok));
    w_cap = -1;
    while (!ok && st->tao_capped && st->tao_its - tao0 < st->tao_maxit) { /* in all at most -static_tao_max_it, as without the cap */
      PetscBool taken;
      PetscCall(SeparatedShortcut(st, z, o.w, w_prev - o.w, &w_cap, u, &taken));
      if (taken) {
        ok                      = PETSC_TRUE;
        res->separated_shortcut = PETSC_TRUE;
      } else PetscCall(SnapStaticSolve(st, z, u, &ok)); /* on from where the minimiser stopped, with the same cap */
    }
    if (st->sc_fired && ok) {
      res->separated_shortcut = PETSC_TRUE;
      res->slide_stopped      = PETSC_TRUE;
    }
    st->sc_armed = PETSC_FALSE;
    st->sc_fired = PETSC_FALSE;
    st->tao_cap  = 0;
    tao_step_max = PetscMax(tao_step_max, st->tao_its - tao0);
    if (!ok) { /* the predictor may have overshot a snap: restart from the last state */
      PetscCall(VecCopy(uold, u));
      PetscCall(SnapStaticSolve(st, z, u, &ok));
    }
    PetscCheck(ok, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g (d = %g) during the pull-off", (double)z,
               (double)(z - z0));
    if (st->ptc_steps > ptc) res->snaps++;
    w_prev = o.w;
    A_prev = o.area;
    PetscCall(Row(st, monitor, z, z0, u, &o));
    if (shift) {
      PetscCall(SnapModelGap(m, z, u, m->g));
      PetscCall(SnapSpectralGather(m->sp, m->g, gk));
      xl_prev = xl;
      xr_prev = xr;
      xl      = o.x_lc;
      xr      = o.x_rc;
    }
    F = o.F;
    W += 0.5 * (F + Fprev) * dz;
    /* a sampled local maximum at zprev: bracket (zprev2, zprev, z) */
    if (Fprev >= Fprev2 && F < Fprev && Fprev > bestF) {
      bestF = Fprev;
      ba    = zprev2;
      bbk   = zprev;
      bc    = z;
      Fbk   = Fprev;
      W_ba  = W - 0.5 * (F + Fprev) * dz - 0.5 * (Fprev + Fprev2) * dz; /* the work up to ba */
      F_ba  = Fprev2;
      PetscCall(VecCopy(uold2, ua));
      PetscCall(VecCopy(uold, ub));
      have = PETSC_TRUE;
    }
    Fprev2 = Fprev;
    zprev2 = zprev;
    Fprev  = F;
    zprev  = z;
    if (o.separated) break;
    /* near_max: past the maximum by stop_drop; the rest of the branch (final
     * snap, separation) is not needed for F_p */
    if (near && have && F < (1.0 - st->p.stop_drop) * bestF) break;
    PetscCheck(z - z0 < dmax, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: not separated after pulling d = %g (-static_dmax); F = %g",
               (double)(z - z0), (double)F);
  }
  PetscCheck(o.separated || near, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED,
             "static solver: not separated after %" PetscInt_FMT " steps (-static_maxsteps)", res->steps);
  res->separated = o.separated;
  res->d_sep     = z - z0;
  o_sep_at_bc    = (o.separated && have && bc == z) ? PETSC_TRUE : PETSC_FALSE;
  if (near && (!have || ba <= z0 || bestF <= res->F_start)) {
    /* the highest sampled maximum is the start itself: F did not rise */
    res->start_past_max = PETSC_TRUE;
    goto done;
  }
  PetscCheck(have, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no force maximum found on the pull-off branch; decrease -static_dz");
  (void)snaps0;
  PetscCall(VecCopy(ua, uold)); /* the state at the bracket's left end, for the fine scan */
  st->phase = "golden section of the maximum";
  PetscCall(GoldenMax(st, ba, bbk, bc, Fbk, ua, ub, ux, ztol, &res->z_at_Fp, &res->Fp_tooth));
  PetscCall(SnapModelObserve(m, res->z_at_Fp, ub, &o));
  if (m->geo->flat_face) {
    /* flat punch: the maximum is the fold where the contact snaps off (no
     * lattice hops before it: the contact keeps its size), so F_p is the
     * highest equilibrium located above, and beyond the fold F = 0 at once.
     * The trapezoid sum of the continuation would add a triangle over the
     * last step (up to F_p dz/2, W/40 at the default step); W is instead the work
     * up to ba plus the trapezoids ba -> bb -> fold, then nothing: the snap
     * does no work under displacement control. */
    res->Fp_envelope  = res->Fp_tooth;
    res->z_envelope   = res->z_at_Fp;
    res->tooth_height = 0;
    if (o_sep_at_bc) { /* separated right after the bracket: the snap-off lies in (z_at_Fp, bc) */
      const PetscReal zm = res->z_at_Fp;
      if (zm >= bbk) W = W_ba + 0.5 * (F_ba + Fbk) * (bbk - ba) + 0.5 * (Fbk + res->Fp_tooth) * (zm - bbk);
      else W = W_ba + 0.5 * (F_ba + res->Fp_tooth) * (zm - ba);
      /* With a cohesive zone that is not small against rho0 the branch goes
       * on past the maximum, falling, to the fold (measured: line punch at
       * E* = 10, l_cz/rho0 = 0.8: 1.7 % of d_max, 2.6 % of W). Bisection
       * for the fold, each trial continued from the last state still on the
       * branch (F >= F_p/2; beyond the fold the solve lands on the separated
       * state, F = 0), and the work along the accepted, increasing points. The
       * fold is located to 1e-3 of the bracket (each trial past it is a snap
       * to the separated state, costly in 2-D); the work it misses is below
       * F_p 1e-3 dz, 3e-5 W at the default step. */
      st->phase = "fold of the flat punch";
      PetscCall(FoldWork(st, zm, bc, res->Fp_tooth, ub, ux, PetscMax(ztol, 1e-3 * (bc - zm)), &W, &res->z_fold));
    } else if (res->separated) {
      /* the branch fell over several steps after the maximum (a zone not
       * small against rho0): replace the last step's trapezoid, from the last
       * state on the branch (uold, at zprev2 with force Fprev2) to the
       * separated one, by the work up to the fold */
      W -= 0.5 * Fprev2 * dz;
      st->phase = "fold of the flat punch";
      PetscCall(FoldWork(st, zprev2, z, Fprev2, uold, ux, PetscMax(ztol, 1e-3 * dz), &W, &res->z_fold));
    }
  } else {
    /* fine-scan window: centred on the tooth top, half-width d_scale/40 (about
     * ten teeth at R0 = 1) whatever the continuation step, so that the
     * parabola sees the same stretch of F(z) for any -static_dz; reached by
     * continuation from the bracket's left end */
    const PetscReal hw = PetscMin(dscale / 40.0, 0.5 * (bc - ba));
    PetscReal       za = PetscMax(ba, res->z_at_Fp - hw);
    PetscBool       ok2;
    for (PetscReal zz = ba + hw / 4; zz < za; zz += hw / 4) {
      PetscCall(SnapStaticSolve(st, zz, uold, &ok2));
      PetscCheck(ok2, PETSC_COMM_WORLD, PETSC_ERR_NOT_CONVERGED, "static solver: no equilibrium at z = %g before the fine scan", (double)zz);
    }
    st->phase = "fine scan of the maximum";
    PetscCall(SawtoothEnvelope(st, za, za + 2 * hw, uold, res));
  }
  res->w_at_Fp = o.w;
  res->b_at_Fp = 0.5 * o.w;
  res->d_max   = res->z_at_Fp - z0;
  res->z0      = z0;
  res->W       = W;
done:
  res->newton_its         = st->newton;
  res->krylov_its         = st->krylov;
  res->newton_failed      = st->newton_failed;
  res->krylov_failed      = st->krylov_failed;
  res->tao_its            = st->tao_its;
  res->tao_krylov         = st->tao_krylov;
  res->scan_predictions   = st->scan_predictions;
  res->golden_predictions = st->golden_predictions;
  PetscCall(PetscFree(gk));
  PetscCall(VecDestroy(&uold));
  PetscCall(VecDestroy(&uold2));
  PetscCall(VecDestroy(&ua));
  PetscCall(VecDestroy(&ub));
  PetscCall(VecDestroy(&ux));
  PetscCall(VecDestroy(&du));
  PetscFunctionReturn(0);
}
