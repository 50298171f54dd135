#pragma once
/* The error norm of IDA's local error and Newton convergence tests
 * (src/integrator/error_norm.c, -ida_error_norm). */
#include <sundials/sundials_nvector.h>
#include <petscsys.h>

/* Replaces v's weighted RMS norms (masked and unmasked) by the weighted max
 * norm max_i |x_i w_i|; clones made afterwards inherit it. */
PetscErrorCode SnapNVecMaxNorm(N_Vector v);
