#pragma once
/// @file
/// `auvform tune --objective certified` (docs/theory.md §8.8): the gains that minimise the
/// certified ultimate error e_∞ of §5.7 subject to the O3 saturation bound, the O4
/// criterion, hypothesis A_ρ and the fitted NN size, by Ipopt with exact derivatives
/// (tuning/tune_problem.hpp). The result is a proposal: the command re-verifies it with
/// `verify` and the Lyapunov monitor and reports what they say, never what the solve says.

#include <string>
#include <vector>

#include "controller/formation_config.hpp"
#include "scenario/scenario.hpp"
#include "tuning/tune_problem.hpp"

namespace auvform {
namespace tuning {

/// One design parameter (an axis of k_p, k_d, λ counts as its own entry).
struct TunedParameter {
  std::string name;        ///< "kp" ... as in the scenario's `control:` block
  int axis{-1};            ///< 0..2 for kp, kd, lambda; −1 otherwise
  double old_value{0.0};   ///< the scenario's value
  double new_value{0.0};   ///< the tuned value
  bool frozen{false};      ///< held at old_value
  double lo{0.0}, hi{0.0}; ///< the search range
  int variable{-1};        ///< its index in the solve's variables (−1 for L, scanned)
};

/// One constraint at the tuned point: its slack in the form "≥ 0 holds" (normalised as
/// the constraint is written in tune_problem.hpp).
struct ConstraintSlack {
  std::string name;   ///< e.g. "sat_q", "crit_x_y", "rho"
  double slack{0.0};  ///< ≥ 0: satisfied
};

/// The outcome of the solve.
struct TuneResult {
  bool solved{false};             ///< Ipopt converged (Solve_Succeeded / Acceptable)
  bool feasible{false};           ///< every constraint holds at the returned point
  std::string ipopt_status;       ///< Ipopt's status name
  int iterations{0};              ///< Ipopt iterations
  double seconds{0.0};            ///< wall time of the solve [s]
  std::vector<TunedParameter> parameters;  ///< the design parameters, old and new
  std::vector<ConstraintSlack> slacks;     ///< every constraint at the tuned point
  /// The multi-start (docs/theory.md §8.8): starting points per branch, how many of the
  /// 2 × starts solves ended feasible, and the start whose end won ("scenario", "warm",
  /// "spread_1", ...; "none" when no end is feasible: then the least violating end is kept).
  int starts{1};
  int feasible_starts{0};
  std::string winning_start{"none"};
  double design_e_inf{0.0};       ///< t: the e_∞ bound the solve reached [m] (re-certified by O4)
  double level{0.0};              ///< v, the level V̄* of the solve [J]
  double rate{0.0};               ///< a, the rate α* of the solve [1/s]
  double c{0.0};                  ///< §5 constant c at the tuned point [W]
  TuneConstants constants;        ///< θ_max, τ̄, N_h, L, m₁, m₂, d_F, ‖W*‖_F, margins
  /// When no configuration exists: the argument, checkable by hand (else empty).
  std::string infeasibility;
  /// The tuned controller configuration of every vehicle (the scenario's with the tuned values).
  std::vector<VehicleControlConfig> tuned;
};

/// The constants of `scenario`: its limits, envelope, masses, d_F (from the verification
/// inputs) and the given fitted ‖W*‖_F. Throws std::invalid_argument when the vehicles do
/// not share one control configuration, one parameter set and one set of limits.
TuneConstants ConstantsOf(const Scenario& scenario, double w_star_fitted);

/// The value of design parameter `name` (axis 0..2 for kp, kd, lambda) in `config`.
/// Throws std::invalid_argument for an unknown name.
double ParameterValue(const VehicleControlConfig& config, const std::string& name, int axis);

/// The solve at the scenario's L (every other design parameter free unless frozen in
/// `scenario.tune`), no L scan: per e_∞ branch, Ipopt from `scenario.tune.starts` starting
/// points (`warm`'s tuned values when given, clamped into the ranges; the scenario's values;
/// then a fixed, deterministic spread over the ranges), the best feasible end kept (a tie,
/// within a relative 1e-9, keeps the earlier start).
TuneResult SolveAtL(const Scenario& scenario, double w_star_fitted, const TuneResult* warm = nullptr);
/// The same with the constants given (ConstantsOf(scenario, ·) with its branch ignored):
/// what a test uses to see that a mis-modelled constant shows in the re-verification.
TuneResult SolveAtL(const Scenario& scenario, const TuneConstants& constants, const TuneResult* warm = nullptr);

/// Runs the solve (L scanned on a grid unless frozen, one start from the scenario's values
/// at each L; the best L then gets the other `tune.starts` − 1 starts, the scan's end first). `w_star_fitted`: ‖W*‖_F fitted on a run of the scenario (the Lyapunov
/// monitor's assumption check), the lower end W_M must keep.
TuneResult RunTune(const Scenario& scenario, double w_star_fitted);

/// The hand-checkable saturation argument of an infeasibility at constants `k`: the least
/// sup|τ_c,k| over the ranges of `scenario` (frozen parameters at their values), with ρ_M and
/// W_M raised to what A_ρ and k.w_star need, against the limits; empty when no channel is
/// ruled out. `tune` uses it for the fitted ‖W*‖_F of the run as a floor of W_M.
std::string SaturationArgumentAt(const Scenario& scenario, const TuneConstants& k);

/// The scenario text with the tuned values in its `defaults: control:` block, each line
/// commented with the old value. Throws std::invalid_argument when that block is missing.
std::string TunedScenarioText(const Scenario& scenario, const TuneResult& result);

}  // namespace tuning
}  // namespace auvform
