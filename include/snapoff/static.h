#pragma once
/* Quasi-static (adiabatic) solver: equilibrium of the relaxed solid (modulus
 * E_relaxed of the scene's rheology) at a given indenter height z,
 *   R(u; z) = K_E0 u - V'(g) + <V'(g)> = 0   (q = 0 row: k0 <u> = 0),
 * by Newton-Krylov (PETSc SNES, options prefix -static_): the Jacobian
 *   J v = K_E0 v + V''(g) v - <V''(g) v>
 * is applied matrix-free with one FFT pair, and preconditioned by the contact
 * operator's preconditioner (include/snapoff/contact.h, -contact_pc_type:
 * by default the exact zone inverse). Where Newton alone fails
 * (first contact, snaps between equilibria: after -static_snes_max_it
 * iterations, or sooner with -static_newton_stall) the solver falls back to
 * trust-region minimisation of the energy (TAO NTR, descending from the
 * previous state to the next minimum; by default on the orthonormal Fourier
 * coefficients of the field, -static_tao_modes, where K, the projection and
 * the fourier preconditioner are diagonal), or with -static_snap_tao false to
 * pseudo-transient continuation, i.e. implicit steps of the damped dynamics
 *   eta du/dt = -R(u; z), which follow the physical jump to the next minimum.
 *
 * On top of it: the force-free state z0 (spec section 5), and the quasi-static
 * pull-off: continuation in z from z0 to separation with the maximum of F(z)
 * located by golden-section search on the continuation branch. */
#include <snapoff/model.h>
#include <snapoff/output.h>
#include <snapoff/contact.h>

typedef struct {
  PetscReal dz;                        /* continuation step [length] (0: automatic) */
  PetscReal ztol;                      /* tolerance in z of the located maximum [length] (0: automatic) */
  PetscReal dmax;                      /* give up past this pulled distance [length] (0: automatic) */
  PetscInt  maxsteps;                  /* continuation steps at most */
  PetscReal rtol;                      /* residual tolerance relative to sigma_c */
  PetscReal ptc_shift0;                /* first pseudo-transient shift / kmax */
  PetscBool snap_tao;                  /* snaps by TAO energy minimisation (else pseudo-transient) */
  PetscBool fold_predict;              /* after a snap, the next solve starts with the minimiser */
  PetscBool tao_modes;                 /* the minimiser works on the Fourier coefficients (no transform for the fourier preconditioner) */
  PetscBool shift_predict;             /* line contacts: predictor that moves each contact edge by whole cells (ShiftPredictor) */
  PetscBool golden_predict;            /* the same predictor for the golden section's trials (-static_golden_predict) */
  PetscBool scan_predict;              /* the same predictor between the fine scan's points (-static_scan_predict) */
  PetscInt  shift_margin;              /* cells fewer than the edges' last move, so that the prediction keeps more contact than the branch */
  PetscBool sep_shortcut;              /* the final snap: take the separated state once the slide has left the branch (SeparatedShortcut) */
  PetscInt  fine_n;                    /* points of the fine scan around the maximum */
  PetscInt  newton_stall;              /* Newton gives up after this many non-contracting iterations (0: never) */
  char      state[PETSC_MAX_PATH_LEN]; /* force-free state cache file ("" none) */
  PetscInt  start;                     /* -mode static only: SNAP_STATIC_START_FORCEFREE or _NEAR_MAX */
  PetscReal start_b;                   /* near_max: half-width of the conforming start / continuum b_c */
  PetscReal stop_drop;                 /* near_max: stop the continuation once F < (1 - stop_drop) x best sample */
  PetscInt  forcefree;                 /* SNAP_STATIC_FORCEFREE_AUTO, _LOAD or _BRACKET (-static_forcefree) */
  PetscBool ff_conforming;             /* load: start from the conforming surface even where the JKR field is known */
  PetscReal progress;                  /* seconds between progress lines on stderr (0: none; -quiet: none) [s] */
} SnapStaticParams;

/* How the force-free state is found (-static_forcefree):
 * AUTO (default): LOAD where the tip has a continuum JKR start (the
 *   cylinder), else BRACKET. From the conforming start on the sphere the
 *   load-controlled minimiser stops in a shallower lattice-trapped minimum
 *   (measured at 128^2 and 256^2: energy 0.35 % higher, z0 2.5 % off in
 *   either direction, F_p 2.4 % low and not grid-converged), which the
 *   bracket's approach in z does not.
 * LOAD: one solve under load control at F = 0. The unknown is w = u - z
 *   (gap g = h - w) with no stiffness in the mean mode, so the mean row of
 *   the force balance is <V'(g)> = 0, i.e. F = 0, and z = -<w>: the state is
 *   a minimum of the total energy 1/2 w.K w + sum V(h - w) over the surface
 *   and the indenter height together. From the surface conforming to the tip
 *   over the continuum zero-load half-width, Newton (the trust-region
 *   minimiser where Newton finds no root) reaches it in one solve, with no
 *   lattice hop to cross on the way to another z. Then polished at fixed z.
 * BRACKET: displacement control, F(z) = 0 by bracketing and regula falsi,
 *   each solve continued from the last (every solve crosses the lattice hops
 *   between its z and the previous one). The method of releases <= 0.5. */
enum { SNAP_STATIC_FORCEFREE_AUTO = 0, SNAP_STATIC_FORCEFREE_LOAD = 1, SNAP_STATIC_FORCEFREE_BRACKET = 2 };

/* Where -mode static starts its continuation (-static_start):
 * FORCEFREE: the force-free state z0 of spec section 5, continued through
 *   every lattice hop to the maximum and on to separation (d, d_max, W are
 *   relative to z0);
 * NEAR_MAX: an equilibrium found from a surface conforming to the tip over
 *   the half-width start_b * b_c (continuum b_c of spec section 7), on the
 *   rising branch before the maximum; the continuation stops once F has
 *   fallen stop_drop below its best sample. z0, d_max, d_sep and W are not
 *   computed; d in the CSV is z - z_start. */
enum { SNAP_STATIC_START_FORCEFREE = 0, SNAP_STATIC_START_NEAR_MAX = 1 };

PetscErrorCode SnapStaticParamsFromOptions(MPI_Comm comm, SnapStaticParams *p);

typedef struct _p_SnapStatic *SnapStatic;

PetscErrorCode SnapStaticCreate(SnapModel model, const SnapStaticParams *p, SnapStatic *st);
PetscErrorCode SnapStaticDestroy(SnapStatic *st);
/* Equilibrium at height z; u holds the initial guess and receives the
 * solution. converged is false only if even the pseudo-transient fallback
 * failed. */
PetscErrorCode SnapStaticSolve(SnapStatic st, PetscReal z, Vec u, PetscBool *converged);
/* Force-free state: brings the tip into contact and adjusts z until F = 0.
 * With -static_state FILE (p->state): loaded from FILE if it exists and was
 * made for this scene (fingerprint below), else computed and saved there. */
PetscErrorCode SnapStaticForceFree(SnapStatic st, Vec u, PetscReal *z0);
/* Near-maximum start (-static_start near_max): u receives an equilibrium on
 * the rising branch of F(z), found from a surface conforming to the tip over
 * the half-width s * b_c; z_start its height, b_start the half-width of its
 * g = gc/2 points, F_start its force. ok is false when the equilibrium found
 * has b_start <= b_c (possibly past the maximum): start further back. (Whether
 * F rises after the start is checked by SnapStaticPulloff.) */
PetscErrorCode SnapStaticNearMaxStart(SnapStatic st, PetscReal s, Vec u, PetscReal *z_start, PetscReal *b_start, PetscReal *F_start, PetscBool *ok);
/* Overrides the start recorded in the params (the fallback of -mode static). */
PetscErrorCode SnapStaticSetStart(SnapStatic st, PetscInt start);
/* Whether the last SnapStaticForceFree loaded its state from the cache. */
PetscBool SnapStaticForceFreeLoaded(SnapStatic st);
/* The cache itself (src/static/state_file.c). The fingerprint is N, L, dx, R0,
 * the relaxed modulus, dgamma, gc, the static tolerance, the geometry and
 * czm types; a file of another scene is a PETSC_ERR_USER error naming the
 * first difference. found is false when the file does not exist. With u = NULL
 * only the header is read and checked (SnapStaticCreate does this, so that a
 * wrong file is refused before any output file is opened). */
PetscErrorCode SnapStaticStateLoad(SnapModel m, PetscReal E_relaxed, PetscReal rtol, const char *path, Vec u, PetscReal *z0, PetscBool *found);
PetscErrorCode SnapStaticStateSave(SnapModel m, PetscReal E_relaxed, PetscReal rtol, const char *path, Vec u, PetscReal z0);

typedef struct {
  PetscReal Fp_tooth;                         /* highest saw-tooth top found: golden-section maximum on the branch */
  PetscReal Fp_envelope;                      /* saw-tooth average: maximum of the parabola fitted to a fine scan */
  PetscReal z_envelope;                       /* where that maximum is */
  PetscReal tooth_height;                     /* range of the fine scan's residuals about the parabola */
  PetscReal z_at_Fp, d_max, b_at_Fp, w_at_Fp; /* at the tooth top */
  PetscReal z0, d_sep;                        /* force-free height, pulled distance at separation */
  PetscReal W;                                /* work of separation: integral of F dd to separation (trapezoid; flat punches: to the fold) */
  PetscReal z_fold;                           /* flat punches: height of the snap-off (end of the branch past the maximum); 0 otherwise */
  PetscInt  steps, newton_its, krylov_its, snaps;
  /* parts of newton_its/krylov_its: in Newton solves that failed (a fold: the
   * minimiser follows), and in the trust-region minimiser itself */
  PetscInt  newton_failed, krylov_failed, tao_its, tao_krylov;
  PetscInt  golden_predictions; /* golden-section trials started from the edge-shift prediction */
  PetscInt  scan_predictions;   /* fine-scan points started from the edge-shift prediction */
  PetscBool separated_shortcut; /* the final snap was taken to the separated state at once (SeparatedShortcut or the in-solve test) */
  PetscBool slide_stopped;      /* ... by the in-solve test (TaoConvergedSlide), not at an iteration cap */
  PetscBool separated;
  PetscBool start_past_max; /* near_max: F did not rise after the start (the start may lie past the maximum) */
  PetscReal F_start;        /* force at the start of the continuation */
} SnapStaticResult;

/* Called at every continuation point with its height z, the start z0, its
 * observables and the Newton iterations so far. */
typedef struct {
  PetscErrorCode (*fn)(void *ctx, PetscReal z, PetscReal z0, const SnapObservables *o, PetscInt newton_total);
  void *ctx;
} SnapStaticMonitor;

/* Quasi-static pull-off from the state u at z0 (force-free state, or with
 * st's start = NEAR_MAX the near-maximum start) to separation (near_max: until
 * F has fallen past the maximum; res->start_past_max says when the maximum
 * was not preceded by a rise, and then nothing else in res is valid);
 * calls the monitor (if not NULL) at every continuation point. */
PetscErrorCode SnapStaticPulloff(SnapStatic st, Vec u, PetscReal z0, const SnapStaticMonitor *monitor, SnapStaticResult *res);
/* The contact operator the solver uses (its preconditioner statistics). */
SnapContact SnapStaticContact(SnapStatic st);
/* Counters. */
PetscErrorCode SnapStaticCounters(SnapStatic st, PetscInt *newton, PetscInt *krylov);
