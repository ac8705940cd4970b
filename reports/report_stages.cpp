#include "reports/report_stages.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <stdexcept>

#include "scenario/scenario_adversary.hpp"
#include "common/version.hpp"
#include "common/interrupt.hpp"
#include "reports/gnuplot.hpp"
#include "reports/report_text.hpp"
#include "run/certificate_run.hpp"
#include "verification/certificate.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace report {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

void Announce(int index, const std::string& name) {
  std::fprintf(stderr, "auvform report: [%d/4] %s ...\n", index, name.c_str());
  std::fflush(stderr);
}

void Finish(ReportData* data, const std::string& name, Clock::time_point start, const std::string& status) {
  const double s = Since(start);
  data->timings.push_back({name, s, status});
  std::fprintf(stderr, "auvform report:       %s: %s in %s\n", name.c_str(), status.c_str(), Duration(s).c_str());
  std::fflush(stderr);
}

/// The full run observed by the Lyapunov monitor; without the monitor if it cannot run.
RunResult RunMonitored(const Scenario& sc, ReportData* data) {
  RunOptions options;
  options.progress = true;
  try {
    lyapunov::TrajectoryMonitor monitor(sc.fleet, sc.formation, sc.integrator);
    options.extra_observer = monitor.AsObserver();
    RunResult run = RunScenario(sc, options);
    data->monitor = monitor.Finish(!run.failed);
    return run;
  } catch (const std::exception& e) {
    data->monitor_absence = {"auvform lyapunov", std::string("the Lyapunov monitor failed: ") + e.what()};
  }
  options.extra_observer = nullptr;
  return RunScenario(sc, options);
}

void RunSimulationStages(ReportData* data) {
  const Scenario& sc = data->scenario;
  auto start = Clock::now();
  const std::string sim = "simulation of the full controller with the Lyapunov monitor (O5)";
  Announce(1, sim);
  RunResult full = RunMonitored(sc, data);
  const std::string status = full.failed ? "failed: " + full.error : "ok";
  Finish(data, sim, start, data->monitor ? status : status + "; monitor unavailable");
  start = Clock::now();
  const std::string abl = "ablation: NN off, NN and robust term off";
  Announce(2, abl);
  data->runs = RunAblation(sc, true);
  data->runs.front().result = std::move(full);
  bool failed = false;
  for (const auto& v : data->runs) failed = failed || v.result.failed;
  Finish(data, abl, start, failed ? "a variant failed (see the ablation table)" : "ok");
}

void RunVerificationStage(ReportData* data) {
  const Scenario& sc = data->scenario;
  const auto start = Clock::now();
  const std::string name = "interval verification O1-O4, O7, O8";
  Announce(3, name + " (budget " + Num(data->options.verify_budget) + " s)");
  try {
    const auto inputs = ScenarioVerificationInputs(sc);
    verification::VerifyOptions options;
    options.budget_seconds = data->options.verify_budget;
    options.map = data->options.verify_map;
    const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
    const verification::CertificateMeta meta{sc.name, sc.hash, AuvformVersion(), verification::UtcTimestamp(), sc.text};
    data->certificate = verification::MakeCertificate(result, meta);
    for (const auto& o : result.obligations) data->verify_reasons.push_back(verification::VerdictReason(o));
    (*data->certificate)["partial"] = (*data->certificate)["interrupted"] = InterruptRequested();
    Finish(data, name, start, "ok");
  } catch (const std::exception& e) {
    data->certificate_absence = {"auvform verify", std::string("the verification failed: ") + e.what()};
    Finish(data, name, start, std::string("failed: ") + e.what());
  }
}

}  // namespace

ReportOptions MakeReportOptions(const std::string& scenario_argument, const std::string& out_dir, bool quick) {
  ReportOptions o;
  o.scenario_argument = scenario_argument;
  o.out_dir = out_dir;
  o.quick = quick;
  if (quick) {
    o.verify_budget = 15.0;
    // The quick search is budgeted in iterations like the full one, so a busy machine gives
    // the same witness; the wall time is only the safety cap. 15 lets a small search
    // converge (tests/reports/short_formation.yaml: 8 variables, Solve_Succeeded after 13);
    // on the default's 820 variables it is a few seconds per start.
    o.adversary_max_iter = 15;
    o.adversary_budget = 20.0;
    o.adversary_starts = 2;
  }
  return o;
}

ReportData RunReportStages(const Scenario& scenario, const ReportOptions& options) {
  if (scenario.controller != ControllerKind::kFormation) {
    throw std::invalid_argument("report needs a formation scenario; " + scenario.display_path +
                                " uses controller open_loop");
  }
  ReportData data;
  data.scenario = scenario;
  data.options = options;
  data.original_t_final = scenario.integrator.t_final;
  if (options.quick) {
    double horizon = kQuickHorizon;  // long enough for the adversary's window
    try {
      horizon = std::max(horizon, AdversaryConfigOf(scenario).horizon);
    } catch (const std::exception&) {
      // no usable adversary section: the adversarial stage reports it
    }
    data.scenario.integrator.t_final = std::min(scenario.integrator.t_final, horizon);
  }
  data.reproduce_command = "./auvform report" +
                           (options.scenario_argument.empty() ? std::string() : " " + ShellWord(options.scenario_argument)) +
                           " --out " + ShellWord(options.out_dir) + (options.quick ? " --quick" : "") +
                           (options.tune ? " --tune " + ShellWord(options.tune_dir) : std::string()) +
                           (options.campaign ? " --campaign " + ShellWord(options.campaign_dir) : std::string());
  data.gnuplot_version = GnuplotVersion();  // fail before the long stages if gnuplot is missing
  RunSimulationStages(&data);
  RunVerificationStage(&data);
  RunAdversaryStage(options, &data);
  data.interrupted = InterruptRequested();
  return data;
}

}  // namespace report
}  // namespace auvform
