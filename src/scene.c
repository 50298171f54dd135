/* Scene: reads and validates the scene options (spec section 1). */
#include <snapoff/scene.h>
#include <snapoff/geometry.h>
#include <snapoff/czm.h>
#include <snapoff/rheology.h>
#include <unistd.h>
#include <libgen.h>

PetscReal SnapSceneSigmaC(const SnapScene *s) { return PETSC_PI * s->dgamma / (2.0 * s->gc); }

PetscErrorCode SnapCheckWritable(const char *option, const char *path)
{
  char dir[PETSC_MAX_PATH_LEN], *d;

  PetscFunctionBegin;
  if (!path || !path[0]) PetscFunctionReturn(0);
  PetscCall(PetscStrncpy(dir, path, sizeof(dir)));
  d = dirname(dir);
  PetscCheck(access(d, F_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_USER,
             "option %s: '%s': folder '%s' does not exist; give a path in an existing, writable folder", option, path, d);
  PetscCheck(access(d, W_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_USER,
             "option %s: '%s': folder '%s' is not writable; give a path in an existing, writable folder", option, path, d);
  if (access(path, F_OK) == 0)
    PetscCheck(access(path, W_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s' exists and is not writable", option, path);
  PetscFunctionReturn(0);
}

/* Lattice rule of spec section 1: max V'' = one tenth of the largest relaxed
 * elastic stiffness, gc = sqrt(10 pi dgamma dx / E0*). */
static PetscReal LatticeRuleGc(PetscReal dgamma, PetscReal dx, PetscReal E0) { return PetscSqrtReal(10.0 * PETSC_PI * dgamma * dx / E0); }

PetscErrorCode SnapSceneFromOptions(MPI_Comm comm, SnapScene *s)
{
  PetscBool set, setL, setgc, gcrule = PETSC_FALSE;
  char      types[512];
  PetscReal ratio;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(s, sizeof(*s)));
  s->R0     = 1.0;
  s->dx     = 1.0 / 1024.0;
  s->E0     = 1.0;
  s->E1     = 100.0;
  s->tau    = 1.0;
  s->dgamma = 0.01;
  s->gc     = 0.0175156;
  s->vp     = 0.1;
  PetscCall(PetscStrncpy(s->geometry, "cylinder", sizeof(s->geometry)));
  PetscCall(PetscStrncpy(s->czm, "wang", sizeof(s->czm)));
  PetscCall(PetscStrncpy(s->rheology, "sls_maxwell", sizeof(s->rheology)));
  PetscCall(PetscStrncpy(s->integrator, "ida", sizeof(s->integrator)));
  PetscCall(PetscStrncpy(s->mode, "static", sizeof(s->mode)));

  PetscOptionsBegin(comm, NULL, "snapoff scene (units: stress E0*, time tau, length R0 of the smallest tip; spec section 1)", NULL);
  PetscCall(PetscOptionsReal("-R0", "Tip radius of curvature [length]", NULL, s->R0, &s->R0, NULL));
  s->L = 4.0 * s->R0;
  PetscCall(PetscOptionsReal("-L", "Periodic cell length [length]; default 4 R0", NULL, s->L, &s->L, &setL));
  PetscCall(PetscOptionsReal("-dx", "Grid spacing [length]; L/dx must be a whole, even number", NULL, s->dx, &s->dx, NULL));
  PetscCall(PetscOptionsReal("-E0", "Relaxed (low-frequency) contact modulus E0* = E0/(1-nu^2) [stress]", NULL, s->E0, &s->E0, NULL));
  PetscCall(PetscOptionsReal("-E1", "Instantaneous (high-frequency) contact modulus [stress]; E1 >= E0", NULL, s->E1, &s->E1, NULL));
  PetscCall(PetscOptionsReal("-tau", "Creep (retardation) time of the Kelvin form [time]", NULL, s->tau, &s->tau, NULL));
  PetscCall(PetscOptionsReal("-dgamma", "Interfacial energy (work of adhesion) [stress*length]", NULL, s->dgamma, &s->dgamma, NULL));
  PetscCall(PetscOptionsReal("-gc", "Range of the cohesive law [length]; held fixed when -dx changes unless -gc_lattice_rule", NULL, s->gc, &s->gc,
                             &setgc));
  PetscCall(PetscOptionsBool("-gc_lattice_rule", "Set gc = sqrt(10 pi dgamma dx/E0*) (max V'' = 1/10 of the largest elastic stiffness)", NULL, gcrule,
                             &gcrule, NULL));
  PetscCall(PetscOptionsReal("-vp", "Pull-off velocity of the indenter [length/time]", NULL, s->vp, &s->vp, NULL));
  PetscCall(SnapGeometryTypes(types, sizeof(types)));
  PetscCall(PetscOptionsString("-geometry", "Indenter geometry", types, s->geometry, s->geometry, sizeof(s->geometry), NULL));
  PetscCall(SnapCZMTypes(types, sizeof(types)));
  PetscCall(PetscOptionsString("-czm", "Cohesive zone model", types, s->czm, s->czm, sizeof(s->czm), NULL));
  PetscCall(SnapRheologyTypes(types, sizeof(types)));
  PetscCall(PetscOptionsString("-rheology", "Rheology of the half-space", types, s->rheology, s->rheology, sizeof(s->rheology), NULL));
  PetscCall(PetscOptionsString("-mode", "What to run: static (quasi-static pull-off), pull (viscoelastic pull-off), theory (Persson-Brener)", NULL,
                               s->mode, s->mode, sizeof(s->mode), NULL));
  PetscCall(PetscOptionsString("-summary", "Write the run's scalar results as a flat JSON object to this file", NULL, s->summary, s->summary,
                               sizeof(s->summary), NULL));
  PetscCall(PetscOptionsString("-output", "Write the time (or continuation) series as CSV to this file", NULL, s->output, s->output,
                               sizeof(s->output), NULL));
  PetscCall(PetscOptionsBool("-quiet", "No progress or summary on stdout/stderr", NULL, s->quiet, &s->quiet, &set));
  PetscOptionsEnd();

  /* ---- validation: one line naming the option, the value and what is allowed */
  PetscCheck(s->R0 > 0, comm, PETSC_ERR_USER, "option -R0: value %g is not allowed; the tip radius must be > 0", (double)s->R0);
  PetscCheck(s->L > 0, comm, PETSC_ERR_USER, "option -L: value %g is not allowed; the cell length must be > 0", (double)s->L);
  PetscCheck(s->dx > 0, comm, PETSC_ERR_USER, "option -dx: value %g is not allowed; the grid spacing must be > 0", (double)s->dx);
  ratio = s->L / s->dx;
  PetscCheck(PetscAbsReal(ratio - PetscFloorReal(ratio + 0.5)) <= 1e-9 * ratio, comm, PETSC_ERR_USER,
             "option -L: value %.12g is not a whole number of grid spacings -dx %.12g (L/dx = %.9g); L must be N dx with N a whole, even number",
             (double)s->L, (double)s->dx, (double)ratio);
  s->N = (PetscInt)PetscFloorReal(ratio + 0.5);
  PetscCheck(s->N >= 8 && s->N % 2 == 0, comm, PETSC_ERR_USER, "option -L: L/dx = %" PetscInt_FMT " grid points; it must be even and >= 8", s->N);
  {
    SnapGeometry geo;
    PetscCall(SnapGeometryCreate(s->geometry, s->R0, &geo));
    s->dim = geo->dim;
    PetscCall(SnapGeometryDestroy(&geo));
  }
  PetscCheck(s->N <= (1 << 26), comm, PETSC_ERR_USER, "option -L: L/dx = %" PetscInt_FMT " grid points is more than the allowed 2^26", s->N);
  PetscCheck(s->dim == 1 || s->N <= (1 << 13), comm, PETSC_ERR_USER,
             "option -L: L/dx = %" PetscInt_FMT
             " points per side of the 2-D interface of -geometry %s (%g points in all) is more than the allowed 2^13 per side",
             s->N, s->geometry, (double)s->N * (double)s->N);
  s->dx = s->L / (PetscReal)s->N; /* exactly consistent */
  PetscCheck(s->E0 > 0, comm, PETSC_ERR_USER, "option -E0: value %g is not allowed; the relaxed modulus must be > 0", (double)s->E0);
  PetscCheck(s->E1 >= s->E0, comm, PETSC_ERR_USER, "option -E1: value %g is not allowed; the instantaneous modulus must be >= E0 = %g", (double)s->E1,
             (double)s->E0);
  PetscCheck(s->tau > 0, comm, PETSC_ERR_USER, "option -tau: value %g is not allowed; the creep time must be > 0", (double)s->tau);
  PetscCheck(s->dgamma > 0, comm, PETSC_ERR_USER, "option -dgamma: value %g is not allowed; the work of adhesion must be > 0", (double)s->dgamma);
  PetscCheck(!(gcrule && setgc), comm, PETSC_ERR_USER, "option -gc: given together with -gc_lattice_rule; use one of them");
  if (gcrule) s->gc = LatticeRuleGc(s->dgamma, s->dx, s->E0);
  PetscCheck(s->gc > 0, comm, PETSC_ERR_USER, "option -gc: value %g is not allowed; the range of the cohesive law must be > 0", (double)s->gc);
  PetscCheck(s->vp > 0, comm, PETSC_ERR_USER, "option -vp: value %g is not allowed; the pull-off velocity must be > 0", (double)s->vp);
  PetscCheck(s->gc < 0.5 * s->L, comm, PETSC_ERR_USER, "option -gc: value %g is not allowed; it must be well below the cell length L = %g",
             (double)s->gc, (double)s->L);
  (void)setL;
  PetscCall(SnapCheckWritable("-summary", s->summary));
  PetscCall(SnapCheckWritable("-output", s->output));
  PetscFunctionReturn(0);
}
