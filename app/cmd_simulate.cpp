// auvform simulate [SCENARIO] [--out DIR] [--seed N] [--ablation]
#include <charconv>
#include <cstdio>
#include <iostream>

#include "run/ablation.hpp"
#include "app/commands.hpp"
#include "run/run_scenario.hpp"
#include "common/atomic_file.hpp"

namespace auvform::cli {
namespace {

struct SimulateArgs {
  std::string scenario;
  std::string out{"out/simulate"};
  std::optional<std::uint64_t> seed;
  std::string seed_text;
  bool ablation{false};
};

std::string Optional(const std::optional<double>& v, const char* format) {
  if (!v) return "never";
  char buf[32];
  std::snprintf(buf, sizeof buf, format, *v);
  return buf;
}

void PrintVehicleTable(const Scenario& sc, const RunResult& result) {
  const bool formation = sc.controller == ControllerKind::kFormation;
  std::printf("%-10s %15s %15s %15s %16s %16s %22s\n", "vehicle", "late_err_max[m]",
              "settle_time[s]", "peak|tau_u|[N]", "peak|tau_q|[N*m]", "peak|tau_r|[N*m]",
              "saturated u/q/r [s]");
  for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
    const VehicleRunStats& s = result.recorder->stats(static_cast<int>(i));
    char sat[48];
    std::snprintf(sat, sizeof sat, "%.2f/%.2f/%.2f", s.saturated_time[0], s.saturated_time[1],
                  s.saturated_time[2]);
    std::printf("%-10s %15s %15s %15.2f %16.2f %16.2f %22s\n", sc.fleet[i].name.c_str(),
                formation ? Optional(s.late_error_max, "%.4f").c_str() : "-",
                formation ? Optional(s.settle_time, "%.2f").c_str() : "-",
                s.peak_tau_commanded[0], s.peak_tau_commanded[1], s.peak_tau_commanded[2], sat);
  }
}

std::uint64_t ParseSeed(const std::string& text) {
  std::uint64_t v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw UsageError("--seed: value '" + text + "' — expected an integer >= 0");
  }
  return v;
}

int Simulate(const SimulateArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, args.seed);
  EnsureWritableDirectory(args.out);
  RunOptions options;
  options.progress = true;
  const RunResult result = RunScenario(sc, options);
  WriteRunOutputs(args.out, sc, result);
  PrintVehicleTable(sc, result);
  std::printf("wrote %s/trajectory.csv (%zu rows)\nwrote %s/summary.json\n", args.out.c_str(),
              result.recorder->row_count(), args.out.c_str());
  std::fflush(stdout);
  if (result.interrupted) {
    std::fprintf(stderr, "auvform: %s: partial outputs written up to t = %g s (status \"interrupted\")\n",
                 result.error.c_str(), result.stats.t_end);
    return kExitInterrupted;
  }
  if (result.failed) {
    std::cerr << "auvform: simulation failed: " << result.error
              << " (partial outputs written, status \"failed\")\n";
    return kExitSimulationFailed;
  }
  std::fprintf(stderr, "auvform simulate: %s, %g s simulated in %.3f s wall (%lld steps)\n",
               sc.name.c_str(), result.stats.t_end, result.wall_time,
               static_cast<long long>(result.stats.steps));
  return kExitOk;
}

int Ablation(const SimulateArgs& args) {
  const Scenario sc = LoadScenarioArgument(args.scenario, args.seed);
  if (sc.controller != ControllerKind::kFormation) {
    throw UsageError("--ablation needs a formation scenario; " + sc.display_path +
                     " uses controller open_loop");
  }
  EnsureWritableDirectory(args.out);
  const std::vector<AblationVariant> variants = RunAblation(sc, true);
  WriteFileAtomic(args.out + "/ablation.json", AblationJson(sc, variants).dump(2) + "\n");
  std::printf("ablation of %s (late error: max |e| over t >= %g s)\n%s", sc.name.c_str(),
              0.5 * sc.integrator.t_final, FormatAblationTable(variants).c_str());
  std::printf("wrote %s/ablation.json\n", args.out.c_str());
  std::fflush(stdout);
  bool failed = false, interrupted = false;
  for (const auto& v : variants) {
    failed = failed || v.result.failed;
    interrupted = interrupted || v.result.interrupted;
  }
  if (interrupted) std::fprintf(stderr, "auvform: interrupted: partial ablation.json written\n");
  return interrupted ? kExitInterrupted : failed ? kExitSimulationFailed : kExitOk;
}

}  // namespace

void RegisterSimulate(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "simulate", "Simulate a scenario; writes DIR/trajectory.csv and DIR/summary.json");
  auto args = std::make_shared<SimulateArgs>();
  cmd->add_option("SCENARIO", args->scenario,
                  "Scenario file (YAML); default: the built-in scenarios/paper_default.yaml");
  cmd->add_option("--out", args->out, "Output directory (created if missing)")
      ->type_name("DIR")
      ->capture_default_str();
  CLI::Option* seed = cmd->add_option("--seed", args->seed_text,
                                      "Override the scenario's top-level seed (integer >= 0)")
                           ->type_name("N");
  cmd->add_flag("--ablation", args->ablation,
                "Run full / NN off / NN and robust off; writes DIR/ablation.json");
  cmd->callback([args, seed] {
    RefuseSeveralRanks("simulate");
    if (seed->count() > 0) args->seed = ParseSeed(args->seed_text);
    const int code = args->ablation ? Ablation(*args) : Simulate(*args);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
