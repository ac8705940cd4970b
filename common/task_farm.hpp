#pragma once
/// @file
/// MPI task farm (docs/theory.md §8.10): under `mpirun -np N auvform …` rank 0 hands tasks
/// 0…n−1 out one at a time (a rank gets the next when it sends back a result), runs tasks
/// itself on a second thread, and hands every result to its caller as it arrives; ranks
/// 1…N−1 serve tasks until told to stop. A task's result is text (JSON, say): the caller
/// decides what a task is; campaigns farm samples, `verify` vehicle groups. Only the main
/// thread calls MPI (MPI_THREAD_FUNNELED). Built only when CMake finds MPI
/// (AUVFORM_HAVE_MPI); without it a Session is always one process and every caller runs
/// single-process. The farm keeps its state in the command's Session, none in globals.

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

/// The MPI session of a command: the farm's state. The constructor initialises MPI when the
/// process was started by mpirun (OMPI_COMM_WORLD_SIZE or PMI_SIZE set) and MPI is not
/// running yet; otherwise it makes no MPI call and the session is this process alone. It
/// throws std::runtime_error when the ranks do not add up (the binary's MPI calls do not reach
/// Open MPI). The destructor (also when the command throws) first tells every worker that is
/// still waiting to stop (a command that failed before it farmed anything), then calls
/// MPI_Finalize when this session initialised MPI.
class Session {
 public:
  Session();
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  int size() const;  ///< the world size (1 without mpirun)
  int rank() const;  ///< this process's rank (0 without mpirun)
  bool worker() const { return rank() > 0; }  ///< a rank > 0: serves tasks, writes nothing

  /// Rank 0: runs the tasks numbered in `tasks` over all ranks, in that order of hand-out;
  /// `record(k, text)` is called on this thread for each result as it arrives (rank 0's own
  /// included). Hands out nothing more after Ctrl-C and returns once the tasks in flight are
  /// back. Returns whether every task finished. One farm per session over several ranks: the
  /// workers stop when it returns. In a session of one process the tasks run here, in order.
  bool FarmTasks(const std::vector<int>& tasks, const Task& run,
                 const std::function<void(int k, const std::string& text)>& record);
  /// Ranks > 0: runs the tasks rank 0 sends with `run` until it says stop. Waits by
  /// polling every 2 ms, so a worker waiting while rank 0 simulates takes no core.
  void ServeTasks(const Task& run) const;

  /// FarmTasks as a TaskMap (the results in task order) when this process is rank 0 of
  /// several; an empty TaskMap (the caller's own single-process loop) otherwise. The map
  /// refers to this session, which must outlive it.
  TaskMap FarmMap();

 private:
  bool initialised_ = false;  ///< this session called MPI_Init (and will call MPI_Finalize)
  bool farmed_ = false;       ///< rank 0 has run its farm: every worker was told to stop
};

}  // namespace mpi
}  // namespace auvform
