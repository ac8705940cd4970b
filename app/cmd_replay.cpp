// auvform replay SCENARIO DISTURBANCE.csv: re-simulates a witness of `auvform adversary`
// (theory §7) and checks that it reproduces the recorded J to 1e-9 relative.
#include <cmath>
#include <cstdio>
#include <iostream>

#include "app/commands.hpp"
#include "adversary/witness.hpp"
#include "run/adversary_run.hpp"

namespace auvform::cli {
namespace {

using namespace auvform::adversary;

int Replay(const std::string& scenario_path, const std::string& csv_path) {
  const Scenario sc = LoadScenarioFile(scenario_path);
  try {
    const ReplayOutcome r = ReplayWitness(sc, csv_path);
    std::printf("replay %s on %s: J = %.17g m^2 (%s), recorded %.17g m^2, relative difference "
                "%.3g (tolerance %.0e): %s\n",
                csv_path.c_str(), sc.name.c_str(), r.J, ObjectiveName(r.objective), r.recorded, r.relative,
                kReplayTolerance, r.reproduced ? "reproduced" : "MISMATCH");
    std::printf("witness run: %s, max |tau_w|/d_bar = %.6g, max |theta| = %.4g rad\n",
                r.run.saturated ? "saturated" : "unsaturated", r.run.max_bound_ratio, r.run.max_abs_theta);
    std::fflush(stdout);
    if (!r.reproduced) {
      std::cerr << "auvform: replay: J differs from the recorded value by " << r.relative
                << " relative (more than " << kReplayTolerance << ")\n";
      return kExitError;
    }
  } catch (const WitnessError& e) {
    std::cerr << e.what() << "\n";
    return kExitBadInput;
  }
  return kExitOk;
}

}  // namespace

void RegisterReplay(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand(
      "replay", "Re-simulate a worst-case witness of 'auvform adversary' and check its J");
  auto scenario = std::make_shared<std::string>();
  auto csv = std::make_shared<std::string>();
  cmd->add_option("SCENARIO", *scenario, "The scenario file the witness was found for")
      ->required();
  cmd->add_option("DISTURBANCE", *csv,
                  "worst_disturbance.csv (its sidecar worst_disturbance.json must sit next to it)")
      ->required();
  cmd->callback([scenario, csv] {
    if (!OnRankZeroOnly("replay")) return;
    const int code = Replay(*scenario, *csv);
    if (code != kExitOk) Exit(code);
  });
}

}  // namespace auvform::cli
