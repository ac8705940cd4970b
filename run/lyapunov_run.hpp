#pragma once
/// @file
/// `auvform lyapunov`'s run (obligation O5 of docs/theory.md §6 along one simulation): the
/// run with the trajectory monitor attached, and its outputs lyapunov.csv and lyapunov.json.
/// Shared by the CLI (app/cmd_lyapunov.cpp) and the Python module (python/).

#include <nlohmann/json.hpp>

#include <string>

#include "lyapunov/trajectory_monitor.hpp"
#include "run/run_scenario.hpp"

namespace auvform {

/// A run and what the monitor found along it.
struct LyapunovRun {
  RunResult run;                    ///< the simulation (partial when failed or interrupted)
  lyapunov::MonitorResult monitor;  ///< the monitor's checks over the steps it saw
};

/// Simulates a formation scenario with the trajectory monitor observing every step (after
/// options.extra_observer, which may be empty). Throws std::invalid_argument for an
/// open-loop scenario.
LyapunovRun RunLyapunov(const Scenario& scenario, RunOptions options = {});

/// lyapunov.json: summary.json's head (scenario, hash, seed, version, status, ...) and the
/// monitor's results.
nlohmann::ordered_json LyapunovJson(const Scenario& scenario, const RunResult& run,
                                    const lyapunov::MonitorResult& monitor);

/// Writes DIR/lyapunov.csv and DIR/lyapunov.json atomically (DIR must exist).
void WriteLyapunovOutputs(const std::string& dir, const Scenario& scenario, const LyapunovRun& result);

}  // namespace auvform
