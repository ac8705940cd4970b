// auvform lyapunov [SCENARIO] [--out DIR] [--seed N]: obligation O5 of theory §6 on one
// run — the F and dV_e/dt identities, the §5 constants and the semi-global verdict, the
// finite-time envelope, A0, saturation events, the late error against e_inf and the
// a-posteriori assumptions. Writes DIR/lyapunov.csv and DIR/lyapunov.json.
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>

#include "app/commands.hpp"
#include "run/lyapunov_run.hpp"
#include "common/verdict.hpp"
#include "lyapunov/monitor_output.hpp"

namespace auvform::cli {
namespace {

struct LyapunovArgs {
  std::string scenario;
  std::string out{"out/lyapunov"};
  std::optional<std::uint64_t> seed;
  std::uint64_t seed_value{0};
};

std::string Fmt(double x, const char* format = "%.3g") {
  if (!std::isfinite(x)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}

void PrintTable(const lyapunov::MonitorResult& mr) {
  std::printf("%-10s %9s %9s %28s %21s %9s %9s %9s %11s %9s\n", "vehicle", "F_res", "dV_res",
              "semi_global", "envelope", "c", "lam*kp", "late|e|", "e_inf", "sat[s]");
  for (const lyapunov::VehicleResult& v : mr.vehicles) {
    const auto& b = v.semi_global.bounds;
    const bool ok = v.semi_global.Holds();
    std::printf("%-10s %9s %9s %28s %21s %9s %9s %9s %11s %9s\n", v.name.c_str(),
                Fmt(v.f_check.residual.value, "%.2e").c_str(),
                Fmt(v.dvdt_check.residual.value, "%.2e").c_str(),
                VerdictDisplay(v.semi_global.verdict, Evidence::kFloatingPoint).c_str(),
                VerdictDisplay(v.envelope.verdict, Evidence::kSampled).c_str(),
                Fmt(b.c, "%.4g").c_str(), Fmt(b.threshold, "%.4g").c_str(),
                Fmt(v.late_window_reached ? v.late_error_max : NAN).c_str(),
                Fmt(ok ? b.e_inf.maxCoeff() : NAN).c_str(),
                Fmt(v.saturation.time.sum(), "%.2f").c_str());
  }
  // Every INCONCLUSIVE with its reason (the envelope's is the semi-global condition's).
  std::map<std::string, std::string> why;  // reason -> the vehicles it applies to
  for (const lyapunov::VehicleResult& v : mr.vehicles) {
    if (v.semi_global.verdict != Verdict::kInconclusive) continue;
    std::string& names = why[v.semi_global.reason];
    names += (names.empty() ? "" : ", ") + v.name;
  }
  for (const auto& [reason, names] : why) {
    std::printf("semi_global and envelope INCONCLUSIVE (%s): %s\n", names.c_str(), reason.c_str());
  }
  // The fleet's sampled checks, in the words a campaign counts them in (lyapunov.*).
  const lyapunov::FleetVerdicts f = lyapunov::SummarizeFleet(mr);
  if (!f.budget_vehicle.empty()) {
    std::printf("A_NN with A_rho's budget REFUTED by the run for every W with ||W||_F <= W_M (sampled): %s\n",
                f.budget.Text(f.budget_vehicle).c_str());
  }
  std::printf("fleet: envelope %s, A0 %s, A_NN %s, A_rho %s, H_sat %s%s\n",
              VerdictDisplay(f.envelope, Evidence::kSampled).c_str(), VerdictDisplay(f.a0, Evidence::kSampled).c_str(),
              VerdictDisplay(f.a_nn, Evidence::kSampled).c_str(), VerdictDisplay(f.a_rho, Evidence::kSampled).c_str(),
              VerdictDisplay(f.h_sat, Evidence::kSampled).c_str(),
              f.envelope_reason.empty() ? "" : ("; envelope INCONCLUSIVE: " + f.envelope_reason).c_str());
}

int Lyapunov(const LyapunovArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, args.seed);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("lyapunov needs a formation scenario; " + sc.display_path +
                     " uses controller open_loop");
  }
  EnsureWritableDirectory(args.out);
  RunOptions options;
  options.progress = true;
  const LyapunovRun result = RunLyapunov(sc, options);
  const RunResult& run = result.run;
  const lyapunov::MonitorResult& mr = result.monitor;
  WriteLyapunovOutputs(args.out, sc, result);
  PrintTable(mr);
  std::printf("wrote %s/lyapunov.csv (%zu rows)\nwrote %s/lyapunov.json\n", args.out.c_str(),
              mr.row_times.size(), args.out.c_str());
  std::fflush(stdout);
  if (run.interrupted) {  // Ctrl-C (common/interrupt.hpp)
    std::cerr << "auvform: " << run.error << ": partial outputs written (status \"interrupted\")\n";
    return kExitInterrupted;
  }
  if (run.failed) {
    std::cerr << "auvform: simulation failed: " << run.error
              << " (partial outputs written, status \"failed\")\n";
    return kExitSimulationFailed;
  }
  return kExitOk;
}

}  // namespace

void RegisterLyapunov(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "lyapunov",
      "Check the Lyapunov analysis (docs/theory.md §5, O5) along a run; writes DIR/lyapunov.csv and "
      "DIR/lyapunov.json");
  auto args = std::make_shared<LyapunovArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")
      ->capture_default_str();
  CLI::Option* seed = cmd->add_option("--seed", args->seed_value,
                                      "Override the scenario's top-level seed (integer >= 0)");
  cmd->callback([args, seed] {
    RefuseSeveralRanks("lyapunov");
    if (seed->count() > 0) args->seed = args->seed_value;
    const int code = Lyapunov(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
