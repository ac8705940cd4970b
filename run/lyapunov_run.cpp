#include "run/lyapunov_run.hpp"

#include <stdexcept>

#include "common/atomic_file.hpp"
#include "lyapunov/monitor_output.hpp"

namespace auvform {

LyapunovRun RunLyapunov(const Scenario& sc, RunOptions options) {
  if (sc.controller != ControllerKind::kFormation) {
    throw std::invalid_argument("lyapunov needs a formation scenario; " + sc.display_path +
                                " uses controller open_loop");
  }
  lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, sc.integrator);
  const StepObserver watch = monitor.AsObserver();
  const StepObserver extra = options.extra_observer;
  options.extra_observer = extra ? StepObserver([&](double t, const Eigen::VectorXd& y, const FleetProbe& p,
                                                    bool output) {
    extra(t, y, p, output);
    watch(t, y, p, output);
  }) : watch;
  LyapunovRun result;
  result.run = RunScenario(sc, options);
  result.monitor = monitor.Finish(!result.run.failed);
  return result;
}

nlohmann::ordered_json LyapunovJson(const Scenario& sc, const RunResult& run,
                                    const lyapunov::MonitorResult& mr) {
  const nlohmann::ordered_json summary = MakeSummary(sc, run);
  nlohmann::ordered_json j;
  for (const char* key : {"scenario", "scenario_file", "scenario_hash", "seed", "version",
                          "status", "partial", "interrupted", "error", "integrator", "wall_time"}) {
    j[key] = summary[key];
  }
  j["note"] = "docs/theory.md §§2-8 (transformation, controller, Lyapunov analysis) are a "
              "reconstruction of Shojaei 2016, not the paper's own text";
  const nlohmann::ordered_json body = lyapunov::MonitorJson(mr);
  for (const auto& item : body.items()) j[item.key()] = item.value();
  return j;
}

void WriteLyapunovOutputs(const std::string& dir, const Scenario& sc, const LyapunovRun& result) {
  WriteFileAtomic(dir + "/lyapunov.csv", lyapunov::MonitorCsv(result.monitor));
  WriteFileAtomic(dir + "/lyapunov.json", LyapunovJson(sc, result.run, result.monitor).dump(2) + "\n");
}

}  // namespace auvform
