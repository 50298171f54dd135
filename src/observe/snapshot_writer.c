/* Registry of the snapshot writers and the fields they share
 * (include/snapoff/snapshot.h). */
#include <snapoff/snapshot.h>
#include <snapoff/registry.h>

static PetscFunctionList SnapSnapshotWriterList       = NULL;
static PetscBool         SnapSnapshotWriterRegistered = PETSC_FALSE;

PetscErrorCode SnapSnapshotWriterRegister(const char name[], PetscErrorCode (*create)(SnapSnapshotWriter))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapSnapshotWriterList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotWriterRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapSnapshotWriterRegistered) PetscFunctionReturn(0);
  SnapSnapshotWriterRegistered = PETSC_TRUE;
  PetscCall(SnapSnapshotWriterRegister("csv", SnapSnapshotWriterCreate_CSV));
  PetscCall(SnapSnapshotWriterRegister("hdf5", SnapSnapshotWriterCreate_HDF5));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotWriterTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapSnapshotWriterRegisterAll());
  PetscCall(SnapRegistryNames(SnapSnapshotWriterList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotWriterCreate(const char option[], const char type[], const char prefix[], SnapSnapshotWriter *out)
{
  PetscErrorCode (*create)(SnapSnapshotWriter) = NULL;
  SnapSnapshotWriter w;

  PetscFunctionBegin;
  PetscCall(SnapSnapshotWriterRegisterAll());
  PetscCall(SnapRegistryFind(SnapSnapshotWriterList, option, type, &create));
  PetscCall(PetscNew(&w));
  PetscCall(PetscStrncpy(w->type, type, sizeof(w->type)));
  PetscCall(PetscStrncpy(w->prefix, prefix, sizeof(w->prefix)));
  PetscCall((*create)(w));
  *out = w;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotWriterDestroy(SnapSnapshotWriter *w)
{
  PetscFunctionBegin;
  if (!*w) PetscFunctionReturn(0);
  if ((*w)->ops.destroy) PetscCall((*w)->ops.destroy(*w));
  else PetscCall(PetscFree((*w)->data));
  PetscCall(PetscFree(*w));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapSnapshotFields(SnapObsCtx c, const SnapSnapshot *snap, PetscReal *F)
{
  SnapModel   m = c->m;
  Vec         v;
  PetscScalar s;

  PetscFunctionBegin;
  c->cur_id = 0; /* the model's fields are overwritten below */
  PetscCall(SnapDAEGetU(c->dae, snap->Y, &v));
  PetscCall(VecCopy(v, c->u));
  PetscCall(SnapDAERestoreU(c->dae, snap->Y, &v));
  PetscCall(SnapModelInterface(m, SnapDAEHeight(c->dae, snap->t), c->u));
  PetscCall(VecSum(m->s, &s));
  *F = m->dA * PetscRealPart(s);
  PetscFunctionReturn(0);
}

/* The local block of Y is [u | w_1 | ... | w_m], nlocal values each (include/snapoff/dae.h). */
PetscErrorCode SnapSnapshotInternal(SnapObsCtx c, Vec Y, PetscInt i, Vec w)
{
  const PetscInt     nl = c->m->nlocal;
  const PetscScalar *ya;
  PetscScalar       *wa;
  PetscInt           ny, nw;

  PetscFunctionBegin;
  PetscCheck(i >= 0 && i < SnapDAENumInternal(c->dae), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "internal variable %" PetscInt_FMT " of %" PetscInt_FMT, i, SnapDAENumInternal(c->dae));
  PetscCall(VecGetLocalSize(Y, &ny));
  PetscCall(VecGetLocalSize(w, &nw));
  PetscCheck(nw == nl && ny == (1 + SnapDAENumInternal(c->dae)) * nl, PETSC_COMM_SELF, PETSC_ERR_PLIB, "state layout is not [u | w_1 .. w_m]");
  PetscCall(VecGetArrayRead(Y, &ya));
  PetscCall(VecGetArrayWrite(w, &wa));
  PetscCall(PetscArraycpy(wa, ya + (1 + i) * nl, nl));
  PetscCall(VecRestoreArrayWrite(w, &wa));
  PetscCall(VecRestoreArrayRead(Y, &ya));
  PetscFunctionReturn(0);
}
