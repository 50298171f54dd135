#pragma once
/* Private part of the contact operator (include/snapoff/contact.h): the
 * object and the operations a preconditioner type implements. */
#include <snapoff/contact.h>
#include <snapoff/checkpoint.h>

typedef struct {
  /* builds the preconditioner for ct->a at the linearisation point, with the
   * curvature field ct->cpc (V'' or, for the SPD surrogate, max(V'', 0)) */
  PetscErrorCode (*setup)(SnapContact ct);
  PetscErrorCode (*apply)(SnapContact ct, Vec r, Vec y);
  /* optional: y = A^-1 (r - F^-1[m2 F x2]) with the Fourier stage fused
   * (two forward transforms, one inverse); NULL: the rhs is formed first */
  PetscErrorCode (*apply2)(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y);
  PetscErrorCode (*destroy)(SnapContact ct);
  /* optional: the apply on mode-space coefficients (SnapSpectralToModes);
   * NULL: transformed back to the field, applied, transformed again */
  PetscErrorCode (*apply_modes)(SnapContact ct, Vec rh, Vec yh);
  /* optional: saves or restores the type's data (ct->data) when its set-up
   * depends on earlier set-ups (reuse); NULL: the set-up is a function of
   * ct->cpc, ct->a and the operator form alone, and SnapContactCheckpoint
   * rebuilds it at load */
  PetscErrorCode (*checkpoint)(SnapContact ct, SnapCheckpoint ck);
  /* optional: SnapContactPCRefreshCost of the last set-up; NULL: PETSC_MAX_REAL */
  PetscErrorCode (*refresh_cost)(SnapContact ct, PetscReal *cost);
} SnapContactPCOps;

typedef struct {
  char             type[32];
  SnapContactPCOps ops;
  void            *data;
  PetscBool        unproj; /* the operator form (SnapContactSetUnprojected) its factors were built for */
} SnapContactPC;

struct _p_SnapContact {
  SnapModel         m;
  SnapContactPC     pc[2]; /* [0] exact operator (-contact_pc_type), [1] SPD surrogate (-contact_spd_pc_type) */
  SnapContactPCOps  ops;   /* the operations and data of the last set-up's preconditioner (pc[spd]) */
  void             *data;
  PetscInt          nm;      /* number of Fourier modes */
  Vec               c, cpc;  /* V''(g) at the linearisation; the curvature the preconditioner sees */
  Vec               tmp;     /* work */
  PetscReal        *a;       /* multiplier a(q) of the last set-up */
  PetscReal        *ainv;    /* 1/a(q) (all modes) */
  PetscReal        *finv;    /* fourier: 1/(a(q) + cbar) (q = 0: 1/a(0)) */
  PetscReal        *kinv;    /* 1/a(q) for q != 0, 0 at q = 0: K~^-1 */
  PetscReal        *mbuf;    /* scratch multiplier */
  Vec               rhs;     /* scratch field (apply2 without a fused type) */
  Vec               mh;      /* scratch mode Vec (SnapContactZoneApplyModes; created on first use) */
  PetscBool         spd;     /* last set-up was the SPD surrogate */
  PetscReal         cbar;    /* max(<V''>, 0) at the last linearisation set up (fourier's stand-in for V'') */
  SnapContactParams par;     /* the -contact_* options */
  PetscReal         quality; /* Krylov iterations per linear solve since the last set-up, as the caller measured it (< 0: unknown) */
  SnapContactStats  st;
  PetscBool         unprojected; /* operator F_a + C (no projection; SnapContactSetUnprojected) */
  PetscBool         rebuild;     /* the form changed since this preconditioner's last set-up: rebuild everything */
  PetscBool         refreshing;  /* the set-up is a SnapContactPCRefresh */
  /* ZoneScatter's record of the zone field it wrote last: the Vec, its
   * object state after the write and the local points set, so that the next
   * write clears those points instead of the whole field */
  Vec              zs_vec;
  PetscObjectState zs_state;
  PetscInt         zs_n, zs_cap;
  PetscInt        *zs_idx;
};

/* The zone box's Green's matrix by transforms of the box's size
 * (src/contact/boxconv.c): WorthIt, whether the 2n x 2n embedding is smaller
 * than half the cell; Create gathers the kernel K~^-1 e_0 (multiplier kinv,
 * one pair on the cell; e, work scratch fields; collective); Apply y = G_BB w
 * (box order, replicated, no communication); DCT: Y = REDFT10 of x on the
 * box (2^d sum x cos ...). */
typedef struct _p_SnapBoxConv *SnapBoxConv;
PetscBool                      SnapBoxConvWorthIt(SnapModel m, const PetscInt nax[2]);
PetscErrorCode                 SnapBoxConvCreate(SnapModel m, const PetscReal *kinv, const PetscInt nax[2], Vec e, Vec work, SnapBoxConv *bc);
PetscErrorCode                 SnapBoxConvApply(SnapBoxConv bc, const PetscReal *w, PetscReal *y);
PetscErrorCode                 SnapBoxConvDCT(SnapBoxConv bc, const PetscReal *x, PetscReal *Y);
PetscErrorCode                 SnapBoxConvDestroy(SnapBoxConv *bc);

/* b <- A^-1 b for the LU factors (n x n, column major) and pivots of
 * LAPACK's getrf: the same bits as the reference getrs (src/contact/dense.c) */
PetscErrorCode SnapLUSolve(PetscInt n, const PetscReal *LU, const PetscBLASInt *piv, PetscReal *b);
/* M = A^T B, A (k x m) given row major, B (k x n) column major, M (m x n,
 * leading dimension m): the sums of the reference dgemm("T", "N") in its
 * order (src/contact/dense.c) */
void SnapGramTNRows(PetscInt k, PetscInt m, PetscInt n, const PetscReal *Ar, const PetscReal *B, PetscReal *M);

/* Constructors of the registered types (src/contact/fourier.c, woodbury.c, deflation.c). */
PetscErrorCode SnapContactPCCreate_Fourier(SnapContact ct);
PetscErrorCode SnapContactPCCreate_Woodbury(SnapContact ct);
PetscErrorCode SnapContactPCCreate_Deflation(SnapContact ct);
PetscErrorCode SnapContactPCCreate_Nystrom(SnapContact ct);
/* The fourier type's set-up and apply, used by the others as their fallback
 * or second level: ct->finv becomes 1/(a + cbar) (q = 0: 1/a(0)) with cbar
 * the nonnegative mean of ct->cpc. */
PetscErrorCode SnapContactFourierSetUp(SnapContact ct, PetscReal *cbar);
/* ... and as the fallback of a zone type (counted in the statistics). */
PetscErrorCode SnapContactFourierFallback(SnapContact ct);
/* The reuse rule of both zone types (woodbury.c, nystrom.c): whether the
 * factors built for multiplier af (after `applies` applies since the last
 * set-up) are to be rebuilt: the caller's quality report (or applies - 1)
 * above -contact_woodbury_refactor, or a(q) moved by more than
 * -contact_woodbury_aratio in some mode. */
PetscErrorCode SnapContactFactorsStale(SnapContact ct, const PetscReal *af, PetscInt64 applies, PetscBool *stale);
/* The second half of that rule alone (nystrom's box basis); also true when
 * the operator's form (projected or not) changed since the last set-up.
 * Both are collective: the modes are distributed in 2-D. */
PetscErrorCode SnapContactMultiplierMoved(SnapContact ct, const PetscReal *af, PetscBool *moved);
/* Whether a differs from af at all (SnapContactPCRefresh's rescale); collective. */
PetscErrorCode SnapContactMultiplierChanged(SnapContact ct, const PetscReal *af, PetscBool *changed);
/* The last step of both zone types: y -= K~^-1 E_Z w for the zone points
 * idx (global grid indices, nz of them) and the multiplier kinv (0 at
 * q = 0); e and work are scratch fields. One FFT pair. */
PetscErrorCode SnapContactZoneCorrect(SnapContact ct, PetscInt nz, const PetscInt *idx, const PetscReal *w, const PetscReal *kinv, Vec e, Vec work,
                                      Vec y);
/* The zone types' inverse (woodbury, nystrom) on mode-space coefficients
 * (the trust-region minimiser's CG, SnapContactPCApplyModes): yh = afinv .* rh;
 * t = C_Z (the field F^-1[mz .* rh] on the zone), mz = kinv for the projected
 * SPD surrogate (the zone sees K~^-1 r, woodbury.c), afinv otherwise;
 * solve(ct, t) replaces t by the zone solution w; yh -= kinv .* F(E_Z w).
 * One FFT pair (FromModes, ToModes) where the field form costs three (the
 * coefficients to the field, 2 pairs, back). Scratch: the mode Vec ct->mh,
 * the fields e and work, t (nz). */
PetscErrorCode SnapContactZoneApplyModes(SnapContact ct, Vec rh, Vec yh, const PetscReal *afinv, const PetscReal *kinv, PetscBool projected_spd,
                                         PetscInt nz, const PetscInt *idx, const PetscReal *cz, PetscReal *t,
                                         PetscErrorCode (*solve)(SnapContact, PetscReal *), Vec e, Vec work);
