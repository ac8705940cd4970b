#pragma once
/// @file
/// The `tune:` section of a scenario (README "auvform tune", docs/theory.md §8.8): which
/// design parameters `auvform tune` keeps fixed, the range of each free one, and the
/// margins of its constraints. Read with the checked NodeReader, so every problem is one
/// line "FILE:LINE:COL: key 'tune.ranges.kp': ...".

#include <array>
#include <map>
#include <string>
#include <vector>

namespace auvform {

class NodeReader;  // scenario/node_reader.hpp (yaml-cpp stays out of the files that include this one)

/// The design parameters `tune` may change, in its order (kp, kd, lambda: all three axes):
/// the gains of controller/gains.hpp that tune's solve or its L grid changes.
const std::vector<std::string>& TuneParameterNames();

/// The default search range of a design parameter (units as in the `control:` block), as
/// listed in controller/gains.hpp. ϵ starts at 0.05 m/s: below it the robust term
/// ρ̂ tanh(r/ϵ) is too stiff for the scenarios' RK4 step (a tuned ϵ = 0.001 made the run
/// fail), which no proof sees. Throws std::out_of_range for another name.
std::array<double, 2> DefaultTuneRange(const std::string& name);

/// The settings of `auvform tune` for one scenario.
struct TuneConfig {
  /// Parameters held at the scenario's value.
  std::vector<std::string> freeze;
  /// [lo, hi] of each free parameter (DefaultTuneRange for the others).
  std::map<std::string, std::array<double, 2>> ranges;
  /// sup |tau_c,k| <= (1 - margin) tau_bar_k (O3, with the joint NN bound).
  double saturation_margin{0.02};
  /// min lambda * min k_p >= (1 + margin) c (the O4 criterion).
  double criterion_margin{0.05};
  /// rho_M >= (1 + margin) d_F (hypothesis A_rho).
  double rho_margin{0.02};
  /// W_M >= (1 + margin) times the fitted ||W*||_F of the run (assumption A_NN's check).
  double w_star_margin{0.1};
  /// Ipopt's iteration limit (the solve is deterministic; no wall-time budget).
  int max_iter{500};
  /// Starting points of each inner solve (docs/theory.md §8.8): the scenario's values, the
  /// previous solve's point when there is one, then a fixed spread over the ranges; the best
  /// feasible end wins.
  int starts{3};
  /// Whether `name` is frozen.
  bool IsFrozen(const std::string& name) const;
  /// The range of `name` (its entry in `ranges`, else the default).
  std::array<double, 2> RangeOf(const std::string& name) const;
};

namespace scenario_detail {
/// Reads and validates the section (names from TuneParameterNames, lo < hi, margins).
TuneConfig ReadTune(const NodeReader& node);
}  // namespace scenario_detail

}  // namespace auvform
