// dem_liggghts: the DEM service backed by LIGGGHTS 3.8 (thin main over liggghts_engine).
#include <mpi.h>
#include <unistd.h>

#include <climits>

#include "cfddem/liggghts/LiggghtsService.hpp"

int main(int argc, char** argv) {
  // Open MPI's singleton start forks a helper that inherits this process's descriptors; one
  // inherited from the orchestrator (an HDF5 file it holds open, with its lock) would then
  // outlive this service. Nothing beyond stdin, stdout and stderr is ours to keep.
  ::close_range(3, UINT_MAX, 0);
  cfddem::lig::LiggghtsService service;
  const int rc = cfddem::protocol::serviceMain(argc, argv, service);
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
  return rc;
}
