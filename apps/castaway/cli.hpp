#pragma once
//! The castaway command line, callable in-process (main() and the command-line fuzzer).
//!
//! Exit status, the same for every command:
//!   0    success
//!   1    a failure while running: a file that could not be written, memory exhausted, ...
//!   2    the command cannot be done as given: a bad command line, a scenario that cannot be used,
//!        an output folder that may not be written, or work beyond what this machine can give
//!   130  stopped by SIGINT or SIGTERM; the partial results are written, marked as such

namespace castaway::cli {

inline constexpr int kSuccess = 0;
inline constexpr int kRunFailure = 1;
inline constexpr int kRefused = 2;
inline constexpr int kInterrupted = 130;

//! Runs one castaway command line. Under MPI (CASTAWAY_WITH_MPI) every rank calls it with its own
//! arguments and takes part in the same collective steps whatever happens, so that a failure on
//! one rank ends every rank.
int run(int argc, char** argv);

//! Whether an MPI launcher (mpirun, mpiexec, srun) started this process: its environment says so
//! (OMPI_COMM_WORLD_SIZE, PMI_SIZE, PMIX_SIZE or MV2_COMM_WORLD_SIZE). Only then does main()
//! initialise MPI; without it the collective steps are those of a single rank.
bool started_by_mpi_launcher();

}  // namespace castaway::cli
