/* Contract test of the component registries (issue 13 item 5): every
 * registered type of each concept is looped over (the lists come from the
 * registries themselves, so a new type is tested without a new line here)
 * and must keep the promises of its header.
 *
 * Cohesive laws (include/snapoff/czm.h), for two (dgamma, gc) pairs:
 *  - V(0) = -dgamma; V = V' = V'' = 0 at g = gc and beyond (the range);
 *  - V' >= 0 on [0, gc] (tensile: the surface is pulled toward the tip);
 *  - V' and V'' against central differences of V and V' (step h = 1e-4 gc:
 *    truncation h^2/6 |V'''| ~ 2e-8 sigma_c for a law of scale dgamma/gc,
 *    rounding eps dgamma/h ~ 1e-12 sigma_c; tolerance 1e-6 sigma_c, resp.
 *    1e-6 kmax; points within 2h of the cut-off gc are skipped, V'' may jump
 *    there);
 *  - sigma_c = V'(g_peak) = max V' and kmax = max |V''|, the maxima sampled
 *    on 20001 points of [-gc, gc) (no sample above the stated value, the
 *    best within 1e-7 of it: the sampling error of a smooth maximum is
 *    (spacing)^2 |V'''|/2 ~ 1e-8);
 *  - the integral of V' over [0, gc] (composite Simpson, 20000 intervals) is
 *    dgamma: a second way to the work of adhesion;
 *  - the lattice rule: the gc of SnapCZMLatticeRuleGc gives a law whose
 *    kmax is pi E0/(20 dx) (one tenth of the largest elastic stiffness,
 *    spec section 1) and SnapCZMLatticeRuleDx inverts it; for wang the spec's
 *    sqrt(10 pi dgamma dx/E0) too; -gc with -gc_lattice_rule is refused.
 * Rheologies (include/snapoff/rheology.h), for two (E0, E1, tau) sets, prony
 * with the arms -prony_E 30,69 -prony_tau 0.003,0.3:
 *  - E(0) = E_relaxed = E0 (EffectiveModulus(0) and ComplexModulus(0)),
 *    E(inf) = E_instant (EffectiveModulus at alpha = 1e12/tau_min, and the
 *    closed form at t = 0+);
 *  - the relaxation modulus E(t) under a step strain, obtained by
 *    integrating the internal-variable equations tau_i dw_i/dt = c_i u +
 *    d_i w_i (u = 1, w(0) = 0) with classical RK4 from the coefficients
 *    alone, against the type's closed form from the scene parameters (table
 *    below; a registered type without an entry fails): to 1e-9;
 *  - capabilities: IsStandardSolid <=> at most one internal variable;
 *    the relaxation times tau_i/(-d_i) are > 0.
 * Geometries (include/snapoff/geometry.h), R0 = 1 and 8:
 *  - h(0) = 0, h(-x) = h(x), h increasing in |x| (flat punches: non-
 *    decreasing), h''(0) = 1/R0 for curved tips (central difference; R0 is
 *    the tip's radius of curvature by definition);
 *  - pull-off theory finite and > 0, zero-load size a_0 > the size at
 *    pull-off (the contact shrinks while it is pulled, JKR), and
 *    SnapGeometryGetCaps agrees with the object;
 *  - flat punches (flat_face): h = 0 on the face up to rho0 and >= 100 rho0
 *    outside (no cohesion off the face), a_0 = the size at pull-off = rho0,
 *    dmax_theory, work_theory and min_cell present, W = F_p d_max/2 (linear
 *    branch) independent of E* (the supplement's two equal limits), and
 *    with no cell the circular punch's closed forms (Kendall):
 *    F_p = sqrt(8 pi E* dgamma rho0^3), d = F_p/(2 rho0 E*), W = 2 dgamma
 *    pi rho0^2, the line punch's F_p = sqrt(2 pi E* dgamma rho0).
 * Integrators (include/snapoff/integrator.h): each type is created from the
 * default options and reports its capabilities (set by the constructor, not
 * the registry's "unset" marker), has every operation, an adaptive type has
 * a tolerance rtol > 0 and a fixed-step type rtol = 0, ops.solver_help exists
 * exactly when it says it uses PETSc solvers, and the solver help runs. */
#include <snapoff/czm.h>
#include <snapoff/rheology.h>
#include <snapoff/geometry.h>
#include <snapoff/integrator.h>
#include "snaptest.h"

#define MAXTYPES 32

/* the comma-separated list of a registry into names */
static int SplitTypes(char *buf, char *names[])
{
  int   n = 0;
  char *save, *t;
  for (t = strtok_r(buf, ", ", &save); t && n < MAXTYPES; t = strtok_r(NULL, ", ", &save)) names[n++] = t;
  return n;
}

/* ------------------------------------------------------------ cohesive laws */
static PetscReal CZMV(SnapCZM c, PetscReal g, int k)
{
  PetscReal v[3];
  SnapCZMEval(c, 1, &g, &v[0], &v[1], &v[2]);
  return v[k];
}

static PetscErrorCode CheckCZM(const char *type, PetscReal dgamma, PetscReal gc)
{
  SnapCZM         c;
  const PetscReal h     = 1e-4 * gc;
  const PetscInt  n     = 20000;
  PetscReal       best1 = -PETSC_MAX_REAL, bestk = 0, simpson = 0;

  PetscFunctionBegin;
  PetscCall(SnapCZMCreate(type, dgamma, gc, &c));
  SNAP_CHECK(!strcmp(c->type, type), "czm %s: type '%s'", type, c->type);
  SNAP_CHECK(c->dgamma == dgamma && c->gc == gc, "czm %s: parameters stored", type);
  SNAP_CHECK(c->sigma_c > 0 && c->kmax > 0 && c->g_peak > 0 && c->g_peak < gc, "czm %s: sigma_c %g, kmax %g, g_peak %g", type, (double)c->sigma_c,
             (double)c->kmax, (double)c->g_peak);
  SNAP_CHECK_CLOSE(CZMV(c, 0, 0), -dgamma, 1e-14, 0, "czm %s: V(0) = -dgamma", type);
  for (int k = 0; k < 4; k++) {
    const PetscReal g = gc * (k == 0 ? 1.0 : k == 1 ? 1.001 : k == 2 ? 1.5 : 10.0);
    for (int d = 0; d < 3; d++)
      SNAP_CHECK(CZMV(c, g, d) == 0, "czm %s: V^(%d)(%g gc) = %g, must be 0 beyond the range", type, d, (double)(g / gc), (double)CZMV(c, g, d));
  }
  /* derivatives against central differences on [-gc, 2 gc] */
  for (PetscInt i = 0; i <= 300; i++) {
    const PetscReal g = -gc + 3.0 * gc * (PetscReal)i / 300.0;
    if (PetscAbsReal(g - gc) < 2 * h) continue;
    SNAP_CHECK_CLOSE(CZMV(c, g, 1), (CZMV(c, g + h, 0) - CZMV(c, g - h, 0)) / (2 * h), 0, 1e-6 * c->sigma_c, "czm %s: V'(%g) vs FD of V", type,
                     (double)g);
    SNAP_CHECK_CLOSE(CZMV(c, g, 2), (CZMV(c, g + h, 1) - CZMV(c, g - h, 1)) / (2 * h), 0, 1e-6 * c->kmax, "czm %s: V''(%g) vs FD of V'", type,
                     (double)g);
  }
  /* maxima, sign, work of adhesion */
  for (PetscInt i = 0; i <= n; i++) {
    const PetscReal g = -gc + 2.0 * gc * (PetscReal)i / (PetscReal)n;
    if (g >= gc) continue;
    best1 = PetscMax(best1, CZMV(c, g, 1));
    bestk = PetscMax(bestk, PetscAbsReal(CZMV(c, g, 2)));
    if (g >= 0) SNAP_CHECK(CZMV(c, g, 1) >= 0, "czm %s: V'(%g) = %g < 0 inside the range", type, (double)g, (double)CZMV(c, g, 1));
  }
  SNAP_CHECK(best1 <= c->sigma_c * (1 + 1e-12), "czm %s: sampled max V' %.17g above sigma_c %.17g", type, (double)best1, (double)c->sigma_c);
  SNAP_CHECK_CLOSE(best1, c->sigma_c, 1e-7, 0, "czm %s: sampled max V' = sigma_c", type);
  SNAP_CHECK_CLOSE(CZMV(c, c->g_peak, 1), c->sigma_c, 1e-12, 0, "czm %s: V'(g_peak) = sigma_c", type);
  SNAP_CHECK(PetscAbsReal(CZMV(c, c->g_peak, 2)) <= 1e-9 * c->kmax, "czm %s: V''(g_peak) = %g, must vanish at the maximum of V'", type,
             (double)CZMV(c, c->g_peak, 2));
  SNAP_CHECK(bestk <= c->kmax * (1 + 1e-12), "czm %s: sampled max |V''| %.17g above kmax %.17g", type, (double)bestk, (double)c->kmax);
  SNAP_CHECK_CLOSE(bestk, c->kmax, 1e-7, 0, "czm %s: sampled max |V''| = kmax", type);
  for (PetscInt i = 0; i <= n; i++) {
    const PetscReal g = gc * (PetscReal)i / (PetscReal)n, w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    simpson += w * (i == n ? CZMV(c, gc * (1 - 1e-15), 1) : CZMV(c, g, 1));
  }
  simpson *= gc / (3.0 * (PetscReal)n);
  SNAP_CHECK_CLOSE(simpson, dgamma, 1e-9, 0, "czm %s: integral of V' over [0, gc] = dgamma", type);
  PetscCall(SnapCZMDestroy(&c));

  /* lattice rule */
  {
    const PetscReal dx[2] = {1.0 / 1024, 1.0 / 256}, E0[2] = {1.0, 3.0};
    for (int k = 0; k < 2; k++) {
      PetscReal gl;
      SnapCZM   cl;
      PetscCall(SnapCZMLatticeRuleGc(type, dgamma, dx[k], E0[k], &gl));
      PetscCall(SnapCZMCreate(type, dgamma, gl, &cl));
      SNAP_CHECK_CLOSE(cl->kmax, PETSC_PI * E0[k] / (20 * dx[k]), 1e-12, 0, "czm %s: kmax at the lattice-rule gc = pi E0/(20 dx)", type);
      SNAP_CHECK_CLOSE(SnapCZMLatticeRuleStiffness(dx[k], E0[k]), PETSC_PI * E0[k] / (20 * dx[k]), 1e-15, 0, "lattice-rule stiffness");
      SNAP_CHECK_CLOSE(SnapCZMLatticeRuleDx(cl, E0[k]), dx[k], 1e-12, 0, "czm %s: SnapCZMLatticeRuleDx inverts the rule", type);
      if (!strcmp(type, "wang"))
        SNAP_CHECK_CLOSE(gl, PetscSqrtReal(10 * PETSC_PI * dgamma * dx[k] / E0[k]), 1e-15, 0, "wang: spec's lattice-rule gc");
      PetscCall(SnapCZMDestroy(&cl));
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode CheckCZMOptions(const char *type)
{
  SnapCZMParams  p;
  PetscErrorCode ierr;
  PetscReal      gl;

  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "0.02"));
  PetscCall(PetscOptionsSetValue(NULL, "-gc_lattice_rule", "1"));
  PetscCall(SnapCZMParamsFromOptions(PETSC_COMM_WORLD, type, 1.0 / 512, 2.0, &p));
  PetscCall(SnapCZMLatticeRuleGc(type, 0.02, 1.0 / 512, 2.0, &gl));
  SNAP_CHECK(p.dgamma == 0.02 && p.gc == gl && p.gc_lattice, "czm %s: options -dgamma 0.02 -gc_lattice_rule give dgamma %g gc %g (want %g)", type,
             (double)p.dgamma, (double)p.gc, (double)gl);
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.01"));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = SnapCZMParamsFromOptions(PETSC_COMM_WORLD, type, 1.0 / 512, 2.0, &p);
  PetscCall(PetscPopErrorHandler());
  SNAP_CHECK(ierr == PETSC_ERR_USER, "czm %s: -gc with -gc_lattice_rule: error %d, expected PETSC_ERR_USER", type, (int)ierr);
  PetscCall(PetscOptionsClearValue(NULL, "-gc_lattice_rule"));
  PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "-1"));
  PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  ierr = SnapCZMParamsFromOptions(PETSC_COMM_WORLD, type, 1.0 / 512, 2.0, &p);
  PetscCall(PetscPopErrorHandler());
  SNAP_CHECK(ierr == PETSC_ERR_USER, "czm %s: -dgamma -1: error %d, expected PETSC_ERR_USER", type, (int)ierr);
  PetscCall(PetscOptionsClearValue(NULL, "-gc"));
  PetscCall(PetscOptionsClearValue(NULL, "-dgamma"));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ rheologies */
/* closed-form relaxation modulus of each type, from the scene parameters
 * (spec section 3; the prony arms of this test) */
static PetscBool ClosedRelaxation(const char *type, const SnapRheologyParams *p, PetscReal t, PetscReal *E)
{
  static const PetscReal Ei[2] = {30, 69}, ti[2] = {0.003, 0.3};
  const PetscReal        tauR = p->tau * p->E0 / p->E1; /* relaxation time of the three-element solid */
  if (!strcmp(type, "elastic")) *E = p->E0;
  else if (!strcmp(type, "sls_maxwell") || !strcmp(type, "sls_kelvin")) *E = p->E0 + (p->E1 - p->E0) * PetscExpReal(-t / tauR);
  else if (!strcmp(type, "prony")) *E = p->E0 + Ei[0] * PetscExpReal(-t / ti[0]) + Ei[1] * PetscExpReal(-t / ti[1]);
  else return PETSC_FALSE;
  return PETSC_TRUE;
}

static PetscErrorCode CheckRheology(const char *type, const SnapRheologyParams *p)
{
  SnapRheology rh;
  PetscReal    E, tmin = PETSC_MAX_REAL, tmax = 0, w[SNAP_MAX_ARMS] = {0}, t = 0, Ere, Eim;

  PetscFunctionBegin;
  PetscCall(SnapRheologyCreate(type, p, &rh));
  SNAP_CHECK(!strcmp(rh->type, type), "rheology %s: type '%s'", type, rh->type);
  SNAP_CHECK(rh->m >= 0 && rh->m <= SNAP_MAX_ARMS, "rheology %s: m = %d", type, (int)rh->m);
  SNAP_CHECK(SnapRheologyNumInternal(rh) == rh->m, "rheology %s: NumInternal", type);
  SNAP_CHECK(SnapRheologyIsStandardSolid(rh) == (rh->m <= 1), "rheology %s: IsStandardSolid <=> m <= 1", type);
  for (PetscInt i = 0; i < rh->m; i++) {
    const PetscReal tr = SnapRheologyRelaxationTime(rh, i);
    SNAP_CHECK(tr > 0 && tr < PETSC_MAX_REAL, "rheology %s: relaxation time %d = %g", type, (int)i, (double)tr);
    SNAP_CHECK(rh->time_option[0] == '-', "rheology %s: names the option of its times ('%s')", type, rh->time_option);
    tmin = PetscMin(tmin, tr);
    tmax = PetscMax(tmax, tr);
  }
  SNAP_CHECK(ClosedRelaxation(type, p, 0, &E), "rheology %s: no closed-form relaxation modulus in this test; add one to ClosedRelaxation", type);
  if (!ClosedRelaxation(type, p, 0, &E)) {
    PetscCall(SnapRheologyDestroy(&rh));
    PetscFunctionReturn(0);
  }
  /* E(0) and E(inf) */
  SNAP_CHECK_CLOSE(rh->E_relaxed, p->E0, 1e-13, 0, "rheology %s: E_relaxed = E0", type);
  SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, 0), p->E0, 1e-13, 0, "rheology %s: E_eff(0) = E0", type);
  SnapRheologyComplexModulus(rh, 0, &Ere, &Eim);
  SNAP_CHECK_CLOSE(Ere, p->E0, 1e-13, 0, "rheology %s: E(omega = 0) = E0", type);
  SNAP_CHECK(Eim == 0, "rheology %s: E''(0) = %g", type, (double)Eim);
  SNAP_CHECK_CLOSE(rh->E_instant, E, 1e-13, 0, "rheology %s: E_instant = closed-form E(t = 0+)", type);
  if (rh->m) SNAP_CHECK_CLOSE(SnapRheologyEffectiveModulus(rh, 1e12 / tmin), E, 1e-10, 0, "rheology %s: E_eff(alpha -> inf) = E(0+)", type);
  /* E(t) by RK4 on tau_i dw_i/dt = c_i u + d_i w_i, u = 1, w(0) = 0, from the coefficients */
  {
    const PetscReal hstep = rh->m ? tmin / 200 : 0.1, tend = rh->m ? 5 * tmax : 1;
    PetscReal       next = 0, maxerr = 0;
    while (t <= tend) {
      if (t >= next) {
        PetscReal Enum = rh->a, Ec;
        for (PetscInt i = 0; i < rh->m; i++) Enum += rh->b[i] * w[i];
        (void)ClosedRelaxation(type, p, t, &Ec);
        maxerr = PetscMax(maxerr, PetscAbsReal(Enum - Ec) / rh->E_instant);
        next += tend / 50;
      }
      for (PetscInt i = 0; i < rh->m; i++) {
        const PetscReal r = 1.0 / rh->tau[i], c = rh->c[i], d = rh->d[i];
        const PetscReal k1 = r * (c + d * w[i]), k2 = r * (c + d * (w[i] + 0.5 * hstep * k1)), k3 = r * (c + d * (w[i] + 0.5 * hstep * k2)),
                        k4 = r * (c + d * (w[i] + hstep * k3));
        w[i] += hstep * (k1 + 2 * k2 + 2 * k3 + k4) / 6;
      }
      t += hstep;
    }
    SNAP_CHECK(maxerr <= 1e-9, "rheology %s: relaxation modulus by RK4 of its equations vs the closed form: max error %g E_instant", type,
               (double)maxerr);
  }
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ geometries */
static PetscErrorCode CheckGeometry(const char *type, PetscReal R0)
{
  SnapGeometry     geo;
  SnapGeometryCaps caps;
  PetscReal        x[7] = {0, 1e-3, -1e-3, 0.1, -0.1, 0.5, -0.5}, hh[7], Fp, b, a0, prev = -1;
  const PetscReal  d = 1e-3 * R0;

  PetscFunctionBegin;
  PetscCall(SnapGeometryCreate(type, R0, &geo));
  SNAP_CHECK(!strcmp(geo->type, type) && geo->R0 == R0, "geometry %s: type and R0 stored", type);
  SNAP_CHECK(geo->dim == 1 || geo->dim == 2, "geometry %s: dim %d", type, (int)geo->dim);
  SNAP_CHECK(geo->ops.height && geo->ops.pulloff_theory && geo->ops.zeroload_theory, "geometry %s: every operation", type);
  for (int k = 1; k < 7; k++) x[k] *= R0;
  PetscCall(geo->ops.height(geo, 7, x, hh));
  SNAP_CHECK(hh[0] == 0, "geometry %s: h(0) = %g", type, (double)hh[0]);
  for (int k = 1; k < 7; k += 2) {
    SNAP_CHECK(hh[k] == hh[k + 1], "geometry %s: h(%g) = %g != h(%g) = %g", type, (double)x[k], (double)hh[k], (double)x[k + 1], (double)hh[k + 1]);
    if (geo->flat_face) SNAP_CHECK(hh[k] >= prev, "geometry %s: h non-decreasing in |x| (h(%g) = %g)", type, (double)x[k], (double)hh[k]);
    else SNAP_CHECK(hh[k] > prev, "geometry %s: h increasing in |x| (h(%g) = %g)", type, (double)x[k], (double)hh[k]);
    prev = hh[k];
  }
  if (geo->flat_face) {
    const PetscReal rho0  = SnapGeometryPunchSize(geo);
    PetscReal       xf[4] = {0.5 * rho0, rho0, 1.001 * rho0, 3 * rho0}, hf[4], F1, F2, b1, b2, d1, d2, W1, W2, Lmin;
    SNAP_CHECK(rho0 > 0, "geometry %s: rho0 = %g", type, (double)rho0);
    PetscCall(geo->ops.height(geo, 4, xf, hf));
    SNAP_CHECK(hf[0] == 0 && hf[1] == 0 && hf[2] >= 100 * rho0 && hf[3] >= 100 * rho0, "geometry %s: face h = 0 up to rho0, wall >= 100 rho0 outside",
               type);
    SNAP_CHECK(geo->ops.dmax_theory && geo->ops.work_theory && geo->ops.min_cell, "geometry %s: punch theory operations", type);
    PetscCall(geo->ops.min_cell(geo, 1.0, 0.01, &Lmin));
    SNAP_CHECK(Lmin >= 8 * rho0, "geometry %s: min_cell %g >= 8 rho0", type, (double)Lmin);
    PetscCall(SnapGeometrySetCell(geo, Lmin));
    PetscCall(geo->ops.pulloff_theory(geo, 1.0, 0.01, &F1, &b1));
    PetscCall(geo->ops.dmax_theory(geo, 1.0, 0.01, &d1));
    PetscCall(geo->ops.work_theory(geo, 1.0, 0.01, &W1));
    PetscCall(geo->ops.pulloff_theory(geo, 100.0, 0.01, &F2, &b2));
    PetscCall(geo->ops.dmax_theory(geo, 100.0, 0.01, &d2));
    PetscCall(geo->ops.work_theory(geo, 100.0, 0.01, &W2));
    SNAP_CHECK(b1 == rho0 && b2 == rho0, "geometry %s: size at pull-off = rho0", type);
    SNAP_CHECK_CLOSE(W1, 0.5 * F1 * d1, 1e-14, 0, "geometry %s: W = F_p d/2", type);
    SNAP_CHECK_CLOSE(W2, W1, 1e-12, 0, "geometry %s: W independent of E* (v_p -> 0 and -> inf limits equal)", type);
    SNAP_CHECK_CLOSE(F2, 10.0 * F1, 1e-12, 0, "geometry %s: F_p ~ sqrt(E*)", type);
    SNAP_CHECK_CLOSE(d2, 0.1 * d1, 1e-12, 0, "geometry %s: d_max ~ 1/sqrt(E*)", type);
    PetscCall(SnapGeometrySetCell(geo, 0.0));
    PetscCall(geo->ops.pulloff_theory(geo, 2.0, 0.01, &F1, &b1));
    if (geo->dim == 2) {
      PetscCall(geo->ops.dmax_theory(geo, 2.0, 0.01, &d1));
      PetscCall(geo->ops.work_theory(geo, 2.0, 0.01, &W1));
      SNAP_CHECK_CLOSE(F1, PetscSqrtReal(8 * PETSC_PI * 2.0 * 0.01 * rho0 * rho0 * rho0), 1e-14, 0, "geometry %s: Kendall F_p", type);
      SNAP_CHECK_CLOSE(d1, F1 / (2 * rho0 * 2.0), 1e-14, 0, "geometry %s: d = F/(2 rho0 E*)", type);
      SNAP_CHECK_CLOSE(W1, 2 * 0.01 * PETSC_PI * rho0 * rho0, 1e-14, 0, "geometry %s: W = 2 dgamma pi rho0^2", type);
    } else SNAP_CHECK_CLOSE(F1, PetscSqrtReal(2 * PETSC_PI * 2.0 * 0.01 * rho0), 1e-14, 0, "geometry %s: line punch F_p", type);
  } else {
    PetscReal xs[3] = {-d, 0, d}, hs[3];
    PetscCall(geo->ops.height(geo, 3, xs, hs));
    SNAP_CHECK_CLOSE((hs[0] - 2 * hs[1] + hs[2]) / (d * d), 1.0 / R0, 1e-6, 0, "geometry %s: h''(0) = 1/R0", type);
  }
  PetscCall(geo->ops.pulloff_theory(geo, 1.0, 0.01, &Fp, &b));
  PetscCall(geo->ops.zeroload_theory(geo, 1.0, 0.01, &a0));
  SNAP_CHECK(Fp > 0 && !PetscIsInfOrNanReal(Fp) && b > 0 && !PetscIsInfOrNanReal(b), "geometry %s: pull-off theory F_p %g, size %g", type, (double)Fp,
             (double)b);
  if (geo->flat_face) SNAP_CHECK(a0 == b, "geometry %s: zero-load size %g = size at pull-off %g (flat punch)", type, (double)a0, (double)b);
  else
    SNAP_CHECK(a0 > b && !PetscIsInfOrNanReal(a0), "geometry %s: zero-load size %g must exceed the size at pull-off %g", type, (double)a0, (double)b);
  PetscCall(SnapGeometryGetCaps(type, &caps));
  SNAP_CHECK(caps.dim == geo->dim && caps.line_jkr_state == geo->line_jkr_state && caps.flat_face == geo->flat_face,
             "geometry %s: GetCaps agrees with the object", type);
  SNAP_CHECK(!(geo->flat_face && geo->line_jkr_state), "geometry %s: a flat punch has no line-contact JKR state", type);
  SNAP_CHECK(!geo->line_jkr_state || geo->dim == 1, "geometry %s: the line-contact JKR state needs dim 1", type);
  PetscCall(SnapGeometryDestroy(&geo));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ integrators */
static PetscErrorCode CheckIntegrator(const char *type)
{
  SnapIntegrator in;

  PetscFunctionBegin;
  PetscCall(SnapIntegratorCreate(type, &in));
  SNAP_CHECK(!strcmp(in->type, type), "integrator %s: type '%s'", type, in->type);
  SNAP_CHECK(in->caps.max_internal == -1 || in->caps.max_internal >= 0, "integrator %s: capabilities not set (max_internal %d)", type,
             (int)in->caps.max_internal);
  SNAP_CHECK(in->ops.setup && in->ops.step && in->ops.interpolate && in->ops.getstats && in->ops.destroy, "integrator %s: every operation", type);
  SNAP_CHECK(in->caps.adaptive ? in->rtol > 0 : in->rtol == 0, "integrator %s: adaptive %d with rtol %g", type, (int)in->caps.adaptive,
             (double)in->rtol);
  SNAP_CHECK(in->caps.petsc_solvers == (in->ops.solver_help ? PETSC_TRUE : PETSC_FALSE), "integrator %s: petsc_solvers <=> solver_help", type);
  printf("  integrator %-6s adaptive %d, max internal variables %d, PETSc solvers %d\n", type, (int)in->caps.adaptive, (int)in->caps.max_internal,
         (int)in->caps.petsc_solvers);
  PetscCall(SnapIntegratorDestroy(&in));
  PetscCall(SnapIntegratorSolverHelp(type)); /* no -help: creates and destroys, prints nothing */
  PetscFunctionReturn(0);
}

static PetscErrorCode Run(void)
{
  char                     buf[1024], *names[MAXTYPES];
  int                      n;
  const SnapRheologyParams rp[2] = {{1.0, 100.0, 1.0}, {2.0, 7.0, 0.3}};

  PetscFunctionBegin;
  PetscCall(SnapCZMTypes(buf, sizeof(buf)));
  n = SplitTypes(buf, names);
  SNAP_CHECK(n >= 1, "no cohesive law registered");
  for (int i = 0; i < n; i++) {
    printf("  czm %s\n", names[i]);
    PetscCall(CheckCZM(names[i], 0.01, 0.0175156));
    PetscCall(CheckCZM(names[i], 0.3, 2.0));
    PetscCall(CheckCZMOptions(names[i]));
  }
  PetscCall(PetscOptionsSetValue(NULL, "-prony_E", "30,69"));
  PetscCall(PetscOptionsSetValue(NULL, "-prony_tau", "0.003,0.3"));
  PetscCall(SnapRheologyTypes(buf, sizeof(buf)));
  n = SplitTypes(buf, names);
  SNAP_CHECK(n >= 1, "no rheology registered");
  for (int i = 0; i < n; i++) {
    printf("  rheology %s\n", names[i]);
    for (int k = 0; k < 2; k++) PetscCall(CheckRheology(names[i], &rp[k]));
  }
  PetscCall(SnapGeometryTypes(buf, sizeof(buf)));
  n = SplitTypes(buf, names);
  SNAP_CHECK(n >= 1, "no geometry registered");
  for (int i = 0; i < n; i++) {
    printf("  geometry %s\n", names[i]);
    PetscCall(CheckGeometry(names[i], 1.0));
    PetscCall(CheckGeometry(names[i], 8.0));
  }
  PetscCall(SnapIntegratorTypes(buf, sizeof(buf)));
  n = SplitTypes(buf, names);
  SNAP_CHECK(n >= 1, "no integrator registered");
  for (int i = 0; i < n; i++) PetscCall(CheckIntegrator(names[i]));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(Run());
  {
    int rc = SnapTestFinish("test_contract");
    PetscCall(PetscFinalize());
    return rc;
  }
}
