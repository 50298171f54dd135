/* Events of a pull-off: three observers.
 *
 * "fmax": the force maximum F_p. Candidates are the step ends; where dF/dt
 *   changes sign inside a step, the step reaches within 2 % of the best
 *   maximum so far and the cubic Hermite interpolant of F on the step (F and
 *   the exact dF/dt at its ends) rises above the best maximum less a margin
 *   (5 % of the step's variation of F), a golden-section search on the
 *   interpolated F(t) of that step, to 1e-5 of the step. At v_p = 1e-3 F(t)
 *   ripples near its maximum (the tips' lattice hops): a search in every
 *   ripple cost 4300 dense-output evaluations, 1.5 per step. F(t) inside a
 *   step is not unimodal (a point crossing g_c is a kink, a lattice hop a
 *   dip): a root search on dF/dt, tried, converged to the lower of two
 *   maxima of one step (F_p 3e-5 low at v_p = 0.1); the golden section
 *   finds the higher there. Summary: Fp, t_max, d_max, the tips, width and crack speed there,
 *   sigma_c w (sphere: the contact radius and area there too).
 * "rupture": final rupture, the most negative dF/dd at the step ends and the
 *   Gauss nodes (-pull_quadrature gauss3), or at the step ends and, where the
 *   cubic Hermite interpolant of F(t) on a step (F and dF/dt at its ends)
 *   has its steepest descent inside the step and steeper than the best so
 *   far, at that time (hermite: one evaluation in the few steps of the final
 *   rupture), dF/dt = dx sum V''(g) (vp - du/dt) (exact, no differencing).
 *   Column dF_dd. Summary: t_rup, d_rup, dFdd_rup, F_rup.
 * "separation": complete separation (every g >= gc, F = 0 exactly), found by
 *   the driver (it ends the run) by a bracketed root search on
 *   gmin(t) - gc inside the step. Column gmin. Summary: t_sep, d_sep.
 * With -pull_snapshots, fmax and rupture copy the state of each new
 * candidate into ctx->Ymax, ctx->Yrup (for the "snapshots" observer). The
 * static continuation reports its maximum itself (src/static/solver.c:
 * golden section on the branch and the saw-tooth envelope), so these are
 * pull only. */
#include <snapoff/observer.h>
#include <snapoff/checkpoint.h>

/* ------------------------------------------------------------------ fmax */
typedef struct {
  SnapObsPoint max;
} FMaxData;

static PetscErrorCode SetUp_Pull(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  PetscFunctionBegin;
  (void)o;
  *active = ctx->mode == SNAP_OBS_PULL ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

static PetscErrorCode MaxCandidate(SnapObsCtx ctx, FMaxData *d, SnapObsPoint *p, PetscBool init)
{
  PetscFunctionBegin;
  if (!init && !(p->F > d->max.F)) PetscFunctionReturn(0);
  PetscCall(SnapObsTips(ctx, p));
  d->max    = *p;
  ctx->Fmax = p->F;
  if (ctx->Ymax) {
    PetscCall(SnapObsLoad(ctx, p));
    PetscCall(VecCopy(ctx->Y, ctx->Ymax));
    ctx->t_Ymax = p->t;
    ctx->n_Ymax = ctx->n;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Point_FMax(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  FMaxData *d = (FMaxData *)o->data;

  PetscFunctionBegin;
  if (p->kind == SNAP_POINT_INIT) {
    PetscCall(MaxCandidate(ctx, d, p, PETSC_TRUE));
  } else if (p->kind == SNAP_POINT_END) PetscCall(MaxCandidate(ctx, d, p, PETSC_FALSE));
  PetscFunctionReturn(0);
}

#define GOLDEN 0.6180339887498949

/* One golden-section step on the bracket [a, b] with interior points x1 < x2
 * (F values in r1, r2; F at the ends in Fa, Fb): the bracket shrinks toward
 * the better interior point and one new light evaluation fills the gap. */
static PetscErrorCode GoldenStep(SnapObsCtx c, PetscReal *a, PetscReal *b, PetscReal *Fa, PetscReal *Fb, PetscReal *x1, PetscReal *x2,
                                 SnapObsPoint *r1, SnapObsPoint *r2)
{
  PetscFunctionBegin;
  if (r1->F >= r2->F) {
    *b  = *x2;
    *Fb = r2->F;
    *x2 = *x1;
    *r2 = *r1;
    *x1 = *b - GOLDEN * (*b - *a);
    PetscCall(SnapObsEvalLight(c, *x1, r1));
  } else {
    *a  = *x1;
    *Fa = r1->F;
    *x1 = *x2;
    *r1 = *r2;
    *x2 = *a + GOLDEN * (*b - *a);
    PetscCall(SnapObsEvalLight(c, *x2, r2));
  }
  PetscFunctionReturn(0);
}

/* Search for the maximum of F(t) on [a, b] (dense output; Fa, Fb: F at the
 * ends): light evaluations (F only, bit-identical) inside, the full one at
 * the point found. Golden section until the bracket is 1e-2 of the step:
 * that phase chooses among the maxima of a step that is not unimodal (kinks
 * where a point crosses g_c, dips at lattice hops), as the golden section to
 * the end did. Then, where the best point lies inside its bracket (a local
 * maximum at that scale), successive parabolic interpolation through the
 * bracketing triple, to 1e-5 of the step: on the smooth cap of a maximum it
 * converges in 2-4 evaluations where the golden section needed 14 more
 * (24 evaluations per search before session 11; R0 = 64, v_p = 0.01 made
 * 6477 light evaluations in 4436 steps, ~10 % of the run). */
static PetscErrorCode GoldenMax(SnapObsCtx c, PetscReal a, PetscReal b, PetscReal Fa, PetscReal Fb, SnapObsPoint *best)
{
  const PetscReal tol = 1e-5 * (b - a), tolg = 1e-2 * (b - a);
  PetscReal       x1 = b - GOLDEN * (b - a), x2 = a + GOLDEN * (b - a), xm;
  SnapObsPoint    r1, r2;

  PetscFunctionBegin;
  PetscCall(SnapObsEvalLight(c, x1, &r1));
  PetscCall(SnapObsEvalLight(c, x2, &r2));
  while (b - a > tolg) PetscCall(GoldenStep(c, &a, &b, &Fa, &Fb, &x1, &x2, &r1, &r2));
  {
    /* the bracketing triple around the better interior point */
    PetscReal xl, xr, Fl, Fm, Fr;
    if (r1.F >= r2.F) {
      xl = a, Fl = Fa, xm = x1, Fm = r1.F, xr = x2, Fr = r2.F;
    } else {
      xl = x1, Fl = r1.F, xm = x2, Fm = r2.F, xr = b, Fr = Fb;
    }
    if (Fm >= Fl && Fm >= Fr) {
      for (PetscInt it = 0; it < 20 && xr - xl > tol; it++) {
        const PetscReal p = (xm - xl) * (Fm - Fr), q = (xm - xr) * (Fm - Fl), den = 2 * (p - q);
        PetscReal       u = den != 0 ? xm - ((xm - xl) * p - (xm - xr) * q) / den : xm;
        SnapObsPoint    ru;
        PetscBool       done;
        /* safeguards: inside the bracket, at least tol/2 from its ends and from xm */
        if (!(u > xl + 0.5 * tol && u < xr - 0.5 * tol)) u = (xm - xl > xr - xm) ? 0.5 * (xl + xm) : 0.5 * (xm + xr);
        done = PetscAbsReal(u - xm) < 0.5 * tol ? PETSC_TRUE : PETSC_FALSE; /* the vertex is xm to the tolerance */
        if (done) u = (xm - xl > xr - xm) ? xm - 0.5 * tol : xm + 0.5 * tol;
        PetscCall(SnapObsEvalLight(c, u, &ru));
        if (u > xm) {
          if (ru.F >= Fm) xl = xm, Fl = Fm, xm = u, Fm = ru.F;
          else xr = u, Fr = ru.F;
        } else {
          if (ru.F >= Fm) xr = xm, Fr = Fm, xm = u, Fm = ru.F;
          else xl = u, Fl = ru.F;
        }
        if (done) break;
      }
      PetscCall(SnapObsEval(c, xm, SNAP_POINT_OTHER, best));
      PetscFunctionReturn(0);
    }
  }
  /* the best point at an end of its bracket: the golden section to the end */
  while (b - a > tol) PetscCall(GoldenStep(c, &a, &b, &Fa, &Fb, &x1, &x2, &r1, &r2));
  PetscCall(SnapObsEval(c, 0.5 * (a + b), SNAP_POINT_OTHER, best));
  PetscFunctionReturn(0);
}

/* The cubic Hermite interpolant p(s) of F on a step of size h, s in [0, 1]
 * (F and dF/dt at its ends; G = h dF/dt): its derivative
 *   p'(s) = (6 s^2 - 6 s)(F0 - F1) + (3 s^2 - 4 s + 1) G0 + (3 s^2 - 2 s) G1
 *         = qa s^2 + qb s + qc. */
typedef struct {
  PetscReal F0, G0, F1, G1, qa, qb, qc;
} Cubic;

static Cubic CubicOfStep(PetscReal h, PetscReal F0, PetscReal dF0, PetscReal F1, PetscReal dF1)
{
  Cubic           c = {F0, dF0 * h, F1, dF1 * h, 0, 0, 0};
  const PetscReal D = F0 - F1;

  c.qa = 6 * D + 3 * (c.G0 + c.G1);
  c.qb = -6 * D - 4 * c.G0 - 2 * c.G1;
  c.qc = c.G0;
  return c;
}

/* The largest value of the cubic Hermite interpolant of F on a step of size h. */
static PetscReal CubicMax(PetscReal h, PetscReal F0, PetscReal dF0, PetscReal F1, PetscReal dF1)
{
  const Cubic     cu = CubicOfStep(h, F0, dF0, F1, dF1);
  const PetscReal qa = cu.qa, qb = cu.qb, qc = cu.qc, G0 = cu.G0, G1 = cu.G1;
  PetscReal       best = PetscMax(F0, F1), roots[2];
  PetscInt        nr   = 0;

  if (qa != 0) {
    const PetscReal disc = qb * qb - 4 * qa * qc;
    if (disc >= 0) {
      roots[nr++] = (-qb + PetscSqrtReal(disc)) / (2 * qa);
      roots[nr++] = (-qb - PetscSqrtReal(disc)) / (2 * qa);
    }
  } else if (qb != 0) roots[nr++] = -qc / qb;
  for (PetscInt k = 0; k < nr; k++) {
    const PetscReal s = roots[k];
    if (s > 0 && s < 1) {
      const PetscReal h00 = (1 + 2 * s) * (1 - s) * (1 - s), h10 = s * (1 - s) * (1 - s), h01 = s * s * (3 - 2 * s), h11 = s * s * (s - 1);
      best = PetscMax(best, h00 * F0 + h10 * G0 + h01 * F1 + h11 * G1);
    }
  }
  return best;
}

static PetscErrorCode Step_FMax(SnapObserver o, SnapObsCtx ctx)
{
  FMaxData     *d = (FMaxData *)o->data;
  SnapObsPoint *e = &ctx->end;

  PetscFunctionBegin;
  if (ctx->start.dFdt > 0 && e->dFdt <= 0 && PetscMax(ctx->start.F, e->F) >= 0.98 * d->max.F) {
    const PetscReal h      = ctx->si.t - ctx->t_prev;
    const PetscReal margin = 0.05 * (PetscAbsReal(e->F - ctx->start.F) + h * (PetscAbsReal(ctx->start.dFdt) + PetscAbsReal(e->dFdt)));
    if (CubicMax(h, ctx->start.F, ctx->start.dFdt, e->F, e->dFdt) >= d->max.F - margin) {
      SnapObsPoint best;
      PetscCall(GoldenMax(ctx, ctx->t_prev, ctx->si.t, ctx->start.F, e->F, &best));
      PetscCall(MaxCandidate(ctx, d, &best, PETSC_FALSE));
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_FMax(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  FMaxData          *d  = (FMaxData *)o->data;
  const SnapObsPoint m  = d->max;
  const PetscReal    sc = ctx->m->czm->sigma_c;

  PetscFunctionBegin;
  PetscCall(SnapSummaryReal(s, "Fp", m.F));
  PetscCall(SnapSummaryReal(s, "t_max", m.t));
  PetscCall(SnapSummaryReal(s, "d_max", m.d));
  PetscCall(SnapSummaryReal(s, "w_at_max", m.w));
  PetscCall(SnapSummaryReal(s, "v_at_max", m.v));
  PetscCall(SnapSummaryReal(s, "x_lc_at_max", m.xl));
  PetscCall(SnapSummaryReal(s, "x_rc_at_max", m.xr));
  PetscCall(SnapSummaryReal(s, "sigma_c_w_at_max", sc * m.w));
  if (ctx->m->dim == 2) {
    /* sphere: contact radius along x (w/2) and from the contact area, and
     * the cohesive bound sigma_c * area */
    PetscCall(SnapSummaryReal(s, "a_at_max", 0.5 * m.w));
    PetscCall(SnapSummaryReal(s, "area_at_max", m.area));
    PetscCall(SnapSummaryReal(s, "a_area_at_max", PetscSqrtReal(m.area / PETSC_PI)));
    PetscCall(SnapSummaryReal(s, "sigma_c_area_at_max", sc * m.area));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_FMax(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  PetscFunctionBegin;
  PetscCall(SnapCheckpointBytes(ck, "observer.fmax", sizeof(FMaxData), o->data));
  ctx->Fmax = ((FMaxData *)o->data)->max.F;
  if (ctx->Ymax) {
    PetscCall(SnapCheckpointVec(ck, "observer.fmax.Y", ctx->Ymax));
    PetscCall(SnapCheckpointBytes(ck, "observer.fmax.t", sizeof(PetscReal), &ctx->t_Ymax));
    PetscCall(SnapCheckpointBytes(ck, "observer.fmax.step", sizeof(PetscInt), &ctx->n_Ymax));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_FMax(SnapObserver o)
{
  FMaxData *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  o->data           = d;
  o->ops.setup      = SetUp_Pull;
  o->ops.point      = Point_FMax;
  o->ops.step       = Step_FMax;
  o->ops.finish     = Finish_FMax;
  o->ops.checkpoint = Checkpoint_FMax;
  PetscFunctionReturn(0);
}

/* --------------------------------------------------------------- rupture */
typedef struct {
  SnapObsPoint rup;
  PetscReal    dFdd;
} RuptureData;

static PetscErrorCode SetUp_Rupture(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  PetscFunctionBegin;
  PetscCall(SetUp_Pull(o, ctx, active));
  o->ncol    = 1;
  o->cols[0] = "dF_dd";
  PetscFunctionReturn(0);
}

static PetscErrorCode RuptureCandidate(SnapObsCtx ctx, RuptureData *d, SnapObsPoint *p, PetscBool init);

static PetscErrorCode Point_Rupture(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p)
{
  RuptureData *d    = (RuptureData *)o->data;
  PetscBool    init = p->kind == SNAP_POINT_INIT ? PETSC_TRUE : PETSC_FALSE;

  PetscFunctionBegin;
  if (!init && p->kind != SNAP_POINT_END && p->kind != SNAP_POINT_GAUSS) PetscFunctionReturn(0);
  PetscCall(RuptureCandidate(ctx, d, p, init));
  PetscFunctionReturn(0);
}

/* hermite: the steepest descent of the step's cubic Hermite interpolant of F
 * (s in (0, 1), p''(s) = 0, p''' > 0), evaluated only where it would be a
 * new candidate; the exact dF/dt there decides. */
static PetscErrorCode Step_Rupture(SnapObserver o, SnapObsCtx ctx)
{
  RuptureData    *d = (RuptureData *)o->data;
  const PetscReal h = ctx->tend - ctx->t_prev;

  PetscFunctionBegin;
  if (!ctx->hermite) PetscFunctionReturn(0);
  if (h > 0) {
    const Cubic cu = CubicOfStep(h, ctx->start.F, ctx->start.dFdt, ctx->qend.F, ctx->qend.dFdt);
    if (cu.qa > 0) { /* p'' = 2 qa s + qb, p''' = 2 qa */
      const PetscReal sm = -cu.qb / (2 * cu.qa);
      if (sm > 0 && sm < 1) {
        const PetscReal slope = (cu.qa * sm * sm + cu.qb * sm + cu.qc) / h;
        if (slope / ctx->vp < d->dFdd) {
          SnapObsPoint p;
          PetscCall(SnapObsEval(ctx, ctx->t_prev + sm * h, SNAP_POINT_OTHER, &p));
          PetscCall(RuptureCandidate(ctx, d, &p, PETSC_FALSE));
        }
      }
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode RuptureCandidate(SnapObsCtx ctx, RuptureData *d, SnapObsPoint *p, PetscBool init)
{
  PetscFunctionBegin;
  if (!init && !(p->dFdt / ctx->vp < d->dFdd)) PetscFunctionReturn(0);
  d->dFdd = p->dFdt / ctx->vp;
  d->rup  = *p;
  if (ctx->Yrup) {
    PetscCall(SnapObsLoad(ctx, p));
    PetscCall(VecCopy(ctx->Y, ctx->Yrup));
    ctx->t_Yrup = p->t;
    ctx->n_Yrup = ctx->n;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Rupture(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  PetscFunctionBegin;
  (void)o;
  v[0] = p->dFdt / ctx->vp;
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Rupture(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  RuptureData *d = (RuptureData *)o->data;

  PetscFunctionBegin;
  (void)ctx;
  PetscCall(SnapSummaryReal(s, "t_rup", d->rup.t));
  PetscCall(SnapSummaryReal(s, "d_rup", d->rup.d));
  PetscCall(SnapSummaryReal(s, "dFdd_rup", d->dFdd));
  PetscCall(SnapSummaryReal(s, "F_rup", d->rup.F));
  PetscFunctionReturn(0);
}

static PetscErrorCode Checkpoint_Rupture(SnapObserver o, SnapObsCtx ctx, SnapCheckpoint ck)
{
  PetscFunctionBegin;
  PetscCall(SnapCheckpointBytes(ck, "observer.rupture", sizeof(RuptureData), o->data));
  if (ctx->Yrup) {
    PetscCall(SnapCheckpointVec(ck, "observer.rupture.Y", ctx->Yrup));
    PetscCall(SnapCheckpointBytes(ck, "observer.rupture.t", sizeof(PetscReal), &ctx->t_Yrup));
    PetscCall(SnapCheckpointBytes(ck, "observer.rupture.step", sizeof(PetscInt), &ctx->n_Yrup));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Rupture(SnapObserver o)
{
  RuptureData *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  o->data           = d;
  o->ops.setup      = SetUp_Rupture;
  o->ops.point      = Point_Rupture;
  o->ops.step       = Step_Rupture;
  o->ops.fill       = Fill_Rupture;
  o->ops.finish     = Finish_Rupture;
  o->ops.checkpoint = Checkpoint_Rupture;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ separation */
static PetscErrorCode SetUp_Separation(SnapObserver o, SnapObsCtx ctx, PetscBool *active)
{
  PetscFunctionBegin;
  PetscCall(SetUp_Pull(o, ctx, active));
  o->ncol    = 1;
  o->cols[0] = "gmin";
  PetscFunctionReturn(0);
}

static PetscErrorCode Fill_Separation(SnapObserver o, SnapObsCtx ctx, SnapObsPoint *p, PetscReal *v)
{
  PetscFunctionBegin;
  (void)o;
  (void)ctx;
  v[0] = p->gmin;
  PetscFunctionReturn(0);
}

static PetscErrorCode Finish_Separation(SnapObserver o, SnapObsCtx ctx, SnapSummary s)
{
  PetscFunctionBegin;
  (void)o;
  if (!ctx->separated) PetscFunctionReturn(0);
  PetscCall(SnapSummaryReal(s, "t_sep", ctx->t_sep));
  PetscCall(SnapSummaryReal(s, "d_sep", ctx->vp * ctx->t_sep));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapObserverCreate_Separation(SnapObserver o)
{
  PetscFunctionBegin;
  o->ops.setup  = SetUp_Separation;
  o->ops.fill   = Fill_Separation;
  o->ops.finish = Finish_Separation;
  PetscFunctionReturn(0);
}
