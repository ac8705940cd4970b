#pragma once
/// @file
/// The outer, simulation-driven layer of `auvform tune` (docs/theory.md §8.9): the
/// `tracking` objective, the weighted objectives of `--sweep` and the attitude envelope A0
/// as a constraint.
///
/// The certified solve (tuning/tune.hpp) has exact derivatives; the simulated late error
/// and the run staying inside the envelope have none. So the search is split in two:
///   - outer variables z: L, and common scale factors of the k_p, k_d and λ vectors, and ϵ
///     (those not frozen), searched derivative-free (NLopt Sbplx, in log coordinates);
///   - at each z, the certified solve over the remaining parameters (adaptation gains,
///     W_M, V_M, ρ_M) gives the smallest certified e_∞ or "no configuration", and one
///     simulation of the tuned gains gives the late error, or the time the run failed.
/// A point counts only when the certified solve is feasible, O4 certifies its e_∞, neither
/// O4.nn_budget nor O3 (H_sat) is REFUTED for it and the run ends without failure (A0: the
/// pitch guard did not stop it). The objective of weight w ∈ [0, 1] is
/// w·ln(e_∞ / 1 m) + (1 − w)·ln(late / 1 m): w = 1 is `certified`, w = 0 `tracking`.
/// Points that do not count get a penalty above every counted point, graded so that the
/// search is led back (a later failure, a smaller violation is better).

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "tuning/tune.hpp"
#include "verification/inputs.hpp"

namespace auvform {
namespace tuning {

/// O3 refuting H_sat for a configuration: its worst REFUTED O3.joint channel.
struct SaturationRefutation {
  double excess{0.0};   ///< certified sup|tau_c,k| − τ̄_k there (> 0: refuted) [N or N·m]
  std::string id;       ///< e.g. "O3.joint_q"
  std::string unit;     ///< O3's margin unit
};

/// One evaluated outer point.
struct Candidate {
  std::vector<double> z;           ///< outer values (not logs), in OuterSearch::names() order
  bool certified{false};           ///< the certified solve found a feasible configuration
  double violation{0.0};           ///< else: the sum of its negative slacks (normalised)
  /// > 0: O4.nn_budget refutes A_NN at a start state by this much [N] (not certified)
  double nn_budget_excess{0.0};
  /// excess > 0: O3 refutes H_sat for these gains (a REFUTED O3.joint channel; not certified).
  /// Checked only on a point that would count otherwise (after its run).
  SaturationRefutation saturation;
  bool ran{false};                 ///< the run was simulated (only when the solve and O4's formulas hold)
  bool run_failed{false};          ///< the run stopped with an error (A0 or the integrator)
  double fail_time{0.0};           ///< when [s]
  std::string run_error;           ///< its message
  /// O4's certified e_∞ of the tuned gains (CertifiedEInf) [m]; the solve's own value is
  /// solve.design_e_inf (the same formulas in floating point, the smaller branch)
  double certified_e_inf{0.0};
  double late_error{0.0};          ///< max over vehicles of max ‖e‖ over t ≥ t_final/2 [m]
  double seconds{0.0};             ///< wall time of this evaluation [s]
  TuneResult solve;                ///< the certified solve at z
  /// The point counts: certified and run to the end with a late window.
  bool counts() const { return certified && ran && !run_failed; }
};

/// The largest certified e_∞,k of O4 over the vehicle groups of `scenario`, in intervals
/// (verification::RunO4, the upper ends); NaN when O4 certifies none.
double CertifiedEInf(const Scenario& scenario);
/// The same from the scenario's verification inputs, already made.
double CertifiedEInf(const verification::VerificationInputs& inputs);

/// The largest excess ‖F_free‖ − W_M√(N_h+1) − (ρ_M − d_F) by which O4.nn_budget refutes
/// A_NN at a start state over the vehicle groups of `inputs` (a scenario's verification
/// inputs) [N]; 0 when none refutes it.
double NnBudgetExcess(const verification::VerificationInputs& inputs);

/// The worst channel by which O3 refutes H_sat over the vehicle groups of `inputs`: a
/// REFUTED O3.joint_k (the joint bound is at most the box bound, so the box variant's
/// channel k is REFUTED too and neither variant can prove every channel); excess 0 when
/// none is. Runs RunO3, as `auvform verify` does, with a 1 s budget per search.
SaturationRefutation RefutedSaturation(const verification::VerificationInputs& inputs);

/// The objective of weight w of a candidate (the penalties of the file comment).
double WeightedObjective(const Candidate& c, double weight);

/// The indices of the candidates that count and are not dominated in (e_∞, late error),
/// sorted by e_∞.
std::vector<int> ParetoFront(const std::vector<Candidate>& candidates);

/// One minimisation of a weighted objective.
struct SearchOutcome {
  double weight{0.0};
  int best{-1};               ///< index into OuterSearch::evaluated(); −1: nothing counts
  int evaluations{0};         ///< new evaluations this minimisation made (the cache is shared)
  std::string status;         ///< NLopt's result name
  double seconds{0.0};
};

class OuterSearch {
 public:
  /// `scenario`: the scenario to tune (its `tune:` section: ranges, freeze, margins).
  /// Throws std::invalid_argument as ConstantsOf does.
  OuterSearch(const Scenario& scenario, double w_star_fitted);

  /// The outer variables ("L", "kp", "kd", "lambda", "epsilon" unless frozen); kp, kd and
  /// lambda are scale factors of the scenario's vectors.
  const std::vector<std::string>& names() const { return names_; }
  /// Their ranges (scale factors for the vectors: every axis stays in its range).
  const std::vector<std::array<double, 2>>& ranges() const { return ranges_; }
  /// z of the scenario itself (scales 1).
  std::vector<double> ScenarioPoint() const;
  /// z of a tuned configuration (its L, its vectors over the scenario's, its ϵ), clamped
  /// into the ranges.
  std::vector<double> PointOf(const TuneResult& result) const;

  /// Evaluates z (cached: the same z is solved and simulated once).
  int Evaluate(const std::vector<double>& z);
  /// Minimises WeightedObjective(weight) from the best of `starts` and `samples` seeded
  /// uniform points (in log coordinates), then NLopt Sbplx; at most `max_evaluations` new
  /// evaluations after the starts (which are always evaluated; cached points are free).
  SearchOutcome Minimise(double weight, const std::vector<std::vector<double>>& starts, int samples,
                         std::uint64_t seed, int max_evaluations);

  const std::vector<Candidate>& evaluated() const { return evaluated_; }
  /// The scenario at z with the certified solve's values (what a tuned.yaml holds).
  Scenario TunedScenario(const Candidate& c) const;

  /// The candidate's solve stated against the scenario (old values, frozen flags and ranges
  /// the scenario's, L included): what TunedScenarioText writes.
  TuneResult ResultOf(const Candidate& c) const;

  /// Called after every evaluation (e.g. a progress line); may be empty.
  std::function<void(const Candidate&, int count)> progress;

 private:
  Scenario ScenarioAt(const std::vector<double>& z) const;

  Scenario scenario_;
  double w_star_;
  std::vector<std::string> names_;
  std::vector<std::array<double, 2>> ranges_;
  std::vector<Candidate> evaluated_;
  /// The last evaluation whose solve was feasible: the next solve's warm start (−1: none).
  int warm_{-1};
};

}  // namespace tuning
}  // namespace auvform
