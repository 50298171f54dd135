/* Rigid flat punches (spec section 2, "Later scenes"; docs/punch.md):
 * -geometry line_punch (line contact, half-width -rho0) and
 * -geometry circular_punch (2-D interface, radius -rho0).
 *
 * Profile. The gap formulation g = h + z - u measures vertical distance only,
 * so a flat punch is its face: h = 0 on the face (|x| <= rho0, resp.
 * r <= rho0) and a wall of height H = SNAP_PUNCH_WALL rho0 outside. The
 * cohesive law acts only where g < g_c; outside the face g = H + z - u, and
 * u there stays below the face's own displacement (the free surface next to
 * a rigid punch under tension falls off from the edge), so g >= H >> g_c:
 * no cohesion on the side walls or beyond, as for a punch whose sides are
 * perpendicular to the surface. H is finite (not inf) so that every field
 * written (gap, energies) stays finite; its value does not enter any result
 * as long as H > g_c + max(u - z) outside the face; u - z there is below
 * the face's own u - z = -g_face <= 0 for a punch under tension, and the
 * wall of 1000 rho0 leaves a margin of orders of magnitude over g_c in every
 * scene of docs/punch.md.
 * The discrete face is the set of grid points inside it; a point stands for
 * its cell, so the line punch's face is exactly [-rho0, rho0] when rho0/dx
 * is a half-integer (docs/punch.md; the summaries give the discrete face
 * measure, face_area).
 *
 * Initial state (flag flat_face): the undeformed surface touching the face,
 * u = 0, z = 0. Every face point has g = 0, where V'(0) = 0 for the Wang-
 * Mueser law (and V''(0) > 0: a stable minimum), and the outside has
 * g = H >= g_c: the state is exactly force-free and in equilibrium, with no
 * search (src/static/solver.c).
 *
 * Adiabatic theory (elastic solid of contact modulus E*; the spec's
 * stiffness (|q|/2) E*). Short-range adhesion: the contact keeps its size up
 * to the maximum, then a crack runs in from the edge; under displacement
 * control it runs unstably in the cell sizes allowed (min_cell below), so the
 * maximum is the pull-off and the work of separation is the elastic energy
 * stored at it, W = F_p d_p / 2. The energy release rate of the edge crack
 * between the rigid punch and the half-space is G = K_I^2/(2 E*) (E* the
 * contact modulus: the crack sees one compliant side; for a crack inside one
 * homogeneous solid of plane-strain modulus E' = 2 E* it is K^2/E'), which
 * reproduces Kendall's circular result below (G = K^2/E* would give
 * sqrt(4 pi ...), half of Kendall's F_p^2).
 *
 * Line punch, periodic cell of length L, mean displacement held at 0 (spec
 * section 2): the contact stress of a periodic row of punches,
 *   p(x) = (P/L) cos(pi x/L) / sqrt(sin^2(pi rho0/L) - sin^2(pi x/L)),
 * has K_I = P sqrt(cot(pi rho0/L)/L) (-> P/sqrt(pi rho0) as L -> inf), so
 *   P_p = sqrt(2 E* dgamma L tan(pi rho0/L))  -> sqrt(2 pi E* dgamma rho0)
 * (force per length; spec section 7), and from G = (P^2/4) |dC/drho0| (two
 * edges) with C = 0 at full contact (rho0 = L/2, where u = <u> = 0) the
 * compliance is C = (2/(pi E*)) ln(1/sin(pi rho0/L)), d_p = C P_p: the
 * distance grows like ln L, the force does not.
 *
 * Circular punch, L x L cell: isolated (Kendall 1971) C = 1/(2 rho0 E*),
 * F_p = sqrt(8 pi E* dgamma rho0^3), d_p = F_p/(2 rho0 E*), W = 2 dgamma
 * pi rho0^2. In the periodic cell with <u> = 0 the point-force response is
 * 1/(pi E* r) + R(r) with R(r) = [Z(1/2) + Z(3/2) r^2/(4 L^2)]/(pi E* L) +
 * O(r^4/L^5), Z(s) = sum' |n|^(-2s) over the square lattice = 4 zeta(s)
 * beta(s): Z(1/2) = -3.9002649, Z(3/2) = 9.0336217. Averaged over the
 * isolated punch's stress (<|r - r'|^2> = 4 rho0^2/3) this gives
 *   C = 1/(2 rho0 E*) + [Z(1/2) + Z(3/2) rho0^2/(3 L^2)]/(pi E* L),
 * correct to first order in R (the reciprocal/variational estimate; checked
 * against the lattice sum in docs/punch.md), and F_p = sqrt(4 pi rho0
 * dgamma / |dC/drho0|). At rho0 = L/8 the compliance is 31 % below the
 * isolated one, F_p 0.37 % above Kendall (|dC/drho0| is smaller). */
#include <snapoff/geometry.h>

#define SNAP_PUNCH_WALL 1000.0 /* wall height outside the face, in units of rho0 [dimensionless] */

static const PetscReal Z_HALF = -3.900264920001956, Z_THREEHALF = 9.033621683100950; /* square-lattice Epstein zeta */

typedef struct {
  PetscReal rho0;        /* half-width (line) or radius (circular) of the face [length] */
  PetscReal cell_factor; /* smallest cell L / rho0 with an unstable detachment (LINE_, CIRC_MIN_CELL) */
} PunchData;

static PetscErrorCode PunchOptions(MPI_Comm comm, const char *title, const char *help, PetscReal *rho0)
{
  PetscFunctionBegin;
  PetscOptionsBegin(comm, NULL, title, NULL);
  PetscCall(PetscOptionsReal("-rho0", help, NULL, *rho0, rho0, NULL));
  PetscOptionsEnd();
  PetscCheck(*rho0 > 0 && !PetscIsInfOrNanReal(*rho0), comm, PETSC_ERR_USER,
             "option -rho0: value %g is not allowed; the punch size must be finite and > 0", (double)*rho0);
  PetscFunctionReturn(0);
}

static PetscErrorCode LineOptions(MPI_Comm comm, PetscReal *rho0)
{
  PetscFunctionBegin;
  PetscCall(PunchOptions(comm, "Line flat punch (-geometry line_punch; docs/punch.md)",
                         "Half-width of the flat punch face [length]; face exactly [-rho0, rho0] when rho0/dx is a half-integer", rho0));
  PetscFunctionReturn(0);
}

static PetscErrorCode CircularOptions(MPI_Comm comm, PetscReal *rho0)
{
  PetscFunctionBegin;
  PetscCall(PunchOptions(comm, "Circular flat punch (-geometry circular_punch; docs/punch.md)", "Radius of the flat punch face [length]", rho0));
  PetscFunctionReturn(0);
}

#define SNAP_PUNCH_RHO0_DEFAULT 0.125

PetscErrorCode SnapGeometryOptions_LinePunch(MPI_Comm comm)
{
  PetscReal r = SNAP_PUNCH_RHO0_DEFAULT;
  PetscFunctionBegin;
  PetscCall(LineOptions(comm, &r));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryOptions_CircularPunch(MPI_Comm comm)
{
  PetscReal r = SNAP_PUNCH_RHO0_DEFAULT;
  PetscFunctionBegin;
  PetscCall(CircularOptions(comm, &r));
  PetscFunctionReturn(0);
}

static PetscErrorCode PunchHeight(SnapGeometry geo, PetscInt n, const PetscReal *x, PetscReal *h)
{
  const PetscReal rho0 = ((PunchData *)geo->data)->rho0;
  /* a grid point exactly on the edge (rho0 a multiple of dx) belongs to the
   * face; the relative slack absorbs the rounding of x_i = -L/2 + i dx */
  const PetscReal edge = rho0 * (1.0 + 1e-12);

  PetscFunctionBegin;
  for (PetscInt i = 0; i < n; i++) h[i] = PetscAbsReal(x[i]) <= edge ? 0.0 : SNAP_PUNCH_WALL * rho0;
  PetscFunctionReturn(0);
}

/* ---- line punch: periodic row (cell L; L = 0: isolated) */
static PetscReal LineCompliance(PetscReal rho0, PetscReal L, PetscReal E)
{
  return (2.0 / (PETSC_PI * E)) * PetscLogReal(1.0 / PetscSinReal(PETSC_PI * rho0 / L));
}

static PetscErrorCode LinePulloff(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *Fp, PetscReal *b)
{
  const PetscReal rho0 = ((PunchData *)geo->data)->rho0, L = geo->L;

  PetscFunctionBegin;
  if (L > 0) *Fp = PetscSqrtReal(2.0 * E * dgamma * L * PetscTanReal(PETSC_PI * rho0 / L));
  else *Fp = PetscSqrtReal(2.0 * PETSC_PI * E * dgamma * rho0);
  *b = rho0;
  PetscFunctionReturn(0);
}

/* d_p = C P_p; needs the cell (the isolated line punch has no finite compliance) */
static PetscErrorCode LineDmax(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *d)
{
  PetscReal Fp, b;

  PetscFunctionBegin;
  PetscCall(LinePulloff(geo, E, dgamma, &Fp, &b));
  *d = geo->L > 0 ? Fp * LineCompliance(b, geo->L, E) : (PetscReal)NAN;
  PetscFunctionReturn(0);
}

/* Unstable detachment under displacement control needs, in the periodic row,
 * 2 cos^2 x < ln(1/sin x) at x = pi rho0/L (G(rho0) at fixed d must rise as
 * the contact shrinks), i.e. rho0/L < 0.0449; rho0/L <= 1/24 keeps it. */
#define LINE_MIN_CELL 24.0

/* ---- circular punch */
static PetscReal CircCompliance(PetscReal a, PetscReal L, PetscReal E)
{
  PetscReal C = 1.0 / (2.0 * a * E);
  if (L > 0) C += (Z_HALF + Z_THREEHALF * a * a / (3.0 * L * L)) / (PETSC_PI * E * L);
  return C;
}

static PetscErrorCode CircPulloff(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *Fp, PetscReal *b)
{
  const PetscReal a = ((PunchData *)geo->data)->rho0, L = geo->L;
  PetscReal       dC = -1.0 / (2.0 * a * a * E); /* dC/da */

  PetscFunctionBegin;
  if (L > 0) dC += 2.0 * Z_THREEHALF * a / (3.0 * PETSC_PI * E * L * L * L);
  *Fp = PetscSqrtReal(4.0 * PETSC_PI * a * dgamma / PetscAbsReal(dC));
  *b  = a;
  PetscFunctionReturn(0);
}

static PetscErrorCode CircDmax(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *d)
{
  PetscReal Fp, b;

  PetscFunctionBegin;
  PetscCall(CircPulloff(geo, E, dgamma, &Fp, &b));
  *d = Fp * CircCompliance(b, geo->L, E);
  PetscFunctionReturn(0);
}

/* G at fixed d ~ 1/(a (1 + beta a)^2), beta = 2 Z(1/2)/(pi L) < 0: the
 * detachment is unstable for a < pi L/(6 |Z(1/2)|) = 0.134 L (to first
 * order); rho0/L <= 1/8 keeps it. */
#define CIRC_MIN_CELL 8.0

/* ---- common */
static PetscErrorCode PunchMinCell(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *Lmin)
{
  const PunchData *d = (PunchData *)geo->data;

  PetscFunctionBegin;
  (void)E;
  (void)dgamma;
  *Lmin = d->cell_factor * d->rho0;
  PetscFunctionReturn(0);
}

static PetscErrorCode PunchWork(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *W)
{
  PetscReal Fp, b, d;

  PetscFunctionBegin;
  PetscCall(geo->ops.pulloff_theory(geo, E, dgamma, &Fp, &b));
  PetscCall(geo->ops.dmax_theory(geo, E, dgamma, &d));
  *W = 0.5 * Fp * d;
  PetscFunctionReturn(0);
}

/* the contact does not grow or shrink before the maximum: a_0 = rho0 */
static PetscErrorCode PunchZeroLoad(SnapGeometry geo, PetscReal E, PetscReal dgamma, PetscReal *a0)
{
  PetscFunctionBegin;
  (void)E;
  (void)dgamma;
  *a0 = ((PunchData *)geo->data)->rho0;
  PetscFunctionReturn(0);
}

static PetscErrorCode PunchDestroy(SnapGeometry geo)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(geo->data));
  PetscFunctionReturn(0);
}

static PetscErrorCode PunchCreate(SnapGeometry geo, PetscInt dim)
{
  PunchData *d;

  PetscFunctionBegin;
  PetscCall(PetscNew(&d));
  d->rho0        = SNAP_PUNCH_RHO0_DEFAULT;
  d->cell_factor = dim == 1 ? LINE_MIN_CELL : CIRC_MIN_CELL;
  if (dim == 1) PetscCall(LineOptions(PETSC_COMM_WORLD, &d->rho0));
  else PetscCall(CircularOptions(PETSC_COMM_WORLD, &d->rho0));
  geo->data                = d;
  geo->dim                 = dim;
  geo->flat_face           = PETSC_TRUE;
  geo->ops.height          = PunchHeight;
  geo->ops.pulloff_theory  = dim == 1 ? LinePulloff : CircPulloff;
  geo->ops.dmax_theory     = dim == 1 ? LineDmax : CircDmax;
  geo->ops.work_theory     = PunchWork;
  geo->ops.min_cell        = PunchMinCell;
  geo->ops.zeroload_theory = PunchZeroLoad;
  geo->ops.destroy         = PunchDestroy;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryCreate_LinePunch(SnapGeometry geo)
{
  PetscFunctionBegin;
  PetscCall(PunchCreate(geo, 1));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapGeometryCreate_CircularPunch(SnapGeometry geo)
{
  PetscFunctionBegin;
  PetscCall(PunchCreate(geo, 2));
  PetscFunctionReturn(0);
}

PetscReal SnapGeometryPunchSize(SnapGeometry geo) { return geo->flat_face ? ((PunchData *)geo->data)->rho0 : 0.0; }
