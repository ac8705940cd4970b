#pragma once
/// @file
/// The ablation (docs/theory.md §4.1): a formation scenario run three times — the full controller,
/// NN off, and NN and robust term off — compared by late formation error and peak torque.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "run/run_scenario.hpp"

namespace auvform {

struct AblationVariant {
  std::string name;         ///< "full", "nn_off", "nn_robust_off"
  std::string description;
  RunResult result;
};

/// Runs the three variants of a formation scenario (throws std::invalid_argument for an
/// open-loop scenario).
std::vector<AblationVariant> RunAblation(const Scenario& scenario, bool progress);

/// A fixed-width table: per variant and vehicle the late error max ‖e‖ over t ≥ t_final/2
/// [m] and the peak |τ_c| per channel [N, N·m, N·m].
std::string FormatAblationTable(const std::vector<AblationVariant>& variants);

/// ablation.json: scenario identity and, per variant, status and per-vehicle figures.
nlohmann::ordered_json AblationJson(const Scenario& scenario,
                            const std::vector<AblationVariant>& variants);

}  // namespace auvform
