/* Registry of run modes (-mode NAME). */
#include <snapoff/modes.h>
#include <snapoff/registry.h>
#include <snapoff/static.h>
#include <snapoff/contact.h>
#include <snapoff/rheology.h>
#include <snapoff/pull.h>
#include <snapoff/theory.h>
#include <snapoff/czm.h>
#include <snapoff/geometry.h>
#include <snapoff/integrator.h>
#include <snapoff/dae.h>

static PetscFunctionList SnapModeList       = NULL;
static PetscFunctionList SnapModeHelpList   = NULL; /* mode -> the -help of the PETSc solvers it uses */
static PetscBool         SnapModeRegistered = PETSC_FALSE;

/* -mode static: SNES + TAO of the static solver */
static PetscErrorCode SolverHelp_Static(const SnapScene *scene)
{
  PetscFunctionBegin;
  (void)scene;
  PetscCall(SnapStaticSolverOptionsHelp(PETSC_COMM_WORLD));
  PetscFunctionReturn(0);
}

/* -mode pull: the static solver (force-free state), the DAE's initial-rate
 * KSP, and the PETSc solvers of -integrator (ts: TS, SNES, KSP) */
static PetscErrorCode SolverHelp_Pull(const SnapScene *scene)
{
  char      integ[SNAP_NAME_LEN];
  PetscBool set;

  PetscFunctionBegin;
  PetscCall(SnapStaticSolverOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(SnapDAESolverOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(PetscStrncpy(integ, scene->integrator, sizeof(integ)));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-integrator", integ, sizeof(integ), &set));
  PetscCall(SnapIntegratorSolverHelp(integ));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModesRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapModeRegistered) PetscFunctionReturn(0);
  SnapModeRegistered = PETSC_TRUE;
  PetscCall(PetscFunctionListAdd(&SnapModeList, "static", SnapModeRun_Static));
  PetscCall(PetscFunctionListAdd(&SnapModeList, "pull", SnapModeRun_Pull));
  PetscCall(PetscFunctionListAdd(&SnapModeList, "theory", SnapModeRun_Theory));
  PetscCall(PetscFunctionListAdd(&SnapModeHelpList, "static", SolverHelp_Static));
  PetscCall(PetscFunctionListAdd(&SnapModeHelpList, "pull", SolverHelp_Pull));
  /* theory: no PETSc solver */
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeFind(const char name[], SnapModeFn *fn)
{
  PetscFunctionBegin;
  PetscCall(SnapModesRegisterAll());
  PetscCall(SnapRegistryFind(SnapModeList, "-mode", name, fn));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapModesRegisterAll());
  PetscCall(SnapRegistryNames(SnapModeList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapAllOptionsHelp(const SnapScene *scene)
{
  SnapStaticParams sp;
  PetscBool        measure;

  PetscFunctionBegin;
  (void)scene;
  PetscCall(SnapSpectralOptions(PETSC_COMM_WORLD, &measure));
  PetscCall(SnapStaticParamsFromOptions(PETSC_COMM_WORLD, &sp));
  {
    SnapContactParams cp;
    PetscCall(SnapContactParamsFromOptions(PETSC_COMM_WORLD, NULL, &cp));
  }
  PetscCall(SnapGeometryOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(SnapCZMOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(SnapRheologyOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(SnapPullOptionsHelp(scene));
  PetscCall(SnapTheoryOptionsHelp(scene));
  PetscCall(SnapModeSolverHelp(scene));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapModeSolverHelp(const SnapScene *scene)
{
  PetscErrorCode (*help)(const SnapScene *) = NULL;
  SnapModeFn run;

  PetscFunctionBegin;
  PetscCall(SnapModeFind(scene->mode, &run)); /* an unknown -mode is refused by name */
  PetscCall(PetscFunctionListFind(SnapModeHelpList, scene->mode, &help));
  if (help) {
    PetscBool hashelp;
    PetscCall(PetscOptionsHasHelp(NULL, &hashelp));
    /* the line scripts/gen-options-doc.sh stops at */
    if (hashelp) PetscCall((*PetscHelpPrintf)(PETSC_COMM_WORLD, "\n==== PETSc solvers of -mode %s: their own options follow ====\n", scene->mode));
    PetscCall((*help)(scene));
  }
  PetscFunctionReturn(0);
}
