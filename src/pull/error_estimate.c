/* -pull_error_estimate: the relative errors of F_p and W of a pull run at
 * -pull_accuracy EPS, estimated by a second pull at EPS/10 (tolerances by
 * the same rule, 10x tighter) from the same force-free state and consistent
 * initial values (computed once):
 *   Fp_err_est = (F_p - F_p')/F_p',  W_err_est = (W - W')/W',
 * primes for the second pull. The reported F_p and W stay those of the run
 * at EPS; the estimate is of their error, signed like (X - X_true)/X_true.
 * It is good when the second pull's own error is small against the first's
 * (the rule's error falls about 10x per decade of EPS; docs/convergence.md
 * section 7 measures how well the estimate tracks the true error). */
#include "pull_impl.h"
#include <snapoff/integrator.h>
#include <snapoff/spectral.h>
#include <stdio.h>
#include <string.h>

PetscErrorCode SnapPullErrorEstimate(const SnapScene *scene, const SnapPullParams *pp, SnapModel m, PetscReal z0, PetscReal eta, Vec Y0, Vec Yd0,
                                     PetscReal dmax, SnapPullEstimate *est)
{
  SnapScene            sc = *scene;
  SnapPullParams       p  = *pp;
  SnapIntegrator       in;
  SnapDAE              dae;
  struct _p_SnapObsCtx cx;
  SnapObsCtx           c = &cx;
  SnapObsPoint         p0;
  SnapIntegratorStats  is;
  const PetscReal      cpu0 = SnapPullProcessCPU(), pairs0 = SnapSpectralPairs(m->sp);

  PetscFunctionBegin;
  PetscCall(PetscMemzero(est, sizeof(*est)));
  /* what the second pull must not touch: the run's files and stderr */
  sc.output[0]    = 0;
  sc.summary[0]   = 0;
  sc.quiet        = PETSC_TRUE;
  p.energy        = PETSC_FALSE;
  p.snapshots[0]  = 0;
  p.checkpoint[0] = 0;
  p.restart[0]    = 0;
  p.progress      = 0;
  p.step_timing   = PETSC_FALSE;
  p.accuracy      = 0.1 * pp->accuracy;
  est->accuracy   = p.accuracy;
  PetscCall(SnapIntegratorCreate(p.integrator, &in));
  PetscCall(SnapIntegratorSetAccuracy(in, p.accuracy));
  est->rtol = in->rtol;
  PetscCall(SnapDAECreate(m, z0, sc.vp, eta, &dae));
  PetscCall(SnapIntegratorSetUp(in, dae, 0.0, Y0, Yd0, dmax / sc.vp));

  PetscCall(PetscMemzero(c, sizeof(*c)));
  c->mode  = SNAP_OBS_PULL;
  c->scene = &sc;
  c->pp    = &p;
  c->m     = m;
  c->dae   = dae;
  c->in    = in;
  c->vp    = sc.vp;
  c->z0    = z0;
  c->Y0    = Y0;
  c->Yd0   = Yd0;
  PetscCall(SnapPullQuadratureHermite(&p, in, &c->hermite));
  PetscCall(SnapPullObsCtxAlloc(c));
  PetscCall(SnapObserversSetUp(c));
  PetscCall(SnapObsEvalInitial(c, &p0));
  c->end = p0;
  PetscCall(SnapObserversPoint(c, &p0));
  {
    PetscBool failed;
    PetscCall(SnapPullStepLoop(c, p.max_steps, dmax, NULL, NULL, NULL, est->failure, sizeof(est->failure), &failed));
    est->done = (!failed && c->separated) ? PETSC_TRUE : PETSC_FALSE;
  }
  est->Fp = c->Fmax;
  est->W  = c->W;
  if (est->done && !(est->Fp > 0 && est->W > 0)) { /* a relative error needs a nonzero reference */
    est->done = PETSC_FALSE;
    snprintf(est->failure, sizeof(est->failure), "F_p = %g, W = %g of the second pull: no relative error", (double)est->Fp, (double)est->W);
  }
  PetscCall(PetscMemzero(&is, sizeof(is)));
  PetscCall(SnapIntegratorGetStats(in, &is));
  est->steps = (PetscInt)is.steps;
  est->pairs = SnapSpectralPairs(m->sp) - pairs0;
  est->cpu   = SnapPullProcessCPU() - cpu0;
  PetscCall(SnapObserversDestroy(c));
  PetscCall(SnapPullObsCtxFree(c));
  PetscCall(SnapIntegratorDestroy(&in));
  PetscCall(SnapDAEDestroy(&dae));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapPullEstimateSummary(const SnapPullEstimate *est, PetscReal Fp, PetscReal W, SnapSummary s)
{
  PetscFunctionBegin;
  if (!est->done) { /* no estimate rather than a wrong one */
    PetscCall(SnapSummaryString(s, "error_estimate_status", "failed"));
    PetscCall(SnapSummaryString(s, "error_estimate_failure", est->failure));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapSummaryString(s, "error_estimate_status", "done"));
  PetscCall(SnapSummaryReal(s, "Fp_err_est", (Fp - est->Fp) / est->Fp));
  PetscCall(SnapSummaryReal(s, "W_err_est", (W - est->W) / est->W));
  PetscCall(SnapSummaryReal(s, "error_estimate_accuracy", est->accuracy));
  PetscCall(SnapSummaryReal(s, "error_estimate_rtol", est->rtol));
  PetscCall(SnapSummaryReal(s, "error_estimate_Fp", est->Fp));
  PetscCall(SnapSummaryReal(s, "error_estimate_W", est->W));
  PetscCall(SnapSummaryInt(s, "error_estimate_steps", est->steps));
  PetscCall(SnapSummaryReal(s, "error_estimate_fft_pairs", est->pairs));
  PetscCall(SnapSummaryReal(s, "error_estimate_cpu_s", est->cpu));
  PetscFunctionReturn(0);
}
