#pragma once
/// @file
/// The typed content of tune.json (`auvform tune`, docs/theory.md §8.8–8.9), with one ToJson
/// and one FromJson: tuning/tune_pipeline.cpp fills it, the CLI prints it, the report's
/// tuning section and the Pareto figure read it (reports/figures_tune.hpp). tune_report.cpp
/// is the one place that names the file's keys.
///
/// Numbers that may be absent are NaN here and null in the file (as nlohmann-json writes a
/// NaN); FromJson reads null back as NaN. It throws std::invalid_argument naming the key
/// (e.g. "sweep.optima[1].weight") when a key is missing or has the wrong type.
///
/// tune.json has three shapes, by how far the command got:
///   - no certified configuration: the solve, then "tuned_yaml": null (`searched` empty);
///   - the outer search found no configuration that counts: the solve, the search, then
///     "tuned_yaml": null and "infeasibility" (`searched`, no `tuned`);
///   - tuned: the search, the chosen point, tuned.yaml and its re-verification (`tuned`).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tuning/tune.hpp"

namespace auvform {
namespace tuning {

/// The goal of `auvform tune` (docs/theory.md §8.9): every obligation PROVED (O4 with every
/// hypothesis it rests on PROVED), none REFUTED, no failed sampled assumption, the certified e_∞ and the
/// simulated late error within these bounds. The one definition of its thresholds.
struct TuneGoal {
  double e_inf_max_m{1.0};       ///< certified e_∞ ≤ this [m]
  double late_error_max_m{0.3};  ///< late error max ‖e‖, t ≥ t_f/2, ≤ this [m]
};
inline constexpr TuneGoal kTuneGoal{};

/// `x` as printf's %g writes it ("1", "0.3"): the goal's numbers in the texts that state it.
std::string GoalNumber(double x);

/// The solve's part of tune.json ("solve", "chosen_solve"): a TuneResult without the tuned
/// configurations (the constants without their branch, the parameters without their
/// variable index).
struct SolveReport {
  std::string ipopt_status;
  int iterations{0};
  bool solved{false};
  bool feasible{false};
  double solve_seconds{0.0};
  double design_e_inf_m{0.0};
  double design_level_J{0.0};
  double design_rate_per_s{0.0};
  double c_W{0.0};
  /// The multi-start of the inner solve (TuneResult::starts, feasible_starts, winning_start):
  /// starting points per e_∞ branch, how many of the 2 × starts ends were feasible, the winner.
  int inner_starts{1};
  int inner_feasible_ends{0};
  std::string inner_winning_start{"none"};
  TuneConstants constants;
  std::vector<TunedParameter> parameters;
  std::vector<ConstraintSlack> constraint_slacks;
  std::string infeasibility;  ///< empty: null
  /// chosen_solve only: ρ_M − d_F, what A_ρ leaves for ε_N (docs/theory.md §6.4).
  std::optional<double> rho_margin_left_for_eps_N_N;

  static SolveReport Of(const TuneResult& r);
  nlohmann::ordered_json ToJson() const;
  static SolveReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// One evaluated point of the outer search (Candidate): NaN where the file has null.
struct CandidateReport {
  std::vector<std::pair<std::string, double>> z;  ///< "L", "kp_scale", … as written
  bool certified{false};
  double certified_e_inf_m{0.0};  ///< NaN unless certified
  bool ran{false};
  bool run_failed{false};
  double fail_time_s{0.0};             ///< NaN unless run_failed
  std::optional<std::string> run_error;  ///< only when run_failed
  double late_error_m{0.0};            ///< NaN unless the point counts
  double seconds{0.0};

  /// The point counts: certified and run to the end (Candidate::counts).
  bool counts() const { return certified && ran && !run_failed; }
  nlohmann::ordered_json ToJson() const;
  static CandidateReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// "search": the minimisation of the objective's weighting.
struct SearchReport {
  std::vector<std::string> outer_variables;
  double weight{1.0};
  std::string status;
  int evaluations{0};
  std::optional<double> seconds;          ///< when the minimisation ran
  std::optional<std::string> chosen_over; ///< with --sweep

  nlohmann::ordered_json ToJson() const;
  static SearchReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// One weighting of the sweep and its optimum (none when nothing counts).
struct SweepOptimum {
  double weight{0.0};
  std::string status;
  int evaluations{0};
  double seconds{0.0};
  std::optional<CandidateReport> point;
};

/// One counted point of the sweep's figure.
struct EvaluatedPoint {
  double e_inf_m{0.0};
  double late_error_m{0.0};
};

/// A scenario marked on the Pareto figure (NaN: none certified / the run failed).
struct ParetoMark {
  std::string label;
  std::string file;
  double e_inf_m{0.0};
  double late_error_m{0.0};
};

/// "sweep" (--sweep N).
struct SweepReport {
  int weights_from_certified_to_tracking{0};
  std::int64_t evaluations{0};
  std::vector<SweepOptimum> optima;
  std::vector<CandidateReport> front;
  std::vector<EvaluatedPoint> evaluated;
  std::vector<ParetoMark> marks;
  /// Set once the figure was tried: its path, or (path empty) why it was not drawn.
  struct FigureOutcome {
    std::optional<std::string> path;
    std::string error;
  };
  std::optional<FigureOutcome> figure;

  nlohmann::ordered_json ToJson() const;
  static SweepReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// One obligation of `verify` on tuned.yaml.
struct VerdictReport {
  std::string id;
  std::string verdict;
  std::string verdict_text;
  std::vector<std::pair<std::string, std::string>> hypotheses;  ///< name, status
  std::string reason;  ///< why not PROVED, as `auvform verify` prints it ("" for PROVED)
};

/// "verify".
struct VerifyReport {
  std::vector<VerdictReport> obligations;
  bool all_proved{true};
  bool any_refuted_hypothesis{false};
  double certified_e_inf_m{0.0};  ///< NaN: O4 certified none (O4 not PROVED)
  /// O4's derived e_∞ when its derivation holds but O4 is not PROVED (a hypothesis it rests
  /// on is REFUTED or undecided): a conditional bound, never shown as certified [m]; NaN else
  double conditional_e_inf_m{std::numeric_limits<double>::quiet_NaN()};

  nlohmann::ordered_json ToJson() const;
  static VerifyReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// "simulate": the tuned run with the Lyapunov monitor.
struct SimulateReport {
  bool failed{false};
  std::optional<std::string> error;  ///< when failed
  double late_error_max_m{0.0};      ///< NaN when failed or no late window
  int saturation_events{0};
  double w_star_fitted{0.0};
  bool w_star_within_W_M{true};
  double rho_needed_N{0.0};
  bool rho_needed_within_rho_M{true};
  bool envelope_violated{false};
  double envelope_first_violation_s{0.0};  ///< NaN when not violated
  double envelope_max_ratio{0.0};
  /// The late error against √3 e_∞ (when e_∞ is certified and the run reached its window).
  struct BoundCheck {
    double late_error_over_sqrt3_e_inf{0.0};
    bool bound_contradicted_by_run{false};
  };
  std::optional<BoundCheck> bound;

  nlohmann::ordered_json ToJson() const;
  static SimulateReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// "adversary": the budgeted worst-case search on tuned.yaml.
struct AdversaryReport {
  bool run{false};
  std::string why;  ///< when not run
  int variables{0};
  double budget_s{0.0};
  int max_iter{0};
  int iterations{0};
  std::string ipopt_status;
  bool stopped_by_wall_time_cap{false};
  double nominal_J_m2{0.0};
  double J_star_m2{0.0};
  bool witness_saturated{false};
  std::string O6;
  std::string O6_reason;
  long simulations{0};
  double wall_seconds{0.0};
  std::string how;

  nlohmann::ordered_json ToJson() const;
  static AdversaryReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// "goal", item by item (TuneGoal).
struct GoalReport {
  std::string statement;
  bool no_refuted_hypothesis{false};
  bool every_obligation_proved{false};
  bool sampled_assumptions_hold{false};
  bool certified_e_inf_le_1m{false};
  bool late_error_le_0_3m{false};
  bool met{false};

  /// The goal `goal` judged on the verification and the run.
  static GoalReport Of(const TuneGoal& goal, const VerifyReport& verify, const SimulateReport& simulate);
  nlohmann::ordered_json ToJson() const;
  static GoalReport FromJson(const nlohmann::ordered_json& j, const std::string& where);
};

/// The outer search's part (when the certified solve found a configuration).
struct SearchStage {
  CandidateReport solve_point;     ///< the solve's own point, simulated (A0)
  std::optional<SweepReport> sweep;
  SearchReport search;
  std::string infeasibility;       ///< when no configuration counts (then no `tuned`)
};

/// The tuned configuration and its re-verification.
struct TunedStage {
  CandidateReport chosen;
  SolveReport chosen_solve;
  std::string tuned_yaml;
  VerifyReport verify;
  SimulateReport simulate;
  AdversaryReport adversary;
  GoalReport goal;
  double wall_seconds{0.0};
};

/// tune.json.
struct TuneReport {
  std::string scenario;
  std::string scenario_sha256;
  std::string objective;  ///< "certified" or "tracking"
  std::uint64_t seed{0};
  double w_star_fitted_before{0.0};  ///< NaN when the run failed
  double w_star_floor_in_solve{0.0};
  std::optional<std::string> w_star_floor_argument;
  SolveReport solve;
  std::optional<SearchStage> searched;
  std::optional<TunedStage> tuned;  ///< only with `searched`

  nlohmann::ordered_json ToJson() const;
  /// Throws std::invalid_argument naming the key that is missing or of the wrong type.
  static TuneReport FromJson(const nlohmann::ordered_json& j);
  static TuneReport FromJson(const nlohmann::json& j);
};

}  // namespace tuning
}  // namespace auvform
