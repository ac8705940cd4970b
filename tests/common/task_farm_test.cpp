/// @file
/// The task farm (common/task_farm.hpp) in a process mpirun did not start: no MPI call,
/// the tasks run here in the order given, Ctrl-C stops before the next task, and FarmMap is
/// empty (its callers use their own single-process loop). The farm over ranks is tested
/// end to end by the campaign and verify tests under mpirun.

#include <catch2/catch.hpp>

#include <csignal>
#include <string>
#include <vector>

#include "common/interrupt.hpp"
#include "common/task_farm.hpp"

namespace auvform {
namespace task_farm_test_file {

TEST_CASE("without mpirun the farm runs every task here, in order", "[common][mpi]") {
  mpi::Session session;
  REQUIRE(session.size() == 1);
  CHECK(session.rank() == 0);
  CHECK_FALSE(session.worker());
  CHECK_FALSE(static_cast<bool>(session.FarmMap()));
  std::vector<int> ran;
  std::vector<std::string> recorded;
  const bool complete = session.FarmTasks(
      {4, 1, 7}, [&ran](int k) { ran.push_back(k); return "task " + std::to_string(k); },
      [&recorded](int k, const std::string& text) { recorded.push_back(std::to_string(k) + ": " + text); });
  CHECK(complete);
  CHECK(ran == std::vector<int>{4, 1, 7});
  CHECK(recorded == std::vector<std::string>{"4: task 4", "1: task 1", "7: task 7"});
  // An error of a task reaches the caller.
  CHECK_THROWS_WITH(session.FarmTasks({0}, [](int) -> std::string { throw std::runtime_error("no such group"); },
                                      [](int, const std::string&) {}),
                    "no such group");
  // A session of one process farms as often as asked.
  CHECK(session.FarmTasks({2}, [](int k) { return std::to_string(k); }, [](int, const std::string&) {}));
}

TEST_CASE("after Ctrl-C the farm hands out no further task and says it is incomplete", "[common][mpi]") {
  mpi::Session session;
  std::vector<int> ran;
  const bool complete = session.FarmTasks(
      {0, 1, 2},
      [&ran](int k) {
        ran.push_back(k);
        if (k == 0) RequestInterrupt(SIGINT);
        return std::string("done");
      },
      [](int, const std::string&) {});
  ResetInterrupt();
  CHECK_FALSE(complete);
  CHECK(ran == std::vector<int>{0});
}

}  // namespace task_farm_test_file
}  // namespace auvform
