#pragma once
/* Process start-up before PetscInitialize (docs/performance.md, "Start-up").
 *
 * A process not started by a launcher (mpiexec, srun) is an MPI singleton.
 * OpenMPI 4's singleton start-up then forks an orted and resolves the host
 * name (5.5 s where name resolution is slow, e.g. a minimal root without
 * /etc/hosts), and initialises the UCX point-to-point layer (0.25 s here),
 * neither of which a one-process run needs; hwloc's topology discovery (in
 * MPI_Init) tries X displays through its gl component, which looks up
 * "localhost" by DNS where /etc/hosts is missing (0 or 5 s, the resolver's
 * timeout). SnapStartupEnvironment sets, only for such a singleton and only
 * where the user has not set them already,
 *   OMPI_MCA_ess_singleton_isolated=1   (no orted, no name look-up)
 *   OMPI_MCA_pml=ob1                    (no UCX initialisation)
 *   HWLOC_COMPONENTS=-gl                (no X display probing)
 *   OMPI_MCA_orte_create_session_dirs=0 (no session folder in /tmp: isolated
 *                                        singletons share one and race on it)
 * Runs started by mpiexec (OMPI_COMM_WORLD_SIZE, PMIX_RANK, PMI_RANK or
 * PMI_SIZE in the environment) are left alone. Uses only libc: it runs
 * before MPI and PETSc exist. Returns the number of variables set. */
int SnapStartupEnvironment(void);
