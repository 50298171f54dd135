#pragma once
/* Model: the grid, the spectral operator, the tip, the cohesive law and the
 * rheology of one scene, and the discrete equations built from them.
 *
 * Discrete force balance at grid point i (spec sections 2 and 4):
 *   (K_E u)_i = V'(g_i) - <V'(g)>,   g_i = h(x_i) + z - u_i,
 * with K_E the spectral operator of multiplier |q| E/2 and <.> the grid mean:
 * the mean mode q = 0 carries no force balance (the mean of u is held at 0).
 * To keep one equation per unknown, the q = 0 row is replaced by k0 <u> = 0,
 * which the operator applies as its q = 0 multiplier (k0 = E0 q_1/2, the
 * stiffness of the lowest mode, so the row is scaled like its neighbours).
 *
 * Units as in the spec: stress E0*, length R0 (smallest), time tau. Force is
 * per unit length of the line contact: F = dx sum_i V'(g_i). */
#include <petscvec.h>
#include <snapoff/scene.h>
#include <snapoff/spectral.h>
#include <snapoff/geometry.h>
#include <snapoff/czm.h>
#include <snapoff/rheology.h>

typedef struct _p_SnapModel *SnapModel;

struct _p_SnapModel {
  SnapScene    scene;
  SnapSpectral sp;
  SnapGeometry geo;
  SnapCZM      czm;
  SnapRheology rheo;
  PetscInt     N, nlocal, rstart;
  PetscReal    dx, L, k0;
  Vec          x, h;       /* grid coordinates and tip profile */
  Vec          g, s, c, w; /* work: gap, V'(g), V''(g), scratch */
  PetscReal   *mult;       /* scratch multiplier array, N/2+1 */
  PetscReal   *full;       /* scratch gathered field, N */
};

PetscErrorCode SnapModelCreate(const SnapScene *scene, SnapModel *model);
PetscErrorCode SnapModelDestroy(SnapModel *model);
PetscErrorCode SnapModelCreateVec(SnapModel model, Vec *v);

/* Fills mult with |q| E/2 (+ shift) for q != 0 and k0 (+ shift) at q = 0. */
PetscErrorCode SnapModelStiffnessMultiplier(SnapModel model, PetscReal E, PetscReal shift, PetscReal *mult);
/* sigma = K_E u with the mean-mode row: the elastic stress of modulus E. */
PetscErrorCode SnapModelElasticStress(SnapModel model, PetscReal E, Vec u, Vec sigma);
/* g = h + z - u; and s = V'(g), c = V''(g) into the model's work vectors. */
PetscErrorCode SnapModelGap(SnapModel model, PetscReal z, Vec u, Vec g);
PetscErrorCode SnapModelInterface(SnapModel model, PetscReal z, Vec u);

/* Observables (spec section 6) of the displacement u at indenter height z. */
typedef struct {
  PetscReal F;         /* tensile force per unit length [stress*length] */
  PetscReal x_lc;      /* left crack tip (outermost g = g_peak) [length] */
  PetscReal x_rc;      /* right crack tip [length] */
  PetscReal w;         /* contact width x_rc - x_lc (0 when no contact) */
  PetscReal E_el;      /* elastic energy at the relaxed modulus, (dx/2) u.K_E0 u */
  PetscReal E_int;     /* interfacial energy dx sum V(g) */
  PetscReal gmin;      /* smallest gap */
  PetscBool contact;   /* some g < g_peak */
  PetscBool separated; /* every g >= gc: F = 0 exactly */
} SnapObservables;

/* Crack tips of a gathered gap field g (N values, grid order): the outermost
 * crossings of g = gp, linearly interpolated; with gdot (or NULL) also their
 * speeds dx_tip/dt. No crossing: contact = false, all values 0. */
typedef struct {
  PetscReal xl, xr; /* left and right tip [length] */
  PetscReal vl, vr; /* their velocities [length/time] (0 without gdot) */
  PetscBool contact;
} SnapCrackTipInfo;
void SnapCrackTips(const PetscReal *g, const PetscReal *gdot, PetscInt N, PetscReal dx, PetscReal L, PetscReal gp, SnapCrackTipInfo *tips);

PetscErrorCode SnapModelObserve(SnapModel model, PetscReal z, Vec u, SnapObservables *obs);
/* Only the force (cheap: no FFT). */
PetscErrorCode SnapModelForce(SnapModel model, PetscReal z, Vec u, PetscReal *F);
