/* Scene: reads and validates the scene options (spec section 1). */
#include <snapoff/scene.h>
#include <snapoff/geometry.h>
#include <snapoff/czm.h>
#include <snapoff/rheology.h>
#include <snapoff/checks.h>
#include <unistd.h>
#include <libgen.h>
#include <fcntl.h>
#include <errno.h>
#include <string.h>
#include <sys/stat.h>

PetscErrorCode SnapCheckWritable(const char *option, const char *path)
{
  char        dir[PETSC_MAX_PATH_LEN], probe[PETSC_MAX_PATH_LEN + 64], *d;
  size_t      len;
  struct stat sb;
  int         fd;

  PetscFunctionBegin;
  if (!path || !path[0]) PetscFunctionReturn(0);
  PetscCall(PetscStrlen(path, &len));
  PetscCheck(len + 16 < sizeof(dir), PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: path '%s' is too long", option, path);
  PetscCheck(path[len - 1] != '/', PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s' names a folder (trailing '/'); give a file name", option, path);
  if (stat(path, &sb) == 0) {
    PetscCheck(!S_ISDIR(sb.st_mode), PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s' is a folder; give a file name", option, path);
    /* /dev/null, a FIFO: written directly (output.h), no rename needed */
    if (!S_ISREG(sb.st_mode)) PetscFunctionReturn(0);
    PetscCheck(access(path, W_OK) == 0, PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s' exists and is not writable", option, path);
  }
  PetscCall(PetscStrncpy(dir, path, sizeof(dir)));
  d = dirname(dir);
  PetscCheck(stat(d, &sb) == 0, PETSC_COMM_SELF, PETSC_ERR_USER,
             "option %s: '%s': folder '%s' does not exist; give a path in an existing, writable folder", option, path, d);
  PetscCheck(S_ISDIR(sb.st_mode), PETSC_COMM_SELF, PETSC_ERR_USER,
             "option %s: '%s': '%s' is not a folder; give a path in an existing, writable folder", option, path, d);
  /* access(W_OK) says yes to root everywhere and knows nothing of /proc or a
   * read-only mount: create (and remove) a file where the output's temporary
   * file will go, so that a folder that takes no files is refused now and not
   * after the run */
  snprintf(probe, sizeof(probe), "%s/.snapoff-probe-%d", d, (int)getpid());
  fd = open(probe, O_WRONLY | O_CREAT | O_EXCL, 0600);
  PetscCheck(fd >= 0, PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s': cannot create a file in folder '%s' (%s); give a path in a writable folder",
             option, path, d, strerror(errno));
  (void)close(fd);
  (void)unlink(probe);
  PetscFunctionReturn(0);
}

/* A non-finite scene value is refused first, by name, before any relation
 * between values is checked (-E0 inf would otherwise be blamed on -E1). */
static PetscErrorCode CheckFinite(MPI_Comm comm, const char *option, PetscReal v)
{
  PetscFunctionBegin;
  PetscCheck(!PetscIsInfOrNanReal(v), comm, PETSC_ERR_USER, "option %s: value %g is not allowed; it must be a finite number", option, (double)v);
  PetscFunctionReturn(0);
}

/* The cell must hold the initial contact with room. The largest contact of a
 * run is the first one, the relaxed force-free state; its continuum size at
 * E0* is the zero-load JKR half-width or radius that the geometry reports
 * (ops.zeroload_theory; cylinder: a_0 = 16^(1/3) b_c, sphere: a_0 = 4^(1/3) a_c).
 * "Room": the free surface between the contact and its periodic image,
 * L - 2 a_0, is at least a_0, i.e. L >= 3 a_0. With less, the images of the
 * indenter interact through the periodic elastic field and the contact may
 * span the whole cell (-L 0.5 at R0 = 1: F_p 0.444 instead of 0.250). The
 * paper's cylinders have L/a_0 = 8.6 (R0 = 1) ... 21 (R0 = 64), the sphere
 * scene 3.5. A type may set its own rule (ops.min_cell: the punches). */
PetscErrorCode SnapSceneCheckRoom(MPI_Comm comm, const SnapScene *s)
{
  SnapGeometry geo;
  PetscReal    a0, Lmin = 0;
  PetscInt     dim;
  PetscBool    own;

  PetscFunctionBegin;
  PetscCall(SnapGeometryCreate(s->geometry, s->R0, &geo));
  PetscCall(SnapGeometrySetCell(geo, s->L));
  PetscCall(geo->ops.zeroload_theory(geo, s->E0, s->dgamma, &a0));
  own = geo->ops.min_cell ? PETSC_TRUE : PETSC_FALSE;
  if (own) PetscCall(geo->ops.min_cell(geo, s->E0, s->dgamma, &Lmin));
  dim = geo->dim;
  PetscCall(SnapGeometryDestroy(&geo));
  /* flat punches (src/geometry/punch.c): the cell must keep the detachment
   * after the maximum unstable under displacement control, as for an
   * isolated punch: line L >= 24 rho0, circular L >= 8 rho0 */
  PetscCheck(!own || Lmin <= s->L * (1 + 1e-12), comm, PETSC_ERR_USER,
             "option %s: the cell L = %g is too small for -geometry %s with -rho0 %g: it needs L >= %g (the neighbouring punches of the periodic "
             "cell must be far enough apart for the contact to snap off at the force maximum, as an isolated punch does; docs/punch.md)",
             s->L_set ? "-L" : "-rho0", (double)s->L, s->geometry, (double)a0, (double)Lmin);
  PetscCheck(own || 3.0 * a0 <= s->L, comm, PETSC_ERR_USER,
             "option %s: the cell L = %g is too small for the contact of -R0 %g, -dgamma %g, -E0 %g: its zero-load %s a_0 = %g needs L >= 3 a_0 = %g "
             "(the contact, 2 a_0, and at least a_0 of free surface between it and its periodic image)",
             s->L_set ? "-L" : "-R0", (double)s->L, (double)s->R0, (double)s->dgamma, (double)s->E0, dim == 1 ? "half-width" : "radius", (double)a0,
             (double)(3.0 * a0));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSceneFromOptions(MPI_Comm comm, SnapScene *s)
{
  PetscBool     set, setL;
  char          types[512];
  PetscReal     ratio;
  SnapCZMParams cp;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(s, sizeof(*s)));
  s->R0  = 1.0;
  s->dx  = 1.0 / 1024.0;
  s->E0  = 1.0;
  s->E1  = 100.0;
  s->tau = 1.0;
  s->vp  = 0.1;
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
  PetscCall(PetscOptionsBool("-snapoff_allow_unused",
                             "Run even if some options are not read by any component of the run (by default such an option, e.g. a misspelling, "
                             "stops the run before it starts, naming the nearest known option)",
                             NULL, s->allow_unused, &s->allow_unused, NULL));
  PetscOptionsEnd();

  /* ---- validation: one line naming the option, the value and what is allowed */
  {
    const char     *names[]  = {"-R0", "-L", "-dx", "-E0", "-E1", "-tau", "-vp"};
    const PetscReal values[] = {s->R0, s->L, s->dx, s->E0, s->E1, s->tau, s->vp};
    for (size_t k = 0; k < sizeof(values) / sizeof(values[0]); k++) PetscCall(CheckFinite(comm, names[k], values[k]));
  }
  PetscCheck(s->R0 > 0, comm, PETSC_ERR_USER, "option -R0: value %g is not allowed; the tip radius must be > 0", (double)s->R0);
  PetscCheck(s->L > 0, comm, PETSC_ERR_USER, "option -L: value %g is not allowed; the cell length must be > 0", (double)s->L);
  PetscCheck(s->dx > 0, comm, PETSC_ERR_USER, "option -dx: value %g is not allowed; the grid spacing must be > 0", (double)s->dx);
  ratio = s->L / s->dx;
  /* before the conversion to an integer (1e300 would wrap around) */
  PetscCheck(ratio <= (PetscReal)(1 << 26) * (1 + 1e-9), comm, PETSC_ERR_USER,
             "option -L: L/dx = %g grid points (-L %g, -dx %g) is more than the allowed 2^26 = %d", (double)ratio, (double)s->L, (double)s->dx,
             1 << 26);
  PetscCheck(PetscAbsReal(ratio - PetscFloorReal(ratio + 0.5)) <= 1e-9 * ratio, comm, PETSC_ERR_USER,
             "option -L: value %.12g is not a whole number of grid spacings -dx %.12g (L/dx = %.9g); L must be N dx with N a whole, even number",
             (double)s->L, (double)s->dx, (double)ratio);
  s->N = (PetscInt)PetscFloorReal(ratio + 0.5);
  PetscCheck(s->N >= 8 && s->N % 2 == 0, comm, PETSC_ERR_USER, "option -L: L/dx = %" PetscInt_FMT " grid points; it must be even and >= 8", s->N);
  {
    SnapGeometryCaps caps;
    PetscCall(SnapGeometryGetCaps(s->geometry, &caps));
    s->dim = caps.dim;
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
  /* the cohesive law reads and checks its own parameters (src/czm/registry.c) */
  PetscCall(SnapCZMParamsFromOptions(comm, s->czm, s->dx, s->E0, &cp));
  s->dgamma = cp.dgamma;
  s->gc     = cp.gc;
  PetscCheck(s->vp > 0, comm, PETSC_ERR_USER, "option -vp: value %g is not allowed; the pull-off velocity must be > 0", (double)s->vp);
  PetscCheck(s->gc < 0.5 * s->L, comm, PETSC_ERR_USER, "option -gc: value %g is not allowed; it must be well below the cell length L = %g",
             (double)s->gc, (double)s->L);
  s->L_set = setL;
  PetscCall(SnapCheckWritable("-summary", s->summary));
  PetscCall(SnapCheckWritable("-output", s->output));
  {
    const char *opts[2] = {"-summary", "-output"}, *paths[2] = {s->summary, s->output};
    PetscCall(SnapCheckDistinctOutputs(2, opts, paths));
  }
  PetscFunctionReturn(0);
}
