/* -mode static: the quasi-static pull-off of the relaxed solid, F_p(0) beside
 * the continuum value of spec section 7. */
#include <snapoff/modes.h>
#include <snapoff/static.h>
#include <snapoff/version.h>

PetscErrorCode SnapModeRun_Static(const SnapScene *scene)
{
  SnapModel        m;
  SnapStatic       st;
  SnapStaticParams p;
  SnapStaticResult r;
  SnapCSV          csv = NULL;
  SnapSummary      sum;
  Vec              u;
  PetscReal        z0, Fth, bth;
  PetscLogDouble   t0, t1;
  PetscLogStage    stage;
  const char      *cols[] = {"d", "z", "F", "x_lc", "x_rc", "w", "E_el", "E_int", "newton_total"};

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(SnapStaticParamsFromOptions(PETSC_COMM_WORLD, &p));
  PetscCall(SnapModelCreate(scene, &m));
  PetscCall(SnapStaticCreate(m, &p, &st));
  /* every option is read and validated: only now are files created */
  if (scene->output[0]) PetscCall(SnapCSVOpen(PETSC_COMM_WORLD, scene->output, cols, 9, &csv));
  PetscCall(SnapModelCreateVec(m, &u));
  PetscCall(PetscLogStageRegister("Static pull-off", &stage));
  PetscCall(PetscLogStagePush(stage));
  PetscCall(SnapStaticForceFree(st, u, &z0));
  PetscCall(SnapStaticPulloff(st, u, z0, csv, &r));
  PetscCall(PetscLogStagePop());
  PetscCall(SnapCSVClose(&csv));
  PetscCall(m->geo->ops.pulloff_theory(m->geo, m->rheo->E_relaxed, scene->dgamma, &Fth, &bth));
  PetscCall(PetscTime(&t1));

  PetscCall(SnapSummaryCreate(&sum));
  PetscCall(SnapSummaryString(sum, "program", "snapoff " SNAPOFF_VERSION " (git " SNAPOFF_GIT_HASH ")"));
  PetscCall(SnapSummaryString(sum, "mode", "static"));
  PetscCall(SnapSummaryString(sum, "geometry", scene->geometry));
  PetscCall(SnapSummaryString(sum, "force_free_state", SnapStaticForceFreeLoaded(st) ? "loaded" : "computed"));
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
  PetscCall(SnapSummaryReal(sum, "Fp_tooth", r.Fp_tooth));
  PetscCall(SnapSummaryReal(sum, "Fp_tooth_rel_dev", (r.Fp_tooth - Fth) / Fth));
  PetscCall(SnapSummaryReal(sum, "tooth_height", r.tooth_height));
  PetscCall(SnapSummaryReal(sum, "d_max_envelope", r.z_envelope - z0));
  PetscCall(SnapSummaryReal(sum, "b_at_Fp", r.b_at_Fp));
  PetscCall(SnapSummaryReal(sum, "b_theory", bth));
  PetscCall(SnapSummaryReal(sum, "w_at_Fp", r.w_at_Fp));
  PetscCall(SnapSummaryReal(sum, "z_at_Fp", r.z_at_Fp));
  PetscCall(SnapSummaryReal(sum, "d_max", r.d_max));
  PetscCall(SnapSummaryReal(sum, "z0", z0));
  PetscCall(SnapSummaryReal(sum, "d_sep", r.d_sep));
  PetscCall(SnapSummaryReal(sum, "W_static", r.W));
  PetscCall(SnapSummaryInt(sum, "steps", r.steps));
  PetscCall(SnapSummaryInt(sum, "snaps", r.snaps));
  PetscCall(SnapSummaryInt(sum, "newton_iters", r.newton_its));
  PetscCall(SnapSummaryInt(sum, "krylov_iters", r.krylov_its));
  PetscCall(SnapSummaryReal(sum, "fft_pairs", SnapSpectralPairs(m->sp)));
  PetscCall(SnapSummaryReal(sum, "wall_s", (PetscReal)(t1 - t0)));
  PetscCall(SnapSummaryWrite(sum, PETSC_COMM_WORLD, scene->summary, scene->quiet ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(SnapSummaryDestroy(&sum));
  PetscCall(VecDestroy(&u));
  PetscCall(SnapStaticDestroy(&st));
  PetscCall(SnapModelDestroy(&m));
  PetscFunctionReturn(0);
}
