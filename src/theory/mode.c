/* -mode theory: the Persson-Brener curves G(v)/G0, F_p(v)/F_p(0) and
 * q_c(v)/q0 for the scene's rheology, beside the static cylinder pull-off
 * (spec section 7; docs/theory.md).
 *
 * The JSON summary (SnapSummary, output.h) holds the arrays v, G_over_G0,
 * Fp_ratio, qc_over_q0 beside the scalars. With -output, the same curves are
 * also written as CSV (SnapCSV). */
#include <snapoff/modes.h>
#include <snapoff/theory.h>
#include <snapoff/output.h>
#include <snapoff/version.h>
#include <snapoff/checks.h>
#include <snapoff/geometry_report.h>
#include <stdio.h>
#include <string.h>
#include <math.h>

/* ------------------------------------------------------------ options */
PetscErrorCode SnapTheoryParamsFromOptions(MPI_Comm comm, const SnapScene *scene, SnapRheology rh, SnapTheoryParams *p)
{
  PetscReal buf[SNAP_THEORY_MAX_V + 1];
  PetscInt  nv = SNAP_THEORY_MAX_V + 1, nfv = SNAP_THEORY_MAX_V + 1, nfr = SNAP_THEORY_MAX_V + 1;
  PetscBool vset = PETSC_FALSE, fvset = PETSC_FALSE, frset = PETSC_FALSE, sls;
  PetscReal fr[SNAP_THEORY_MAX_V + 1];

  PetscFunctionBegin;
  PetscCall(PetscMemzero(p, sizeof(*p)));
  p->q0 = 2.0 * PETSC_PI / 0.019; /* the paper's a0 = 0.019, read as a0 = 2 pi/q0 */
  p->nv = 25;                     /* 4 per decade, 1e-4 .. 1e2 */
  for (PetscInt k = 0; k < p->nv; k++) p->v[k] = PetscPowReal(10.0, -4.0 + 0.25 * (PetscReal)k);
  /* the closed form is the three-element solid's: one internal variable (asked of the rheology, not its name) */
  sls       = SnapRheologyNumInternal(rh) == 1 ? PETSC_TRUE : PETSC_FALSE;
  p->method = sls ? SNAP_THEORY_CLOSED_FORM : SNAP_THEORY_QUADRATURE;
  /* what -help shows as the current values */
  PetscCall(PetscArrayzero(buf, SNAP_THEORY_MAX_V + 1));
  PetscCall(PetscArrayzero(fr, SNAP_THEORY_MAX_V + 1));
  PetscCall(PetscArraycpy(buf, p->v, p->nv));

  PetscOptionsBegin(comm, NULL, "Persson-Brener theory (-mode theory; spec section 7)", NULL);
  PetscCall(PetscOptionsReal("-theory_q0",
                             "Static cut-off wave number q0 = q_c(0) [1/length]; default 2 pi/0.019 (paper's a0 = 0.019 read as 2 pi/q0)", NULL,
                             p->q0, &p->q0, &p->q0_set));
  PetscCall(PetscOptionsRealArray("-theory_v",
                                  "Crack-tip speeds v [length/time], comma-separated, 1 to 256 values >= 0; default 25 log-spaced from 1e-4 to 1e2",
                                  NULL, buf, &nv, &vset));
  PetscCall(PetscOptionsEnum("-theory_method",
                             "Evaluation of I(omega): closed_form (three-element model only) or quadrature (any rheology); default closed_form for "
                             "a rheology with one internal variable (sls_maxwell, sls_kelvin, one-arm prony), quadrature otherwise",
                             "SnapTheoryMethod", SnapTheoryMethods, (PetscEnum)p->method, (PetscEnum *)&p->method, &p->method_set));
  PetscCall(PetscOptionsRealArray("-theory_fit_v",
                                  "Fit q0 to these small-v crack-tip speeds [length/time] (with -theory_fit_Fp_ratio; replaces -theory_q0)", NULL,
                                  p->fit_v, &nfv, &fvset));
  PetscCall(
      PetscOptionsRealArray("-theory_fit_Fp_ratio", "Measured F_p(v)/F_p(0) [dimensionless] at the speeds of -theory_fit_v", NULL, fr, &nfr, &frset));
  PetscOptionsEnd();

  {
    PetscBool has = PETSC_FALSE;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-theory_v", &has));
    PetscCheck(!has || vset, comm, PETSC_ERR_USER, "option -theory_v: no values given; give 1 to %d comma-separated crack-tip speeds >= 0",
               SNAP_THEORY_MAX_V);
  }
  if (vset) {
    PetscCheck(nv >= 1 && nv <= SNAP_THEORY_MAX_V, comm, PETSC_ERR_USER,
               "option -theory_v: %s values given; give 1 to %d comma-separated crack-tip speeds >= 0",
               nv > SNAP_THEORY_MAX_V ? "more than 256" : "no", SNAP_THEORY_MAX_V);
    p->nv = nv;
    for (PetscInt k = 0; k < nv; k++) p->v[k] = buf[k];
  }
  for (PetscInt k = 0; k < p->nv; k++)
    PetscCheck(p->v[k] >= 0 && !PetscIsInfOrNanReal(p->v[k]), comm, PETSC_ERR_USER,
               "option -theory_v: value %g at position %" PetscInt_FMT " is not allowed; crack-tip speeds must be finite and >= 0", (double)p->v[k],
               k + 1);
  PetscCheck(p->q0 > 0 && !PetscIsInfOrNanReal(p->q0), comm, PETSC_ERR_USER,
             "option -theory_q0: value %g is not allowed; the cut-off wave number must be finite and > 0", (double)p->q0);
  for (PetscInt k = 0; k < p->nv; k++)
    PetscCheck(!PetscIsInfOrNanReal(p->v[k] * p->q0), comm, PETSC_ERR_USER,
               "option -theory_v: value %g at position %" PetscInt_FMT " times q0 = %g overflows; use smaller speeds", (double)p->v[k], k + 1,
               (double)p->q0);
  if (p->method == SNAP_THEORY_CLOSED_FORM) {
    PetscBool has;
    PetscCall(SnapTheoryHasClosedForm(rh, &has));
    PetscCheck(has, comm, PETSC_ERR_USER,
               "option -theory_method: closed_form needs a three-element rheology (one internal variable), but -rheology %s has %" PetscInt_FMT
               "; use -theory_method quadrature",
               scene->rheology, rh->m);
  }
  PetscCheck(fvset == frset, comm, PETSC_ERR_USER, "option %s: given without %s; the q0 fit needs both",
             fvset ? "-theory_fit_v" : "-theory_fit_Fp_ratio", fvset ? "-theory_fit_Fp_ratio" : "-theory_fit_v");
  if (fvset) {
    PetscCheck(nfv >= 1 && nfv <= SNAP_THEORY_MAX_V, comm, PETSC_ERR_USER, "option -theory_fit_v: give 1 to %d comma-separated speeds > 0",
               SNAP_THEORY_MAX_V);
    PetscCheck(nfr == nfv, comm, PETSC_ERR_USER,
               "option -theory_fit_Fp_ratio: %" PetscInt_FMT " values given, but -theory_fit_v has %" PetscInt_FMT "; both must have the same length",
               nfr, nfv);
    PetscCheck(!p->q0_set, comm, PETSC_ERR_USER,
               "option -theory_q0: given together with -theory_fit_v; q0 is either given or fitted, use one of them");
    for (PetscInt k = 0; k < nfv; k++) {
      PetscCheck(p->fit_v[k] > 0 && !PetscIsInfOrNanReal(p->fit_v[k]), comm, PETSC_ERR_USER,
                 "option -theory_fit_v: value %g at position %" PetscInt_FMT " is not allowed; speeds must be finite and > 0", (double)p->fit_v[k],
                 k + 1);
      PetscCheck(fr[k] > 0 && !PetscIsInfOrNanReal(fr[k]), comm, PETSC_ERR_USER,
                 "option -theory_fit_Fp_ratio: value %g at position %" PetscInt_FMT " is not allowed; F_p/F_p(0) must be finite and > 0",
                 (double)fr[k], k + 1);
      p->fit_Fp_ratio[k] = fr[k];
    }
    p->nfit = nfv;
    /* the fit's own preconditions, as option errors (SnapTheoryFitQ0 checks them too) */
    {
      PetscReal c1, Gpl, svy = 0.0, sv = 0.0;
      PetscCall(SnapTheoryISlope(rh, &c1));
      PetscCall(SnapTheoryGPlateau(rh, &Gpl));
      PetscCheck(c1 > 0, comm, PETSC_ERR_USER,
                 "option -theory_fit_v: -rheology %s dissipates nothing (I = 0), so q0 cannot be fitted; give -theory_q0 instead", scene->rheology);
      for (PetscInt k = 0; k < nfv; k++) {
        svy += p->fit_v[k] * (fr[k] - 1.0);
        sv += p->fit_v[k];
      }
      PetscCheck(svy > 0, comm, PETSC_ERR_USER,
                 "option -theory_fit_Fp_ratio: the data's least-squares slope of F_p/F_p(0) - 1 vs v is <= 0; it must be > 0 (F_p grows with v)");
      PetscCheck(svy < sv * (PetscPowReal(Gpl, 2.0 / 3.0) - 1.0), comm, PETSC_ERR_USER,
                 "option -theory_fit_Fp_ratio: the data exceed the theory's plateau F_p/F_p(0) = (E_instant/E_relaxed)^(2/3) = %g; no q0 fits",
                 (double)PetscPowReal(Gpl, 2.0 / 3.0));
    }
  }
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ the mode */
PetscErrorCode SnapModeRun_Theory(const SnapScene *scene)
{
  SnapRheology       rh;
  SnapRheologyParams rp;
  SnapTheoryParams  *p;
  PetscReal         *G, *Fr, *qr, *y = NULL;
  PetscReal          q0, q0_lin = 0.0, a0_2pi, a0_pi, Fp0, bc, Gpl, c1, tc = 0.0;
  const char        *q0_source;
  SnapSummary        o;
  SnapCSV            csv    = NULL;
  const char        *cols[] = {"v", "G_over_G0", "Fp_ratio", "qc_over_q0"};

  PetscFunctionBegin;
  rp.E0  = scene->E0;
  rp.E1  = scene->E1;
  rp.tau = scene->tau;
  PetscCall(SnapRheologyCreate(scene->rheology, &rp, &rh));
  PetscCall(PetscNew(&p));
  PetscCall(SnapTheoryParamsFromOptions(PETSC_COMM_WORLD, scene, rh, p));

  /* everything is computed (and thereby validated) before any file is created */
  q0        = p->q0;
  q0_source = p->q0_set ? "option -theory_q0" : "default 2 pi/0.019";
  if (p->nfit) {
    PetscCall(PetscMalloc1(p->nfit, &y));
    for (PetscInt k = 0; k < p->nfit; k++) y[k] = p->fit_Fp_ratio[k] - 1.0;
    PetscCall(SnapTheoryFitQ0(rh, p->method, p->nfit, p->fit_v, y, &q0, &q0_lin));
    q0_source = "fit to -theory_fit_v, -theory_fit_Fp_ratio";
  }
  PetscCall(PetscMalloc3(p->nv, &G, p->nv, &Fr, p->nv, &qr));
  for (PetscInt k = 0; k < p->nv; k++) {
    PetscReal qc = 1.0;
    PetscCall(SnapTheoryQc(rh, p->method, q0, p->v[k], &qc));
    qr[k] = qc / q0;
    G[k]  = q0 / qc;
    Fr[k] = PetscPowReal(G[k], 2.0 / 3.0);
  }
  PetscCall(SnapTheoryA0FromQ0(q0, &a0_2pi, &a0_pi));
  PetscCall(SnapTheoryCylinderPulloff(rh->E_relaxed, scene->dgamma, scene->R0, &Fp0, &bc));
  PetscCall(SnapTheoryGPlateau(rh, &Gpl));
  PetscCall(SnapTheoryISlope(rh, &c1));
  if (rh->m == 1) PetscCall(SnapTheoryCreepTime(rh, &tc));

  PetscCall(SnapSummaryCreate(&o));
  PetscCall(SnapSummaryString(o, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(SnapSummaryString(o, "command", SnapCommandLine()));
  PetscCall(SnapSummaryString(o, "mode", "theory"));
  PetscCall(SnapSummaryString(o, "rheology", scene->rheology));
  PetscCall(SnapSummaryString(o, "method", SnapTheoryMethods[p->method]));
  PetscCall(SnapSummaryReal(o, "E0", rh->E_relaxed));
  PetscCall(SnapSummaryReal(o, "E_instant", rh->E_instant));
  if (rh->m == 1) PetscCall(SnapSummaryReal(o, "tau_creep", tc));
  PetscCall(SnapSummaryReal(o, "I_slope", c1));
  PetscCall(SnapSummaryReal(o, "q0", q0));
  PetscCall(SnapSummaryString(o, "q0_source", q0_source));
  if (p->nfit) {
    PetscCall(SnapSummaryInt(o, "fit_n", p->nfit));
    PetscCall(SnapSummaryReal(o, "q0_fit_linear", q0_lin));
    PetscCall(SnapSummaryRealArray(o, "fit_v", p->nfit, p->fit_v));
    PetscCall(SnapSummaryRealArray(o, "fit_Fp_ratio", p->nfit, p->fit_Fp_ratio));
  }
  PetscCall(SnapSummaryReal(o, "a0_2pi", a0_2pi));
  PetscCall(SnapSummaryReal(o, "a0_pi", a0_pi));
  PetscCall(SnapSummaryReal(o, "R0", scene->R0));
  PetscCall(SnapSummaryReal(o, "dgamma", scene->dgamma));
  PetscCall(SnapSummaryReal(o, "Fp0_cylinder", Fp0));
  PetscCall(SnapSummaryReal(o, "b_c_cylinder", bc));
  {
    /* a geometry with adiabatic closed forms beyond F_p (the flat punches):
     * both limits, v_p -> 0 (relaxed modulus) and v_p -> inf (instantaneous),
     * in the scene's periodic cell and for an isolated punch */
    SnapGeometry geo;
    PetscCall(SnapGeometryCreate(scene->geometry, scene->R0, &geo));
    PetscCall(SnapGeometrySetCell(geo, scene->L));
    if (geo->flat_face) {
      PetscCall(SnapSummaryString(o, "geometry", scene->geometry));
      PetscCall(SnapSummaryReal(o, "rho0", SnapGeometryPunchSize(geo)));
      PetscCall(SnapSummaryReal(o, "L", scene->L));
      PetscCall(SnapGeometryReportTheory(geo, rh->E_relaxed, scene->dgamma, "_relaxed", o));
      PetscCall(SnapGeometryReportTheory(geo, rh->E_instant, scene->dgamma, "_instant", o));
    }
    PetscCall(SnapGeometryDestroy(&geo));
  }
  PetscCall(SnapSummaryReal(o, "G_plateau", Gpl));
  PetscCall(SnapSummaryReal(o, "Fp_ratio_plateau", PetscPowReal(Gpl, 2.0 / 3.0)));
  PetscCall(SnapSummaryInt(o, "n_v", p->nv));
  PetscCall(SnapSummaryRealArray(o, "v", p->nv, p->v));
  PetscCall(SnapSummaryRealArray(o, "G_over_G0", p->nv, G));
  PetscCall(SnapSummaryRealArray(o, "Fp_ratio", p->nv, Fr));
  PetscCall(SnapSummaryRealArray(o, "qc_over_q0", p->nv, qr));

  PetscCall(SnapOptionsCheckUnused(PETSC_COMM_WORLD, scene));
  if (scene->output[0]) {
    PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, 4, &csv));
    for (PetscInt k = 0; k < p->nv; k++) {
      const PetscReal row[4] = {p->v[k], G[k], Fr[k], qr[k]};
      PetscCall(SnapCSVRow(csv, row));
    }
  }
  PetscCall(SnapSummaryWrite(o, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SnapCSVClose(&csv)); /* after the summary: a full disk at the end leaves both earlier files */
  PetscCall(SnapSummaryDestroy(&o));
  PetscCall(PetscFree3(G, Fr, qr));
  PetscCall(PetscFree(y));
  PetscCall(PetscFree(p));
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}

/* For -help (SnapAllOptionsHelp): lists the -theory_* options. Uses an elastic
 * stand-in for the rheology, so that -help never needs -prony_E etc. */
PetscErrorCode SnapTheoryOptionsHelp(const SnapScene *scene)
{
  SnapRheology       rh;
  SnapRheologyParams rp;
  SnapTheoryParams  *p;

  PetscFunctionBegin;
  rp.E0  = scene->E0;
  rp.E1  = scene->E1;
  rp.tau = scene->tau;
  {
    /* the scene's rheology, for the defaults that depend on it; one that
     * cannot be made from the options given (prony without -prony_E) is
     * replaced by the elastic one: -help lists the options all the same */
    PetscErrorCode ierr;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = SnapRheologyCreate(scene->rheology, &rp, &rh);
    PetscCall(PetscPopErrorHandler());
    if (ierr) PetscCall(SnapRheologyCreate("elastic", &rp, &rh));
  }
  PetscCall(PetscNew(&p));
  PetscCall(SnapTheoryParamsFromOptions(PETSC_COMM_WORLD, scene, rh, p));
  PetscCall(PetscFree(p));
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}
