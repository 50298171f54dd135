/* Registry of run modes (-mode NAME). */
#include <snapoff/modes.h>
#include <snapoff/registry.h>
#include <snapoff/static.h>
#include <snapoff/contact.h>
#include <snapoff/rheology.h>
#include <snapoff/pull.h>
#include <snapoff/theory.h>

static PetscFunctionList SnapModeList       = NULL;
static PetscBool         SnapModeRegistered = PETSC_FALSE;

PetscErrorCode SnapModesRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapModeRegistered) PetscFunctionReturn(0);
  SnapModeRegistered = PETSC_TRUE;
  PetscCall(PetscFunctionListAdd(&SnapModeList, "static", SnapModeRun_Static));
  PetscCall(PetscFunctionListAdd(&SnapModeList, "pull", SnapModeRun_Pull));
  PetscCall(PetscFunctionListAdd(&SnapModeList, "theory", SnapModeRun_Theory));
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
    PetscCall(SnapContactParamsFromOptions(PETSC_COMM_WORLD, &cp));
  }
  PetscCall(SnapRheologyOptionsHelp(PETSC_COMM_WORLD));
  PetscCall(SnapPullOptionsHelp(scene));
  PetscCall(SnapTheoryOptionsHelp(scene));
  PetscFunctionReturn(0);
}
