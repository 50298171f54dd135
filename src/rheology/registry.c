/* Registry of rheologies (-rheology NAME) and the generic operations on the
 * internal-variable form documented in include/snapoff/rheology.h. */
#include <snapoff/rheology.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapRheologyList       = NULL;
static PetscFunctionList SnapRheologyHelpList   = NULL; /* type name -> its options block, for -help */
static PetscBool         SnapRheologyRegistered = PETSC_FALSE;

PetscErrorCode SnapRheologyRegister(const char name[], PetscErrorCode (*create)(SnapRheology, const SnapRheologyParams *))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapRheologyList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapRheologyRegistered) PetscFunctionReturn(0);
  SnapRheologyRegistered = PETSC_TRUE;
  PetscCall(SnapRheologyRegister("elastic", SnapRheologyCreate_Elastic));
  PetscCall(SnapRheologyRegister("sls_maxwell", SnapRheologyCreate_SLSMaxwell));
  PetscCall(SnapRheologyRegister("sls_kelvin", SnapRheologyCreate_SLSKelvin));
  PetscCall(SnapRheologyRegister("prony", SnapRheologyCreate_Prony));
  PetscCall(PetscFunctionListAdd(&SnapRheologyHelpList, "prony", SnapRheologyOptionsHelp_Prony));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyOptionsHelp(MPI_Comm comm)
{
  const char **names = NULL;
  int          n     = 0;

  PetscFunctionBegin;
  PetscCall(SnapRheologyRegisterAll());
  PetscCall(PetscFunctionListGet(SnapRheologyHelpList, &names, &n));
  for (int i = 0; i < n; i++) {
    PetscErrorCode (*help)(MPI_Comm) = NULL;
    if (!names[i]) continue; /* PETSc 3.18 may report a trailing NULL */
    PetscCall(PetscFunctionListFind(SnapRheologyHelpList, names[i], &help));
    if (help) PetscCall((*help)(comm));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapRheologyRegisterAll());
  PetscCall(SnapRegistryNames(SnapRheologyList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyCreate(const char type[], const SnapRheologyParams *p, SnapRheology *rh)
{
  PetscErrorCode (*create)(SnapRheology, const SnapRheologyParams *) = NULL;
  SnapRheology r;

  PetscFunctionBegin;
  PetscCall(SnapRheologyRegisterAll());
  PetscCall(SnapRegistryFind(SnapRheologyList, "-rheology", type, &create));
  PetscCall(PetscNew(&r));
  PetscCall(PetscStrncpy(r->type, type, sizeof(r->type)));
  PetscCall((*create)(r, p));
  r->E_relaxed = SnapRheologyEffectiveModulus(r, 0.0);
  r->E_instant = r->a;
  *rh          = r;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapRheologyDestroy(SnapRheology *rh)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(*rh));
  PetscFunctionReturn(0);
}

PetscReal SnapRheologyEffectiveModulus(SnapRheology rh, PetscReal alpha)
{
  PetscReal E = rh->a;
  for (PetscInt i = 0; i < rh->m; i++) E += rh->b[i] * rh->c[i] / (alpha * rh->tau[i] - rh->d[i]);
  return E;
}

/* Time dependence exp(-i omega t) (the spec's convention, in which
 * E0/E = E0/E1 + (1-E0/E1)/(1 - i omega tau)): d/dt -> -i omega, so
 * w_i = c_i u / (-i omega tau_i - d_i). */
void SnapRheologyComplexModulus(SnapRheology rh, PetscReal omega, PetscReal *Ere, PetscReal *Eim)
{
  PetscReal re = rh->a, im = 0.0;
  for (PetscInt i = 0; i < rh->m; i++) {
    const PetscReal x = -rh->d[i], y = -omega * rh->tau[i]; /* denominator x + i y */
    const PetscReal n = x * x + y * y;
    re += rh->b[i] * rh->c[i] * x / n;
    im += -rh->b[i] * rh->c[i] * y / n;
  }
  *Ere = re;
  *Eim = im;
}
