/* snapoff: pull-off of a rigid indenter from an adhesive, viscoelastic
 * half-space (Mueser & Persson). Parses the options, builds the scene, and
 * dispatches on -mode. Errors are reported as one line on stderr
 * ("snapoff: error: ...") with a non-zero exit status; -snapoff_traceback
 * restores PETSc's full traceback for debugging. */
#include <petscsys.h>
#include <snapoff/scene.h>
#include <snapoff/modes.h>
#include <snapoff/output.h>
#include <snapoff/checks.h>
#include <snapoff/startup.h>
#include <ctype.h>
#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <unistd.h>
#include <sys/stat.h>

static const char help[] = "snapoff: crack and pull-off dynamics of an adhesive, viscoelastic half-space\n"
                           "pulled off a rigid indenter. Units: stress E0*, time tau, length R0.\n"
                           "Usage: snapoff [-options_file scene.opts] [-option value ...]; see docs/options.md.\n\n";

/* PETSc reads -options_file inside PetscInitialize, before any error handler
 * of ours is in place: an unreadable file or a folder gives a multi-line
 * trace, a line that is not an option a 16-line trace, and a file that
 * includes itself recurses until the stack overflows (exit 139, no message).
 * So every options file, and every file it includes with -options_file, is
 * checked here first, by PETSc's own rules (src/sys/objects/options.c:
 * '#' starts a comment; a line is empty, "-name [value]" or "alias -a -b"),
 * and each problem is one line naming the file and the line. */
#define SNAP_OPTIONS_FILE_DEPTH 16

static int OptionsFileError(const char *chain, const char *fmt, ...)
{
  va_list ap;
  fprintf(stderr, "snapoff: error: option -options_file: ");
  va_start(ap, fmt);
  vfprintf(stderr, fmt, ap);
  va_end(ap);
  if (chain && chain[0]) fprintf(stderr, " (included from %s)", chain);
  fprintf(stderr, "\n");
  return 1;
}

/* '-' and a letter, as PetscOptionsValidKey (which needs PETSc initialised) */
static int IsKey(const char *t)
{
  char *end;
  if (t[0] != '-') return 0;
  if (t[1] == '-') t++;
  if (!isalpha((unsigned char)t[1])) return 0;
  (void)strtod(t, &end); /* "-inf" is a number, not a key */
  return end == t || *end == '_' || isalnum((unsigned char)*end);
}

static int CheckOptionsFile(const char *path, int depth, char stack[][PATH_MAX], const char *chain)
{
  struct stat sb;
  FILE       *fp;
  char       *line = NULL, real[PATH_MAX], here[PATH_MAX + 64];
  size_t      cap  = 0;
  ssize_t     len;
  int         lineno = 0, rc = 0;

  if (stat(path, &sb) != 0) return OptionsFileError(chain, "cannot read '%s' (%s)", path, strerror(errno));
  if (S_ISDIR(sb.st_mode)) return OptionsFileError(chain, "'%s' is a folder, not an options file", path);
  fp = fopen(path, "r");
  if (!fp) return OptionsFileError(chain, "cannot read '%s' (%s)", path, strerror(errno));
  if (!realpath(path, real)) snprintf(real, sizeof(real), "%s", path);
  for (int k = 0; k < depth; k++)
    if (!strcmp(stack[k], real)) {
      fclose(fp);
      return OptionsFileError(chain, "'%s' includes itself (through -options_file)", path);
    }
  if (depth >= SNAP_OPTIONS_FILE_DEPTH) {
    fclose(fp);
    return OptionsFileError(chain, "'%s': options files nest deeper than %d levels", path, SNAP_OPTIONS_FILE_DEPTH);
  }
  snprintf(stack[depth], PATH_MAX, "%s", real);
  while (!rc && (len = getline(&line, &cap, fp)) >= 0) {
    char *tok[4] = {NULL, NULL, NULL, NULL}, *save = NULL, *c;
    int   nt = 0;
    lineno++;
    for (ssize_t i = 0; i < len; i++) {
      const unsigned char ch = (unsigned char)line[i];
      if ((ch < 0x20 && ch != '\t' && ch != '\r' && ch != '\n') || ch == 0x7f) {
        rc = OptionsFileError(chain, "'%s' line %d is not text (byte 0x%02x): not an options file?", path, lineno, ch);
        break;
      }
    }
    if (rc) break;
    if ((c = strchr(line, '#'))) *c = 0;
    for (char *t = strtok_r(line, " \t\r\n", &save); t && nt < 4; t = strtok_r(NULL, " \t\r\n", &save)) tok[nt++] = t;
    if (!nt) continue;
    if (!strcasecmp(tok[0], "alias")) continue;
    if (!IsKey(tok[0]))
      rc = OptionsFileError(chain, "'%s' line %d: '%s' is not an option (a line holds '-name [value]' or a '#' comment)", path, lineno, tok[0]);
    else if (nt > 2) rc = OptionsFileError(chain, "'%s' line %d: more than one value after %s ('%s')", path, lineno, tok[0], tok[2]);
    else if (nt == 2 && IsKey(tok[1]))
      rc = OptionsFileError(chain, "'%s' line %d: two options on one line (%s %s); give one per line", path, lineno, tok[0], tok[1]);
    else if (!strcasecmp(tok[0], "-options_file")) {
      if (nt < 2) rc = OptionsFileError(chain, "'%s' line %d: -options_file without a file name", path, lineno);
      else {
        snprintf(here, sizeof(here), "%s line %d", path, lineno);
        rc = CheckOptionsFile(tok[1], depth + 1, stack, here);
      }
    }
  }
  free(line);
  fclose(fp);
  return rc;
}

static int CheckOptionsFiles(int argc, char **argv)
{
  static char stack[SNAP_OPTIONS_FILE_DEPTH + 1][PATH_MAX];
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-options_file") || !strcmp(argv[i], "-options_file_yaml")) {
      if (i + 1 >= argc || argv[i + 1][0] == '-') {
        fprintf(stderr, "snapoff: error: option %s: missing file name\n", argv[i]);
        return 1;
      }
      if (!strcmp(argv[i], "-options_file")) {
        if (CheckOptionsFile(argv[i + 1], 0, stack, NULL)) return 1;
      } else {
        struct stat sb;
        if (stat(argv[i + 1], &sb) != 0 || access(argv[i + 1], R_OK) != 0) {
          fprintf(stderr, "snapoff: error: option %s: cannot read '%s' (%s)\n", argv[i], argv[i + 1], strerror(errno));
          return 1;
        }
        if (S_ISDIR(sb.st_mode)) {
          fprintf(stderr, "snapoff: error: option %s: '%s' is a folder, not an options file\n", argv[i], argv[i + 1]);
          return 1;
        }
      }
    }
  }
  return 0;
}

/* PETSc's parsers of an integer or a logical value say "Input string X has
 * no integer value" or "Unknown logical value: X" without the option's name:
 * the option is the one whose value is X in the database (the first, if
 * several have it). Returns 1 and its name in opt if found. */
static int OptionOfBadValue(const char *msg, char *opt, size_t len)
{
  char        val[256] = "", *all = NULL, *save = NULL, *prev = NULL;
  const char *p;
  int         found = 0;

  if (!strncmp(msg, "Input string ", 13)) p = msg + 13;
  else if (!strncmp(msg, "Unknown logical value: ", 23)) p = msg + 23;
  else return 0;
  snprintf(val, sizeof(val), "%.*s", (int)strcspn(p, " "), p);
  if (!val[0] || PetscOptionsGetAll(NULL, &all) || !all) return 0;
  for (char *t = strtok_r(all, " ", &save); t; t = strtok_r(NULL, " ", &save)) {
    if (prev && t[0] && !strcmp(t, val)) {
      snprintf(opt, len, "%s", prev);
      found = 1;
      break;
    }
    prev = (t[0] == '-' && isalpha((unsigned char)t[1])) ? t : NULL;
  }
  (void)PetscFree(all);
  return found;
}

static PetscErrorCode Run(void)
{
  SnapScene  scene;
  SnapModeFn run;
  PetscBool  hashelp;

  PetscFunctionBegin;
  PetscCall(SnapOptionsCheckValues(PETSC_COMM_WORLD));
  PetscCall(PetscOptionsHasHelp(NULL, &hashelp));
  if (!hashelp) PetscCall(SnapOptionsCollectKnown(PETSC_COMM_WORLD));
  PetscCall(SnapSceneFromOptions(PETSC_COMM_WORLD, &scene));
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
  (void)SnapStartupEnvironment(); /* before MPI starts: singleton start-up without orted and UCX */
  ierr = PetscInitialize(&argc, &argv, NULL, help);
  if (ierr) return 1;
  ierr = PetscOptionsGetBool(NULL, NULL, "-snapoff_traceback", &traceback, NULL);
  if (!ierr && !traceback) ierr = PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  if (!ierr) SnapOutputInstallSignalHandlers();
  if (!ierr && !traceback) SnapOutputInstallCrashHandlers();
  if (!ierr) ierr = Run();
  if (ierr) {
    const char *text     = NULL;
    char       *specific = NULL;
    PetscMPIInt rank     = 0;
    SnapOutputAbandonAll(); /* unfinished outputs: earlier files stay as they were */
    PetscErrorMessage(ierr, &text, &specific);
    MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
    if (!rank) {
      const char *msg = (specific && specific[0]) ? specific : (text ? text : "unknown error");
      char        opt[256];
      if (OptionOfBadValue(msg, opt, sizeof(opt))) fprintf(stderr, "snapoff: error: option %s: %s\n", opt, msg);
      else fprintf(stderr, "snapoff: error: %s\n", msg);
    }
    if (!traceback) PetscPopErrorHandler();
    PetscFinalize();
    return 1;
  }
  if (!traceback) PetscPopErrorHandler();
  ierr = PetscFinalize();
  return ierr ? 1 : 0;
}
