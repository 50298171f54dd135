/* Start-up environment of an MPI singleton (include/snapoff/startup.h). */
#include <snapoff/startup.h>
#include <stdlib.h>

int SnapStartupEnvironment(void)
{
  static const char *launched[] = {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"};
  /* each measured to help on its own (docs/performance.md); OMPI_MCA_btl=self,vader was measured and did not */
  static const char *set[][2] = {
      {"OMPI_MCA_ess_singleton_isolated", "1"},
      {"OMPI_MCA_pml", "ob1"},
      {"HWLOC_COMPONENTS", "-gl"},
      /* no session folder: isolated singletons all use /tmp/ompi.HOST.UID/jf.0,
       * and one ending removes it while another starts ("A call to mkdir was
       * unable to create the desired directory", a failed start about once in
       * 500 with other snapoff processes running; docs/robustness.md
       * section 8); a single rank needs no shared-memory backing files */
      {"OMPI_MCA_orte_create_session_dirs", "0"},
      /* MPI-IO (the hdf5 snapshots) through ROMIO: OMPIO's shared-file-
       * pointer components need that session folder (sm, which then says so
       * on stderr) or create lock or data files beside the file (lockedfile,
       * individual) that a killed run leaves behind; ROMIO creates none */
      {"OMPI_MCA_io", "romio321"},
  };
  int n = 0;

  for (size_t i = 0; i < sizeof(launched) / sizeof(launched[0]); i++)
    if (getenv(launched[i])) return 0;
  for (size_t i = 0; i < sizeof(set) / sizeof(set[0]); i++)
    if (!getenv(set[i][0]) && !setenv(set[i][0], set[i][1], 0)) n++;
  return n;
}
