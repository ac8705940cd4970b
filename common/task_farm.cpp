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

bool g_started = false;
bool g_farmed = false;  // rank 0 has run its farm: every worker was told to stop

void SendTask(int k, int rank) { MPI_Send(&k, 1, MPI_INT, rank, kTagWork, MPI_COMM_WORLD); }

}  // namespace

int Init() {
  const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
  if (!launched || g_started) return Size();
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  g_started = true;
  const int size = Size(), rank = Rank();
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

int Size() {
  if (!g_started) return 1;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return size;
}

void Finalize() {
  if (!g_started) return;
  if (Rank() == 0 && !g_farmed) {
    for (int w = 1; w < Size(); ++w) SendTask(-1, w);
  }
  g_farmed = true;
  MPI_Finalize();
  g_started = false;
}

bool FarmTasks(const std::vector<int>& tasks, const Task& run,
               const std::function<void(int, const std::string&)>& record) {
  if (!g_started || Size() == 1) return RunHere(tasks, run, record);
  if (g_farmed) throw std::logic_error("mpi::FarmTasks: one farm per process (the workers have stopped)");
  g_farmed = true;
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
  const int size = Size();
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

void ServeTasks(const Task& run) {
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

int Init() { return 1; }
int Rank() { return 0; }
int Size() { return 1; }
void Finalize() {}
bool FarmTasks(const std::vector<int>& tasks, const Task& run,
               const std::function<void(int, const std::string&)>& record) {
  return RunHere(tasks, run, record);
}
void ServeTasks(const Task&) {}

#endif

TaskMap FarmMap() {
  if (Size() <= 1 || Rank() != 0) return {};
  return [](int count, const Task& run) {
    std::vector<std::string> out(static_cast<std::size_t>(count));
    std::vector<int> tasks(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k) tasks[static_cast<std::size_t>(k)] = k;
    FarmTasks(tasks, run, [&out](int k, const std::string& text) { out[static_cast<std::size_t>(k)] = text; });
    return out;
  };
}

}  // namespace mpi
}  // namespace auvform
