#pragma once
/* Coarse-space (deflation) correction for the contact problem.
 *
 * The Newton matrix of the force balance is A = K + D - (1/N) 1 c^T (+ k0 and
 * shift terms), with K the Fourier-diagonal elastic stiffness and D = diag(c),
 * c = V''(g) the cohesive curvature. The Fourier-diagonal preconditioner is
 * exact where c is uniform, but in the contact zone c = kmax exceeds the
 * elastic stiffness |q| E/2 of all modes with q < 2 kmax/E: those smooth,
 * contact-localised modes are the outliers that cost Krylov iterations (their
 * number grows with the contact width). A coarse space Z of hat functions of
 * width H = p dx on the interacting zone (c != 0, i.e. g < gc) captures them: the
 * preconditioner applies y1 = Z (Z^T A Z)^-1 Z^T r, then the Fourier inverse
 * on the remaining residual r - A y1 (a two-level, coarse-first cycle).
 * Z^T K Z is Toeplitz (K is translation invariant and the hats are
 * translates), so building the coarse matrix costs one FFT pair and O(n_c^2),
 * and it is factorised by LAPACK. */
#include <snapoff/model.h>

typedef struct _p_SnapDeflation *SnapDeflation;

PetscErrorCode SnapDeflationCreate(SnapModel model, PetscInt p, SnapDeflation *dfl);
PetscErrorCode SnapDeflationDestroy(SnapDeflation *dfl);
/* Builds and factorises Z^T A Z for the curvature c = V''(g), whose support
 * is the zone (c != 0 exactly where g < gc), elastic multiplier kmult (as
 * applied by A, incl. the q = 0 entry k0) and the diagonal shift. Empty zone:
 * no coarse space. */
PetscErrorCode SnapDeflationSetup(SnapDeflation dfl, Vec c, const PetscReal *kmult, PetscReal shift);
/* y = Z (Z^T A Z)^-1 Z^T r (y = 0 when there is no coarse space). */
PetscErrorCode SnapDeflationApply(SnapDeflation dfl, Vec r, Vec y);
PetscInt       SnapDeflationSize(SnapDeflation dfl);
