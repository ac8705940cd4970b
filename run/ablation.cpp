#include "run/ablation.hpp"

#include <cstdio>
#include <stdexcept>

#include "common/version.hpp"

namespace auvform {

std::vector<AblationVariant> RunAblation(const Scenario& scenario, bool progress) {
  if (scenario.controller != ControllerKind::kFormation) {
    throw std::invalid_argument("--ablation needs a formation scenario; " +
                                scenario.display_path + " is open_loop");
  }
  struct Spec {
    const char* name;
    const char* description;
    bool nn, robust;
  };
  const Spec specs[] = {{"full", "NN and robust term as configured", true, true},
                        {"nn_off", "NN off (nn: false on every vehicle)", false, true},
                        {"nn_robust_off", "NN and robust term off", false, false}};
  std::vector<AblationVariant> variants;
  for (const Spec& spec : specs) {
    Scenario variant = scenario;
    for (auto& v : variant.formation.vehicles) {
      v.nn_enabled = v.nn_enabled && spec.nn;
      v.robust_enabled = v.robust_enabled && spec.robust;
    }
    RunOptions options;
    options.progress = progress;
    variants.push_back({spec.name, spec.description, RunScenario(variant, options)});
  }
  return variants;
}

std::string FormatAblationTable(const std::vector<AblationVariant>& variants) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-14s %-10s %17s %15s %17s %17s\n", "variant", "vehicle",
                "late_err_max[m]", "peak|tau_u|[N]", "peak|tau_q|[N*m]", "peak|tau_r|[N*m]");
  out += line;
  for (const auto& v : variants) {
    const TrajectoryRecorder& rec = *v.result.recorder;
    const auto& names = rec.vehicle_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
      const VehicleRunStats& s = rec.stats(static_cast<int>(i));
      char late[32];
      if (s.late_error_max) {
        std::snprintf(late, sizeof late, "%.4f", *s.late_error_max);
      } else {
        std::snprintf(late, sizeof late, "n/a");
      }
      std::snprintf(line, sizeof line, "%-14s %-10s %17s %15.2f %17.2f %17.2f\n",
                    v.name.c_str(), names[i].c_str(), late,
                    s.peak_tau_commanded[0], s.peak_tau_commanded[1], s.peak_tau_commanded[2]);
      out += line;
    }
    if (v.result.failed) out += "  (" + v.name + " failed: " + v.result.error + ")\n";
  }
  return out;
}

nlohmann::ordered_json AblationJson(const Scenario& scenario,
                            const std::vector<AblationVariant>& variants) {
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  bool partial = false, interrupted = false;  // a variant stopped early / by Ctrl-C
  for (const auto& v : variants) {
    partial = partial || v.result.failed;
    interrupted = interrupted || v.result.interrupted;
  }
  for (const auto& v : variants) {
    list.push_back({{"name", v.name},
                    {"description", v.description},
                    {"status", v.result.interrupted ? "interrupted" : v.result.failed ? "failed" : "ok"},
                    {"error", v.result.failed ? nlohmann::ordered_json(v.result.error) : nlohmann::ordered_json()},
                    {"wall_time", v.result.wall_time},
                    {"vehicles", v.result.recorder->VehiclesJson()}});
  }
  return {{"scenario", scenario.name},
          {"scenario_file", scenario.display_path},
          {"scenario_hash", scenario.hash},
          {"seed", scenario.seed},
          {"version", AuvformVersion()},
          {"partial", partial},
          {"interrupted", interrupted},
          {"variants", list},
          {"units", variants.empty() ? nlohmann::ordered_json() : variants[0].result.recorder->UnitsJson()}};
}

}  // namespace auvform
