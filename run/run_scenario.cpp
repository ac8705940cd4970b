#include "run/run_scenario.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>

#include "common/version.hpp"
#include "common/atomic_file.hpp"
#include "common/interrupt.hpp"
#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace {

/// "\rsimulating NAME: 40 % (t = 160 / 400 s)" every 10 % of simulated time, on a TTY,
/// once the run has taken more than half a second of wall time.
class ProgressLine {
 public:
  ProgressLine(const Scenario& sc, bool wanted)
      : name_(sc.name), t_final_(sc.integrator.t_final), enabled_(wanted && ::isatty(2)),
        start_(std::chrono::steady_clock::now()) {}
  ~ProgressLine() {
    if (enabled_ && shown_) std::fprintf(stderr, "\r\033[K");
  }
  void Update(double t) {
    if (!enabled_ || t < next_ * t_final_ / 10.0) return;
    while (t >= next_ * t_final_ / 10.0) next_++;
    if (std::chrono::steady_clock::now() - start_ < std::chrono::milliseconds(500)) return;
    std::fprintf(stderr, "\rsimulating %s: %3d %% (t = %g / %g s)", name_.c_str(),
                 10 * (next_ - 1), t, t_final_);
    std::fflush(stderr);
    shown_ = true;
  }

 private:
  std::string name_;
  double t_final_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_;
  bool shown_{false};
  int next_{1};
};

template <class Controller>
SimulationStats SimulateWith(const Scenario& sc, Controller controller,
                             const StepObserver& observer) {
  const ClosedLoopSystem<Controller> system(sc.fleet, std::move(controller));
  Eigen::VectorXd y = system.InitialState();
  return Simulate(system, &y, sc.integrator, observer);
}

}  // namespace

RunResult RunScenario(const Scenario& sc, const RunOptions& options) {
  RunResult result;
  const bool formation = sc.controller == ControllerKind::kFormation;
  result.recorder =
      std::make_unique<TrajectoryRecorder>(sc.fleet, formation, sc.integrator.t_final);
  ProgressLine progress(sc, options.progress);
  TrajectoryRecorder* recorder = result.recorder.get();
  const StepObserver observer = [&](double t, const Eigen::VectorXd& y, const FleetProbe& p,
                                    bool output) {
    recorder->Observe(t, y, p, output);
    if (options.extra_observer) options.extra_observer(t, y, p, output);
    progress.Update(t);
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    if (formation) {
      result.stats = SimulateWith(sc, FormationController(sc.formation, sc.fleet), observer);
    } else {
      result.stats = SimulateWith(sc, sc.open_loop, observer);
    }
  } catch (const SimulationError& e) {
    result.failed = true;
    result.error = e.what();
  } catch (const Interrupted& e) {  // Ctrl-C: keep the steps so far
    result.failed = result.interrupted = true;
    result.error = e.what();
  }
  if (result.failed) {
    result.stats.steps = std::max<std::int64_t>(0, recorder->observed_steps() - 1);
    result.stats.t_end = recorder->last_time();
  }
  result.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

nlohmann::ordered_json MakeSummary(const Scenario& sc, const RunResult& result) {
  const IntegratorSettings& in = sc.integrator;
  const bool rk4 = in.method == IntegratorSettings::Method::kRk4;
  nlohmann::ordered_json integrator = {{"method", rk4 ? "rk4" : "adaptive"},
                               {"dt", in.dt},
                               {"t_final", in.t_final},
                               {"output_dt", in.output_dt},
                               {"theta_max", in.theta_max},
                               {"t_end", result.stats.t_end},
                               {"steps", result.stats.steps}};
  integrator["rhs_evaluations"] =
      result.failed ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(result.stats.rhs_evaluations);
  if (!rk4) {
    integrator["rtol"] = in.rtol;
    integrator["atol"] = in.atol;
  }
  nlohmann::ordered_json units = result.recorder->UnitsJson();
  units["wall_time"] = "s";
  units["integrator"] = {{"dt", "s"}, {"t_final", "s"}, {"output_dt", "s"},
                         {"theta_max", "rad"}, {"t_end", "s"}};
  return {{"scenario", sc.name},
          {"scenario_file", sc.display_path},
          {"scenario_hash", sc.hash},
          {"seed", sc.seed},
          {"version", AuvformVersion()},
          {"controller", ControllerKindName(sc.controller)},
          {"status", result.interrupted ? "interrupted" : result.failed ? "failed" : "ok"},
          {"partial", result.failed},
          {"interrupted", result.interrupted},
          {"error", result.failed ? nlohmann::ordered_json(result.error) : nlohmann::ordered_json(nullptr)},
          {"integrator", integrator},
          {"wall_time", result.wall_time},
          {"trajectory_rows", result.recorder->row_count()},
          {"vehicles", result.recorder->VehiclesJson()},
          {"units", units}};
}

void WriteRunOutputs(const std::string& dir, const Scenario& sc, const RunResult& result) {
  WriteFileAtomic(dir + "/trajectory.csv", result.recorder->Csv());
  WriteFileAtomic(dir + "/summary.json", MakeSummary(sc, result).dump(2) + "\n");
}

}  // namespace auvform
