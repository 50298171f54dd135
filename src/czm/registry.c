/* Registry of cohesive zone models (-czm NAME), their options (the
 * parameters every law has, -dgamma and -gc or -gc_lattice_rule, then each
 * type's own block if it has one) and the lattice rule. */
#include <snapoff/czm.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapCZMList        = NULL;
static PetscFunctionList SnapCZMOptionsList = NULL; /* type name -> its own options block (read by the type's constructor, walked by -help) */
static PetscBool         SnapCZMRegistered  = PETSC_FALSE;

PetscErrorCode SnapCZMRegisterOptions(const char name[], PetscErrorCode (*options)(MPI_Comm))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapCZMOptionsList, name, options));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMRegister(const char name[], PetscErrorCode (*create)(SnapCZM))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapCZMList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapCZMRegistered) PetscFunctionReturn(0);
  SnapCZMRegistered = PETSC_TRUE;
  PetscCall(SnapCZMRegister("wang", SnapCZMCreate_Wang)); /* no options of its own: dgamma and gc are all it has */
  PetscFunctionReturn(0);
}

PetscReal SnapCZMLatticeRuleStiffness(PetscReal dx, PetscReal E0) { return PETSC_PI * E0 / (20.0 * dx); }

PetscErrorCode SnapCZMLatticeRuleGc(const char type[], PetscReal dgamma, PetscReal dx, PetscReal E0, PetscReal *gc)
{
  SnapCZM c;

  PetscFunctionBegin;
  PetscCall(SnapCZMCreate(type, dgamma, 1.0, &c));
  PetscCheck(c->ops.lattice_gc, PETSC_COMM_SELF, PETSC_ERR_SUP,
             "option -gc_lattice_rule: cohesive law '%s' does not provide the lattice rule; give -gc", type);
  *gc = c->ops.lattice_gc(c, dx, E0);
  PetscCall(SnapCZMDestroy(&c));
  PetscFunctionReturn(0);
}

PetscReal SnapCZMLatticeRuleDx(SnapCZM czm, PetscReal E0) { return PETSC_PI * E0 / (20.0 * czm->kmax); }

/* The generic block; with -help also the types' own blocks. */
static PetscErrorCode CZMOptions(MPI_Comm comm, SnapCZMParams *p, PetscBool *gc_set)
{
  PetscFunctionBegin;
  PetscOptionsBegin(comm, NULL,
                    "Cohesive zone model (-czm): V(0) = -dgamma, V(g) = 0 for g >= gc; sigma_c = max V', kmax = max |V''| (spec section 4)", NULL);
  PetscCall(PetscOptionsReal("-dgamma", "Interfacial energy (work of adhesion) [stress*length]", NULL, p->dgamma, &p->dgamma, NULL));
  PetscCall(PetscOptionsReal("-gc", "Range of the cohesive law [length]; held fixed when -dx changes unless -gc_lattice_rule", NULL, p->gc, &p->gc,
                             gc_set));
  PetscCall(
      PetscOptionsBool("-gc_lattice_rule",
                       "Set gc by the lattice rule: kmax = max V'' = 1/10 of the largest elastic stiffness pi E0*/(2 dx) (wang: gc = sqrt(10 pi "
                       "dgamma dx/E0*))",
                       NULL, p->gc_lattice, &p->gc_lattice, NULL));
  PetscOptionsEnd();
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMParamsFromOptions(MPI_Comm comm, const char type[], PetscReal dx, PetscReal E0, SnapCZMParams *p)
{
  PetscErrorCode (*create)(SnapCZM)   = NULL;
  PetscErrorCode (*options)(MPI_Comm) = NULL;
  PetscBool gc_set                    = PETSC_FALSE;

  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(SnapRegistryFind(SnapCZMList, "-czm", type, &create));
  p->dgamma     = 0.01;
  p->gc         = 0.0175156;
  p->gc_lattice = PETSC_FALSE;
  PetscCall(CZMOptions(comm, p, &gc_set));
  PetscCall(PetscFunctionListFind(SnapCZMOptionsList, type, &options));
  if (options) PetscCall((*options)(comm));
  /* a non-finite value first, by name (relations between values come after) */
  PetscCheck(!PetscIsInfOrNanReal(p->dgamma), comm, PETSC_ERR_USER, "option -dgamma: value %g is not allowed; it must be a finite number",
             (double)p->dgamma);
  PetscCheck(!PetscIsInfOrNanReal(p->gc), comm, PETSC_ERR_USER, "option -gc: value %g is not allowed; it must be a finite number", (double)p->gc);
  PetscCheck(p->dgamma > 0, comm, PETSC_ERR_USER, "option -dgamma: value %g is not allowed; the work of adhesion must be > 0", (double)p->dgamma);
  PetscCheck(!(p->gc_lattice && gc_set), comm, PETSC_ERR_USER, "option -gc: given together with -gc_lattice_rule; use one of them");
  if (p->gc_lattice) PetscCall(SnapCZMLatticeRuleGc(type, p->dgamma, dx, E0, &p->gc));
  PetscCheck(p->gc > 0, comm, PETSC_ERR_USER, "option -gc: value %g is not allowed; the range of the cohesive law must be > 0", (double)p->gc);
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMOptionsHelp(MPI_Comm comm)
{
  SnapCZMParams p = {0.01, 0.0175156, PETSC_FALSE};
  PetscBool     set;
  const char  **names = NULL;
  int           n     = 0;

  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(CZMOptions(comm, &p, &set));
  PetscCall(PetscFunctionListGet(SnapCZMOptionsList, &names, &n));
  for (int i = 0; i < n; i++) {
    PetscErrorCode (*options)(MPI_Comm) = NULL;
    if (!names[i]) continue; /* PETSc 3.18 may report a trailing NULL */
    PetscCall(PetscFunctionListFind(SnapCZMOptionsList, names[i], &options));
    if (options) PetscCall((*options)(comm));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(SnapRegistryNames(SnapCZMList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMCreate(const char type[], PetscReal dgamma, PetscReal gc, SnapCZM *czm)
{
  PetscErrorCode (*create)(SnapCZM) = NULL;
  SnapCZM c;

  PetscFunctionBegin;
  PetscCall(SnapCZMRegisterAll());
  PetscCall(SnapRegistryFind(SnapCZMList, "-czm", type, &create));
  PetscCall(PetscNew(&c));
  PetscCall(PetscStrncpy(c->type, type, sizeof(c->type)));
  c->dgamma = dgamma;
  c->gc     = gc;
  PetscCall((*create)(c));
  *czm = c;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapCZMDestroy(SnapCZM *czm)
{
  PetscFunctionBegin;
  if (!*czm) PetscFunctionReturn(0);
  if ((*czm)->ops.destroy) PetscCall((*czm)->ops.destroy(*czm));
  PetscCall(PetscFree(*czm));
  PetscFunctionReturn(0);
}
