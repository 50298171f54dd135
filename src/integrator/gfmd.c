/* -integrator gfmd: the explicit Green's-function-molecular-dynamics scheme
 * of the paper (spec section 9), as a fixed-step reference for convergence
 * studies. Derivation, stability conditions and measurements: docs/gfmd.md.
 *
 * Per Fourier mode q != 0, no inertia, the interfacial stress lagged by one
 * step (explicit): sigma_n = V'(g(u_n, z(t_{n+1}))) - <V'>, the drive taken at
 * the new time, the surface at the old state.
 *
 * - variant paper (default): the three-element solid as the single per-mode
 *   relation k(q)(u~ + tau du~/dt) = r~, r = sigma + tau_R dsigma/dt,
 *   k(q) = |q| E0/2, tau_R = tau E0/E1 (tau the creep time), by forward Euler
 *   with the lagged difference quotient for dsigma/dt:
 *     r_n = sigma_n + (tau_R/dt)(sigma_n - sigma_{n-1}),
 *     u_{n+1} = u_n + (dt/tau)(K0^-1 rbar_n - u_n),
 *   rbar the low-pass-filtered r (below). The internal variables of the
 *   DAE's layout are then advanced by their own equation with u frozen at
 *   u_{n+1} (exact exponential): w_{n+1} = w*(u) + (w_n - w*(u)) exp(d dt/tau_i),
 *   w* = -(c/d) u. The regularisation dashpot eta is not part of this form.
 * - variant exponential: the DAE's own equations, force balance solved per
 *   mode with the lagged stress, then the internal variables by the exact
 *   exponential update (the same as above):
 *     (eta/dt + (|q|/2) a) u~_{n+1} = sbar~_n + (eta/dt) u~_n - (|q|/2) sum_i b_i w~_i,n,
 *   for sls_maxwell u~ = (sbar~ + (|q|/2)(E1-E0) v~)/((|q|/2) E1) and
 *   v += (1 - exp(-dt/tau_R))(u - v).
 * Filter (-gfmd_lpf c >= 0, dimensionless): first order low pass of time
 * constant c dt on the right-hand side (r for paper, sigma for exponential),
 *   xbar_n = xbar_{n-1} + (x_n - xbar_{n-1})/(1 + c),  xbar_0 = x_0;
 * c = 0: no filter. Because the time constant is c dt, the filtered scheme is
 * still consistent (first order, lag c dt).
 *
 * Dense output: linear interpolation between the last two states (k = 0),
 * their difference quotient (k = 1). Stats: steps, res_evals = interfacial
 * stress evaluations (one per step); FFT pairs are counted by the model's
 * spectral object (one per step for paper and for exponential with eta = 0,
 * two for exponential with eta > 0). */
#include <snapoff/reduce.h>
#include <snapoff/integrator.h>
#include <snapoff/checkpoint.h>
#include <stdio.h>
#include <string.h>

typedef enum { GFMD_PAPER, GFMD_EXPONENTIAL } GFMDVariant;
static const char *const GFMDVariants[] = {"paper", "exponential", "GFMDVariant", "GFMD_", NULL};

typedef struct {
  /* options */
  GFMDVariant variant;
  PetscReal   dt, lpf, growth;
  PetscInt    osc_steps;
  PetscBool   check;
  /* problem */
  SnapDAE      dae;
  SnapModel    m;
  SnapRheology rh;
  PetscInt     nb, nl, N;
  PetscReal    eta, tau, tauR, tstop;
  /* state */
  PetscReal  t, tprev;
  PetscBool  started;
  Vec        Y, Yprev;              /* states at t and tprev */
  Vec        bu, bw[SNAP_MAX_ARMS]; /* block views of Y */
  Vec        sig, sigprev, xbar;    /* lagged stress, its predecessor, filtered rhs */
  Vec        work, work2, du, duprev;
  PetscReal *minv, *mb; /* multipliers */
  PetscReal  dumax_prev;
  PetscInt   nosc;
  PetscReal  oscgrowth; /* growth of max|du| over the current run of sign-alternating, growing steps */
  PetscReal  gamma0;    /* largest gain V''/(|q| E1/2) at the initial state */
  /* counters */
  PetscInt64 steps, res_evals;
} GFMDData;

static PetscErrorCode PlaceBlocks(GFMDData *d, Vec Y, PetscScalar **a)
{
  PetscFunctionBegin;
  PetscCall(VecGetArray(Y, a));
  PetscCall(VecPlaceArray(d->bu, *a));
  for (PetscInt i = 0; i < d->nb - 1; i++) PetscCall(VecPlaceArray(d->bw[i], *a + (i + 1) * d->nl));
  PetscFunctionReturn(0);
}

static PetscErrorCode ResetBlocks(GFMDData *d, Vec Y, PetscScalar **a)
{
  PetscFunctionBegin;
  PetscCall(VecResetArray(d->bu));
  for (PetscInt i = 0; i < d->nb - 1; i++) PetscCall(VecResetArray(d->bw[i]));
  PetscCall(VecRestoreArray(Y, a));
  PetscFunctionReturn(0);
}

/* sig = V'(g(u, z(t))) - <V'> (q != 0 part of the interfacial stress) */
static PetscErrorCode InterfacialStress(GFMDData *d, PetscReal t, Vec u, Vec sig)
{
  PetscScalar s;

  PetscFunctionBegin;
  PetscCall(SnapModelInterface(d->m, SnapDAEHeight(d->dae, t), u));
  PetscCall(VecCopy(d->m->s, sig));
  PetscCall(VecSum(sig, &s));
  PetscCall(VecShift(sig, -PetscRealPart(s) / (PetscReal)d->N));
  d->res_evals++;
  PetscFunctionReturn(0);
}

/* Largest eigenvalue gamma of A x = K_E1^-1 (V'' x - <V'' x>) on mean-free
 * fields, V'' at the state u (power iteration; A is similar to a symmetric
 * operator, so gamma is real; its dominant eigenvalue is the positive one of
 * the compressed zone when the relaxed state is statically stable). */
static PetscErrorCode GainEstimate(GFMDData *d, Vec u, PetscReal z, PetscReal *gamma)
{
  PetscInt         nm = SnapSpectralNumModes(d->m->sp);
  const PetscReal *q  = SnapSpectralAbsQ(d->m->sp);
  PetscReal       *mult, nrm, lam = 0;
  Vec              x = d->work, y = d->work2, c = d->du;
  PetscScalar      mean, dot;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(nm, &mult));
  for (PetscInt k = 0; k < nm; k++) mult[k] = k == SnapSpectralMeanMode(d->m->sp) ? 0.0 : 1.0 / (0.5 * q[k] * d->rh->a);
  PetscCall(SnapModelInterface(d->m, z, u));
  PetscCall(VecCopy(d->m->c, c));
  /* start: V'' itself, mean-free (weights the interacting zone), plus a ramp */
  PetscCall(VecCopy(c, x));
  PetscCall(VecAXPY(x, 1e-3, d->m->x));
  for (PetscInt it = 0; it < 200; it++) {
    PetscCall(VecSum(x, &mean));
    PetscCall(VecShift(x, -PetscRealPart(mean) / (PetscReal)d->N));
    PetscCall(VecNorm(x, NORM_2, &nrm));
    if (nrm == 0) break;
    PetscCall(VecScale(x, 1.0 / nrm));
    PetscCall(VecPointwiseMult(y, c, x));
    PetscCall(SnapSpectralApply(d->m->sp, mult, y, y));
    PetscCall(VecDot(y, x, &dot));
    lam = PetscRealPart(dot); /* Rayleigh-type estimate (x unit, mean-free) */
    PetscCall(VecNorm(y, NORM_2, &nrm));
    if (lam < 0) lam = -nrm;
    else lam = nrm;
    PetscCall(VecCopy(y, x));
  }
  PetscCall(PetscFree(mult));
  *gamma = lam;
  PetscFunctionReturn(0);
}

static PetscErrorCode SetUp_GFMD(SnapIntegrator in, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop)
{
  GFMDData        *d    = (GFMDData *)in->data;
  SnapModel        m    = SnapDAEModel(dae);
  SnapRheology     rh   = m->rheo;
  MPI_Comm         comm = PETSC_COMM_WORLD;
  const PetscReal *q;
  PetscInt         nm;

  PetscFunctionBegin;
  (void)Ydot0;
  /* the scheme is written for the three-element solid: one relaxation and one creep time (a capability, not a list of names) */
  PetscCheck(SnapRheologyIsStandardSolid(rh) && SnapRheologyNumInternal(rh) <= in->caps.max_internal, comm, PETSC_ERR_USER,
             "-integrator gfmd: rheology '%s' has %" PetscInt_FMT
             " internal variables; the GFMD scheme needs the three-element solid, at most one (elastic, sls_maxwell, sls_kelvin, a one-arm prony)",
             rh->type, SnapRheologyNumInternal(rh));
  d->dae   = dae;
  d->m     = m;
  d->rh    = rh;
  d->nb    = 1 + rh->m;
  d->nl    = m->nlocal;
  d->N     = m->N;
  d->eta   = SnapDAEEta(dae);
  d->tstop = tstop;
  /* relaxation time at fixed u and creep time of the standard solid */
  d->tauR = rh->m > 0 ? SnapRheologyRelaxationTime(rh, 0) : 0;
  d->tau  = rh->m > 0 ? d->tauR * rh->E_instant / rh->E_relaxed : 0;
  if (d->dt == 0) d->dt = 1e-2 * SnapDAETimeScale(dae);
  if (d->variant == GFMD_PAPER && rh->m > 0) {
    /* forward Euler on the relaxation: beyond dt = 2 tau even the unloaded
     * modes diverge (docs/gfmd.md, "Stability") */
    PetscCheck(d->dt < 2 * d->tau, comm, PETSC_ERR_USER,
               "option -gfmd_dt: value %g is not allowed with -gfmd_variant paper; the stable range is 0 < dt < 2 tau = %g (forward Euler on the "
               "creep time; the cohesive feedback narrows it further, docs/gfmd.md)",
               (double)d->dt, (double)(2 * d->tau));
  }
  PetscCall(VecDuplicate(Y0, &d->Y));
  PetscCall(VecDuplicate(Y0, &d->Yprev));
  PetscCall(VecCopy(Y0, d->Y));
  PetscCall(VecCopy(Y0, d->Yprev));
  PetscCall(VecCreateMPIWithArray(comm, 1, d->nl, d->N, NULL, &d->bu));
  PetscCall(SnapReduceAttach(d->bu)); /* rank-independent sums (src/reduce.c) */
  for (PetscInt i = 0; i < d->nb - 1; i++) {
    PetscCall(VecCreateMPIWithArray(comm, 1, d->nl, d->N, NULL, &d->bw[i]));
    PetscCall(SnapReduceAttach(d->bw[i]));
  }
  PetscCall(SnapModelCreateVec(m, &d->sig));
  PetscCall(VecDuplicate(d->sig, &d->sigprev));
  PetscCall(VecDuplicate(d->sig, &d->xbar));
  PetscCall(VecDuplicate(d->sig, &d->work));
  PetscCall(VecDuplicate(d->sig, &d->work2));
  PetscCall(VecDuplicate(d->sig, &d->du));
  PetscCall(VecDuplicate(d->sig, &d->duprev));
  nm = SnapSpectralNumModes(m->sp);
  q  = SnapSpectralAbsQ(m->sp);
  PetscCall(PetscMalloc2(nm, &d->minv, nm, &d->mb));
  for (PetscInt k = 0; k < nm; k++) {
    if (k == SnapSpectralMeanMode(m->sp)) { /* the mean of u stays 0 */
      d->minv[k] = 0;
      d->mb[k]   = 0;
    } else if (d->variant == GFMD_PAPER) {
      d->minv[k] = 1.0 / (0.5 * q[k] * rh->E_relaxed); /* K0^-1 */
      d->mb[k]   = 0;
    } else {
      const PetscReal den = d->eta / d->dt + 0.5 * q[k] * rh->a;
      d->minv[k]          = 1.0 / den;
      d->mb[k]            = 0.5 * q[k] / den;
    }
  }
  {
    Vec u0;
    PetscCall(SnapDAEGetU(dae, Y0, &u0));
    PetscCall(GainEstimate(d, u0, SnapDAEHeight(dae, t0), &d->gamma0));
    PetscCall(SnapDAERestoreU(dae, Y0, &u0));
  }
  {
    /* linear stability (docs/gfmd.md): paper gamma < (1 + 2 lpf)/(1 + dt/(2 tau_R)),
     * exponential (sufficient) gamma < 1 + 2 lpf */
    const PetscReal fac = (d->variant == GFMD_PAPER && d->tauR > 0) ? 1 + d->dt / (2 * d->tauR) : 1;
    const PetscReal lim = (1 + 2 * d->lpf) / fac;
    PetscCall(PetscInfo(NULL, "-integrator gfmd: gain gamma = max V''/(|q| E1/2) at t0 = %g, limit %g\n", (double)d->gamma0, (double)lim));
    if (d->check && d->gamma0 >= lim) {
      const PetscReal lpfmin = 0.5 * (d->gamma0 * fac - 1);
      if (d->variant == GFMD_PAPER && d->gamma0 < 1 + 2 * d->lpf)
        SETERRQ(comm, PETSC_ERR_USER,
                "option -gfmd_dt: value %g is not allowed here; the explicit scheme is linearly stable for gain gamma = %g (V'' against |q| E1/2 "
                "at t = 0) only for dt < 2 tau_R ((1 + 2 lpf)/gamma - 1) = %g (or -gfmd_lpf > %g; -gfmd_check 0 skips this check)",
                (double)d->dt, (double)d->gamma0, (double)(2 * d->tauR * ((1 + 2 * d->lpf) / d->gamma0 - 1)), (double)lpfmin);
      SETERRQ(comm, PETSC_ERR_USER,
              "option -gfmd_lpf: value %g is not allowed here; the explicit scheme is linearly stable for gain gamma = %g (V'' against |q| E1/2 at "
              "t = 0, dt = %g) only for lpf > %g (-gfmd_check 0 skips this check)",
              (double)d->lpf, (double)d->gamma0, (double)d->dt, (double)lpfmin);
    }
  }
  d->t         = t0;
  d->tprev     = t0;
  d->started   = PETSC_FALSE;
  d->oscgrowth = 1;
  d->nosc      = 0;
  PetscCall(PetscInfo(NULL, "-integrator gfmd: variant %s, dt %g, lpf %g, tau %g, tau_R %g, eta %g\n", GFMDVariants[d->variant], (double)d->dt,
                      (double)d->lpf, (double)d->tau, (double)d->tauR, (double)d->eta));
  PetscFunctionReturn(0);
}

/* Checkpoint: the whole state of the explicit scheme (the two states, the
 * lagged and filtered stresses, the last increment, the oscillation monitor):
 * a restarted run takes the same steps and gives the same numbers. */
static PetscErrorCode Checkpoint_GFMD(SnapIntegrator in, SnapCheckpoint ck)
{
  GFMDData *d = (GFMDData *)in->data;
  struct {
    PetscReal t, tprev, dumax_prev, oscgrowth;
    PetscInt  nosc;
    PetscBool started;
  } sc;

  PetscFunctionBegin;
  sc.t          = d->t;
  sc.tprev      = d->tprev;
  sc.dumax_prev = d->dumax_prev;
  sc.oscgrowth  = d->oscgrowth;
  sc.nosc       = d->nosc;
  sc.started    = d->started;
  PetscCall(SnapCheckpointBytes(ck, "integrator.gfmd", sizeof(sc), &sc));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.Y", d->Y));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.Yprev", d->Yprev));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.sig", d->sig));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.sigprev", d->sigprev));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.xbar", d->xbar));
  PetscCall(SnapCheckpointVec(ck, "integrator.gfmd.duprev", d->duprev));
  if (SnapCheckpointLoading(ck)) {
    d->t          = sc.t;
    d->tprev      = sc.tprev;
    d->dumax_prev = sc.dumax_prev;
    d->oscgrowth  = sc.oscgrowth;
    d->nosc       = sc.nosc;
    d->started    = sc.started;
    d->steps      = 0; /* counted on from the checkpoint's (SnapIntegratorCheckpoint) */
    d->res_evals  = 0;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Step_GFMD(SnapIntegrator in, SnapStepInfo *info)
{
  GFMDData    *d  = (GFMDData *)in->data;
  SnapRheology rh = d->rh;
  PetscReal    h = d->dt, tnew, beta = 1.0 / (1.0 + d->lpf), dumax, osc;
  PetscScalar *a, dot;

  PetscFunctionBegin;
  if (d->t >= d->tstop) {
    info->failed = PETSC_TRUE;
    info->t = info->t_prev = d->t;
    snprintf(info->reason, sizeof(info->reason), "-integrator gfmd: stop time %g reached", (double)d->tstop);
    PetscFunctionReturn(0);
  }
  if (d->t + h > d->tstop) h = d->tstop - d->t;
  tnew = d->t + h;
  PetscCall(VecCopy(d->Y, d->Yprev));
  PetscCall(PlaceBlocks(d, d->Y, &a));
  /* lagged interfacial stress: surface at t_n, drive at t_{n+1} */
  PetscCall(InterfacialStress(d, tnew, d->bu, d->sig));
  if (!d->started) PetscCall(VecCopy(d->sig, d->sigprev));
  PetscCall(VecCopy(d->bu, d->du)); /* u_n */
  if (d->variant == GFMD_PAPER) {
    /* r = sigma + (tau_R/h)(sigma - sigma_prev) */
    PetscCall(VecWAXPY(d->work, -1.0, d->sigprev, d->sig));
    PetscCall(VecAYPX(d->work, d->tauR / h, d->sig));
    if (!d->started) PetscCall(VecCopy(d->work, d->xbar));
    else PetscCall(VecAXPBY(d->xbar, beta, 1.0 - beta, d->work));
    if (rh->m > 0) {
      /* u += (h/tau)(K0^-1 rbar - u) */
      PetscCall(SnapSpectralApply(d->m->sp, d->minv, d->xbar, d->work));
      PetscCall(VecAXPBY(d->bu, h / d->tau, 1.0 - h / d->tau, d->work));
    } else PetscCall(SnapSpectralApply(d->m->sp, d->minv, d->xbar, d->bu)); /* elastic: K0 u = rbar */
  } else {
    PetscScalar mean;
    if (!d->started) PetscCall(VecCopy(d->sig, d->xbar));
    else PetscCall(VecAXPBY(d->xbar, beta, 1.0 - beta, d->sig));
    /* (eta/h + K a) u = sbar + (eta/h) u_n - K sum b_i w_i */
    PetscCall(VecSet(d->work2, 0.0));
    for (PetscInt i = 0; i < rh->m; i++) PetscCall(VecAXPY(d->work2, rh->b[i], d->bw[i]));
    if (d->eta > 0) {
      PetscCall(VecWAXPY(d->work, d->eta / h, d->bu, d->xbar));
      PetscCall(SnapSpectralApply(d->m->sp, d->minv, d->work, d->bu));
      if (rh->m > 0) {
        PetscCall(SnapSpectralApply(d->m->sp, d->mb, d->work2, d->work));
        PetscCall(VecAXPY(d->bu, -1.0, d->work));
      }
    } else {
      /* K/(K a) acts as (x - <x>)/a: no transform needed for the w part */
      PetscCall(SnapSpectralApply(d->m->sp, d->minv, d->xbar, d->bu));
      PetscCall(VecSum(d->work2, &mean));
      PetscCall(VecShift(d->work2, -PetscRealPart(mean) / (PetscReal)d->N));
      PetscCall(VecAXPY(d->bu, -1.0 / rh->a, d->work2));
    }
  }
  /* internal variables: tau_i dw/dt = c u + d w with u frozen at u_{n+1} */
  for (PetscInt i = 0; i < rh->m; i++) {
    const PetscReal e = PetscExpReal(rh->d[i] * h / rh->tau[i]), weq = -rh->c[i] / rh->d[i];
    /* w = weq u + (w - weq u) e = e w + (1 - e) weq u */
    PetscCall(VecAXPBY(d->bw[i], (1.0 - e) * weq, e, d->bu));
  }
  /* instability monitor: du = u_{n+1} - u_n */
  PetscCall(VecAYPX(d->du, -1.0, d->bu));
  PetscCall(ResetBlocks(d, d->Y, &a));
  PetscCall(VecNorm(d->du, NORM_INFINITY, &dumax));
  PetscCall(VecCopy(d->sig, d->sigprev));
  /* oscillation: du_n against du_{n-1} */
  osc = 0;
  if (d->started && d->dumax_prev > 0) {
    PetscCall(VecDot(d->du, d->duprev, &dot));
    osc = PetscRealPart(dot);
  }
  {
    const PetscReal floor = 1e-6 * d->m->czm->gc;
    const PetscBool alt   = (PetscBool)(osc < 0 && dumax > d->dumax_prev && dumax > floor);
    d->nosc               = alt ? d->nosc + 1 : 0;
    d->oscgrowth          = alt ? d->oscgrowth * dumax / d->dumax_prev : 1;
    /* the growth criterion needs two consecutive alternations: a single sign
     * flip with a large jump happens in the first steps of a stable run
     * (start-up transient of the filter), an instability keeps alternating */
    if (d->started && dumax > floor && ((d->nosc >= 2 && d->oscgrowth > d->growth) || d->nosc >= d->osc_steps)) {
      info->failed = PETSC_TRUE;
      info->t = info->t_prev = d->t;
      snprintf(info->reason, sizeof(info->reason),
               "-integrator gfmd: explicit scheme unstable at t = %.10g (max|u_n+1 - u_n| = %g after %g, sign-alternating%s): the lagged cohesive "
               "stiffness exceeds the instantaneous one of a mode; reduce -gfmd_dt or raise -gfmd_lpf (stable for max V'' < (|q_min| E1/2)(1 + "
               "2 lpf)/(1 + dt/(2 tau_R)) for paper; docs/gfmd.md)",
               (double)tnew, (double)dumax, (double)d->dumax_prev, d->nosc >= d->osc_steps ? ", growing for -gfmd_osc_steps steps" : "");
      PetscCall(VecCopy(d->Yprev, d->Y));
      PetscFunctionReturn(0);
    }
  }
  PetscCall(VecCopy(d->du, d->duprev));
  d->dumax_prev = dumax;
  d->started    = PETSC_TRUE;
  d->tprev      = d->t;
  d->t          = tnew;
  d->steps++;
  info->t_prev = d->tprev;
  info->t      = d->t;
  info->h      = h;
  info->order  = 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode Interpolate_GFMD(SnapIntegrator in, PetscReal t, PetscInt k, Vec out)
{
  GFMDData *d = (GFMDData *)in->data;
  PetscReal h = d->t - d->tprev, th;

  PetscFunctionBegin;
  PetscCheck(d->steps > 0 && h > 0, PETSC_COMM_WORLD, PETSC_ERR_ORDER, "-integrator gfmd: no step taken yet, no dense output");
  PetscCheck(k == 0 || k == 1, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE,
             "-integrator gfmd: derivative order %" PetscInt_FMT " not available (0 or 1)", k);
  if (k == 0) {
    th = (t - d->tprev) / h;
    PetscCall(VecAXPBYPCZ(out, 1.0 - th, th, 0.0, d->Yprev, d->Y));
  } else PetscCall(VecAXPBYPCZ(out, -1.0 / h, 1.0 / h, 0.0, d->Yprev, d->Y));
  PetscFunctionReturn(0);
}

static PetscErrorCode GetStats_GFMD(SnapIntegrator in, SnapIntegratorStats *s)
{
  GFMDData *d = (GFMDData *)in->data;

  PetscFunctionBegin;
  s->steps     = d->steps;
  s->res_evals = d->res_evals;
  PetscFunctionReturn(0);
}

static PetscErrorCode Destroy_GFMD(SnapIntegrator in)
{
  GFMDData *d = (GFMDData *)in->data;

  PetscFunctionBegin;
  PetscCall(VecDestroy(&d->Y));
  PetscCall(VecDestroy(&d->Yprev));
  PetscCall(VecDestroy(&d->bu));
  for (PetscInt i = 0; i < SNAP_MAX_ARMS; i++) PetscCall(VecDestroy(&d->bw[i]));
  PetscCall(VecDestroy(&d->sig));
  PetscCall(VecDestroy(&d->sigprev));
  PetscCall(VecDestroy(&d->xbar));
  PetscCall(VecDestroy(&d->work));
  PetscCall(VecDestroy(&d->work2));
  PetscCall(VecDestroy(&d->du));
  PetscCall(VecDestroy(&d->duprev));
  PetscCall(PetscFree2(d->minv, d->mb));
  PetscCall(PetscFree(in->data));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorCreate_GFMD(SnapIntegrator in)
{
  GFMDData *d;
  MPI_Comm  comm = PETSC_COMM_WORLD;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  d->variant   = GFMD_PAPER;
  d->dt        = 0;
  d->lpf       = 0;
  d->growth    = 10;
  d->osc_steps = 5;
  d->check     = PETSC_TRUE;
  PetscOptionsBegin(comm, NULL,
                    "Explicit GFMD integrator (-integrator gfmd): the paper's fixed-step scheme with lagged interfacial stress (docs/gfmd.md)", NULL);
  PetscCall(PetscOptionsEnum("-gfmd_variant",
                             "paper: k(q)(u + tau du/dt) = sigma + tau_R dsigma/dt by forward Euler, filtered; exponential: force balance per mode "
                             "with the lagged stress, internal variables by the exact exponential update",
                             "", GFMDVariants, (PetscEnum)d->variant, (PetscEnum *)&d->variant, NULL));
  PetscCall(
      PetscOptionsReal("-gfmd_dt", "Fixed time step [time]; 0: 1e-2 of the shortest physical time scale min(gc/vp, tau_R)", "", d->dt, &d->dt, NULL));
  PetscCall(PetscOptionsReal("-gfmd_lpf",
                             "Low-pass filter of the right-hand side: time constant lpf*dt, i.e. xbar += (x - xbar)/(1 + lpf) per step "
                             "[dimensionless]; 0: no filter",
                             "", d->lpf, &d->lpf, NULL));
  PetscCall(PetscOptionsReal("-gfmd_growth",
                             "Stop as unstable when max|u_n+1 - u_n| grows by more than this factor over two or more consecutive sign-alternating "
                             "steps [dimensionless]",
                             "", d->growth, &d->growth, NULL));
  PetscCall(PetscOptionsInt("-gfmd_osc_steps", "Stop as unstable after this many consecutive sign-alternating, growing steps", "", d->osc_steps,
                            &d->osc_steps, NULL));
  PetscCall(PetscOptionsBool("-gfmd_check",
                             "At set-up, estimate the largest gain gamma of the lagged cohesive stiffness V'' against the instantaneous one "
                             "|q| E1/2 (power iteration) and refuse dt and lpf outside the linear stability range (docs/gfmd.md)",
                             "", d->check, &d->check, NULL));
  PetscOptionsEnd();
  PetscCheck(d->dt >= 0, comm, PETSC_ERR_USER, "option -gfmd_dt: value %g is not allowed; must be > 0 (0 = automatic)", (double)d->dt);
  PetscCheck(d->lpf >= 0, comm, PETSC_ERR_USER, "option -gfmd_lpf: value %g is not allowed; must be >= 0 (0 = no filter)", (double)d->lpf);
  PetscCheck(d->growth > 1, comm, PETSC_ERR_USER, "option -gfmd_growth: value %g is not allowed; must be > 1", (double)d->growth);
  PetscCheck(d->osc_steps >= 2, comm, PETSC_ERR_USER, "option -gfmd_osc_steps: value %" PetscInt_FMT " is not allowed; must be >= 2", d->osc_steps);
  in->caps.adaptive      = PETSC_FALSE;
  in->caps.max_internal  = 1; /* SnapRheologyIsStandardSolid, checked at set-up */
  in->caps.petsc_solvers = PETSC_FALSE;
  in->caps.dense_order   = 1;
  in->data               = d;
  in->rtol               = 0;
  in->ops.setup          = SetUp_GFMD;
  in->ops.step           = Step_GFMD;
  in->ops.interpolate    = Interpolate_GFMD;
  in->ops.getstats       = GetStats_GFMD;
  in->ops.checkpoint     = Checkpoint_GFMD;
  in->ops.destroy        = Destroy_GFMD;
  PetscFunctionReturn(0);
}
