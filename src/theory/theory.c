/* Persson-Brener theory and the static continuum pull-off forces (spec
 * section 7); see include/snapoff/theory.h and docs/theory.md. */
#include <snapoff/theory.h>
#include <math.h>

static PetscBool Finite(PetscReal x) { return PetscIsInfOrNanReal(x) ? PETSC_FALSE : PETSC_TRUE; }

const char *const SnapTheoryMethods[] = {"quadrature", "closed_form", "SnapTheoryMethod", "SNAP_THEORY_", NULL};

/* ------------------------------------------------------------ quadrature */
/* Gauss-Legendre rule of SNAP_GL_N points on [-1, 1], computed once by Newton
 * iteration on P_N (nodes to machine precision). */
#define SNAP_GL_N 20
static PetscReal GLx[SNAP_GL_N], GLw[SNAP_GL_N];
static PetscBool GLready = PETSC_FALSE;

static void GLInit(void)
{
  const int n = SNAP_GL_N;
  if (GLready) return;
  for (int i = 0; i < (n + 1) / 2; i++) {
    PetscReal z = PetscCosReal(PETSC_PI * (i + 0.75) / (n + 0.5)), dp = 1.0;
    for (int it = 0; it < 100; it++) {
      PetscReal p0 = 1.0, p1 = 0.0, dz;
      for (int j = 0; j < n; j++) { /* recurrence: p0 = P_{j+1}, p1 = P_j */
        const PetscReal p2 = p1;
        p1                 = p0;
        p0                 = ((2.0 * j + 1.0) * z * p1 - j * p2) / (j + 1.0);
      }
      dp = n * (z * p0 - p1) / (z * z - 1.0);
      dz = p0 / dp;
      z -= dz;
      if (PetscAbsReal(dz) < 1e-16) break;
    }
    GLx[i]         = -z;
    GLx[n - 1 - i] = z;
    GLw[i] = GLw[n - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
  }
  GLready = PETSC_TRUE;
}

/* The integrands, after substitutions that make them smooth and finite at the
 * ends (f(s) = Im{E0/E(s)} = -E0 Eim/(Ere^2 + Eim^2) >= 0, f(s)/s finite as
 * s -> 0; no node sits on an end point):
 *   INT_I : I in theta, x = sin theta (dx sqrt(1-x^2) = cos^2 theta dtheta):
 *           (2/pi) cos^2(theta) f(omega sin theta)/sin theta
 *   INT_J1: (2/pi) int_0^1 (1 - sqrt(1-x^2)) f(x omega)/x dx in theta:
 *           (2/pi) tan(theta/2) cos(theta) f(omega sin theta)
 *   INT_J2: (2/pi) int_1^inf f(x omega)/x dx in t = 1/x:
 *           (2/pi) f(omega/t)/t,  t in (0, 1]
 * J = J1 + J2 = I(inf) - I(omega) (see IComplement). */
typedef enum { INT_I, INT_J1, INT_J2 } IntKind;

/* Im{E0/E(s)} from the coefficients. This is SnapRheologyComplexModulus
 * (time dependence exp(-i s t)) written as E = E_relaxed + sum_i Delta_i with
 *   Delta_i = b_i c_i [1/(-i s tau_i - d_i) - 1/(-d_i)]
 *           = b_i c_i (s^2 tau_i^2 + i s tau_i d_i)/(d_i (d_i^2 + s^2 tau_i^2)),
 * which avoids the cancellation a + sum b_i c_i/(...) ~ E_relaxed suffers when
 * E_instant/E_relaxed is large (relative error ~eps E_inst/E_relaxed, enough
 * to stall a 1e-13 quadrature at E1/E0 = 1e6). */
static PetscReal ImE0OverE(SnapRheology rh, PetscReal s)
{
  PetscReal Ere = rh->E_relaxed, Eim = 0.0;
  for (PetscInt i = 0; i < rh->m; i++) {
    const PetscReal st = s * rh->tau[i], d = rh->d[i], bc = rh->b[i] * rh->c[i], n = d * d + st * st;
    Ere += bc * st * st / (d * n);
    Eim += bc * st / n;
  }
  return -rh->E_relaxed * Eim / (Ere * Ere + Eim * Eim);
}

static PetscReal Integrand(IntKind kind, SnapRheology rh, PetscReal omega, PetscReal z)
{
  switch (kind) {
  case INT_I: {
    const PetscReal x = PetscSinReal(z), c = PetscCosReal(z);
    return (2.0 / PETSC_PI) * c * c * ImE0OverE(rh, omega * x) / x;
  }
  case INT_J1:
    return (2.0 / PETSC_PI) * PetscTanReal(0.5 * z) * PetscCosReal(z) * ImE0OverE(rh, omega * PetscSinReal(z));
  case INT_J2:
    return (2.0 / PETSC_PI) * ImE0OverE(rh, omega / z) / z;
  }
  return NAN;
}

static PetscReal GLRule(IntKind kind, SnapRheology rh, PetscReal omega, PetscReal a, PetscReal b)
{
  const PetscReal h = 0.5 * (b - a), m = 0.5 * (a + b);
  PetscReal       s = 0.0;
  for (int i = 0; i < SNAP_GL_N; i++) s += GLw[i] * Integrand(kind, rh, omega, m + h * GLx[i]);
  return h * s;
}

#define SNAP_QUAD_MAXINT 4000
typedef struct {
  PetscReal a, b;
  PetscReal left, right; /* GL on the two halves */
  PetscReal err;         /* |GL(a,b) - left - right| */
} QuadInterval;

static void QuadSetup(IntKind kind, SnapRheology rh, PetscReal omega, QuadInterval *q, PetscReal a, PetscReal b, PetscReal coarse)
{
  const PetscReal m = 0.5 * (a + b);
  q->a              = a;
  q->b              = b;
  q->left           = GLRule(kind, rh, omega, a, m);
  q->right          = GLRule(kind, rh, omega, m, b);
  q->err            = PetscAbsReal(coarse - q->left - q->right);
}

/* Shortest and longest time scales of the rheology: arm relaxation times
 * tau_i/|d_i|; retardation (creep) times lie between those and
 * max(tau_i/|d_i|) E_instant/E_relaxed. */
static void TimeScales(SnapRheology rh, PetscReal *tmin, PetscReal *tmax)
{
  *tmin = PETSC_MAX_REAL;
  *tmax = 0.0;
  for (PetscInt i = 0; i < rh->m; i++) {
    const PetscReal t = rh->tau[i] / PetscAbsReal(rh->d[i]);
    *tmin             = PetscMin(*tmin, t);
    *tmax             = PetscMax(*tmax, t);
  }
  *tmax *= rh->E_instant / rh->E_relaxed;
}

/* Global adaptive Gauss-Legendre (bisect the interval of largest error
 * estimate until the summed estimate is below epsrel |result|). The estimate
 * compares one rule with the rule on both halves; it is pessimistic for smooth
 * integrands, so the true error is far below it. Initial breakpoints a decade
 * apart resolve the Lorentzian-like peaks: near x = 0 (width ~1/(omega t)) for
 * INT_I and INT_J1, from x = 0.01/(omega t_max) up; for INT_J2 at
 * t ~ omega t, from t = 0.01 omega t_min up. */
static PetscErrorCode Quadrature(IntKind kind, SnapRheology rh, PetscReal omega, PetscReal *result)
{
  const PetscReal epsrel = 1e-13;
  QuadInterval   *q;
  PetscInt        n = 0, nb = 0;
  PetscReal       tmin, tmax, lo, zb[64], total = 0.0, errsum;

  PetscFunctionBegin;
  GLInit();
  TimeScales(rh, &tmin, &tmax);
  zb[nb++] = 0.0;
  lo       = kind == INT_J2 ? 0.01 * omega * tmin : 0.01 / (omega * tmax);
  if (lo < 0.1) {
    for (PetscReal z = lo; z < 0.5 && nb < 62; z *= 10.0) zb[nb++] = z;
  }
  zb[nb++] = 1.0;
  if (kind != INT_J2) /* breakpoints in x = sin(theta) */
    for (PetscInt k = 0; k < nb; k++) zb[k] = (k + 1 == nb) ? 0.5 * PETSC_PI : PetscAsinReal(zb[k]);
  PetscCall(PetscMalloc1(SNAP_QUAD_MAXINT, &q));
  for (PetscInt k = 0; k + 1 < nb; k++) {
    QuadSetup(kind, rh, omega, &q[n], zb[k], zb[k + 1], GLRule(kind, rh, omega, zb[k], zb[k + 1]));
    n++;
  }
  for (;;) {
    PetscInt imax = 0;
    total = errsum = 0.0;
    for (PetscInt i = 0; i < n; i++) {
      total += q[i].left + q[i].right;
      errsum += q[i].err;
      if (q[i].err > q[imax].err) imax = i;
    }
    if (errsum <= epsrel * PetscAbsReal(total)) break;
    if (n + 1 >= SNAP_QUAD_MAXINT) {
      PetscCall(PetscFree(q));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
              "SnapTheoryI: adaptive quadrature at omega = %g did not converge in %d intervals (error estimate %g)", (double)omega, SNAP_QUAD_MAXINT,
              (double)errsum);
    }
    {
      const QuadInterval p = q[imax];
      const PetscReal    m = 0.5 * (p.a + p.b);
      QuadSetup(kind, rh, omega, &q[imax], p.a, m, p.left);
      QuadSetup(kind, rh, omega, &q[n], m, p.b, p.right);
      n++;
    }
  }
  PetscCall(PetscFree(q));
  *result = total;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ I(omega) */
PetscErrorCode SnapTheoryHasClosedForm(SnapRheology rh, PetscBool *has)
{
  PetscFunctionBegin;
  *has = rh->m <= 1 ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(0);
}

/* One internal variable: E(w) = a + b c/(-i w tau1 - d), so
 *   1/E = (-d - i w tau1)/(D - i a w tau1),  D = b c - a d = -d E_relaxed,
 * whose single pole gives E0/E = E0/E1 + (1 - E0/E1)/(1 - i w tau_c) with
 * tau_c = a tau1/D. */
PetscErrorCode SnapTheoryCreepTime(SnapRheology rh, PetscReal *tau_c)
{
  PetscReal D;

  PetscFunctionBegin;
  PetscCheck(rh->m == 1, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "SnapTheoryCreepTime: rheology '%s' has %" PetscInt_FMT " internal variables; a single creep time exists only for one", rh->type, rh->m);
  D = rh->b[0] * rh->c[0] - rh->a * rh->d[0];
  PetscCheck(D > 0 && rh->a > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "SnapTheoryCreepTime: rheology '%s' has non-positive moduli (a = %g, b c - a d = %g)", rh->type, (double)rh->a, (double)D);
  *tau_c = rh->a * rh->tau[0] / D;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryISlope(SnapRheology rh, PetscReal *c1)
{
  PetscReal s = 0.0;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < rh->m; i++) s += rh->b[i] * rh->c[i] * rh->tau[i] / (rh->d[i] * rh->d[i]);
  *c1 = -0.5 * s / rh->E_relaxed;
  PetscFunctionReturn(0);
}

/* I(omega) and 1 - I(omega), each to full relative accuracy. In the plateau
 * (I near I(inf)) 1 - I suffers cancellation, so there the complement
 * J = I(inf) - I(omega) is integrated directly: with Kramers-Kronig for the
 * causal 1/E(omega) (analytic in the upper half-plane, 1/E(inf) = 1/E_instant),
 *   I(inf) = (2/pi) int_0^inf f(s)/s ds = 1 - E0/E_instant,
 * and, in x = s/omega,
 *   J = (2/pi) [int_0^1 (1 - sqrt(1-x^2)) f(x w)/x dx + int_1^inf f(x w)/x dx],
 * so 1 - I = E0/E_instant + J. The closed form's complement is written the same
 * way without cancellation: 1 - a/(h+1) = (1 + 1/(h+a))/(h+1), h = sqrt(1+a^2). */
static PetscErrorCode IPair(SnapRheology rh, PetscReal omega, SnapTheoryMethod method, PetscReal *Ival, PetscReal *omI)
{
  const PetscReal r = rh->E_relaxed / rh->E_instant, Iinf = 1.0 - r;

  PetscFunctionBegin;
  PetscCheck(omega >= 0 && Finite(omega), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryI: omega = %g must be finite and >= 0",
             (double)omega);
  if (omega == 0.0 || rh->m == 0) {
    *Ival = 0.0;
    *omI  = 1.0;
    PetscFunctionReturn(0);
  }
  switch (method) {
  case SNAP_THEORY_CLOSED_FORM: {
    PetscReal tc = 0.0, a, h;
    PetscCheck(rh->m == 1, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "SnapTheoryI: the closed form holds for the three-element model only; rheology '%s' has %" PetscInt_FMT
               " internal variables (use quadrature)",
               rh->type, rh->m);
    PetscCall(SnapTheoryCreepTime(rh, &tc));
    a = omega * tc;
    h = hypot(1.0, a);
    /* (sqrt(1+a^2) - 1)/a = a/(sqrt(1+a^2) + 1): no cancellation at small a */
    *Ival = Iinf * a / (h + 1.0);
    *omI  = r + Iinf * (1.0 + 1.0 / (h + a)) / (h + 1.0);
  } break;
  case SNAP_THEORY_QUADRATURE: {
    PetscReal Iq = 0.0, J1 = 0.0, J2 = 0.0;
    PetscCall(Quadrature(INT_I, rh, omega, &Iq));
    if (Iq > 0.5 * Iinf) {
      PetscCall(Quadrature(INT_J1, rh, omega, &J1));
      PetscCall(Quadrature(INT_J2, rh, omega, &J2));
      *Ival = Iinf - (J1 + J2);
      *omI  = r + (J1 + J2);
    } else {
      *Ival = Iq;
      *omI  = 1.0 - Iq;
    }
  } break;
  default:
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryI: unknown method %d", (int)method);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryI(SnapRheology rh, PetscReal omega, SnapTheoryMethod method, PetscReal *Ival)
{
  PetscReal omI;

  PetscFunctionBegin;
  PetscCall(IPair(rh, omega, method, Ival, &omI));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ Brent */
typedef PetscErrorCode (*RootFn)(void *ctx, PetscReal x, PetscReal *f);

/* Brent's method on [a, b] with f(a) f(b) <= 0 (Brent 1973, zeroin): stops when
 * the bracket is below 2 eps |x| + xtol/2 or f = 0. */
static PetscErrorCode Brent(RootFn f, void *ctx, PetscReal a, PetscReal b, PetscReal fa, PetscReal fb, PetscReal xtol, PetscReal *root)
{
  PetscReal c = b, fc = fb, d = b - a, e = d;

  PetscFunctionBegin;
  PetscCheck(fa * fb <= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "Brent: root not bracketed (f(%g) = %g, f(%g) = %g)", (double)a, (double)fa, (double)b,
             (double)fb);
  for (PetscInt it = 0; it < 500; it++) {
    PetscReal tol1, xm;
    if ((fb > 0 && fc > 0) || (fb < 0 && fc < 0)) {
      c  = a;
      fc = fa;
      d = e = b - a;
    }
    if (PetscAbsReal(fc) < PetscAbsReal(fb)) {
      a  = b;
      b  = c;
      c  = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    tol1 = 2.0 * PETSC_MACHINE_EPSILON * PetscAbsReal(b) + 0.5 * xtol;
    xm   = 0.5 * (c - b);
    if (PetscAbsReal(xm) <= tol1 || fb == 0.0) {
      *root = b;
      PetscFunctionReturn(0);
    }
    if (PetscAbsReal(e) >= tol1 && PetscAbsReal(fa) > PetscAbsReal(fb)) {
      PetscReal p, qq, r, s = fb / fa;
      if (a == c) {
        p  = 2.0 * xm * s;
        qq = 1.0 - s;
      } else {
        qq = fa / fc;
        r  = fb / fc;
        p  = s * (2.0 * xm * qq * (qq - r) - (b - a) * (r - 1.0));
        qq = (qq - 1.0) * (r - 1.0) * (s - 1.0);
      }
      if (p > 0) qq = -qq;
      p = PetscAbsReal(p);
      if (2.0 * p < PetscMin(3.0 * xm * qq - PetscAbsReal(tol1 * qq), PetscAbsReal(e * qq))) {
        e = d;
        d = p / qq;
      } else {
        d = xm;
        e = d;
      }
    } else {
      d = xm;
      e = d;
    }
    a  = b;
    fa = fb;
    b += PetscAbsReal(d) > tol1 ? d : (xm > 0 ? tol1 : -tol1);
    PetscCall(f(ctx, b, &fb));
  }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "Brent: no convergence in 500 iterations");
}

/* ------------------------------------------------------------ q_c(v) */
typedef struct {
  SnapRheology     rh;
  SnapTheoryMethod method;
  PetscReal        u; /* v q0 [1/time] */
} QcCtx;

/* h(y) = y - 1 + I(u y) = y - [1 - I(u y)], y = q_c/q0: h(0) = -1,
 * h' = 1 + u I' >= 1. 1 - I is evaluated without cancellation (IPair). */
static PetscErrorCode QcResidual(void *ctx, PetscReal y, PetscReal *h)
{
  QcCtx    *c  = (QcCtx *)ctx;
  PetscReal Iv = 0.0, omI = 1.0;

  PetscFunctionBegin;
  PetscCall(IPair(c->rh, c->u * y, c->method, &Iv, &omI));
  *h = y - omI;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryQc(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *qc)
{
  QcCtx     c;
  PetscReal ylo, hlo = 0.0, hhi = 0.0, y = 1.0;

  PetscFunctionBegin;
  PetscCheck(q0 > 0 && Finite(q0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryQc: q0 = %g must be finite and > 0", (double)q0);
  PetscCheck(v >= 0 && Finite(v), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryQc: crack-tip speed v = %g must be finite and >= 0",
             (double)v);
  c.rh     = rh;
  c.method = method;
  c.u      = v * q0;
  PetscCheck(Finite(c.u), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryQc: v q0 = %g overflows", (double)c.u);
  if (c.u == 0.0) {
    *qc = q0;
    PetscFunctionReturn(0);
  }
  /* I is non-decreasing in omega with I(inf) = 1 - E0/E_inst (docs/theory.md), so
   * the root lies in [E0/E_inst, 1] and h(E0/E_inst) <= 0 <= h(1) = I(u). */
  ylo = rh->E_relaxed / rh->E_instant;
  PetscCall(QcResidual(&c, 1.0, &hhi));
  if (hhi <= 0.0) { /* no dissipation at all (elastic) */
    *qc = q0;
    PetscFunctionReturn(0);
  }
  PetscCall(QcResidual(&c, ylo, &hlo));
  if (hlo >= 0.0) { /* only by round-off, deep in the plateau: |h(ylo)| is tiny */
    *qc = q0 * ylo;
    PetscFunctionReturn(0);
  }
  PetscCall(Brent(QcResidual, &c, ylo, 1.0, hlo, hhi, 0.0, &y));
  *qc = q0 * y;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryGRatio(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *G_over_G0)
{
  PetscReal qc = 1.0;

  PetscFunctionBegin;
  PetscCall(SnapTheoryQc(rh, method, q0, v, &qc));
  *G_over_G0 = q0 / qc;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryFpRatio(SnapRheology rh, SnapTheoryMethod method, PetscReal q0, PetscReal v, PetscReal *Fp_ratio)
{
  PetscReal G = 1.0;

  PetscFunctionBegin;
  PetscCall(SnapTheoryGRatio(rh, method, q0, v, &G));
  *Fp_ratio = PetscPowReal(G, 2.0 / 3.0);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryGPlateau(SnapRheology rh, PetscReal *G_plateau)
{
  PetscFunctionBegin;
  *G_plateau = rh->E_instant / rh->E_relaxed;
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ q0 fit */
typedef struct {
  SnapRheology     rh;
  SnapTheoryMethod method;
  PetscInt         n;
  const PetscReal *v;
  PetscReal        target; /* sum v_i y_i */
} FitCtx;

/* F(q0) = sum_i v_i [Fp_ratio(v_i; q0) - 1] - sum_i v_i y_i, increasing in q0 */
static PetscErrorCode FitResidual(void *ctx, PetscReal q0, PetscReal *F)
{
  FitCtx   *c = (FitCtx *)ctx;
  PetscReal s = 0.0, r = 0.0;

  PetscFunctionBegin;
  for (PetscInt i = 0; i < c->n; i++) {
    PetscCall(SnapTheoryFpRatio(c->rh, c->method, q0, c->v[i], &r));
    s += c->v[i] * (r - 1.0);
  }
  *F = s - c->target;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryFitQ0(SnapRheology rh, SnapTheoryMethod method, PetscInt n, const PetscReal v[], const PetscReal y[], PetscReal *q0,
                               PetscReal *q0_linear)
{
  FitCtx    c;
  PetscReal svv = 0.0, svmax = 0.0, c1, Gpl, lin, lo, hi, flo, fhi;

  PetscFunctionBegin;
  PetscCheck(n >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryFitQ0: needs at least one data point, got %" PetscInt_FMT, n);
  c.rh     = rh;
  c.method = method;
  c.n      = n;
  c.v      = v;
  c.target = 0.0;
  for (PetscInt i = 0; i < n; i++) {
    PetscCheck(v[i] > 0 && Finite(v[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "SnapTheoryFitQ0: speed v[%" PetscInt_FMT "] = %g must be finite and > 0", i, (double)v[i]);
    PetscCheck(Finite(y[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryFitQ0: Fp/Fp0 - 1 at point %" PetscInt_FMT " = %g must be finite",
               i, (double)y[i]);
    svv += v[i] * v[i];
    c.target += v[i] * y[i];
    svmax += v[i];
  }
  PetscCall(SnapTheoryISlope(rh, &c1));
  PetscCall(SnapTheoryGPlateau(rh, &Gpl));
  PetscCheck(c1 > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "SnapTheoryFitQ0: rheology '%s' dissipates nothing (I = 0); q0 cannot be fitted",
             rh->type);
  PetscCheck(c.target > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryFitQ0: the data slope of Fp/Fp0 - 1 vs v is %g; it must be > 0",
             (double)(c.target / svv));
  PetscCheck(c.target < svmax * (PetscPowReal(Gpl, 2.0 / 3.0) - 1.0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "SnapTheoryFitQ0: the data Fp/Fp0 exceed the theory's plateau (E_inst/E_relaxed)^(2/3) = %g; no q0 fits",
             (double)PetscPowReal(Gpl, 2.0 / 3.0));
  /* linear response: Fp/Fp0 - 1 = (2/3) c1 q0 v + O(v^2) */
  lin = 1.5 * (c.target / svv) / c1;
  if (q0_linear) *q0_linear = lin;
  lo = hi = lin;
  PetscCall(FitResidual(&c, lo, &flo));
  fhi = flo;
  for (PetscInt k = 0; flo > 0; k++) {
    PetscCheck(k < 200, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "SnapTheoryFitQ0: cannot bracket q0 from below");
    hi  = lo;
    fhi = flo;
    lo *= 0.5;
    PetscCall(FitResidual(&c, lo, &flo));
  }
  for (PetscInt k = 0; fhi < 0; k++) {
    PetscCheck(k < 200, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED, "SnapTheoryFitQ0: cannot bracket q0 from above");
    lo  = hi;
    flo = fhi;
    hi *= 2.0;
    PetscCall(FitResidual(&c, hi, &fhi));
  }
  PetscCall(Brent(FitResidual, &c, lo, hi, flo, fhi, 0.0, q0));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ static formulas */
PetscErrorCode SnapTheoryA0FromQ0(PetscReal q0, PetscReal *a0_2pi, PetscReal *a0_pi)
{
  PetscFunctionBegin;
  PetscCheck(q0 > 0 && Finite(q0), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryA0FromQ0: q0 = %g must be finite and > 0", (double)q0);
  *a0_2pi = 2.0 * PETSC_PI / q0;
  *a0_pi  = PETSC_PI / q0;
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckPositive(const char fn[], const char name[], PetscReal x)
{
  PetscFunctionBegin;
  PetscCheck(x > 0 && Finite(x), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: %s = %g must be finite and > 0", fn, name, (double)x);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryCylinderPulloff(PetscReal Estar, PetscReal dgamma, PetscReal R0, PetscReal *Fp, PetscReal *b_c)
{
  PetscFunctionBegin;
  PetscCall(CheckPositive("SnapTheoryCylinderPulloff", "E*", Estar));
  PetscCall(CheckPositive("SnapTheoryCylinderPulloff", "dgamma", dgamma));
  PetscCall(CheckPositive("SnapTheoryCylinderPulloff", "R0", R0));
  *Fp = PetscCbrtReal(27.0 * PETSC_PI * dgamma * dgamma * Estar * R0 / 16.0);
  if (b_c) *b_c = PetscCbrtReal(2.0 * dgamma * R0 * R0 / (PETSC_PI * Estar));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheorySpherePulloff(PetscReal dgamma, PetscReal R0, PetscReal *Fp)
{
  PetscFunctionBegin;
  PetscCall(CheckPositive("SnapTheorySpherePulloff", "dgamma", dgamma));
  PetscCall(CheckPositive("SnapTheorySpherePulloff", "R0", R0));
  *Fp = 1.5 * PETSC_PI * dgamma * R0;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryLinePunchPulloff(PetscReal Estar, PetscReal dgamma, PetscReal a, PetscReal *Fp)
{
  PetscFunctionBegin;
  PetscCall(CheckPositive("SnapTheoryLinePunchPulloff", "E*", Estar));
  PetscCall(CheckPositive("SnapTheoryLinePunchPulloff", "dgamma", dgamma));
  PetscCall(CheckPositive("SnapTheoryLinePunchPulloff", "half-width a", a));
  *Fp = PetscSqrtReal(2.0 * PETSC_PI * Estar * dgamma * a);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryCircularPunchPulloff(PetscReal Estar, PetscReal dgamma, PetscReal rho0, PetscReal *Fp)
{
  PetscFunctionBegin;
  PetscCall(CheckPositive("SnapTheoryCircularPunchPulloff", "E*", Estar));
  PetscCall(CheckPositive("SnapTheoryCircularPunchPulloff", "dgamma", dgamma));
  PetscCall(CheckPositive("SnapTheoryCircularPunchPulloff", "radius rho0", rho0));
  *Fp = PetscSqrtReal(8.0 * PETSC_PI * Estar * dgamma * rho0 * rho0 * rho0);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapTheoryCohesiveBound(PetscReal sigma_c, PetscReal w, PetscReal *Fmax)
{
  PetscFunctionBegin;
  PetscCall(CheckPositive("SnapTheoryCohesiveBound", "sigma_c", sigma_c));
  PetscCheck(w >= 0 && Finite(w), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "SnapTheoryCohesiveBound: contact width w = %g must be finite and >= 0",
             (double)w);
  *Fmax = sigma_c * w;
  PetscFunctionReturn(0);
}
