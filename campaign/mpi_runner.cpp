// Campaign samples on MPI ranks (campaign/mpi_runner.hpp).
#include "campaign/mpi_runner.hpp"

#include "common/interrupt.hpp"
#include "common/task_farm.hpp"

namespace auvform {
namespace campaign {
namespace mpi {

Executor MasterExecutor(const CampaignConfig& config, auvform::mpi::Session& session) {
  return [&config, &session](const std::vector<int>& ks,
                             const std::function<void(const SampleResult&)>& record) {
    const bool complete = session.FarmTasks(
        ks, [&](int k) { return RunSample(config, k).ToJson().dump(); },
        [&](int, const std::string& text) { record(SampleResult::FromJson(nlohmann::json::parse(text))); });
    if (!complete) ThrowInterrupted(0.0);
  };
}

void ServeWorker(const CampaignConfig& config, const auvform::mpi::Session& session) {
  // A task is a sample number k: the worker draws sample k from the same campaign file.
  session.ServeTasks([&config](int k) { return RunSample(config, k).ToJson().dump(); });
}

}  // namespace mpi
}  // namespace campaign
}  // namespace auvform
