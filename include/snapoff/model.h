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
 * per unit length of the line contact, F = dx sum_i V'(g_i), and the total
 * force for a 2-D interface (sphere), F = dx^2 sum_i V'(g_i): F = dA sum_i
 * V'(g_i) with dA the cell measure of the spectral operator. Energies
 * likewise (per length, or total).
 *
 * 2-D interface (geometry dim = 2): N = Nside^2 points, row-major (x fast),
 * point (ix, iy) at x = -L/2 + ix dx, y = -L/2 + iy dx; the tip axis passes
 * through grid point (Nside/2, Nside/2). The vector x then holds the distance
 * r from the axis (the argument of the axisymmetric height profile); the
 * crack tips are taken on the x axis through the centre (row iy = Nside/2). */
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
  PetscInt     N, nlocal, rstart; /* N: all grid points (Nside^dim) */
  PetscInt     dim, Nside;        /* interface dimension, points per side */
  PetscReal    dx, L, k0;         /* dx: grid spacing [length] */
  PetscReal    dA;                /* cell measure dx^dim: weight of one point in interface integrals */
  Vec          x, h;              /* grid coordinate (1-D: x; 2-D: distance r from the tip axis) and tip profile */
  Vec          g, s, c, w;        /* work: gap, V'(g), V''(g), scratch */
  PetscReal   *mult;              /* scratch multiplier array, SnapSpectralNumModes */
  PetscReal   *full;              /* scratch gathered row (the cut of the crack tips), Nside */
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
  PetscReal F;         /* tensile force per unit length [stress*length] (2-D: total force [stress*length^2]) */
  PetscReal x_lc;      /* left crack tip (outermost g = g_peak; 2-D: on the x axis through the centre) [length] */
  PetscReal x_rc;      /* right crack tip [length] */
  PetscReal w;         /* contact width x_rc - x_lc (0 when no contact; 2-D: contact diameter along x) */
  PetscReal area;      /* contact area dA #{g < g_peak} (1-D: contact length) */
  PetscReal E_el;      /* elastic energy at the relaxed modulus, (dA/2) u.K_E0 u */
  PetscReal E_int;     /* interfacial energy dA sum V(g) */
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

/* Offset, in a gathered field, of the cut on which the crack tips are taken
 * (0 in 1-D; the row iy = Nside/2 through the tip axis in 2-D), and that
 * row (SnapSpectralGatherRow's argument); the cut has Nside points. */
PetscInt SnapModelCutOffset(SnapModel model);
PetscInt SnapModelCutRow(SnapModel model);
/* Contact area dA #{g_i < gp} of the gap field g (1-D: contact length); collective. */
PetscErrorCode SnapModelContactArea(SnapModel model, Vec g, PetscReal gp, PetscReal *area);

PetscErrorCode SnapModelObserve(SnapModel model, PetscReal z, Vec u, SnapObservables *obs);
/* Only the force (cheap: no FFT). */
PetscErrorCode SnapModelForce(SnapModel model, PetscReal z, Vec u, PetscReal *F);
