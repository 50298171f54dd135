/* snapoff: pull-off of a rigid indenter from an adhesive, viscoelastic
 * half-space (Mueser & Persson). Parses the options, builds the scene, and
 * dispatches on -mode. Errors are reported as one line on stderr
 * ("snapoff: error: ...") with a non-zero exit status; -snapoff_traceback
 * restores PETSc's full traceback for debugging. */
#include <petscsys.h>
#include <snapoff/scene.h>
#include <snapoff/modes.h>
#include <snapoff/output.h>
#include <stdio.h>
#include <string.h>
#include <errno.h>

static const char help[] = "snapoff: crack and pull-off dynamics of an adhesive, viscoelastic half-space\n"
                           "pulled off a rigid indenter. Units: stress E0*, time tau, length R0.\n"
                           "Usage: snapoff [-options_file scene.opts] [-option value ...]; see docs/options.md.\n\n";

/* PETSc reads -options_file inside PetscInitialize and reports an unreadable
 * file with a multi-line trace; check first, so the user gets one line. */
static int CheckOptionsFiles(int argc, char **argv)
{
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-options_file") || !strcmp(argv[i], "-options_file_yaml")) {
      FILE *fp;
      if (i + 1 >= argc) {
        fprintf(stderr, "snapoff: error: option %s: missing file name\n", argv[i]);
        return 1;
      }
      fp = fopen(argv[i + 1], "r");
      if (!fp) {
        fprintf(stderr, "snapoff: error: option %s: cannot read '%s' (%s)\n", argv[i], argv[i + 1], strerror(errno));
        return 1;
      }
      fclose(fp);
    }
  }
  return 0;
}

static PetscErrorCode Run(void)
{
  SnapScene  scene;
  SnapModeFn run;
  PetscBool  hashelp;

  PetscFunctionBegin;
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &scene));
  PetscCall(PetscOptionsHasHelp(NULL, &hashelp));
  if (hashelp) {
    PetscCall(SnapAllOptionsHelp(&scene));
    PetscFunctionReturn(0);
  }
  PetscCall(SnapModeFind(scene.mode, &run));
  PetscCall((*run)(&scene));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;
  PetscBool      traceback = PETSC_FALSE;

  if (CheckOptionsFiles(argc, argv)) return 1;
  SnapSetCommandLine(argc, argv);
  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  ierr = PetscOptionsGetBool(NULL, NULL, "-snapoff_traceback", &traceback, NULL);
  if (!ierr && !traceback) ierr = PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  if (!ierr) ierr = Run();
  if (ierr) {
    const char *text     = NULL;
    char       *specific = NULL;
    PetscMPIInt rank     = 0;
    PetscErrorMessage(ierr, &text, &specific);
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank) fprintf(stderr, "snapoff: error: %s\n", (specific && specific[0]) ? specific : (text ? text : "unknown error"));
    if (!traceback) PetscPopErrorHandler();
    PetscFinalize();
    return 1;
  }
  if (!traceback) PetscPopErrorHandler();
  ierr = PetscFinalize();
  return ierr ? 1 : 0;
}
