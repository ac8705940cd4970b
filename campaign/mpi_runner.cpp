// MPI for campaigns (campaign/mpi_runner.hpp).
#include "campaign/mpi_runner.hpp"

#include <cstdlib>

#ifdef AUVFORM_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/interrupt.hpp"
#endif

namespace auvform {
namespace campaign {
namespace mpi {

#ifdef AUVFORM_HAVE_MPI
namespace {

constexpr int kTagReady = 1;   // worker → rank 0: ready for a sample
constexpr int kTagWork = 2;    // rank 0 → worker: sample k (−1: stop)
constexpr int kTagResult = 3;  // worker → rank 0: the result as a JSON line

bool g_started = false;

}  // namespace

bool Built() { return true; }

int Init() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  if (!launched) return 1;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  g_started = true;
  int size = 1, rank = 0;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  // Every rank must see its own number: if the binary bound MPI to the placeholder
  // functions of a sequential library (MUMPS's libmpiseq), the ranks would all be 0.
  int sum = 0;
  MPI_Allreduce(&rank, &sum, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (sum != size * (size - 1) / 2) {
    throw std::runtime_error("MPI: the ranks of the " + std::to_string(size) +
                             " processes do not add up (the binary's MPI calls do not reach Open MPI; "
                             "see app/CMakeLists.txt on the link order)");
  }
  return size;
}

int Rank() {
  if (!g_started) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

void Finalize() {
  if (g_started) MPI_Finalize();
  g_started = false;
}

Executor MasterExecutor(const CampaignConfig& config, int size) {
  return [&config, size](const std::vector<int>& ks, const std::function<void(const SampleResult&)>& record) {
    std::mutex mutex;
    std::deque<int> queue(ks.begin(), ks.end());
    std::deque<SampleResult> local_results;
    std::exception_ptr local_error;
    std::atomic<bool> local_done{false};
    auto take = [&]() {
      std::lock_guard<std::mutex> lock(mutex);
      if (queue.empty() || local_error) return -1;
      const int k = queue.front();
      queue.pop_front();
      return k;
    };
    // Rank 0 computes too, on its own thread; MPI stays on this one.
    std::thread local([&]() {
      try {
        for (int k = take(); k >= 0; k = take()) {
          SampleResult r = RunSample(config, k);
          std::lock_guard<std::mutex> lock(mutex);
          local_results.push_back(std::move(r));
        }
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        local_error = std::current_exception();
      }
      local_done = true;
    });
    const std::size_t total = ks.size();
    std::size_t recorded = 0;
    int stopped = 0;
    bool lost = false;  // a worker's sample was interrupted: hand out no more
    const int workers = size - 1;
    while (recorded < total || stopped < workers) {
      bool idle = true;
      if (lost || InterruptRequested()) {  // hand out nothing more; rank 0's thread stops too
        std::lock_guard<std::mutex> lock(mutex);
        queue.clear();
      }
      int flag = 0;
      MPI_Status status;
      MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
      if (flag) {
        idle = false;
        if (status.MPI_TAG == kTagResult) {
          int length = 0;
          MPI_Get_count(&status, MPI_CHAR, &length);
          std::string text(static_cast<std::size_t>(length), '\0');
          MPI_Recv(text.data(), length, MPI_CHAR, status.MPI_SOURCE, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
          if (text.empty()) {  // the worker was interrupted: its sample did not finish
            lost = true;
          } else {
            record(SampleResult::FromJson(nlohmann::json::parse(text)));
            ++recorded;
          }
        } else {
          int dummy = 0;
          MPI_Recv(&dummy, 1, MPI_INT, status.MPI_SOURCE, kTagReady, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        }
        // A result is also a request for the next sample.
        int k = InterruptRequested() || lost ? -1 : take();
        MPI_Send(&k, 1, MPI_INT, status.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
        if (k < 0) ++stopped;
      }
      std::deque<SampleResult> mine;
      {
        std::lock_guard<std::mutex> lock(mutex);
        mine.swap(local_results);
      }
      for (const auto& r : mine) {
        record(r);
        ++recorded;
        idle = false;
      }
      if (local_done && local_error && stopped == workers) break;
      if ((InterruptRequested() || lost) && stopped == workers && local_done) break;
      if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    local.join();
    if (local_error) std::rethrow_exception(local_error);
    if (recorded < total) ThrowInterrupted(0.0);
  };
}

void ServeWorker(const CampaignConfig& config) {
  int ready = 0;
  MPI_Send(&ready, 1, MPI_INT, 0, kTagReady, MPI_COMM_WORLD);
  for (;;) {
    int k = -1;
    MPI_Recv(&k, 1, MPI_INT, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return;
    std::string text;  // empty: interrupted (Ctrl-C), the sample is not recorded
    try {
      text = RunSample(config, k).ToJson().dump();
    } catch (const Interrupted&) {
    }
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
  }
}

#else

bool Built() { return false; }
int Init() { return 1; }
int Rank() { return 0; }
void Finalize() {}
Executor MasterExecutor(const CampaignConfig& config, int) { return LocalExecutor(config); }
void ServeWorker(const CampaignConfig&) {}

#endif

}  // namespace mpi
}  // namespace campaign
}  // namespace auvform
