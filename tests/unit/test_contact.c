/* Unit test of the contact operator (src/contact/, include/snapoff/contact.h).
 *
 * Expected values are analytic identities, not numbers from the code:
 * 1. woodbury is the exact inverse of A = F_a + P C on a zone small enough
 *    for the dense path: ||P^-1 A v - v|| <= 1e-9 ||v|| for random v, at a
 *    state with a repulsive core and cohesive zones (V'' from +kmax to
 *    -kmax), for the static multiplier (|q| E/2, k0 at q = 0) and for a
 *    DAE-like one (|q| E_eff/2 + alpha eta), in 1-D and on a 2-D (sphere)
 *    interface; GMRES preconditioned by it converges to 1e-10 in one
 *    iteration, where the fourier type needs more than five (a measured
 *    contrast, asserted only as "> 1": that is the point of the new type).
 * 2. The SPD surrogate F_a + P C_+ P (C_+ = max(C, 0)): its woodbury inverse
 *    is exact, symmetric (<x, P^-1 y> = <P^-1 x, y> to 1e-11) and positive.
 *    nystrom at full rank (eps -> 0: the box basis spans the zone) is exact
 *    too with the double basis (-contact_nystrom_single false); with the
 *    single-precision basis (the default) to the float rounding times the
 *    zone's amplification (1e-5, two GMRES iterations at most); at the
 *    default eps (no rank cap) it needs fewer GMRES iterations than
 *    fourier.
 * 3. Reuse: after a small change of the state with a good quality report the
 *    factorisation is kept (no new getrf) and GMRES still converges in at
 *    most 4 iterations; a zone larger than -contact_woodbury_max is handed to
 *    fourier (counted as a fallback) and P^-1 is then fourier's exactly.
 * 4. The interface residual is -P V'(g): mean zero, and equal to
 *    -(V' - <V'>) evaluated pointwise from the cohesive law.
 * 5. The unprojected form F_a + C (the load-controlled force-free problem,
 *    SnapContactSetUnprojected): woodbury is its exact inverse (1e-9, one
 *    GMRES iteration); the nystrom SPD surrogate (default eps and rank cap)
 *    is positive definite: preconditioned CG on the surrogate converges
 *    without an indefinite-preconditioner breakdown, projected and not.
 * 6. nystrom's reduced matrix by cached blocks (src/contact/nystrom.c
 *    Factorise): after a change of the state on one side of the zone only
 *    and a forced refactorisation, some blocks are reused and some
 *    recomputed, the preconditioner is still the exact inverse at full rank
 *    (1e-8; a stale block would make it wrong at O(1)), and it equals, bit
 *    for bit, that of a fresh operator set up at the new state (each block
 *    is a function of the basis and its own zone list only). A uniform
 *    change of the multiplier (x3) rescales the basis instead of rebuilding
 *    it, and the preconditioner is exact for the new multiplier and agrees
 *    with a fresh operator's to 1e-10. All of it for the double basis, and
 *    for the single one with its bounds (1e-5 exact, 1e-6 rescaled against
 *    fresh; bit-identity of the blocks holds in both).
 * 7. woodbury and nystrom (exact operator and SPD surrogate, projected and
 *    not) on mode-space coefficients: ApplyModes(F v) = F Apply(v) to
 *    1e-12 relative (F is orthogonal: equal up to rounding).
 * Runs on 1 and 2 ranks (the zone solve is replicated). */
#include <snapoff/contact.h>
#include <petscksp.h>
#include "snaptest.h"

typedef struct {
  SnapContact ct;
  PetscReal  *a;
  PetscBool   spd, unproj;
  SnapModel   m;
} Op;

/* A_s v = F_a v + P C_+ P v (C_+ = max(V'', 0)), or F_a v + C_+ v unprojected: built pointwise here */
static PetscErrorCode SurrogateMult(SnapModel m, Op *op, Vec v, Vec Av)
{
  Vec         Pv, cp;
  PetscScalar s, *ca;

  PetscFunctionBegin;
  PetscCall(VecDuplicate(v, &Pv));
  PetscCall(VecDuplicate(v, &cp));
  PetscCall(SnapSpectralApply(m->sp, op->a, v, Av));
  PetscCall(VecCopy(v, Pv));
  PetscCall(VecSum(v, &s));
  if (!op->unproj) PetscCall(VecShift(Pv, -PetscRealPart(s) / (PetscReal)m->N));
  PetscCall(VecCopy(m->c, cp));
  PetscCall(VecGetArray(cp, &ca));
  for (PetscInt i = 0; i < m->nlocal; i++) ca[i] = PetscMax(PetscRealPart(ca[i]), 0.0);
  PetscCall(VecRestoreArray(cp, &ca));
  PetscCall(VecPointwiseMult(Pv, cp, Pv));
  PetscCall(VecSum(Pv, &s));
  if (!op->unproj) PetscCall(VecShift(Pv, -PetscRealPart(s) / (PetscReal)m->N));
  PetscCall(VecAXPY(Av, 1.0, Pv));
  PetscCall(VecDestroy(&Pv));
  PetscCall(VecDestroy(&cp));
  PetscFunctionReturn(0);
}

/* y = A v (exact operator) or A_s v = F_a v + P C_+ P v (surrogate) */
static PetscErrorCode OpMult(Mat A, Vec v, Vec y)
{
  Op *op;

  PetscFunctionBegin;
  PetscCall(MatShellGetContext(A, &op));
  if (op->spd) {
    PetscCall(SurrogateMult(op->m, op, v, y));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapContactApply(op->ct, op->a, v, y));
  if (op->unproj) PetscCall(SnapContactCurvatureMeanAdd(op->ct, v, y));
  PetscFunctionReturn(0);
}

static PetscErrorCode OpPC(PC pc, Vec r, Vec y)
{
  Op *op;

  PetscFunctionBegin;
  PetscCall(PCShellGetContext(pc, &op));
  PetscCall(SnapContactPCApply(op->ct, r, y));
  PetscFunctionReturn(0);
}

/* u: a tip pressed in with a core g < 0 of half-width ~ w and cohesive zones */
static PetscErrorCode ContactState(SnapModel m, PetscReal depth, Vec u, PetscReal *z)
{
  PetscScalar       *ua, mean;
  const PetscScalar *ha;

  PetscFunctionBegin;
  PetscCall(VecGetArray(u, &ua));
  PetscCall(VecGetArrayRead(m->h, &ha));
  for (PetscInt i = 0; i < m->nlocal; i++) ua[i] = PetscMax(depth - PetscRealPart(ha[i]), 0.0) * 0.5;
  PetscCall(VecRestoreArrayRead(m->h, &ha));
  PetscCall(VecRestoreArray(u, &ua));
  PetscCall(VecSum(u, &mean));
  PetscCall(VecShift(u, -PetscRealPart(mean) / (PetscReal)m->N));
  *z = -depth * 0.5 - PetscRealPart(mean) / (PetscReal)m->N;
  PetscFunctionReturn(0);
}

/* GMRES (CG for the surrogate) iterations to rtol 1e-10 on A x = b with the
 * contact preconditioner; 100000 if it did not converge (reason: why) */
static PetscErrorCode KrylovItsReason(SnapModel m, Op *op, Vec b, PetscInt *its, KSPConvergedReason *why)
{
  Mat                A;
  KSP                ksp;
  PC                 pc;
  Vec                x;
  KSPConvergedReason reason;

  PetscFunctionBegin;
  PetscCall(MatCreateShell(PETSC_COMM_WORLD, m->nlocal, m->nlocal, m->N, m->N, op, &A));
  PetscCall(MatShellSetOperation(A, MATOP_MULT, (void (*)(void))OpMult));
  PetscCall(KSPCreate(PETSC_COMM_WORLD, &ksp));
  PetscCall(KSPSetOperators(ksp, A, A));
  if (op->spd) PetscCall(KSPSetType(ksp, KSPCG));
  else {
    PetscCall(KSPSetType(ksp, KSPGMRES));
    PetscCall(KSPGMRESSetRestart(ksp, 300));
  }
  PetscCall(KSPSetTolerances(ksp, 1e-10, 1e-300, PETSC_DEFAULT, 300));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(PCShellSetContext(pc, op));
  PetscCall(PCShellSetApply(pc, OpPC));
  PetscCall(VecDuplicate(b, &x));
  PetscCall(KSPSolve(ksp, b, x));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCall(KSPGetIterationNumber(ksp, its));
  if (reason <= 0) *its = 100000;
  if (why) *why = reason;
  PetscCall(VecDestroy(&x));
  PetscCall(KSPDestroy(&ksp));
  PetscCall(MatDestroy(&A));
  PetscFunctionReturn(0);
}

static PetscErrorCode KrylovIts(SnapModel m, Op *op, Vec b, PetscInt *its)
{
  PetscFunctionBegin;
  PetscCall(KrylovItsReason(m, op, b, its, NULL));
  PetscFunctionReturn(0);
}

/* ||P^-1 A v - v|| / ||v|| */
static PetscErrorCode InverseDefect(SnapModel m, Op *op, Vec v, PetscReal *rel)
{
  Vec       Av, PAv;
  PetscReal nv, nd;

  PetscFunctionBegin;
  PetscCall(VecDuplicate(v, &Av));
  PetscCall(VecDuplicate(v, &PAv));
  if (op->spd) PetscCall(SurrogateMult(m, op, v, Av));
  else {
    PetscCall(SnapContactApply(op->ct, op->a, v, Av));
    if (op->unproj) PetscCall(SnapContactCurvatureMeanAdd(op->ct, v, Av));
  }
  PetscCall(SnapContactPCApply(op->ct, Av, PAv));
  PetscCall(VecAXPY(PAv, -1.0, v));
  PetscCall(VecNorm(v, NORM_2, &nv));
  PetscCall(VecNorm(PAv, NORM_2, &nd));
  *rel = nd / nv;
  PetscCall(VecDestroy(&Av));
  PetscCall(VecDestroy(&PAv));
  PetscFunctionReturn(0);
}

/* The preconditioner on mode-space coefficients (SnapContactPCApplyModes,
 * the static minimiser's CG) against the field form: F is orthogonal, so
 * ApplyModes(F v) = F Apply(v) exactly in exact arithmetic. rel: the max
 * difference over the max of F Apply(v). */
static PetscErrorCode ModesAgree(SnapModel m, SnapContact ct, Vec v, PetscReal *rel)
{
  Vec       y, vh, yh1, yh2;
  PetscReal d, n1;

  PetscFunctionBegin;
  PetscCall(VecDuplicate(v, &y));
  PetscCall(SnapSpectralCreateModeVec(m->sp, &vh));
  PetscCall(VecDuplicate(vh, &yh1));
  PetscCall(VecDuplicate(vh, &yh2));
  PetscCall(SnapContactPCApply(ct, v, y));
  PetscCall(SnapSpectralToModes(m->sp, y, yh1));
  PetscCall(SnapSpectralToModes(m->sp, v, vh));
  PetscCall(SnapContactPCApplyModes(ct, vh, yh2));
  PetscCall(VecNorm(yh1, NORM_INFINITY, &n1));
  PetscCall(VecAXPY(yh2, -1.0, yh1));
  PetscCall(VecNorm(yh2, NORM_INFINITY, &d));
  *rel = d / n1;
  PetscCall(VecDestroy(&y));
  PetscCall(VecDestroy(&vh));
  PetscCall(VecDestroy(&yh1));
  PetscCall(VecDestroy(&yh2));
  PetscFunctionReturn(0);
}

static PetscErrorCode Scene(PetscInt dim, SnapScene *sc)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsClearValue(NULL, "-geometry"));
  if (dim == 1) {
    PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
    PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.015625")); /* N = 256 */
    PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.02"));
    PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "0.01"));
  } else {
    PetscCall(PetscOptionsSetValue(NULL, "-geometry", "sphere"));
    PetscCall(PetscOptionsSetValue(NULL, "-L", "0.5"));
    PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.015625")); /* 32^2 */
    PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.002"));
    PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "2e-4"));
  }
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, sc));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestDim(PetscInt dim)
{
  SnapScene        sc;
  SnapModel        m;
  Op               op;
  Vec              u, v, w, f;
  PetscRandom      rnd;
  PetscReal        z, rel, depth = dim == 1 ? 0.02 : 0.004;
  PetscInt         nm, its_wb, its_fo, its;
  SnapContactStats st0, st1;
  PetscScalar      s;

  PetscFunctionBegin;
  PetscCall(Scene(dim, &sc));
  PetscCall(SnapModelCreate(&sc, &m));
  nm = SnapSpectralNumModes(m->sp);
  /* no rank cap: the default eps alone decides the nystrom rank (with the
   * cap of 200 the 2-D static case is cut short and nystrom is no better
   * than fourier there: 66 against 64 iterations, docs/numerics.md) */
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_rmax", "100000"));
  PetscCall(SnapContactCreate(m, NULL, &op.ct));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_rmax"));
  PetscCall(PetscMalloc1(nm, &op.a));
  op.spd    = PETSC_FALSE;
  op.unproj = PETSC_FALSE;
  op.m      = m;
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(VecDuplicate(u, &v));
  PetscCall(VecDuplicate(u, &w));
  PetscCall(VecDuplicate(u, &f));
  PetscCall(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 7));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(VecSetRandom(v, rnd));
  PetscCall(ContactState(m, depth, u, &z));
  PetscCall(SnapContactLinearise(op.ct, z, u));
  {
    /* the state has a core (V'' = kmax), negative curvature and a free surface */
    PetscReal cmin, cmax;
    PetscCall(VecMin(m->c, NULL, &cmin));
    PetscCall(VecMax(m->c, NULL, &cmax));
    SNAP_CHECK(cmax > 0.99 * m->czm->kmax && cmin < -0.5 * m->czm->kmax, "%dD state: V'' spans [%g, %g], kmax %g", (int)dim, (double)cmin,
               (double)cmax, (double)m->czm->kmax);
  }
  for (PetscInt mult = 0; mult < 2; mult++) {
    /* static: |q| E0/2, k0; DAE-like: |q| E_eff/2 + alpha eta (E_eff = 7, alpha eta = 3) */
    PetscCall(SnapModelStiffnessMultiplier(m, mult ? 7.0 : 1.0, mult ? 3.0 : 0.0, op.a));
    PetscCall(SnapContactSetPCType(op.ct, "woodbury"));
    PetscCall(SnapContactPCSetUp(op.ct, op.a));
    PetscCall(SnapContactGetStats(op.ct, &st0));
    SNAP_CHECK(st0.factorisations >= 1 && st0.fallbacks == 0 && st0.zone_last > 0, "%dD woodbury set-up: %d factorisations, zone %d", (int)dim,
               (int)st0.factorisations, (int)st0.zone_last);
    PetscCall(InverseDefect(m, &op, v, &rel));
    SNAP_CHECK(rel <= 1e-9, "%dD woodbury exact inverse (multiplier %d): ||P^-1 A v - v||/||v|| = %.3g (zone %d points)", (int)dim, (int)mult,
               (double)rel, (int)st0.zone_last);
    PetscCall(KrylovIts(m, &op, v, &its_wb));
    SNAP_CHECK(its_wb == 1, "%dD woodbury: GMRES iterations %d (expected 1)", (int)dim, (int)its_wb);
    PetscCall(SnapContactSetPCType(op.ct, "fourier"));
    PetscCall(SnapContactPCSetUp(op.ct, op.a));
    PetscCall(KrylovIts(m, &op, v, &its_fo));
    {
      /* nystrom: with eps -> 0 the basis spans the box and the inverse is
       * exact; at the default eps it is spectrally equivalent (fewer GMRES
       * iterations than fourier) */
      PetscInt its_ny;
      PetscCall(SnapContactSetPCType(op.ct, "nystrom"));
      PetscCall(SnapContactPCSetUp(op.ct, op.a));
      PetscCall(KrylovIts(m, &op, v, &its_ny));
      SNAP_CHECK(its_ny < its_fo, "%dD nystrom (eps 0.3, no rank cap): GMRES iterations %d, fourier %d", (int)dim, (int)its_ny, (int)its_fo);
      PetscCall(SnapContactDestroy(&op.ct));
      for (PetscInt single = 0; single < 2; single++) {
        PetscInt its_full;
        PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_eps", "1e-12"));
        PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_rmax", "100000"));
        PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_single", single ? "true" : "false"));
        PetscCall(SnapContactCreate(m, NULL, &op.ct));
        PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_eps"));
        PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_rmax"));
        PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_single"));
        PetscCall(SnapContactLinearise(op.ct, z, u));
        PetscCall(SnapContactSetPCType(op.ct, "nystrom"));
        PetscCall(SnapContactPCSetUp(op.ct, op.a));
        PetscCall(InverseDefect(m, &op, v, &rel));
        if (!single) SNAP_CHECK(rel <= 1e-8, "%dD nystrom (double) at full rank exact: ||P^-1 A v - v||/||v|| = %.3g", (int)dim, (double)rel);
        else {
          /* the single-precision basis U_f = U + E, |E| <= 2^-24 |U|: at
           * full rank (W square, orthogonal) the approximation it inverts
           * exactly is G + W E^T, so the defect is the float rounding
           * (6e-8) times the zone's amplification ||(I + C G)^-1 C G||
           * (O(10-100) for this state): bound 1e-5 (measured 1.4e-8 to
           * 1.6e-7), and GMRES needs at most two iterations */
          PetscCall(KrylovIts(m, &op, v, &its_full));
          SNAP_CHECK(rel <= 1e-5 && its_full <= 2, "%dD nystrom (single) at full rank: ||P^-1 A v - v||/||v|| = %.3g, GMRES its %d", (int)dim,
                     (double)rel, (int)its_full);
        }
        if (!single) PetscCall(SnapContactDestroy(&op.ct));
      }
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%dD multiplier %d: nystrom (eps 0.3) %d GMRES its\n", (int)dim, (int)mult, (int)its_ny));
    }
    SNAP_CHECK(its_fo > 1, "%dD fourier: GMRES iterations %d (the zone is not uniform: more than 1 expected)", (int)dim, (int)its_fo);
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%dD multiplier %d: GMRES its to 1e-10: woodbury %d, fourier %d; zone %d of %d points\n", (int)dim,
                          (int)mult, (int)its_wb, (int)its_fo, (int)st0.zone_last, (int)m->N));
  }
  /* 2. SPD surrogate */
  PetscCall(SnapModelStiffnessMultiplier(m, 1.0, 0.0, op.a));
  PetscCall(SnapContactSetSPDPCType(op.ct, "woodbury"));
  PetscCall(SnapContactPCSetUpSPD(op.ct, op.a));
  op.spd = PETSC_TRUE;
  PetscCall(InverseDefect(m, &op, v, &rel));
  SNAP_CHECK(rel <= 1e-9, "%dD woodbury SPD surrogate exact: %.3g", (int)dim, (double)rel);
  {
    PetscScalar a1, a2, a3;
    PetscReal   nrm;
    PetscCall(VecSetRandom(w, rnd));
    PetscCall(SnapContactPCApply(op.ct, v, f));
    PetscCall(VecDot(w, f, &a1)); /* <w, P^-1 v> */
    PetscCall(SnapContactPCApply(op.ct, w, f));
    PetscCall(VecDot(f, v, &a2)); /* <P^-1 w, v> */
    PetscCall(VecDot(f, w, &a3)); /* <P^-1 w, w> */
    PetscCall(VecNorm(f, NORM_2, &nrm));
    SNAP_CHECK_CLOSE(PetscRealPart(a1), PetscRealPart(a2), 1e-11, 0, "%dD SPD surrogate symmetric", (int)dim);
    SNAP_CHECK(PetscRealPart(a3) > 0, "%dD SPD surrogate positive: <P^-1 w, w> = %g", (int)dim, (double)PetscRealPart(a3));
  }
  op.spd = PETSC_FALSE;
  /* 3. reuse: a nearby state, good quality report: the factors are kept */
  PetscCall(SnapContactSetPCType(op.ct, "woodbury"));
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st0));
  PetscCall(SnapContactLinearise(op.ct, z + 1e-3 * m->czm->gc, u));
  PetscCall(SnapContactPCSetQuality(op.ct, 1.0));
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st1));
  SNAP_CHECK(st1.factorisations == st0.factorisations, "%dD reuse: factorisations %d -> %d (expected kept)", (int)dim, (int)st0.factorisations,
             (int)st1.factorisations);
  PetscCall(KrylovIts(m, &op, v, &its));
  SNAP_CHECK(its <= 4, "%dD reused factors: GMRES iterations %d (<= 4)", (int)dim, (int)its);
  PetscCall(SnapContactPCSetQuality(op.ct, 10.0)); /* a poor report: refactorised */
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st1));
  SNAP_CHECK(st1.factorisations == st0.factorisations + 1, "%dD poor quality: refactorised (%d -> %d)", (int)dim, (int)st0.factorisations,
             (int)st1.factorisations);
  PetscCall(InverseDefect(m, &op, v, &rel));
  SNAP_CHECK(rel <= 1e-9, "%dD after refactorisation exact: %.3g", (int)dim, (double)rel);
  PetscCall(SnapContactDestroy(&op.ct));
  /* zone larger than -contact_woodbury_max: fourier, counted */
  PetscCall(PetscOptionsSetValue(NULL, "-contact_woodbury_max", "3"));
  PetscCall(SnapContactCreate(m, NULL, &op.ct));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_woodbury_max"));
  PetscCall(SnapContactSetPCType(op.ct, "woodbury"));
  PetscCall(SnapContactLinearise(op.ct, z, u));
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st1));
  SNAP_CHECK(st1.fallbacks == 1 && st1.factorisations == 0, "%dD zone > woodbury_max: fallbacks %d, factorisations %d", (int)dim, (int)st1.fallbacks,
             (int)st1.factorisations);
  {
    /* then P^-1 = (a + cbar)^-1, cbar = max(<V''>, 0), built here */
    PetscReal *fi, cbar;
    PetscCall(VecSum(m->c, &s));
    cbar = PetscMax(PetscRealPart(s) / (PetscReal)m->N, 0.0);
    PetscCall(PetscMalloc1(nm, &fi));
    for (PetscInt k = 0; k < nm; k++) fi[k] = k == SnapSpectralMeanMode(m->sp) ? 1.0 / op.a[k] : 1.0 / (op.a[k] + cbar); /* local modes */
    PetscCall(SnapSpectralApply(m->sp, fi, v, w));
    PetscCall(SnapContactPCApply(op.ct, v, f));
    PetscCall(VecAXPY(f, -1.0, w));
    PetscCall(VecNorm(f, NORM_INFINITY, &rel));
    PetscCall(VecNorm(w, NORM_INFINITY, &z));
    SNAP_CHECK(rel <= 1e-13 * z, "%dD fallback is fourier: max diff %.3g", (int)dim, (double)rel);
    PetscCall(PetscFree(fi));
  }
  /* 4. interface residual */
  PetscCall(ContactState(m, depth, u, &z));
  PetscCall(SnapContactInterfaceResidual(op.ct, z, u, PETSC_FALSE, f));
  PetscCall(VecSum(f, &s));
  SNAP_CHECK(PetscAbsReal(PetscRealPart(s)) <= 1e-12 * m->N * m->czm->sigma_c, "%dD interface residual has mean zero: sum %.3g", (int)dim,
             (double)PetscRealPart(s));
  {
    Vec          g;
    PetscScalar *ga, *wa, mean;
    PetscCall(VecDuplicate(u, &g));
    PetscCall(SnapModelGap(m, z, u, g));
    PetscCall(VecGetArray(g, &ga));
    PetscCall(VecGetArray(w, &wa));
    SnapCZMEval(m->czm, m->nlocal, ga, NULL, wa, NULL); /* w = V'(g) */
    PetscCall(VecRestoreArray(w, &wa));
    PetscCall(VecRestoreArray(g, &ga));
    PetscCall(VecSum(w, &mean));
    PetscCall(VecShift(w, -PetscRealPart(mean) / (PetscReal)m->N));
    PetscCall(VecAXPY(f, 1.0, w)); /* f = -(V' - <V'>) */
    PetscCall(VecNorm(f, NORM_INFINITY, &rel));
    SNAP_CHECK(rel <= 1e-14 * m->czm->sigma_c, "%dD interface residual = -(V' - <V'>): max diff %.3g", (int)dim, (double)rel);
    PetscCall(VecDestroy(&g));
  }
  /* 5. unprojected form F_a + C; SPD surrogates under CG, with the rank cut
   * to 4 so that the Nystrom residual G - G~ is large (without its bound the
   * surrogate is then indefinite: CG breaks down, checked by hand) */
  PetscCall(SnapContactDestroy(&op.ct));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_rmax", "4"));
  PetscCall(SnapContactCreate(m, NULL, &op.ct));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_rmax"));
  PetscCall(ContactState(m, depth, u, &z));
  PetscCall(SnapContactLinearise(op.ct, z, u));
  PetscCall(SnapModelStiffnessMultiplier(m, 1.0, 0.0, op.a)); /* a(0) = k0: the stand-in for the missing mean-mode stiffness */
  PetscCall(SnapContactSetUnprojected(op.ct, PETSC_TRUE));
  op.unproj = PETSC_TRUE;
  PetscCall(SnapContactSetPCType(op.ct, "woodbury"));
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(InverseDefect(m, &op, v, &rel));
  SNAP_CHECK(rel <= 1e-9, "%dD woodbury, unprojected form: ||P^-1 A v - v||/||v|| = %.3g", (int)dim, (double)rel);
  PetscCall(KrylovIts(m, &op, v, &its));
  SNAP_CHECK(its == 1, "%dD woodbury, unprojected form: GMRES iterations %d (expected 1)", (int)dim, (int)its);
  for (PetscInt up = 0; up < 2; up++) {
    KSPConvergedReason why;
    PetscCall(SnapContactSetUnprojected(op.ct, up ? PETSC_TRUE : PETSC_FALSE));
    op.unproj = up ? PETSC_TRUE : PETSC_FALSE;
    PetscCall(SnapContactSetSPDPCType(op.ct, "nystrom"));
    PetscCall(SnapContactPCSetUpSPD(op.ct, op.a));
    op.spd = PETSC_TRUE;
    PetscCall(KrylovItsReason(m, &op, v, &its, &why));
    SNAP_CHECK(why > 0, "%dD nystrom SPD surrogate (%s): CG %s after %d iterations", (int)dim, up ? "unprojected" : "projected",
               KSPConvergedReasons[why], (int)its);
    PetscCall(
        PetscPrintf(PETSC_COMM_WORLD, "%dD nystrom SPD surrogate (%s): CG iterations %d\n", (int)dim, up ? "unprojected" : "projected", (int)its));
    /* 7. the zone types on mode-space coefficients: the field form's values
     * up to rounding (one FFT pair instead of three) */
    {
      /* nystrom SPD (set up above), woodbury SPD, woodbury and nystrom (the exact operator's) */
      const char *const type[4] = {"nystrom", "woodbury", "woodbury", "nystrom"};
      for (PetscInt k = 0; k < 4; k++) {
        const PetscBool spd = k < 2 ? PETSC_TRUE : PETSC_FALSE;
        if (k == 1) PetscCall(SnapContactSetSPDPCType(op.ct, type[k]));
        if (k == 3) PetscCall(SnapContactSetPCType(op.ct, type[k]));
        if (k == 1) PetscCall(SnapContactPCSetUpSPD(op.ct, op.a));
        if (k >= 2) PetscCall(SnapContactPCSetUp(op.ct, op.a));
        PetscCall(ModesAgree(m, op.ct, v, &rel));
        SNAP_CHECK(rel <= 1e-12, "%dD %s%s (%s) on modes: max rel. diff %.3g from the field form", (int)dim, type[k], spd ? " SPD" : "",
                   up ? "unprojected" : "projected", (double)rel);
      }
    }
    PetscCall(SnapContactSetPCType(op.ct, "woodbury"));
    op.spd = PETSC_FALSE;
  }
  PetscCall(SnapContactSetUnprojected(op.ct, PETSC_FALSE));
  op.unproj = PETSC_FALSE;
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(VecDestroy(&u));
  PetscCall(VecDestroy(&v));
  PetscCall(VecDestroy(&w));
  PetscCall(VecDestroy(&f));
  PetscCall(PetscFree(op.a));
  PetscCall(SnapContactDestroy(&op.ct));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}

static PetscErrorCode FullRankNystrom(SnapModel m, PetscBool single, SnapContact *ct)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_single", single ? "true" : "false"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_eps", "1e-12"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_rmax", "100000"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_max_fraction", "1"));
  PetscCall(SnapContactCreate(m, "nystrom", ct));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_eps"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_rmax"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_max_fraction"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_single"));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestNystromBlocks(PetscBool single)
{
  SnapScene        sc;
  SnapModel        m;
  Op               op;
  SnapContact      ct2;
  Vec              u, v, y1, y2;
  PetscRandom      rnd;
  PetscReal        z, rel, d, ny1, *a3;
  PetscInt         nm;
  SnapContactStats st0, st1;
  /* full rank: exact (double) or to the float rounding of the basis times the zone's amplification (single: section 2) */
  const PetscReal   tol  = single ? 1e-5 : 1e-8;
  const char *const prec = single ? "single" : "double";

  PetscFunctionBegin;
  PetscCall(PetscOptionsClearValue(NULL, "-geometry"));
  PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.001953125")); /* N = 2048: the zone spans several blocks of 64 rows */
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.01"));
  PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "0.01"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &sc));
  PetscCall(SnapModelCreate(&sc, &m));
  nm = SnapSpectralNumModes(m->sp);
  PetscCall(PetscMalloc2(nm, &op.a, nm, &a3));
  op.spd    = PETSC_FALSE;
  op.unproj = PETSC_FALSE;
  op.m      = m;
  PetscCall(FullRankNystrom(m, single, &op.ct));
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(VecDuplicate(u, &v));
  PetscCall(VecDuplicate(u, &y1));
  PetscCall(VecDuplicate(u, &y2));
  PetscCall(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 11));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(VecSetRandom(v, rnd));
  PetscCall(ContactState(m, 0.01, u, &z));
  PetscCall(SnapModelStiffnessMultiplier(m, 7.0, 3.0, op.a));
  PetscCall(SnapContactLinearise(op.ct, z, u));
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st0));
  /* the state moved on the right half of the cell only (a tiny amount: the
   * zone keeps its points, its right cohesive zone changes its curvature) */
  {
    PetscScalar *ua;
    PetscInt     lo, hi;
    PetscCall(VecGetOwnershipRange(u, &lo, &hi));
    PetscCall(VecGetArray(u, &ua));
    for (PetscInt i = lo; i < hi; i++)
      if (i > m->N / 2) ua[i - lo] += 1e-6 * m->czm->gc;
    PetscCall(VecRestoreArray(u, &ua));
  }
  PetscCall(SnapContactLinearise(op.ct, z, u));
  PetscCall(SnapContactPCSetQuality(op.ct, 1e6)); /* a poor report: refactorised */
  PetscCall(SnapContactPCSetUp(op.ct, op.a));
  PetscCall(SnapContactGetStats(op.ct, &st1));
  SNAP_CHECK(st1.factorisations == st0.factorisations + 1 && st1.basis_builds == st0.basis_builds, "nystrom blocks: refactorised on the same basis");
  SNAP_CHECK(st1.blocks_reused > st0.blocks_reused && st1.blocks_recomputed > st0.blocks_recomputed,
             "nystrom blocks: reused %d, recomputed %d (both expected > 0; before %d, %d)", (int)(st1.blocks_reused - st0.blocks_reused),
             (int)(st1.blocks_recomputed - st0.blocks_recomputed), (int)st0.blocks_reused, (int)st0.blocks_recomputed);
  PetscCall(InverseDefect(m, &op, v, &rel));
  SNAP_CHECK(rel <= tol, "nystrom blocks (%s): exact after the partial refactorisation: %.3g", prec, (double)rel);
  PetscCall(FullRankNystrom(m, single, &ct2));
  PetscCall(SnapContactLinearise(ct2, z, u));
  PetscCall(SnapContactPCSetUp(ct2, op.a));
  PetscCall(SnapContactPCApply(op.ct, v, y1));
  PetscCall(SnapContactPCApply(ct2, v, y2));
  PetscCall(VecAXPY(y2, -1.0, y1));
  PetscCall(VecNorm(y2, NORM_INFINITY, &d));
  SNAP_CHECK(d == 0.0, "nystrom blocks (%s): reused blocks against a fresh operator: max diff %.3g (must be bit-identical)", prec, (double)d);
  PetscCall(SnapContactDestroy(&ct2));
  /* a uniform change of the multiplier: the basis is rescaled, not rebuilt */
  for (PetscInt k = 0; k < nm; k++) a3[k] = 3.0 * op.a[k];
  PetscCall(SnapContactGetStats(op.ct, &st0));
  PetscCall(SnapContactPCSetUp(op.ct, a3));
  PetscCall(SnapContactGetStats(op.ct, &st1));
  SNAP_CHECK(st1.basis_rescales == st0.basis_rescales + 1 && st1.basis_builds == st0.basis_builds, "nystrom: x3 multiplier rescales the basis");
  {
    PetscReal *asave = op.a;
    op.a             = a3;
    PetscCall(InverseDefect(m, &op, v, &rel));
    op.a = asave;
  }
  SNAP_CHECK(rel <= tol, "nystrom (%s): exact after the rescaling: %.3g", prec, (double)rel);
  PetscCall(FullRankNystrom(m, single, &ct2));
  PetscCall(SnapContactLinearise(ct2, z, u));
  PetscCall(SnapContactPCSetUp(ct2, a3));
  PetscCall(SnapContactPCApply(op.ct, v, y1));
  PetscCall(SnapContactPCApply(ct2, v, y2));
  PetscCall(VecNorm(y1, NORM_INFINITY, &ny1));
  PetscCall(VecAXPY(y2, -1.0, y1));
  PetscCall(VecNorm(y2, NORM_INFINITY, &d));
  /* double: the rescaled basis s U and a fresh G_BB W agree to rounding; single: s fl(U) against fl(U/rho), the float rounding
   * (6e-8) times the amplification, bound 1e-6 */
  SNAP_CHECK(d <= (single ? 1e-6 : 1e-10) * ny1, "nystrom (%s): rescaled against a fresh basis: max diff %.3g (%g of %.3g)", prec, (double)d,
             single ? 1e-6 : 1e-10, (double)ny1);
  PetscCall(SnapContactDestroy(&ct2));
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(VecDestroy(&u));
  PetscCall(VecDestroy(&v));
  PetscCall(VecDestroy(&y1));
  PetscCall(VecDestroy(&y2));
  PetscCall(PetscFree2(op.a, a3));
  PetscCall(SnapContactDestroy(&op.ct));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}

/* The rank in use (-contact_nystrom_trim, line contacts): a basis built for
 * a(q) and kept (rescaled) when a(q) grows six-fold uses only the leading
 * functions the new a(q) asks for, and that preconditioner is the one a
 * fresh operator builds at the new a(q) (the same box, the same rank, U_B's
 * leading columns = G_BB W of that rank up to the rescaling's rounding:
 * double basis, 1e-10 relative). Without the trim the kept operator keeps
 * every function (the check that the trim happened). */
static PetscErrorCode Trimmed(SnapModel m, PetscBool trim, SnapContact *ct)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_single", "false"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_rmax", "100000"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_max_fraction", "1"));
  PetscCall(PetscOptionsSetValue(NULL, "-contact_nystrom_trim", trim ? "true" : "false"));
  PetscCall(SnapContactCreate(m, "nystrom", ct));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_single"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_rmax"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_max_fraction"));
  PetscCall(PetscOptionsClearValue(NULL, "-contact_nystrom_trim"));
  PetscFunctionReturn(0);
}

static PetscErrorCode TestNystromTrim(void)
{
  SnapScene        sc;
  SnapModel        m;
  SnapContact      ct1, ct2, ct3;
  Vec              u, v, y1, y2;
  PetscRandom      rnd;
  PetscReal        z, d, ny1, *a1, *a6;
  PetscInt         nm;
  SnapContactStats s1, s1b, s2, s3;

  PetscFunctionBegin;
  PetscCall(PetscOptionsClearValue(NULL, "-geometry"));
  PetscCall(PetscOptionsSetValue(NULL, "-L", "4"));
  PetscCall(PetscOptionsSetValue(NULL, "-dx", "0.001953125")); /* N = 2048 */
  PetscCall(PetscOptionsSetValue(NULL, "-gc", "0.01"));
  PetscCall(PetscOptionsSetValue(NULL, "-dgamma", "0.01"));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &sc));
  PetscCall(SnapModelCreate(&sc, &m));
  nm = SnapSpectralNumModes(m->sp);
  PetscCall(PetscMalloc2(nm, &a1, nm, &a6));
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(VecDuplicate(u, &v));
  PetscCall(VecDuplicate(u, &y1));
  PetscCall(VecDuplicate(u, &y2));
  PetscCall(PetscRandomCreate(PETSC_COMM_WORLD, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 5));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(VecSetRandom(v, rnd));
  PetscCall(ContactState(m, 0.01, u, &z));
  PetscCall(SnapModelStiffnessMultiplier(m, 1.0, 0.0, a1)); /* the relaxed modulus: a high rank */
  for (PetscInt k = 0; k < nm; k++) a6[k] = 6.0 * a1[k];
  PetscCall(Trimmed(m, PETSC_TRUE, &ct1));
  PetscCall(Trimmed(m, PETSC_FALSE, &ct3));
  PetscCall(SnapContactLinearise(ct1, z, u));
  PetscCall(SnapContactLinearise(ct3, z, u));
  PetscCall(SnapContactPCSetUp(ct1, a1));
  PetscCall(SnapContactPCSetUp(ct3, a1));
  PetscCall(SnapContactGetStats(ct1, &s1));
  PetscCall(SnapContactPCSetUp(ct1, a6));
  PetscCall(SnapContactPCSetUp(ct3, a6));
  PetscCall(SnapContactGetStats(ct1, &s1b));
  PetscCall(SnapContactGetStats(ct3, &s3));
  SNAP_CHECK(s1b.basis_builds == s1.basis_builds && s1b.basis_rescales == s1.basis_rescales + 1, "nystrom trim: x6 multiplier rescales the basis");
  SNAP_CHECK(s1b.rank < s1.rank && s3.rank == s1.rank, "nystrom trim: rank in use %d after x6 (built %d; %d without the trim): must fall",
             (int)s1b.rank, (int)s1.rank, (int)s3.rank);
  PetscCall(Trimmed(m, PETSC_TRUE, &ct2));
  PetscCall(SnapContactLinearise(ct2, z, u));
  PetscCall(SnapContactPCSetUp(ct2, a6));
  PetscCall(SnapContactGetStats(ct2, &s2));
  SNAP_CHECK(s2.rank == s1b.rank, "nystrom trim: rank in use %d, a fresh build at the same a(q) %d", (int)s1b.rank, (int)s2.rank);
  PetscCall(SnapContactPCApply(ct1, v, y1));
  PetscCall(SnapContactPCApply(ct2, v, y2));
  PetscCall(VecNorm(y1, NORM_INFINITY, &ny1));
  PetscCall(VecAXPY(y2, -1.0, y1));
  PetscCall(VecNorm(y2, NORM_INFINITY, &d));
  SNAP_CHECK(d <= 1e-10 * ny1, "nystrom trim: the leading %d of %d functions against a fresh basis of that rank: max diff %.3g (1e-10 of %.3g)",
             (int)s1b.rank, (int)s1.rank, (double)d, (double)ny1);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "nystrom trim: rank %d built, %d in use after x6 (fresh build %d), against the fresh basis %.3g of %.3g\n",
                        (int)s1.rank, (int)s1b.rank, (int)s2.rank, (double)d, (double)ny1));
  PetscCall(SnapContactDestroy(&ct1));
  PetscCall(SnapContactDestroy(&ct2));
  PetscCall(SnapContactDestroy(&ct3));
  PetscCall(PetscRandomDestroy(&rnd));
  PetscCall(VecDestroy(&u));
  PetscCall(VecDestroy(&v));
  PetscCall(VecDestroy(&y1));
  PetscCall(VecDestroy(&y2));
  PetscCall(PetscFree2(a1, a6));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  int status;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(TestDim(1));
  PetscCall(TestDim(2));
  PetscCall(TestNystromBlocks(PETSC_FALSE));
  PetscCall(TestNystromBlocks(PETSC_TRUE));
  PetscCall(TestNystromTrim());
  status = SnapTestFinish("test_contact");
  PetscCall(PetscFinalize());
  return status;
}
