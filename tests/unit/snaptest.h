#pragma once
/* Minimal check helpers for the unit tests: every check is counted, a failed
 * check prints one line (file:line, what, got, expected) and the test's exit
 * status is the number of failed checks summed over ranks (capped at 1). */
#include <petscsys.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

static long snaptest_checks = 0, snaptest_failures = 0;

#define SNAP_CHECK(cond, ...) \
  do { \
    snaptest_checks++; \
    if (!(cond)) { \
      snaptest_failures++; \
      printf("FAIL %s:%d: ", __FILE__, __LINE__); \
      printf(__VA_ARGS__); \
      printf("\n"); \
      fflush(stdout); \
    } \
  } while (0)

/* |got - want| <= atol + rtol |want| */
#define SNAP_CHECK_CLOSE(got, want, rtol, atol, ...) \
  do { \
    const double _g = (double)(got), _w = (double)(want); \
    snaptest_checks++; \
    if (!(fabs(_g - _w) <= (atol) + (rtol) * fabs(_w))) { \
      snaptest_failures++; \
      printf("FAIL %s:%d: ", __FILE__, __LINE__); \
      printf(__VA_ARGS__); \
      printf(": got %.17g, expected %.17g (diff %.3g, rtol %.3g, atol %.3g)\n", _g, _w, fabs(_g - _w), (double)(rtol), (double)(atol)); \
      fflush(stdout); \
    } \
  } while (0)

/* Prints "name: N checks, M failed" on rank 0 and returns the exit status. */
static inline int SnapTestFinish(const char *name)
{
  long        loc[2] = {snaptest_checks, snaptest_failures}, tot[2] = {0, 0};
  PetscMPIInt rank   = 0;
  MPI_Allreduce(loc, tot, 2, MPI_LONG, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  if (!rank) printf("%s: %ld checks, %ld failed\n", name, tot[0], tot[1]);
  fflush(stdout);
  return tot[1] || tot[0] == 0 ? 1 : 0;
}
