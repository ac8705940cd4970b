#pragma once
/// @file
/// Runs a loaded scenario with the controller it names (open loop or formation) and
/// produces its outputs: trajectory.csv and summary.json. Reused by every command that
/// simulates (simulate, ablation, and later verify/report).

#include <nlohmann/json.hpp>

#include <memory>
#include <string>

#include "scenario/scenario.hpp"
#include "run/trajectory_recorder.hpp"

namespace auvform {

struct RunOptions {
  /// Show a "\r"-updated progress line on stderr (only when stderr is a terminal).
  bool progress{false};
  /// Called on every step after the recorder (e.g. for extra checks); may be empty.
  StepObserver extra_observer;
};

struct RunResult {
  std::unique_ptr<TrajectoryRecorder> recorder;  ///< rows and statistics (partial if failed)
  SimulationStats stats;   ///< steps and rhs evaluations (from the recorder if failed)
  double wall_time{0.0};   ///< wall-clock time of the simulation [s]
  bool failed{false};      ///< a SimulationError (or Ctrl-C) stopped the run
  bool interrupted{false}; ///< it was Ctrl-C (common/interrupt.hpp); failed is set too
  std::string error;       ///< its message
};

/// Simulates `scenario`. A SimulationError does not propagate: it is returned with
/// failed = true and the recorder holding every step up to the last good one; so does an
/// Interrupted (Ctrl-C), with interrupted = true as well.
RunResult RunScenario(const Scenario& scenario, const RunOptions& options = {});

/// summary.json of a run (theory §8 figures for formation runs): scenario, hash, seed,
/// version, integrator, wall_time, status ("ok", "failed", "interrupted"), partial,
/// interrupted and per-vehicle statistics with their units.
nlohmann::ordered_json MakeSummary(const Scenario& scenario, const RunResult& result);

/// Writes DIR/trajectory.csv and DIR/summary.json atomically (DIR must exist).
void WriteRunOutputs(const std::string& dir, const Scenario& scenario, const RunResult& result);

}  // namespace auvform
