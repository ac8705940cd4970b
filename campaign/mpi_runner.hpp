#pragma once
/// @file
/// Campaign samples on MPI ranks (docs/theory.md §8.10) through the task farm of
/// common/task_farm.hpp: under `mpirun -np N auvform campaign …` rank 0 hands samples out
/// one at a time, runs samples itself on a second thread and records every result as it
/// arrives; ranks 1…N−1 serve samples until told to stop. A sample travels as its
/// SampleResult JSON line.

#include "campaign/campaign.hpp"
#include "common/task_farm.hpp"

namespace auvform {
namespace campaign {
namespace mpi {

/// Rank 0's executor over the ranks of the MPI session (common/task_farm.hpp); it refers
/// to `config` and `session`, which must outlive it.
Executor MasterExecutor(const CampaignConfig& config, auvform::mpi::Session& session);
/// Ranks > 0: runs the samples rank 0 sends until it says stop.
void ServeWorker(const CampaignConfig& config, const auvform::mpi::Session& session);

}  // namespace mpi
}  // namespace campaign
}  // namespace auvform
