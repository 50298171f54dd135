#pragma once
/* A lean GMRES for IDA's Newton systems (src/integrator/gmres_lean.c,
 * -ida_linsol gmres): SUNDIALS' SPGMR algorithm (left preconditioning,
 * scaling by IDA's error weights, modified Gram-Schmidt, no restarts) with
 * the same arithmetic, minus its copies. */
#include <sundials/sundials_linearsolver.h>
#include <sundials/sundials_nvector.h>

/* maxl: Krylov subspace dimension (>= 1); y: the template vector (cloned
 * maxl + 2 times). NULL if memory runs out. */
SUNLinearSolver SnapGMRESLean(N_Vector y, int maxl, SUNContext ctx);
