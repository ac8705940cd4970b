#pragma once
/// @file
/// MPI task farm (docs/theory.md §8.10): under `mpirun -np N auvform …` rank 0 hands tasks
/// 0…n−1 out one at a time (a rank gets the next when it sends back a result), runs tasks
/// itself on a second thread, and hands every result to its caller as it arrives; ranks
/// 1…N−1 serve tasks until told to stop. A task's result is text (JSON, say): the caller
/// decides what a task is; campaigns farm samples, `verify` vehicle groups. Only the main
/// thread calls MPI (MPI_THREAD_FUNNELED). Built only when CMake finds MPI
/// (AUVFORM_HAVE_MPI); without it Init returns 1 and every caller runs single-process.

#include <functional>
#include <string>
#include <vector>

namespace auvform {
namespace mpi {

/// Runs task k in this process and returns its result as text. It may throw: Interrupted
/// (Ctrl-C) leaves the task unfinished; any other exception stops the farm and reaches
/// the caller of FarmTasks as std::runtime_error with its message.
using Task = std::function<std::string(int k)>;

/// Runs tasks 0…count−1 with `run` and returns the results in task order, "" for a task
/// that did not finish (Ctrl-C). What VerifyOptions and the campaign runner are given.
using TaskMap = std::function<std::vector<std::string>(int count, const Task& run)>;

/// Initialises MPI when the process was started by mpirun (OMPI_COMM_WORLD_SIZE or
/// PMI_SIZE set) and returns the world size; 1 (no MPI call at all) otherwise. Throws
/// std::runtime_error when the ranks do not add up (the binary's MPI calls do not reach
/// Open MPI).
int Init();
/// This process's rank (0 without MPI).
int Rank();
/// The world size (1 without MPI).
int Size();
/// Rank 0 first tells every worker that is still waiting to stop (a command that failed
/// before it farmed anything); then MPI_Finalize when Init started MPI.
void Finalize();

/// Rank 0: runs the tasks numbered in `tasks` over all ranks, in that order of hand-out;
/// `record(k, text)` is called on this thread for each result as it arrives (rank 0's own
/// included). Hands out nothing more after
/// Ctrl-C and returns once the tasks in flight are back. Returns whether every task
/// finished. One farm per process: the workers stop when it returns.
bool FarmTasks(const std::vector<int>& tasks, const Task& run, const std::function<void(int k, const std::string& text)>& record);
/// Ranks > 0: runs the tasks rank 0 sends with `run` until it says stop. Waits by polling
/// every 2 ms, so a worker waiting while rank 0 simulates takes no core.
void ServeTasks(const Task& run);

/// Init in its constructor, Finalize in its destructor (also when the command throws).
class Session {
 public:
  Session() : size_(Init()) {}
  ~Session() { Finalize(); }
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  int size() const { return size_; }  ///< the world size (1 without mpirun)
  bool worker() const { return Rank() > 0; }  ///< a rank > 0: serves tasks, writes nothing

 private:
  int size_;
};

/// FarmTasks as a TaskMap (the results in task order) when this process is rank 0 of
/// several; an empty TaskMap (the caller's own single-process loop) otherwise.
TaskMap FarmMap();

}  // namespace mpi
}  // namespace auvform
