#pragma once
/* The contact operator: the elastic-plus-cohesive problem of the interface,
 * shared by the quasi-static solver (include/snapoff/static.h) and the
 * pull-off DAE (include/snapoff/dae.h). It owns the interface residual, the
 * Newton matrix's action and its preconditioners; the callers add their
 * elastic (static) or viscoelastic-plus-time (DAE) terms around it.
 *
 * Residual pieces (g = h + z - u, <.> the grid mean, P = I - <.> the
 * projection off the mean mode):
 *   interface term   f_int(u; z) = -P V'(g)            [stress]
 * Newton matrix, once the rheology's internal variables are eliminated (the
 * DAE does that elimination; the static solver has none):
 *   A v = F^-1[a(q) F v] + P C v,   C = diag(c),  c = V''(g) at the
 *   linearisation point,
 * with a(q) a real, even Fourier multiplier chosen by the caller:
 *   static:  a(q) = |q| E0/2 + s        (q = 0: k0 + s; s the pseudo-transient shift)
 *   DAE:     a(q) = |q| E_eff(alpha)/2 + alpha eta   (q = 0: k0 + alpha eta).
 * The q = 0 entry a(0) carries the mean-mode row k0 <v> = 0 that replaces the
 * (empty) force balance of the mean mode (include/snapoff/model.h).
 *
 * Preconditioners (-contact_pc_type, a PetscFunctionList registry):
 *  fourier    C replaced by its nonnegative grid mean cbar: the Fourier-
 *             diagonal inverse 1/(a(q) + cbar) (q = 0: 1/a(0)). One FFT pair.
 *             Exact when c is uniform; diluted as the interacting zone becomes
 *             a small fraction of the cell (large R0).
 *  woodbury   exact zone inverse. c vanishes exactly where g >= gc, so
 *             C = E_Z C_Z E_Z^T with E_Z the injection of the interacting zone
 *             Z = {i : g_i < gc} (n_Z points), and A = F_a + (P E_Z)(C_Z E_Z^T).
 *             Sherman-Morrison-Woodbury with F_a^-1 P = K~^-1 (multiplier
 *             1/a(q) for q != 0 and 0 at q = 0: the mean mode drops out):
 *               A^-1 r = y - K~^-1 E_Z w,   y = F_a^-1 r,
 *               (I + C_Z G) w = C_Z y_Z,    G = E_Z^T K~^-1 E_Z.
 *             G_ij = k~(x_i - x_j) is Toeplitz (block-Toeplitz in 2-D): one
 *             column, k~ = K~^-1 e_0, costs one FFT pair; the n_Z x n_Z zone
 *             matrix is factorised by LAPACK (getrf) and applied by getrs.
 *             Two FFT pairs per apply. The factorisation is reused while the
 *             preconditioner keeps working (see SnapContactPCSetUp), so that
 *             Newton iterations at nearly the same state do not refactor.
 *             A zone larger than -contact_woodbury_max points is handled by the
 *             fourier type (counted in the statistics).
 *  nystrom    the same Woodbury inverse with G replaced by a low-rank Nystrom
 *             approximation on the zone's bounding box (src/contact/nystrom.c):
 *             exact up to eigenvalues of C G below -contact_nystrom_eps; set-up
 *             O(n_Z r^2), apply two FFT pairs + O(n_Z r). Scales to zones far
 *             beyond the dense path (R0 = 64, the sphere).
 *  deflation  two-level: coarse hats of half-width -contact_coarse_p on the
 *             zone (include/snapoff/deflation.h), then fourier. 1-D only.
 * The symmetric form used by the trust-region minimiser (Hessian
 * K + P C P, see src/static/solver.c) is preconditioned by a second
 * preconditioner of the same object (-contact_spd_pc_type, default fourier)
 * for the surrogate with c replaced by max(c, 0) (SnapContactPCSetUpSPD):
 * symmetric positive definite, as STCG requires. */
#include <snapoff/model.h>

struct _p_SnapCheckpoint; /* include/snapoff/checkpoint.h */

typedef struct _p_SnapContact *SnapContact;

typedef struct {
  PetscInt64 pc_setups;                        /* SnapContactPCSetUp calls */
  PetscInt64 pc_applies;                       /* SnapContactPCApply calls */
  PetscInt64 factorisations;                   /* woodbury: dense zone factorisations */
  PetscInt64 fallbacks;                        /* woodbury: set-ups handed to fourier (zone too large) */
  PetscInt64 basis_builds;                     /* nystrom: box bases built (rank FFT pairs each) */
  PetscInt64 basis_rescales;                   /* nystrom: box bases rescaled instead (a(q) moved by a uniform factor: no transform) */
  PetscInt64 refreshes;                        /* SnapContactPCRefresh calls (set-ups at a Newton iterate, factors recomputed) */
  PetscInt64 blocks_recomputed, blocks_reused; /* nystrom: blocks of the reduced matrix recomputed / kept at factorisations */
  PetscInt   rank;                             /* nystrom: rank of the last basis */
  PetscInt   zone_last;                        /* zone size of the last set-up [points] */
  PetscInt   zone_max;                         /* largest zone seen [points] */
} SnapContactStats;

/* Preconditioner types (the registry, for -help and error messages). */
PetscErrorCode SnapContactPCTypes(char *buf, size_t len);
/* The options of the contact operator (-contact_*; one PetscOptionsBegin
 * block, so -help documents them), validated. */
typedef struct {
  char      type[32], spdtype[32]; /* -contact_pc_type, -contact_spd_pc_type */
  PetscInt  coarse_p, wb_max, ny_rmax;
  PetscReal wb_refactor, wb_aratio, ny_eps, ny_maxfrac;
  PetscReal ny_maxfrac_exact; /* the same rule for the exact operator: 1 (never) unless -contact_nystrom_max_fraction is given */
  PetscReal spd_refactor;     /* -contact_spd_refactor */
  PetscBool ny_single;        /* -contact_nystrom_single */
  PetscBool ny_trim;          /* -contact_nystrom_trim: line contacts use the leading basis functions the current a(q) asks for */
} SnapContactParams;
/* deftype: the caller's default -contact_pc_type (NULL: nystrom, the
 * DAE's); the option, when given, overrides it for every caller. */
PetscErrorCode SnapContactParamsFromOptions(MPI_Comm comm, const char deftype[], SnapContactParams *p);
/* Reads the options (SnapContactParamsFromOptions) and builds the operator. */
PetscErrorCode SnapContactCreate(SnapModel model, const char deftype[], SnapContact *ct);
PetscErrorCode SnapContactDestroy(SnapContact *ct);
/* Overrides the preconditioner type of the exact operator, and of the SPD
 * surrogate (unit tests, benchmarks). */
PetscErrorCode SnapContactSetPCType(SnapContact ct, const char type[]);
PetscErrorCode SnapContactSetSPDPCType(SnapContact ct, const char type[]);
/* -contact_spd_pc_type auto (the default): the SPD surrogate starts as
 * fourier (the force-free state keeps the lattice-trapped minimum of the
 * Fourier-diagonal era); the static continuation switches it to nystrom
 * (which is fourier again where the zone is wide, R0 = 1). */
PetscBool   SnapContactSPDAuto(SnapContact ct);
const char *SnapContactPCType(SnapContact ct);
const char *SnapContactSPDPCType(SnapContact ct);

/* f_int = -P V'(g(u; z)) into f (or added to f when add is true); V'(g) and
 * V''(g) stay in the model's work vectors m->s, m->c. */
PetscErrorCode SnapContactInterfaceResidual(SnapContact ct, PetscReal z, Vec u, PetscBool add, Vec f);
/* Linearisation point: c = V''(g(u; z)); the zone of the zone types is
 * {c != 0}, the same as {g < gc} (V'' vanishes exactly where g >= gc). */
PetscErrorCode SnapContactLinearise(SnapContact ct, PetscReal z, Vec u);
/* y += P C v (C at the linearisation point). */
PetscErrorCode SnapContactCurvatureAdd(SnapContact ct, Vec v, Vec y);
/* The operator's form: projected (A = F_a + P C, the default, as above) or
 * not (A = F_a + C: the load-controlled force-free problem, with a(0) a
 * positive stand-in for its zero mean-mode stiffness). The preconditioners
 * follow: woodbury and nystrom use F_a^-1 with its mean mode in G (exact
 * inverse of F_a + C, symmetric), fourier 1/(a(0) + cbar) at q = 0; a change
 * of form rebuilds them at the next set-up. */
PetscErrorCode SnapContactSetUnprojected(SnapContact ct, PetscBool unprojected);
/* y += <C v>: after SnapContactCurvatureAdd, y holds C v in full, not
 * projected (the load-controlled force-free problem, whose mean row is the
 * force). */
PetscErrorCode SnapContactCurvatureMeanAdd(SnapContact ct, Vec v, Vec y);
/* y = A v = F^-1[a F v] + P C v: one FFT pair. */
PetscErrorCode SnapContactApply(SnapContact ct, const PetscReal *a, Vec v, Vec y);
/* Preconditioner of A for the multiplier a (copied) at the linearisation
 * point. woodbury refactorises when the zone changed by more than a tenth,
 * when a moved by more than -contact_woodbury_aratio, or when the Krylov
 * iterations per linear solve since the last set-up exceeded
 * -contact_woodbury_refactor (the old factors had become a poor inverse);
 * otherwise it keeps the factors of a nearby operator. */
PetscErrorCode SnapContactPCSetUp(SnapContact ct, const PetscReal *a);
/* What the caller measured since the previous set-up: Krylov iterations per
 * linear solve (woodbury refactorises when it exceeds
 * -contact_woodbury_refactor). Without it the preconditioner applies per
 * set-up interval minus one stand in (one linear solve per set-up, as in the
 * static Newton iteration). Consumed by the next set-up. */
PetscErrorCode SnapContactPCSetQuality(SnapContact ct, PetscReal krylov_per_solve);
/* A refresh: the set-up at a new linearisation point (SnapContactLinearise
 * since the last set-up) with the factors recomputed whatever the quality
 * rule says, and nystrom's box basis rescaled to a even where a moved by
 * less than -contact_woodbury_aratio (the rescale is free; a rebuild still
 * follows the usual rule). The caller (the DAE, at each Newton iterate:
 * SnapDAEPCRefresh) weighs its cost, SnapContactPCRefreshCost, against the
 * Krylov iterations a stale preconditioner costs. */
PetscErrorCode SnapContactPCRefresh(SnapContact ct, const PetscReal *a);
/* The work of a refresh of the last set-up's preconditioner, in units of
 * N log2 N (N grid points: about one FFT pair's butterflies): nystrom's
 * reduced matrix U^T C U costs n_Z r^2 multiply-adds. PETSC_MAX_REAL where
 * a refresh is of no use (fourier: the grid mean of V'' hardly moves in a
 * Newton iteration; nystrom on its fourier fallback; woodbury, whose dense
 * refactorisation is never cheap). */
PetscErrorCode SnapContactPCRefreshCost(SnapContact ct, PetscReal *cost);
/* The same for the symmetric positive definite surrogate with max(c, 0). */
PetscErrorCode SnapContactPCSetUpSPD(SnapContact ct, const PetscReal *a);
/* Same linearisation, new multiplier a (the DAE's alpha changed between
 * set-up and apply): the preconditioner is rebuilt for it (woodbury keeps
 * its factors unless a moved by more than 30 %). */
PetscErrorCode SnapContactPCSetMultiplier(SnapContact ct, const PetscReal *a);
/* y ~= A^-1 r (r and y distinct). */
PetscErrorCode SnapContactPCApply(SnapContact ct, Vec r, Vec y);
/* The same on mode-space coefficients (SnapSpectralToModes; rh, yh mode
 * Vecs, distinct): the fourier type is diagonal there (no transform); the
 * others transform back, apply and transform again (one pair more). */
PetscErrorCode SnapContactPCApplyModes(SnapContact ct, Vec rh, Vec yh);
/* y = C v (the curvature at the linearisation point, not projected). */
PetscErrorCode SnapContactCurvatureMult(SnapContact ct, Vec v, Vec y);
/* y ~= A^-1 (r - F^-1[m2 F x2]): the DAE's Schur right-hand side, with the
 * Fourier stage fused where the type allows (fourier: 1.5 FFT pairs;
 * woodbury: 2.5). y distinct from r and x2. Not for the SPD surrogate. */
PetscErrorCode SnapContactPCApply2(SnapContact ct, Vec r, const PetscReal *m2, Vec x2, Vec y);
/* y = F_a^-1 r with the multiplier of the last set-up, mean mode included
 * (the Fourier part of the preconditioner; one FFT pair). */
PetscErrorCode SnapContactFourierSolve(SnapContact ct, Vec r, Vec y);
PetscErrorCode SnapContactGetStats(SnapContact ct, SnapContactStats *s);
/* Saves or restores (SnapCheckpointLoading) the state an exact restart of
 * the DAE needs (docs/robustness.md section 6): the linearisation (V'' and
 * the curvature the preconditioner was built for), the multiplier of the last
 * set-up, the reuse state (quality report, operator form), the statistics,
 * and the exact operator's preconditioner: the type's own data where its
 * set-up reuses earlier work (woodbury's factors, nystrom's basis, factors
 * and once-per-run decision: ops.checkpoint), else rebuilt at load from the
 * restored linearisation (fourier, deflation: memoryless set-ups, the same
 * numbers). A checkpoint of another -contact_pc_type is rebuilt the same
 * way (not step for step). Before any set-up there is nothing to restore. */
PetscErrorCode SnapContactCheckpoint(SnapContact ct, struct _p_SnapCheckpoint *ck);
