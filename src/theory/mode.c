/* -mode theory: the Persson-Brener curves G(v)/G0, F_p(v)/F_p(0) and
 * q_c(v)/q0 for the scene's rheology, beside the static cylinder pull-off
 * (spec section 7; docs/theory.md).
 *
 * The JSON summary holds arrays (v, G_over_G0, Fp_ratio, qc_over_q0), which
 * the flat scalar SnapSummary of output.c cannot hold, so this file has its
 * own small writer with the same contract: one flat object, values with 17
 * significant digits, non-finite values refused with an error, written to
 * FILE.tmp and renamed, rank 0 only, printed on stdout unless -quiet. With
 * -output, the same curves are also written as CSV (SnapCSV). */
#include <snapoff/modes.h>
#include <snapoff/theory.h>
#include <snapoff/output.h>
#include <snapoff/version.h>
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
  sls       = (!strcmp(scene->rheology, "sls_maxwell") || !strcmp(scene->rheology, "sls_kelvin")) ? PETSC_TRUE : PETSC_FALSE;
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
                             "sls_maxwell/sls_kelvin, quadrature otherwise",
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

/* ------------------------------------------------------------ JSON writer */
typedef enum { JSON_REAL, JSON_INT, JSON_STRING, JSON_ARRAY } JSONKind;

typedef struct {
  const char      *key;
  JSONKind         kind;
  PetscReal        r;
  PetscInt64       i;
  const char      *s;
  const PetscReal *a;
  PetscInt         n;
} JSONEntry;

#define SNAP_THEORY_MAX_KEYS 48
typedef struct {
  JSONEntry e[SNAP_THEORY_MAX_KEYS];
  PetscInt  n;
} JSONObject;

static PetscErrorCode JSONAdd(JSONObject *o, JSONEntry e)
{
  PetscFunctionBegin;
  PetscCheck(o->n < SNAP_THEORY_MAX_KEYS, PETSC_COMM_SELF, PETSC_ERR_PLIB, "theory summary holds at most %d entries", SNAP_THEORY_MAX_KEYS);
  if (e.kind == JSON_REAL)
    PetscCheck(!PetscIsInfOrNanReal(e.r), PETSC_COMM_SELF, PETSC_ERR_FP, "refusing to write a non-finite value for summary key '%s'", e.key);
  if (e.kind == JSON_ARRAY)
    for (PetscInt k = 0; k < e.n; k++)
      PetscCheck(!PetscIsInfOrNanReal(e.a[k]), PETSC_COMM_SELF, PETSC_ERR_FP,
                 "refusing to write a non-finite value for summary key '%s' (element %" PetscInt_FMT ")", e.key, k);
  o->e[o->n++] = e;
  PetscFunctionReturn(0);
}
static PetscErrorCode JSONReal(JSONObject *o, const char *key, PetscReal r)
{
  JSONEntry e = {key, JSON_REAL, r, 0, NULL, NULL, 0};
  PetscFunctionBegin;
  PetscCall(JSONAdd(o, e));
  PetscFunctionReturn(0);
}
static PetscErrorCode JSONInt(JSONObject *o, const char *key, PetscInt64 i)
{
  JSONEntry e = {key, JSON_INT, 0, i, NULL, NULL, 0};
  PetscFunctionBegin;
  PetscCall(JSONAdd(o, e));
  PetscFunctionReturn(0);
}
static PetscErrorCode JSONString(JSONObject *o, const char *key, const char *s)
{
  JSONEntry e = {key, JSON_STRING, 0, 0, s, NULL, 0};
  PetscFunctionBegin;
  PetscCall(JSONAdd(o, e));
  PetscFunctionReturn(0);
}
static PetscErrorCode JSONArray(JSONObject *o, const char *key, const PetscReal *a, PetscInt n)
{
  JSONEntry e = {key, JSON_ARRAY, 0, 0, NULL, a, n};
  PetscFunctionBegin;
  PetscCall(JSONAdd(o, e));
  PetscFunctionReturn(0);
}

static void JSONPutString(FILE *fp, const char *s)
{
  fputc('"', fp);
  for (const char *c = s; *c; c++) {
    if (*c == '"' || *c == '\\')
      fprintf(fp, "\\%c", *c);
    else if ((unsigned char)*c < 0x20)
      fprintf(fp, "\\u%04x", (unsigned)(unsigned char)*c);
    else
      fputc(*c, fp);
  }
  fputc('"', fp);
}

static void JSONPrint(const JSONObject *o, FILE *fp)
{
  fprintf(fp, "{\n");
  for (PetscInt k = 0; k < o->n; k++) {
    const JSONEntry *e = &o->e[k];
    fprintf(fp, "  ");
    JSONPutString(fp, e->key);
    fprintf(fp, ": ");
    switch (e->kind) {
    case JSON_REAL:
      fprintf(fp, "%.17g", (double)e->r);
      break;
    case JSON_INT:
      fprintf(fp, "%lld", (long long)e->i);
      break;
    case JSON_STRING:
      JSONPutString(fp, e->s);
      break;
    case JSON_ARRAY:
      fprintf(fp, "[");
      for (PetscInt j = 0; j < e->n; j++) fprintf(fp, "%s%.17g", j ? ", " : "", (double)e->a[j]);
      fprintf(fp, "]");
      break;
    }
    fprintf(fp, "%s\n", k + 1 < o->n ? "," : "");
  }
  fprintf(fp, "}\n");
}

static PetscErrorCode JSONWrite(const JSONObject *o, MPI_Comm comm, const char path[], PetscBool print)
{
  PetscMPIInt rank;

  PetscFunctionBegin;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank) PetscFunctionReturn(0);
  if (print) {
    JSONPrint(o, stdout);
    fflush(stdout);
  }
  if (path && path[0]) {
    char  tmp[PETSC_MAX_PATH_LEN + 8];
    FILE *fp;
    snprintf(tmp, sizeof(tmp), "%s.tmp", path);
    fp = fopen(tmp, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "option -summary: cannot create '%s'", tmp);
    JSONPrint(o, fp);
    PetscCheck(fclose(fp) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option -summary: error writing '%s'", tmp);
    PetscCheck(rename(tmp, path) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "option -summary: cannot rename '%s' to '%s'", tmp, path);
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
  JSONObject        *o;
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

  PetscCall(PetscNew(&o));
  PetscCall(JSONString(o, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(JSONString(o, "command", SnapCommandLine()));
  PetscCall(JSONString(o, "mode", "theory"));
  PetscCall(JSONString(o, "rheology", scene->rheology));
  PetscCall(JSONString(o, "method", SnapTheoryMethods[p->method]));
  PetscCall(JSONReal(o, "E0", rh->E_relaxed));
  PetscCall(JSONReal(o, "E_instant", rh->E_instant));
  if (rh->m == 1) PetscCall(JSONReal(o, "tau_creep", tc));
  PetscCall(JSONReal(o, "I_slope", c1));
  PetscCall(JSONReal(o, "q0", q0));
  PetscCall(JSONString(o, "q0_source", q0_source));
  if (p->nfit) {
    PetscCall(JSONInt(o, "fit_n", p->nfit));
    PetscCall(JSONReal(o, "q0_fit_linear", q0_lin));
    PetscCall(JSONArray(o, "fit_v", p->fit_v, p->nfit));
    PetscCall(JSONArray(o, "fit_Fp_ratio", p->fit_Fp_ratio, p->nfit));
  }
  PetscCall(JSONReal(o, "a0_2pi", a0_2pi));
  PetscCall(JSONReal(o, "a0_pi", a0_pi));
  PetscCall(JSONReal(o, "R0", scene->R0));
  PetscCall(JSONReal(o, "dgamma", scene->dgamma));
  PetscCall(JSONReal(o, "Fp0_cylinder", Fp0));
  PetscCall(JSONReal(o, "b_c_cylinder", bc));
  PetscCall(JSONReal(o, "G_plateau", Gpl));
  PetscCall(JSONReal(o, "Fp_ratio_plateau", PetscPowReal(Gpl, 2.0 / 3.0)));
  PetscCall(JSONInt(o, "n_v", p->nv));
  PetscCall(JSONArray(o, "v", p->v, p->nv));
  PetscCall(JSONArray(o, "G_over_G0", G, p->nv));
  PetscCall(JSONArray(o, "Fp_ratio", Fr, p->nv));
  PetscCall(JSONArray(o, "qc_over_q0", qr, p->nv));

  if (scene->output[0]) {
    PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, 4, &csv));
    for (PetscInt k = 0; k < p->nv; k++) {
      const PetscReal row[4] = {p->v[k], G[k], Fr[k], qr[k]};
      PetscCall(SnapCSVRow(csv, row));
    }
    PetscCall(SnapCSVClose(&csv));
  }
  PetscCall(JSONWrite(o, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));

  PetscCall(PetscFree(o));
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
  PetscCall(SnapRheologyCreate("elastic", &rp, &rh));
  PetscCall(PetscNew(&p));
  PetscCall(SnapTheoryParamsFromOptions(PETSC_COMM_WORLD, scene, rh, p));
  PetscCall(PetscFree(p));
  PetscCall(SnapRheologyDestroy(&rh));
  PetscFunctionReturn(0);
}
