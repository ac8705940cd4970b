#pragma once
/// @file
/// A small worst-case disturbance search on a scenario (docs/theory.md §7): Ipopt, one
/// start, no baselines, no gradient check, a wall-time budget. What `tune` runs on its
/// tuned gains and `campaign` on each sample; the full search is `auvform adversary`.

#include <string>

#include "scenario/scenario.hpp"

namespace auvform {

struct BudgetedAdversary {
  bool ran{false};
  std::string why_not;        ///< when not run (no usable adversary section, budget 0)
  int variables{0};
  double nominal_j{0.0};      ///< J of the scenario's own disturbance [m²]
  double j_star{0.0};         ///< J of the witness (the worst case found) [m²]
  bool witness_saturated{false};
  std::string o6;             ///< O6's verdict name
  std::string o6_reason;
  long simulations{0};
  double wall_seconds{0.0};
};

/// Runs the search with `budget` seconds of Ipopt wall time (0: not run). Throws
/// Interrupted on Ctrl-C.
BudgetedAdversary RunBudgetedAdversary(const Scenario& scenario, double budget);

}  // namespace auvform
