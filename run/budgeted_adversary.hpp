#pragma once
/// @file
/// A small worst-case disturbance search on a scenario (docs/theory.md §7): Ipopt, one
/// start, no baselines, no gradient check, budgeted in Ipopt iterations (the same result on
/// a busy or an idle machine) with a wall-time safety cap. What `tune` runs on its tuned
/// gains and `campaign` on each sample; the full search is `auvform adversary`.

#include <nlohmann/json.hpp>

#include <optional>
#include <string>

#include "common/verdict.hpp"
#include "optim/ipopt_adapter.hpp"
#include "scenario/scenario.hpp"

namespace auvform {

struct BudgetedAdversary {
  bool ran{false};
  std::string why_not;        ///< when not run (no usable adversary section, budget 0)
  double cap_seconds{0.0};    ///< the wall-time cap it was given [s]
  int variables{0};
  double nominal_j{0.0};      ///< J of the scenario's own disturbance [m²]
  double j_star{0.0};         ///< J of the witness (the worst case found) [m²]
  bool witness_saturated{false};
  Verdict o6{Verdict::kInconclusive};  ///< O6's verdict
  std::string o6_reason;
  long simulations{0};
  double wall_seconds{0.0};
  int max_iter{0};            ///< the iteration budget it ran with
  int iterations{0};          ///< Ipopt's iterations
  /// How Ipopt ended, e.g. kMaximumIterationsExceeded, kWallTimeExceeded (nullopt: not run,
  /// or no start ran).
  std::optional<optim::Status> ipopt_status;

  /// tune.json's "adversary" object: {"run": false, "why"} or the figures with the status
  /// and O6 as their names, "stopped_by_wall_time_cap" and how the search ran.
  nlohmann::ordered_json ToJson() const;
  /// Inverse of ToJson; throws std::invalid_argument naming a missing or mistyped key.
  static BudgetedAdversary FromJson(const nlohmann::json& j);
  bool operator==(const BudgetedAdversary& o) const;
};

/// Whether an Ipopt status (BudgetedAdversary::ipopt_status, as a campaign sample keeps it)
/// says the wall-time cap, not the iteration budget or convergence, stopped the search
/// (then J* depends on the machine's load). False for nullopt (not run).
bool StoppedByWallTimeCap(const std::optional<optim::Status>& ipopt_status);

/// Runs the search with at most `max_iter` Ipopt iterations (> 0) and `cap_seconds` of
/// Ipopt wall time as the safety cap (0: not run). Throws Interrupted on Ctrl-C.
BudgetedAdversary RunBudgetedAdversary(const Scenario& scenario, double cap_seconds, int max_iter);

}  // namespace auvform
