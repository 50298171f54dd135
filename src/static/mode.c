/* -mode static: the quasi-static pull-off of the relaxed solid, F_p(0) beside
 * the continuum value of spec section 7. Every continuation point is handed
 * to the observers (include/snapoff/observer.h) with z in place of t: the
 * CSV columns d, z, F (force), x_lc, x_rc, w (tips), E_el, E_int (energy, of
 * the relaxed solid) and newton_total (steps) are theirs; the summary is the
 * solver's (its force maximum is located on the branch, not among the
 * observed points). */
#include <string.h>
#include <snapoff/modes.h>
#include <snapoff/static.h>
#include <snapoff/version.h>
#include <snapoff/checks.h>
#include <snapoff/observer.h>
#include <snapoff/geometry.h>
#include <snapoff/geometry_report.h>

/* A continuation point as an observed point. */
static PetscErrorCode StaticPoint(void *ctx, PetscReal z, PetscReal z0, const SnapObservables *o, PetscInt newton)
{
  SnapObsCtx   c = (SnapObsCtx)ctx;
  SnapObsPoint p;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&p, sizeof(p)));
  p.kind         = SNAP_POINT_STATIC;
  p.t            = z;
  p.z            = z;
  p.d            = z - z0;
  p.F            = o->F;
  p.gmin         = o->gmin;
  p.separated    = o->separated;
  p.contact      = o->contact;
  p.xl           = o->x_lc;
  p.xr           = o->x_rc;
  p.w            = o->w;
  p.area         = o->area;
  p.E_el         = o->E_el;
  p.E_int        = o->E_int;
  p.newton_total = (PetscReal)newton;
  p.have_tips = p.have_energy = PETSC_TRUE;
  c->z0                       = z0;
  PetscCall(SnapObserversPoint(c, &p));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeRun_Static(const SnapScene *scene)
{
  SnapModel            m;
  SnapStatic           st;
  SnapStaticParams     p;
  SnapStaticResult     r;
  SnapSummary          sum;
  struct _p_SnapObsCtx obsctx;
  SnapObsCtx           oc = &obsctx;
  SnapStaticMonitor    mon;
  const char          *cols[SNAP_OBS_MAX * SNAP_OBS_MAXCOL];
  PetscInt             ncol;
  Vec                  u;
  PetscReal            z0 = 0, Fth, bth, s_used = 0, b_start = 0, z_start = 0;
  PetscBool            near;
  SnapGeometryCaps     gcaps = {1, PETSC_FALSE, PETSC_FALSE};
  PetscInt             start_used;
  PetscLogDouble       t0, t1;
  PetscLogStage        stage;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(SnapSceneCheckRoom(PETSC_COMM_WORLD, scene));
  PetscCall(SnapStaticParamsFromOptions(PETSC_COMM_WORLD, &p));
  near = (p.start == SNAP_STATIC_START_NEAR_MAX) ? PETSC_TRUE : PETSC_FALSE;
  PetscCheck(!(near && p.state[0]), PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_state: not used with -static_start near_max (the force-free state is not computed); drop one of them");
  if (near) PetscCall(SnapGeometryGetCaps(scene->geometry, &gcaps));
  PetscCheck(!near || gcaps.line_jkr_state, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -static_start: near_max is implemented for -geometry cylinder only (its start is the line-contact JKR state), not '%s'",
             scene->geometry);
  {
    const char *opts[3] = {"-summary", "-output", "-static_state"}, *paths[3] = {scene->summary, scene->output, p.state};
    PetscCall(SnapCheckDistinctOutputs(3, opts, paths));
  }
  PetscCall(SnapModelCreate(scene, &m));
  PetscCall(SnapStaticCreate(m, &p, &st));
  PetscCall(PetscMemzero(oc, sizeof(*oc)));
  oc->mode  = SNAP_OBS_STATIC;
  oc->scene = scene;
  oc->m     = m;
  PetscCall(SnapObserversSetUp(oc));
  PetscCall(SnapObserversColumns(oc, SNAP_OBS_MAX * SNAP_OBS_MAXCOL, cols, &ncol));
  mon.fn  = StaticPoint;
  mon.ctx = oc;
  PetscCall(SnapOptionsCheckUnused(PETSC_COMM_WORLD, scene));
  /* every option is read and validated: only now are files created */
  if (scene->output[0]) PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, ncol, &oc->csv));
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(PetscLogStageRegister("Static pull-off", &stage));
  PetscCall(PetscLogStagePush(stage));
  start_used = SNAP_STATIC_START_FORCEFREE;
  if (near) {
    /* near-maximum start; if it turns out to lie past the maximum (too small
     * a contact, or F does not rise after it), start further back, at most
     * three times, then from the force-free state */
    PetscReal s = p.start_b, F_start;
    PetscBool ok;
    for (PetscInt attempt = 0; attempt < 4 && start_used == SNAP_STATIC_START_FORCEFREE; attempt++, s *= 1.25) {
      if (s >= 2.5) break; /* the force-free half-width is 2.52 b_c */
      PetscCall(SnapStaticNearMaxStart(st, s, u, &z_start, &b_start, &F_start, &ok));
      if (!ok) {
        PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                              "snapoff static: near_max start at %g b_c relaxed to b = %g <= b_c (maybe past the maximum): starting further back\n",
                              (double)s, (double)b_start));
        continue;
      }
      PetscCall(SnapStaticPulloff(st, u, z_start, &mon, &r));
      if (r.start_past_max) {
        PetscCall(
            PetscPrintf(PETSC_COMM_WORLD,
                        "snapoff static: F did not rise for two steps after the near_max start at %g b_c (b = %g, F = %g): starting further back\n",
                        (double)s, (double)b_start, (double)r.F_start));
        continue;
      }
      start_used = SNAP_STATIC_START_NEAR_MAX;
      s_used     = s;
    }
    if (start_used != SNAP_STATIC_START_NEAR_MAX)
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "snapoff static: no near_max start before the maximum found: starting from the force-free state\n"));
  }
  if (start_used == SNAP_STATIC_START_FORCEFREE) {
    PetscCall(SnapStaticSetStart(st, SNAP_STATIC_START_FORCEFREE));
    PetscCall(SnapStaticForceFree(st, u, &z0));
    PetscCall(SnapStaticPulloff(st, u, z0, &mon, &r));
  }
  PetscCall(PetscLogStagePop());
  PetscCall(m->geo->ops.pulloff_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  PetscCall(PetscTime(&t1));

  PetscCall(SnapSummaryCreate(&sum));
  PetscCall(SnapSummaryString(sum, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(SnapSummaryString(sum, "mode", "static"));
  PetscCall(SnapSummaryString(sum, "geometry", scene->geometry));
  PetscCall(SnapSummaryString(sum, "static_start", start_used == SNAP_STATIC_START_NEAR_MAX ? "near_max" : "forcefree"));
  PetscCall(SnapSummaryString(sum, "force_free_state",
                              start_used == SNAP_STATIC_START_NEAR_MAX ? "not computed" : (SnapStaticForceFreeLoaded(st) ? "loaded" : "computed")));
  PetscCall(SnapSummaryReal(sum, "R0", scene->R0));
  PetscCall(SnapSummaryReal(sum, "L", scene->L));
  PetscCall(SnapSummaryReal(sum, "dx", scene->dx));
  PetscCall(SnapSummaryInt(sum, "N", scene->N));
  PetscCall(SnapSummaryReal(sum, "E0", m->rheo->E_relaxed));
  PetscCall(SnapSummaryReal(sum, "dgamma", scene->dgamma));
  PetscCall(SnapSummaryReal(sum, "gc", scene->gc));
  /* Fp: the saw-tooth average (envelope); Fp_tooth: the highest tooth top */
  PetscCall(SnapSummaryReal(sum, "Fp", r.Fp_envelope));
  PetscCall(SnapSummaryReal(sum, "Fp_theory", Fth));
  PetscCall(SnapSummaryReal(sum, "Fp_rel_dev", (r.Fp_envelope - Fth) / Fth));
  PetscCall(SnapGeometryReportFace(m, sum)); /* flat punches: the face and the adiabatic d_max, W (docs/punch.md) */
  if (m->geo->ops.dmax_theory) {
    PetscReal dth, Wth;
    PetscCall(m->geo->ops.dmax_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &dth));
    PetscCall(m->geo->ops.work_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &Wth));
    if (r.z_fold > 0) PetscCall(SnapSummaryReal(sum, "d_fold", r.z_fold - z0)); /* the snap-off: end of the branch past F_p */
    if (!PetscIsInfOrNanReal(dth) && start_used == SNAP_STATIC_START_FORCEFREE) {
      PetscCall(SnapSummaryReal(sum, "d_max_theory", dth));
      PetscCall(SnapSummaryReal(sum, "d_max_rel_dev", (r.d_max - dth) / dth));
      PetscCall(SnapSummaryReal(sum, "W_theory", Wth));
      PetscCall(SnapSummaryReal(sum, "W_rel_dev", (r.W - Wth) / Wth));
    }
    PetscCall(SnapGeometryReportTheory(m->geo, m->rheo->E_relaxed, scene->dgamma, "_cell", sum));
  }
  PetscCall(SnapSummaryReal(sum, "Fp_tooth", r.Fp_tooth));
  PetscCall(SnapSummaryReal(sum, "Fp_tooth_rel_dev", (r.Fp_tooth - Fth) / Fth));
  PetscCall(SnapSummaryReal(sum, "tooth_height", r.tooth_height));
  PetscCall(SnapSummaryReal(sum, "z_envelope", r.z_envelope));
  if (start_used == SNAP_STATIC_START_FORCEFREE) PetscCall(SnapSummaryReal(sum, "d_max_envelope", r.z_envelope - z0));
  PetscCall(SnapSummaryReal(sum, "b_at_Fp", r.b_at_Fp));
  PetscCall(SnapSummaryReal(sum, "b_theory", bth));
  PetscCall(SnapSummaryReal(sum, "w_at_Fp", r.w_at_Fp));
  PetscCall(SnapSummaryReal(sum, "z_at_Fp", r.z_at_Fp));
  if (start_used == SNAP_STATIC_START_FORCEFREE) {
    PetscCall(SnapSummaryReal(sum, "d_max", r.d_max));
    PetscCall(SnapSummaryReal(sum, "z0", z0));
    PetscCall(SnapSummaryReal(sum, "d_sep", r.d_sep));
    PetscCall(SnapSummaryReal(sum, "W_static", r.W));
  } else { /* z0, d_max, d_sep, W need the force-free state: not computed */
    PetscCall(SnapSummaryReal(sum, "start_b", s_used));
    PetscCall(SnapSummaryReal(sum, "z_start", z_start));
    PetscCall(SnapSummaryReal(sum, "b_start", b_start));
    PetscCall(SnapSummaryReal(sum, "F_start", r.F_start));
  }
  PetscCall(SnapSummaryInt(sum, "steps", r.steps));
  PetscCall(SnapSummaryInt(sum, "snaps", r.snaps));
  PetscCall(SnapSummaryInt(sum, "newton_iters", r.newton_its));
  PetscCall(SnapSummaryInt(sum, "krylov_iters", r.krylov_its));
  PetscCall(SnapSummaryInt(sum, "newton_failed_iters", r.newton_failed));
  PetscCall(SnapSummaryInt(sum, "krylov_failed_iters", r.krylov_failed));
  PetscCall(SnapSummaryInt(sum, "tao_iters", r.tao_its));
  if (!near)
    PetscCall(SnapSummaryString(sum, "final_snap",
                                r.separated_shortcut ? (r.slide_stopped ? "separated_shortcut_in_solve" : "separated_shortcut") : "minimiser"));
  PetscCall(SnapSummaryInt(sum, "tao_krylov_iters", r.tao_krylov));
  PetscCall(SnapSummaryInt(sum, "scan_predictions", r.scan_predictions));
  PetscCall(SnapSummaryInt(sum, "golden_predictions", r.golden_predictions));
  PetscCall(SnapSummaryReal(sum, "fft_pairs", SnapSpectralPairs(m->sp)));
  {
    SnapContactStats cs;
    PetscCall(SnapContactGetStats(SnapStaticContact(st), &cs));
    PetscCall(SnapSummaryString(sum, "contact_pc_type", SnapContactPCType(SnapStaticContact(st))));
    PetscCall(SnapSummaryInt(sum, "pc_setups", (PetscInt)cs.pc_setups));
    PetscCall(SnapSummaryInt(sum, "pc_applies", (PetscInt)cs.pc_applies));
    PetscCall(SnapSummaryInt(sum, "pc_factorisations", (PetscInt)cs.factorisations));
    PetscCall(SnapSummaryInt(sum, "pc_fallbacks", (PetscInt)cs.fallbacks));
    PetscCall(SnapSummaryInt(sum, "pc_basis_builds", (PetscInt)cs.basis_builds));
    PetscCall(SnapSummaryInt(sum, "pc_basis_rescales", (PetscInt)cs.basis_rescales));
    PetscCall(SnapSummaryInt(sum, "pc_blocks_recomputed", (PetscInt)cs.blocks_recomputed));
    PetscCall(SnapSummaryInt(sum, "pc_blocks_reused", (PetscInt)cs.blocks_reused));
    PetscCall(SnapSummaryInt(sum, "pc_rank", cs.rank));
    PetscCall(SnapSummaryInt(sum, "zone_max", cs.zone_max));
  }
  PetscCall(SnapSummaryReal(sum, "wall_s", (PetscReal)(t1 - t0)));
  PetscCall(SnapSummaryCPU(sum, PETSC_COMM_WORLD));
  PetscCall(SnapSummaryWrite(sum, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SnapCSVClose(&oc->csv)); /* after the summary: a full disk at the end leaves both earlier files */
  PetscCall(SnapObserversDestroy(oc));
  PetscCall(SnapSummaryDestroy(&sum));
  PetscCall(VecDestroy(&u));
  PetscCall(SnapStaticDestroy(&st));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}
