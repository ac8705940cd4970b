#pragma once
/// @file
/// The regression baseline of the default scenario (tests/baseline/default.json):
/// the key figures of `auvform simulate`, `auvform lyapunov` and `auvform verify` on the
/// built-in scenario, each with its tolerance. The test recomputes them and reports every
/// figure that drifted (old versus new); scripts/update-baseline rewrites the file on
/// purpose (the test never writes it).
///
/// A figure passes when |new − old| ≤ abs + rel·|old| (numbers) or new == old (verdicts,
/// null). Tolerances are stored per figure in the file; a regeneration keeps those of the
/// figures already there and gives new ones the default of their class (DefaultTolerance).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace auvform::baseline {

struct Tolerance {
  double abs{0.0};
  double rel{0.0};
  std::string why;  ///< the reason for this size, stored next to it
};

struct Figure {
  std::string name;     ///< e.g. "simulate.follower1.late_error_max"
  nlohmann::json value; ///< number, string (verdict) or null
  std::string unit;
};

/// The outputs of the three commands on the built-in scenario.
struct Outputs {
  nlohmann::json summary, lyapunov, certificate;
  double verify_budget{0.0};  ///< [s]
};

/// The wall-time budget `verify` runs with for the baseline: its default, so that the
/// figures are those a user of `auvform verify` gets.
inline constexpr double kVerifyBudget = 60.0;

/// Runs simulate, lyapunov and verify of `binary` in `scratch_dir` (must exist). Throws
/// std::runtime_error naming the command that failed.
Outputs RunDefaultScenario(const std::string& binary, const std::string& scratch_dir);

/// The figures of the outputs, in a fixed order.
std::vector<Figure> CollectFigures(const Outputs& outputs);

/// The default tolerance of a figure, by its class (see baseline_figures.cpp).
Tolerance DefaultTolerance(const std::string& name);

/// The baseline document of `figures`; tolerances of names present in `previous` (an
/// earlier baseline, or null) are kept.
nlohmann::ordered_json MakeBaseline(const Outputs& outputs, const std::vector<Figure>& figures,
                                    const nlohmann::json& previous);

/// One line per figure that drifted beyond its tolerance, vanished or is new:
/// "NAME: baseline OLD, now NEW (tolerance abs A + rel R·|old|)". Empty: no drift.
std::vector<std::string> CompareWithBaseline(const nlohmann::json& baseline,
                                             const std::vector<Figure>& figures);

}  // namespace auvform::baseline
