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

namespace {

using Record = std::function<void(int, const std::string&)>;

/// Rank 0's own share of a farm: the tasks not yet handed out (to a worker or to rank 0's
/// computing thread) and the results that thread produced, behind one mutex.
class LocalShare {
 public:
  explicit LocalShare(const std::vector<int>& tasks) : queue_(tasks.begin(), tasks.end()) {}

  /// The next task to hand out, or −1 when none is left.
  int Take() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.empty()) return -1;
    const int k = queue_.front();
    queue_.pop_front();
    return k;
  }
  /// Ctrl-C, a lost task or an error: nothing more is handed out.
  void StopHandingOut() {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.clear();
  }
  /// The computing thread's body: runs tasks until none is left; Ctrl-C loses the task at
  /// hand, an error is kept for RethrowError, and either stops the hand-out.
  void Compute(const Task& run) {
    try {
      for (int k = Take(); k >= 0; k = Take()) {
        std::string text = run(k);
        std::lock_guard<std::mutex> lock(mutex_);
        results_.emplace_back(k, std::move(text));
      }
    } catch (const Interrupted&) {
      StopHandingOut();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      error_ = std::current_exception();
      queue_.clear();
    }
    done_ = true;
  }
  /// The results computed since the last call.
  std::deque<std::pair<int, std::string>> TakeResults() {
    std::deque<std::pair<int, std::string>> mine;
    std::lock_guard<std::mutex> lock(mutex_);
    mine.swap(results_);
    return mine;
  }
  bool done() const { return done_; }
  void RethrowError() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::deque<int> queue_;
  std::deque<std::pair<int, std::string>> results_;
  std::exception_ptr error_;
  std::atomic<bool> done_{false};
};

/// Rank 0's account of the workers: the task each holds (−1: none), how many hold one, the
/// results recorded and the first error, after which nothing more is handed out.
struct WorkerBook {
  explicit WorkerBook(int ranks) : in_flight(static_cast<std::size_t>(ranks), -1) {}

  /// Hands worker w the task k (−1: stop).
  void Hand(int w, int k) {
    SendTask(k, w);
    const int before = in_flight[static_cast<std::size_t>(w)];
    in_flight[static_cast<std::size_t>(w)] = k;
    busy += (k >= 0 ? 1 : 0) - (before >= 0 ? 1 : 0);
  }
  /// Records a result; a failing record stops the farm with its message.
  void RecordSafely(const Record& record, int k, const std::string& text) {
    try {
      record(k, text);
      ++recorded;
    } catch (const std::exception& e) {
      if (error.empty()) error = e.what();
      stopping = true;
    }
  }
  /// Receives one worker's message if one waits, records it and hands that worker its
  /// next task (a result is also a request); false when none waited.
  bool ServeOne(LocalShare* share, const Record& record) {
    int flag = 0;
    MPI_Status status;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &status);
    if (!flag) return false;
    int length = 0;
    MPI_Get_count(&status, MPI_CHAR, &length);
    std::string text(static_cast<std::size_t>(length), '\0');
    const int w = status.MPI_SOURCE;
    MPI_Recv(text.data(), length, MPI_CHAR, w, kTagResult, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    const int k = in_flight[static_cast<std::size_t>(w)];
    if (!text.empty() && text[0] == 'R') {
      RecordSafely(record, k, text.substr(1));
    } else {
      stopping = true;
      if (!text.empty() && text[0] == 'E' && error.empty()) {
        error = "rank " + std::to_string(w) + ", task " + std::to_string(k) + ": " + text.substr(1);
      }
    }
    Hand(w, stopping ? -1 : share->Take());
    return true;
  }

  std::vector<int> in_flight;
  int busy = 0;
  int recorded = 0;
  bool stopping = false;
  std::string error;
};

}  // namespace

bool Session::FarmTasks(const std::vector<int>& tasks, const Task& run, const Record& record) {
  if (size() == 1) return RunHere(tasks, run, record);
  if (farmed_) throw std::logic_error("mpi::Session::FarmTasks: one farm per session (the workers have stopped)");
  farmed_ = true;
  LocalShare share(tasks);
  WorkerBook book(size());
  for (int w = 1; w < size(); ++w) book.Hand(w, share.Take());
  // Rank 0 computes too, on its own thread; MPI stays on this one.
  std::thread local([&]() { share.Compute(run); });
  for (;;) {
    const bool done = share.done();  // read before draining: no result can slip in after
    if (InterruptRequested()) book.stopping = true;
    if (book.stopping) share.StopHandingOut();
    bool idle = !book.ServeOne(&share, record);
    const auto mine = share.TakeResults();
    for (const auto& [k, text] : mine) book.RecordSafely(record, k, text);
    idle = idle && mine.empty();
    if (done && book.busy == 0 && mine.empty()) break;
    if (idle) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  local.join();
  share.RethrowError();
  if (!book.error.empty()) throw std::runtime_error(book.error);
  return book.recorded == static_cast<int>(tasks.size());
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
