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
  REQUIRE(mpi::Init() == 1);
  CHECK(mpi::Rank() == 0);
  CHECK(mpi::Size() == 1);
  CHECK_FALSE(static_cast<bool>(mpi::FarmMap()));
  std::vector<int> ran;
  std::vector<std::string> recorded;
  const bool complete = mpi::FarmTasks(
      {4, 1, 7}, [&ran](int k) { ran.push_back(k); return "task " + std::to_string(k); },
      [&recorded](int k, const std::string& text) { recorded.push_back(std::to_string(k) + ": " + text); });
  CHECK(complete);
  CHECK(ran == std::vector<int>{4, 1, 7});
  CHECK(recorded == std::vector<std::string>{"4: task 4", "1: task 1", "7: task 7"});
  // An error of a task reaches the caller.
  CHECK_THROWS_WITH(mpi::FarmTasks({0}, [](int) -> std::string { throw std::runtime_error("no such group"); },
                                   [](int, const std::string&) {}),
                    "no such group");
  mpi::Finalize();
}

TEST_CASE("after Ctrl-C the farm hands out no further task and says it is incomplete", "[common][mpi]") {
  std::vector<int> ran;
  const bool complete = mpi::FarmTasks(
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
