// MPI task farm (common/task_farm.hpp).
#include "common/task_farm.hpp"

#include <cstdlib>
#include <stdexcept>

#include "common/interrupt.hpp"

#ifdef AUVFORM_HAVE_MPI
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>
#endif

namespace auvform {
namespace mpi {
namespace {

/// No other rank: this thread runs the tasks in order, and none after Ctrl-C.
bool RunHere(const std::vector<int>& tasks, const Task& run, const std::function<void(int, const std::string&)>& record) {
  for (int k : tasks) {
    if (InterruptRequested()) return false;
    record(k, run(k));
  }
  return true;
}

}  // namespace

#ifdef AUVFORM_HAVE_MPI
namespace {

constexpr int kTagWork = 2;    // rank 0 → worker: task k (−1: stop)
constexpr int kTagResult = 3;  // worker → rank 0: 'R' + result, 'I' (interrupted) or 'E' + error

void SendTask(int k, int rank) { MPI_Send(&k, 1, MPI_INT, rank, kTagWork, MPI_COMM_WORLD); }

/// MPI's own state, not a copy of it: initialised and not yet finalised.
bool Running() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  return initialised != 0 && finalised == 0;
}

}  // namespace

Session::Session() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  int initialised = 0;
  MPI_Initialized(&initialised);
  if (!launched || initialised != 0) return;
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  initialised_ = true;
  const int size = this->size(), rank = this->rank();
  // Every rank must see its own number: if the binary bound MPI to the placeholder
  // functions of a sequential library (MUMPS's libmpiseq), the ranks would all be 0.
  int sum = 0;
  MPI_Allreduce(&rank, &sum, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
  if (sum != size * (size - 1) / 2) {
    throw std::runtime_error("MPI: the ranks of the " + std::to_string(size) +
                             " processes do not add up (the binary's MPI calls do not reach Open MPI; "
                             "see app/CMakeLists.txt on the link order)");
  }
}

int Session::rank() const {
  if (!Running()) return 0;
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  return rank;
}

int Session::size() const {
  if (!Running()) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

Session::~Session() {
  if (!initialised_ || !Running()) return;
  if (rank() == 0 && !farmed_) {
    for (int w = 1; w < size(); ++w) SendTask(-1, w);
  }
  farmed_ = true;
  MPI_Finalize();
}

bool Session::FarmTasks(const std::vector<int>& tasks, const Task& run,
                        const std::function<void(int, const std::string&)>& record) {
  if (size() == 1) return RunHere(tasks, run, record);
  if (farmed_) throw std::logic_error("mpi::Session::FarmTasks: one farm per session (the workers have stopped)");
  farmed_ = true;
  std::mutex mutex;
  std::deque<int> queue(tasks.begin(), tasks.end());
  std::deque<std::pair<int, std::string>> local_results;
  std::exception_ptr local_error;
  std::atomic<bool> local_done{false};
  auto take = [&]() {
    std::lock_guard<std::mutex> lock(mutex);
    if (queue.empty()) return -1;
    const int k = queue.front();
    queue.pop_front();
    return k;
  };
  auto stop_handing_out = [&]() {
    std::lock_guard<std::mutex> lock(mutex);
    queue.clear();
  };
  const int size = this->size();
  std::vector<int> in_flight(static_cast<std::size_t>(size), -1);
  int busy = 0;
  for (int w = 1; w < size; ++w) {
    const int k = take();
    SendTask(k, w);
    in_flight[static_cast<std::size_t>(w)] = k;
    busy += k >= 0 ? 1 : 0;
  }
  // Rank 0 computes too, on its own thread; MPI stays on this one.
  std::thread local([&]() {
    try {
      for (int k = take(); k >= 0; k = take()) {
        std::string text = run(k);
        std::lock_guard<std::mutex> lock(mutex);
        local_results.emplace_back(k, std::move(text));
      }
    } catch (const Interrupted&) {  // the task is lost; hand out nothing more
      std::lock_guard<std::mutex> lock(mutex);
      queue.clear();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      local_error = std::current_exception();
      queue.clear();
    }
    local_done = true;
  });
  int recorded = 0;
  bool stopping = false;  // Ctrl-C, a lost task or an error: hand out nothing more
  std::string error;
  auto record_safely = [&](int k, const std::string& text) {
    try {
      record(k, text);
      ++recorded;
    } catch (const std::exception& e) {
      if (error.empty()) error = e.what();
      stopping = true;
    }
  };
  for (;;) {
    const bool done = local_done;  // read before draining: no result can slip in after
    bool idle = true;
    if (InterruptRequested()) stopping = true;
    if (stopping) stop_handing_out();
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status);
    if (flag) {
      idle = false;
      int length = 0;
      MPI_Get_count(&status, MPI_CHAR, &length);
      std::string text(static_cast<std::size_t>(length), '\0');
      const int w = status.MPI_SOURCE;
      MPI_Recv(text.data(), length, MPI_CHAR, w, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      const int k = in_flight[static_cast<std::size_t>(w)];
      if (!text.empty() && text[0] == 'R') {
        record_safely(k, text.substr(1));
      } else {
        stopping = true;
        if (!text.empty() && text[0] == 'E' && error.empty()) {
          error = "rank " + std::to_string(w) + ", task " + std::to_string(k) + ": " + text.substr(1);
        }
      }
      // A result is also a request for the next task.
      const int next = stopping ? -1 : take();
      SendTask(next, w);
      in_flight[static_cast<std::size_t>(w)] = next;
      if (next < 0) --busy;
    }
    std::deque<std::pair<int, std::string>> mine;
    {
      std::lock_guard<std::mutex> lock(mutex);
      mine.swap(local_results);
    }
    for (const auto& [k, text] : mine) {
      record_safely(k, text);
      idle = false;
    }
    if (done && busy == 0 && mine.empty()) break;
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  local.join();
  if (local_error) std::rethrow_exception(local_error);
  if (!error.empty()) throw std::runtime_error(error);
  return recorded == static_cast<int>(tasks.size());
}

void Session::ServeTasks(const Task& run) const {
  for (;;) {
    int flag = 0;
    while (MPI_Iprobe(0, kTagWork, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE), !flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    int k = -1;
    MPI_Recv(&k, 1, MPI_INT, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (k < 0) return;
    std::string text;
    try {
      text = "R" + run(k);
    } catch (const Interrupted&) {
      text = "I";
    } catch (const std::exception& e) {
      text = std::string("E") + e.what();
    }
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagResult, MPI_COMM_WORLD);
  }
}

#else

Session::Session() {}
Session::~Session() {}
int Session::rank() const { return 0; }
int Session::size() const { return 1; }
bool Session::FarmTasks(const std::vector<int>& tasks, const Task& run,
                        const std::function<void(int, const std::string&)>& record) {
  return RunHere(tasks, run, record);
}
void Session::ServeTasks(const Task&) const {}

#endif

TaskMap Session::FarmMap() {
  if (size() <= 1 || rank() != 0) return {};
  return [this](int count, const Task& run) {
    std::vector<std::string> out(static_cast<std::size_t>(count));
    std::vector<int> tasks(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) tasks[static_cast<std::size_t>(k)] = k;
    FarmTasks(tasks, run, [&out](int k, const std::string& text) { out[static_cast<std::size_t>(k)] = text; });
    return out;
  };
}

}  // namespace mpi
}  // namespace auvform
