/* Checks made before any output file is created (include/snapoff/checks.h). */
#include <snapoff/checks.h>
#include <snapoff/modes.h>
#include <ctype.h>
#include <errno.h>
#include <libgen.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

/* ------------------------------------------------------------ helpers */

/* PETSc's options that are read only late in a run (at the first solve, at
 * PetscFinalize) or by PetscInitialize itself: never "unused", and their
 * values (viewer specs, file names) are not numbers to be checked. Names
 * without the leading dash, lower case. */
static PetscBool IsLateOption(const char *name)
{
  static const char *prefix[] = {"log",     "info",         "malloc",        "options_",          "on_error",          "no_signal_handler",
                                 "fp_trap", "help",         "version",       "history",           "viewer_",           "objects_dump",
                                 "check",   "memory_view",  "display",       "debugger",          "start_in_debugger", "stop_for_debugger",
                                 "saws",    "skip_petscrc", "snapoff_trace", "use_gpu_aware_mpi", "mpi_linear_solver", "petsc"};
  for (size_t k = 0; k < sizeof(prefix) / sizeof(prefix[0]); k++)
    if (!strncmp(name, prefix[k], strlen(prefix[k]))) return PETSC_TRUE;
  /* -ksp_view, -ts_view_pre, -static_snes_converged_reason, ...: read after a solve */
  if (strstr(name, "_view") || strstr(name, "converged_reason")) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* options whose values are paths (never checked as numbers) */
static PetscBool IsPathOption(const char *name)
{
  static const char *paths[] = {"output", "summary", "static_state", "pull_snapshots", "options_file", "options_file_yaml"};
  for (size_t k = 0; k < sizeof(paths) / sizeof(paths[0]); k++)
    if (!strcmp(name, paths[k])) return PETSC_TRUE;
  return PETSC_FALSE;
}

static void Lower(const char *in, char *out, size_t len)
{
  size_t i = 0;
  for (; in[i] && i + 1 < len; i++) out[i] = (char)tolower((unsigned char)in[i]);
  out[i] = 0;
}

/* A list of option names (without the dash). */
typedef struct {
  char   **name;
  PetscInt n, cap;
} NameList;

static PetscErrorCode NameListAdd(NameList *l, const char *raw)
{
  char name[256];

  PetscFunctionBegin;
  if (raw[0] == '-') raw++;
  PetscCall(PetscStrncpy(name, raw, sizeof(name))); /* kept as spelled (-E1), compared in lower case */
  if (!name[0] || !isalpha((unsigned char)name[0])) PetscFunctionReturn(0);
  for (PetscInt i = 0; i < l->n; i++)
    if (!strcasecmp(l->name[i], name)) PetscFunctionReturn(0);
  if (l->n == l->cap) {
    char   **bigger;
    PetscInt cap = l->cap ? 2 * l->cap : 256;
    PetscCall(PetscCalloc1(cap, &bigger));
    for (PetscInt i = 0; i < l->n; i++) bigger[i] = l->name[i];
    PetscCall(PetscFree(l->name));
    l->name = bigger;
    l->cap  = cap;
  }
  PetscCall(PetscStrallocpy(name, &l->name[l->n++]));
  PetscFunctionReturn(0);
}

static PetscErrorCode NameListDestroy(NameList *l)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < l->n; i++) PetscCall(PetscFree(l->name[i]));
  PetscCall(PetscFree(l->name));
  l->n = l->cap = 0;
  PetscFunctionReturn(0);
}

static PetscBool NameListHas(const NameList *l, const char *name)
{
  for (PetscInt i = 0; i < l->n; i++)
    if (!strcasecmp(l->name[i], name)) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The options database as (key, value) pairs, from PetscOptionsGetAll's
 * "-a 1 -b -c x,y" (a token that PETSc would not take for a key, such as
 * "-1" or "-inf", is a value). */
typedef struct {
  char    *all;
  char   **key, **val;
  PetscInt n;
} OptPairs;

static PetscErrorCode OptPairsGet(OptPairs *p)
{
  char    *tok, *save = NULL;
  PetscInt cap = 0;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(p, sizeof(*p)));
  PetscCall(PetscOptionsGetAll(NULL, &p->all));
  for (char *c = p->all; *c; c++) cap += (*c == ' ');
  cap += 2;
  PetscCall(PetscCalloc2(cap, &p->key, cap, &p->val));
  for (tok = strtok_r(p->all, " ", &save); tok; tok = strtok_r(NULL, " ", &save)) {
    PetscBool key;
    PetscCall(PetscOptionsValidKey(tok, &key));
    if (key) {
      p->key[p->n] = tok;
      p->val[p->n] = NULL;
      p->n++;
    } else if (p->n > 0 && !p->val[p->n - 1]) p->val[p->n - 1] = tok;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode OptPairsFree(OptPairs *p)
{
  PetscFunctionBegin;
  PetscCall(PetscFree2(p->key, p->val));
  PetscCall(PetscFree(p->all));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ values */

/* 1 if s (no surrounding blanks) is a whole number as strtod reads it */
static int IsNumber(const char *s, double *v)
{
  char *end;
  if (!s[0]) return 0;
  errno = 0;
  *v    = strtod(s, &end);
  return end != s && *end == 0;
}

PetscErrorCode SnapOptionsCheckValues(MPI_Comm comm)
{
  OptPairs p;

  PetscFunctionBegin;
  PetscCall(OptPairsGet(&p));
  for (PetscInt i = 0; i < p.n; i++) {
    char        name[256], elem[256];
    const char *v   = p.val[i], *c;
    PetscInt    pos = 0, nnum = 0, nempty = 0, first_empty = 0, nelem = 0;
    Lower(p.key[i] + 1, name, sizeof(name));
    if (!v || IsLateOption(name) || IsPathOption(name)) continue;
    /* every comma-separated element; numbers must be finite */
    for (c = v;; c++) {
      if (*c == ',' || *c == 0) {
        double x;
        elem[pos] = 0;
        nelem++;
        if (!pos) {
          nempty++;
          if (!first_empty) first_empty = nelem;
        } else if (IsNumber(elem, &x)) {
          nnum++;
          PetscCheck(isfinite(x), comm, PETSC_ERR_USER, "option %s: value %s is not allowed; every number must be finite%s", p.key[i], v,
                     errno == ERANGE ? " (it is out of the range of double precision)" : "");
        }
        pos = 0;
        if (!*c) break;
      } else if (pos + 1 < (PetscInt)sizeof(elem)) elem[pos++] = *c;
    }
    /* PETSc's list parser skips empty entries: 30,,69 would become 30,69 */
    PetscCheck(!(nelem > 1 && nempty > 0 && nnum > 0), comm, PETSC_ERR_USER,
               "option %s: value '%s' has an empty entry (position %" PetscInt_FMT "); give comma-separated numbers without gaps", p.key[i], v,
               first_empty);
  }
  PetscCall(OptPairsFree(&p));
  PetscFunctionReturn(0);
}

/* ------------------------------------------------------------ unused options */

/* The -help walk: every option block of every component is run with -help
 * set and PetscHelpPrintf redirected here, which keeps the option names of
 * the lines "  -name <...>: ...". PETSc prints the help of an option block
 * only the first time its title is seen, so the walk is made at the start of
 * the run (SnapOptionsCollectKnown), before any component has read its
 * options; the options it marked as used are then unmarked. */
static NameList *HelpNames = NULL;
static NameList  Known     = {NULL, 0, 0};

static PetscErrorCode CollectHelpLines(char *buf)
{
  for (char *line = buf; line && *line;) {
    char *next = strchr(line, '\n'), *s = line;
    if (next) *next++ = 0;
    while (*s == ' ') s++;
    if (s[0] == '-' && isalpha((unsigned char)s[1])) {
      size_t k = strcspn(s, " <:=\t");
      s[k]     = 0;
      if (NameListAdd(HelpNames, s)) return 0;
    }
    line = next;
  }
  return 0;
}

static PetscErrorCode CollectHelp(MPI_Comm comm, const char format[], ...)
{
  char    buf[8192];
  va_list ap;

  (void)comm;
  va_start(ap, format);
  vsnprintf(buf, sizeof(buf), format, ap);
  va_end(ap);
  if (!HelpNames) return 0;
  return CollectHelpLines(buf);
}

/* PETSc prints the "-X_type <now ...>" line of a solver's type list with
 * PetscFPrintf(stdout), not PetscHelpPrintf: during the walk, stdout goes
 * here too (other streams pass through). */
static PetscErrorCode (*SavedVFPrintf)(FILE *, const char[], va_list) = NULL;
static PetscErrorCode CollectVFPrintf(FILE *fd, const char format[], va_list ap)
{
  char buf[8192];

  if (fd != stdout || !HelpNames) return SavedVFPrintf(fd, format, ap);
  vsnprintf(buf, sizeof(buf), format, ap);
  return CollectHelpLines(buf);
}

PetscErrorCode SnapOptionsCollectKnown(MPI_Comm comm)
{
  PetscErrorCode (*save)(MPI_Comm, const char[], ...) = PetscHelpPrintf;
  OptPairs       p;
  PetscBool     *before;
  SnapScene      tmp;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(OptPairsGet(&p));
  PetscCall(PetscMalloc1(p.n + 1, &before));
  for (PetscInt i = 0; i < p.n; i++) PetscCall(PetscOptionsUsed(NULL, p.key[i] + 1, &before[i]));
  PetscCall(PetscOptionsSetValue(NULL, "-help", NULL));
  HelpNames       = &Known;
  PetscHelpPrintf = CollectHelp;
  SavedVFPrintf   = PetscVFPrintf;
  PetscVFPrintf   = CollectVFPrintf;
  /* its errors (a bad value) only shorten the list: the run proper reports them */
  ierr = SnapSceneFromOptions(comm, &tmp);
  if (!ierr) ierr = SnapAllOptionsHelp(&tmp);
  PetscVFPrintf   = SavedVFPrintf;
  PetscHelpPrintf = save;
  HelpNames       = NULL;
  PetscCall(PetscOptionsClearValue(NULL, "-help"));
  /* unmark what the walk read: clearing and setting again makes an option new */
  for (PetscInt i = 0; i < p.n; i++) {
    PetscBool used;
    if (before[i]) continue;
    PetscCall(PetscOptionsUsed(NULL, p.key[i] + 1, &used));
    if (!used) continue;
    {
      const char *val  = NULL;
      char       *copy = NULL;
      PetscBool   set;
      PetscCall(PetscOptionsFindPair(NULL, NULL, p.key[i], &val, &set));
      if (val) PetscCall(PetscStrallocpy(val, &copy));
      PetscCall(PetscOptionsClearValue(NULL, p.key[i]));
      PetscCall(PetscOptionsSetValue(NULL, p.key[i], copy));
      PetscCall(PetscFree(copy));
    }
  }
  PetscCall(PetscFree(before));
  PetscCall(OptPairsFree(&p));
  (void)ierr;
  PetscFunctionReturn(0);
}

static PetscErrorCode KnownNames(NameList *known)
{
  /* PETSc options read by this program's solvers outside any -help block */
  static const char *petsc[] = {"ts_rtol",
                                "ts_atol",
                                "ts_type",
                                "ts_adapt_type",
                                "ts_max_snes_failures",
                                "ts_monitor",
                                "ts_bdf_order",
                                "ts_arkimex_type",
                                "ts_arkimex_fully_implicit",
                                "snes_type",
                                "snes_rtol",
                                "snes_atol",
                                "snes_max_it",
                                "snes_monitor",
                                "ksp_type",
                                "ksp_rtol",
                                "ksp_atol",
                                "ksp_max_it",
                                "ksp_monitor",
                                "ksp_gmres_restart",
                                "pc_type",
                                "static_snes_type",
                                "static_snes_rtol",
                                "static_snes_monitor",
                                "static_ksp_type",
                                "static_ksp_max_it",
                                "static_ksp_monitor",
                                "log_view",
                                "options_left",
                                "snapoff_traceback",
                                "snapoff_allow_unused",
                                "options_file",
                                "help"};
  OptPairs           p;

  PetscFunctionBegin;
  for (size_t k = 0; k < sizeof(petsc) / sizeof(petsc[0]); k++) PetscCall(NameListAdd(known, petsc[k]));
  for (PetscInt k = 0; k < Known.n; k++) PetscCall(NameListAdd(known, Known.name[k]));
  /* options of the database that some component has read */
  PetscCall(OptPairsGet(&p));
  for (PetscInt i = 0; i < p.n; i++) {
    PetscBool used;
    PetscCall(PetscOptionsUsed(NULL, p.key[i] + 1, &used));
    if (used) PetscCall(NameListAdd(known, p.key[i]));
  }
  PetscCall(OptPairsFree(&p));
  PetscFunctionReturn(0);
}

/* Optimal string alignment distance (Levenshtein with adjacent swaps). */
static PetscInt EditDistance(const char *a, const char *b)
{
  const size_t la = strlen(a), lb = strlen(b);
  PetscInt     d[64][64];

  if (la >= 64 || lb >= 64) return PETSC_MAX_INT;
  for (size_t i = 0; i <= la; i++) d[i][0] = (PetscInt)i;
  for (size_t j = 0; j <= lb; j++) d[0][j] = (PetscInt)j;
  for (size_t i = 1; i <= la; i++) {
    for (size_t j = 1; j <= lb; j++) {
      const PetscInt cost = a[i - 1] == b[j - 1] ? 0 : 1;
      PetscInt       v    = PetscMin(d[i - 1][j] + 1, d[i][j - 1] + 1);
      v                   = PetscMin(v, d[i - 1][j - 1] + cost);
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) v = PetscMin(v, d[i - 2][j - 2] + 1);
      d[i][j] = v;
    }
  }
  return d[la][lb];
}

PetscErrorCode SnapOptionsCheckUnused(MPI_Comm comm, const SnapScene *scene)
{
  PetscInt    nleft = 0, nbad = 0, first = -1;
  char      **names = NULL, **values = NULL, run[160], more[512] = "";
  char        name[256], opt[256];
  NameList    known = {NULL, 0, 0};
  const char *best  = NULL;
  PetscInt    bestd = PETSC_MAX_INT;
  PetscBool   hashelp;

  PetscFunctionBegin;
  PetscCall(PetscOptionsHasHelp(NULL, &hashelp));
  if (scene->allow_unused || hashelp) PetscFunctionReturn(0);
  PetscCall(PetscOptionsLeftGet(NULL, &nleft, &names, &values));
  for (PetscInt i = 0; i < nleft; i++) {
    Lower(names[i], name, sizeof(name));
    if (IsLateOption(name)) continue;
    if (first < 0) first = i;
    else if (strlen(more) + strlen(names[i]) + 4 < sizeof(more)) {
      strcat(more, nbad > 1 ? ", -" : "-");
      strcat(more, names[i]);
    }
    nbad++;
  }
  if (first >= 0) PetscCall(PetscStrncpy(opt, names[first], sizeof(opt)));
  PetscCall(PetscOptionsLeftRestore(NULL, &nleft, &names, &values));
  if (first < 0) {
    PetscCall(NameListDestroy(&Known)); /* the names of the -help walk are needed no more */
    PetscFunctionReturn(0);
  }
  Lower(opt, name, sizeof(name));
  snprintf(run, sizeof(run), "-mode %s", scene->mode);
  if (!strcmp(scene->mode, "pull")) {
    char      integ[64] = "ida";
    PetscBool set;
    PetscCall(PetscOptionsGetString(NULL, NULL, "-integrator", integ, sizeof(integ), &set));
    snprintf(run + strlen(run), sizeof(run) - strlen(run), ", -integrator %s, -rheology %s", integ, scene->rheology);
  }
  PetscCall(KnownNames(&known));
  PetscCall(NameListDestroy(&Known));
  if (NameListHas(&known, name)) {
    PetscCall(NameListDestroy(&known));
    SETERRQ(comm, PETSC_ERR_USER, "option -%s: not used by this run (%s)%s%s%s; remove it, or add -snapoff_allow_unused to run anyway", opt, run,
            nbad > 1 ? "; also unused: " : "", more, "");
  }
  for (PetscInt k = 0; k < known.n; k++) {
    char     lk[256];
    PetscInt dd;
    Lower(known.name[k], lk, sizeof(lk));
    dd = EditDistance(name, lk);
    if (dd < bestd) {
      bestd = dd;
      best  = known.name[k];
    }
  }
  /* a suggestion only when it is plausibly a misspelling of it */
  if (best && bestd <= PetscMax(1, PetscMin(3, (PetscInt)strlen(name) / 3))) {
    char b[256];
    PetscCall(PetscStrncpy(b, best, sizeof(b)));
    PetscCall(NameListDestroy(&known));
    SETERRQ(comm, PETSC_ERR_USER, "option -%s: unknown option; did you mean -%s?%s%s (-snapoff_allow_unused runs anyway)", opt, b,
            nbad > 1 ? " Also unused: " : "", more);
  }
  PetscCall(NameListDestroy(&known));
  SETERRQ(comm, PETSC_ERR_USER, "option -%s: unknown option, not used by this run (%s); see snapoff -help%s%s (-snapoff_allow_unused runs anyway)",
          opt, run, nbad > 1 ? "; also unused: " : "", more);
}

/* ------------------------------------------------------------ output paths */

/* The real folder + name of path (the folder exists: SnapCheckWritable). */
static void Canonical(const char *path, char *out, size_t len)
{
  char  d[PETSC_MAX_PATH_LEN], b[PETSC_MAX_PATH_LEN], real[PATH_MAX];
  char *dn, *bn;

  snprintf(d, sizeof(d), "%s", path);
  snprintf(b, sizeof(b), "%s", path);
  dn = dirname(d);
  bn = basename(b);
  if (realpath(dn, real)) snprintf(out, len, "%s/%s", real, bn);
  else snprintf(out, len, "%s", path);
}

PetscErrorCode SnapCheckDistinctOutputs(PetscInt n, const char *options[], const char *paths[])
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < n; i++) {
    struct stat si;
    int         ei;
    char        ci[PETSC_MAX_PATH_LEN + PATH_MAX];
    if (!paths[i] || !paths[i][0]) continue;
    ei = stat(paths[i], &si);
    if (ei == 0 && S_ISCHR(si.st_mode)) continue;
    Canonical(paths[i], ci, sizeof(ci));
    for (PetscInt j = i + 1; j < n; j++) {
      struct stat sj;
      char        cj[PETSC_MAX_PATH_LEN + PATH_MAX];
      PetscBool   same;
      if (!paths[j] || !paths[j][0]) continue;
      Canonical(paths[j], cj, sizeof(cj));
      same = !strcmp(ci, cj) ? PETSC_TRUE : PETSC_FALSE;
      if (!same && ei == 0 && stat(paths[j], &sj) == 0 && si.st_dev == sj.st_dev && si.st_ino == sj.st_ino) same = PETSC_TRUE;
      PetscCheck(!same, PETSC_COMM_SELF, PETSC_ERR_USER, "option %s: '%s' is the same file as %s '%s'; give each output its own file", options[j],
                 paths[j], options[i], paths[i]);
    }
  }
  PetscFunctionReturn(0);
}
