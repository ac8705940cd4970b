#pragma once
/// @file
/// MPI for campaigns (docs/theory.md §8.10): under `mpirun -np N auvform campaign …` rank 0
/// hands samples out one at a time (a rank gets the next when it sends back a result), runs
/// samples itself on a second thread, and records every result as it arrives; ranks 1…N−1
/// serve samples until told to stop. Only the main thread calls MPI (MPI_THREAD_FUNNELED).
/// Built only when CMake finds MPI (AUVFORM_HAVE_MPI); without it every call is the
/// single-process one.

#include "campaign/campaign.hpp"

namespace auvform {
namespace campaign {
namespace mpi {

/// True when this build has MPI.
bool Built();
/// Initialises MPI when the process was started by mpirun (OMPI_COMM_WORLD_SIZE or
/// PMI_SIZE set) and returns the world size; 1 (no MPI call at all) otherwise.
int Init();
/// This process's rank (0 without MPI).
int Rank();
/// MPI_Finalize when Init started MPI.
void Finalize();
/// Rank 0's executor over `size` ranks.
Executor MasterExecutor(const CampaignConfig& config, int size);
/// Ranks > 0: runs the samples rank 0 sends until it says stop.
void ServeWorker(const CampaignConfig& config);

}  // namespace mpi
}  // namespace campaign
}  // namespace auvform
