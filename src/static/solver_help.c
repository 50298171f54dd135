/* -help of -mode static and -mode pull (whose force-free state the static
 * solver computes): the PETSc solver objects of SnapStaticCreate
 * (src/static/solver.c), with the same types and options prefixes, so that
 * SNESSetFromOptions and TaoSetFromOptions list the options that apply:
 *   -static_snes_*, -static_ksp_*, -static_pc_*   Newton (SNES newtonls, KSP gmres, PC shell)
 *   -static_tao_*                                 trust-region snaps (TAO ntr)
 *   -static_tao_ksp_*, -static_tao_pc_*           its inner solve (KSP stcg, PC shell)
 * The objects have no function, vector or matrix: they are destroyed without
 * a solve. If SnapStaticCreate changes a type or a prefix, change it here. */
#include <snapoff/modes.h>
#include <petscsnes.h>
#include <petsctao.h>

PetscErrorCode SnapStaticSolverOptionsHelp(MPI_Comm comm)
{
  SNES snes;
  Tao  tao;
  KSP  ksp;
  PC   pc;

  PetscFunctionBegin;
  PetscCall(SNESCreate(comm, &snes));
  PetscCall(SNESSetOptionsPrefix(snes, "static_"));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(SNESSetFromOptions(snes));
  PetscCall(SNESDestroy(&snes));
  PetscCall(TaoCreate(comm, &tao));
  PetscCall(TaoSetType(tao, TAONTR));
  PetscCall(TaoSetOptionsPrefix(tao, "static_"));
  PetscCall(TaoGetKSP(tao, &ksp));
  PetscCall(KSPSetOptionsPrefix(ksp, "static_tao_"));
  PetscCall(KSPSetType(ksp, KSPSTCG));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCSHELL));
  PetscCall(TaoSetFromOptions(tao));
  PetscCall(TaoDestroy(&tao));
  PetscFunctionReturn(0);
}
