/* Registry of time integrators (-integrator NAME); see include/snapoff/integrator.h. */
#include <snapoff/integrator.h>
#include <snapoff/registry.h>
#include <snapoff/checkpoint.h>

static PetscFunctionList SnapIntegratorList       = NULL;
static PetscBool         SnapIntegratorRegistered = PETSC_FALSE;

PetscErrorCode SnapIntegratorRegister(const char name[], PetscErrorCode (*create)(SnapIntegrator))
{
  PetscFunctionBegin;
  PetscCall(PetscFunctionListAdd(&SnapIntegratorList, name, create));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorRegisterAll(void)
{
  PetscFunctionBegin;
  if (SnapIntegratorRegistered) PetscFunctionReturn(0);
  SnapIntegratorRegistered = PETSC_TRUE;
  PetscCall(SnapIntegratorRegister("ida", SnapIntegratorCreate_IDA));
  PetscCall(SnapIntegratorRegister("ts", SnapIntegratorCreate_TS));
  PetscCall(SnapIntegratorRegister("gfmd", SnapIntegratorCreate_GFMD));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorTypes(char *buf, size_t len)
{
  PetscFunctionBegin;
  PetscCall(SnapIntegratorRegisterAll());
  PetscCall(SnapRegistryNames(SnapIntegratorList, buf, len));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorCreate(const char type[], SnapIntegrator *out)
{
  PetscErrorCode (*create)(SnapIntegrator) = NULL;
  SnapIntegrator in;

  PetscFunctionBegin;
  PetscCall(SnapIntegratorRegisterAll());
  PetscCall(SnapRegistryFind(SnapIntegratorList, "-integrator", type, &create));
  PetscCall(PetscNew(&in));
  PetscCall(PetscStrncpy(in->type, type, sizeof(in->type)));
  in->caps.max_internal = -2; /* not set: the contract test checks each type sets its capabilities */
  PetscCall((*create)(in));
  *out = in;
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorSetUp(SnapIntegrator in, SnapDAE dae, PetscReal t0, Vec Y0, Vec Ydot0, PetscReal tstop)
{
  PetscFunctionBegin;
  in->dae = dae;
  PetscCall(in->ops.setup(in, dae, t0, Y0, Ydot0, tstop));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorSetAccuracy(SnapIntegrator in, PetscReal eps)
{
  PetscFunctionBegin;
  PetscCheck(in->ops.accuracy, PETSC_COMM_WORLD, PETSC_ERR_USER,
             "option -pull_accuracy: not supported with -integrator %s (no calibrated tolerance rule; use -integrator ida, or choose its own "
             "tolerance options)",
             in->type);
  PetscCall(in->ops.accuracy(in, eps));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorStep(SnapIntegrator in, SnapStepInfo *info)
{
  PetscFunctionBegin;
  PetscCall(PetscMemzero(info, sizeof(*info)));
  PetscCall(in->ops.step(in, info));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorInterpolate(SnapIntegrator in, PetscReal t, PetscInt k, Vec out)
{
  PetscFunctionBegin;
  PetscCall(in->ops.interpolate(in, t, k, out));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorInterpolateU(SnapIntegrator in, PetscReal t, Vec out)
{
  PetscFunctionBegin;
  if (in->ops.interpolate_u) PetscCall(in->ops.interpolate_u(in, t, out));
  else PetscCall(in->ops.interpolate(in, t, 0, out));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorGetStats(SnapIntegrator in, SnapIntegratorStats *s)
{
  PetscFunctionBegin;
  PetscCall(PetscMemzero(s, sizeof(*s)));
  PetscCall(in->ops.getstats(in, s));
  s->steps += in->stats0.steps;
  s->err_test_fails += in->stats0.err_test_fails;
  s->conv_fails += in->stats0.conv_fails;
  s->newton_iters += in->stats0.newton_iters;
  s->krylov_iters += in->stats0.krylov_iters;
  s->lin_conv_fails += in->stats0.lin_conv_fails;
  s->res_evals += in->stats0.res_evals;
  s->jac_vecs += in->stats0.jac_vecs;
  s->pc_setups += in->stats0.pc_setups;
  s->pc_solves += in->stats0.pc_solves;
  PetscFunctionReturn(0);
}

PetscBool SnapIntegratorCanCheckpoint(SnapIntegrator in) { return in->ops.checkpoint ? PETSC_TRUE : PETSC_FALSE; }

PetscErrorCode SnapIntegratorCheckpoint(SnapIntegrator in, SnapCheckpoint ck)
{
  SnapIntegratorStats s;

  PetscFunctionBegin;
  PetscCheck(in->ops.checkpoint, PETSC_COMM_WORLD, PETSC_ERR_USER, "-integrator %s cannot be checkpointed (-pull_checkpoint, -pull_restart)",
             in->type);
  if (SnapCheckpointLoading(ck)) {
    /* an integrator whose own counters restart from 0 (IDAReInit) adds the
     * run's before the checkpoint; one that restored them (IDA's exact
     * restart) counts the whole run itself */
    PetscCall(SnapCheckpointBytes(ck, "integrator.stats", sizeof(s), &s));
    in->counters_restored = PETSC_FALSE;
    PetscCall(in->ops.checkpoint(in, ck));
    if (!in->counters_restored) in->stats0 = s;
  } else {
    PetscCall(SnapIntegratorGetStats(in, &s));
    PetscCall(SnapCheckpointBytes(ck, "integrator.stats", sizeof(s), &s));
    PetscCall(in->ops.checkpoint(in, ck));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorDestroy(SnapIntegrator *in)
{
  PetscFunctionBegin;
  if (!*in) PetscFunctionReturn(0);
  if ((*in)->ops.destroy) PetscCall((*in)->ops.destroy(*in));
  PetscCall(PetscFree(*in));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorOptionsHelp(void)
{
  const char **names = NULL;
  int          n     = 0;

  PetscFunctionBegin;
  PetscCall(SnapIntegratorRegisterAll());
  PetscCall(PetscFunctionListGet(SnapIntegratorList, &names, &n));
  for (int i = 0; i < n; i++) {
    SnapIntegrator in;
    if (!names[i]) continue; /* PETSc 3.18's PetscFunctionListGet counts one name too many */
    PetscCall(SnapIntegratorCreate(names[i], &in));
    PetscCall(SnapIntegratorDestroy(&in));
  }
  PetscCall(PetscFree(names));
  PetscFunctionReturn(0);
}

PetscErrorCode SnapIntegratorSolverHelp(const char type[])
{
  SnapIntegrator in;

  PetscFunctionBegin;
  PetscCall(SnapIntegratorCreate(type, &in));
  if (in->ops.solver_help) PetscCall(in->ops.solver_help(in));
  PetscCall(SnapIntegratorDestroy(&in));
  PetscFunctionReturn(0);
}
