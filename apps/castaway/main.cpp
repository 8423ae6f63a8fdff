// castaway: the command-line tool (cli.hpp says what the commands do and the exit status they give).
#ifdef CASTAWAY_WITH_MPI
#include <mpi.h>
#endif

#include "cli.hpp"

int main(int argc, char** argv) {
#ifdef CASTAWAY_WITH_MPI
  // MPI only when an MPI launcher started this process: alone, castaway is one rank anyway, and
  // MPI_Init would start OpenMPI's daemon (half a second, and a core's worth of work beside the
  // mission's first plans).
  if (!castaway::cli::started_by_mpi_launcher()) return castaway::cli::run(argc, argv);
  MPI_Init(&argc, &argv);
  const int status = castaway::cli::run(argc, argv);
  int worst = status;
  MPI_Allreduce(&status, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
  MPI_Finalize();
  return worst;
#else
  return castaway::cli::run(argc, argv);
#endif
}
