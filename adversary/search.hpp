#pragma once
/// @file
/// The worst-case disturbance search of theory §7: seeded multi-start Ipopt with exact
/// AutoDiff gradients, and at the same measured budget of simulations the baselines that
/// falsification tools use — uniform random search, NLopt's Nelder–Mead (LN_NELDERMEAD,
/// restarted from a new seeded point while budget is left) and CRS2 (GN_CRS2_LM) — plus
/// NLopt's evolution strategy for many variables ESCH (GN_ESCH; on request ISRES, GN_ISRES,
/// whose initial population of 20(n+1) exceeds the default search's budget: it then only
/// samples, and says so), and the scenario's own nominal disturbance — every method's start.
///
/// Budget accounting: one "simulation" is one double evaluation of J(p). A gradient costs
/// (mean CPU time of a gradient) / (mean CPU time of a simulation) simulations, measured
/// in this run on the calling thread (so other processes on the machine do not skew it).
/// Ipopt runs `max_iter` iterations per start, within `budget_seconds` of wall time over all
/// starts (a safety cap); each baseline then gets floor(what Ipopt used) evaluations.
/// Without Ipopt the budget is budget_seconds / (time of one simulation).

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "adversary/problem.hpp"
#include "optim/ipopt_adapter.hpp"

namespace auvform {
namespace adversary {

enum class Optimizer { kIpopt, kRandom, kNelderMead, kCrs2, kEsch, kIsres };
/// "ipopt", "random", "neldermead", "crs2", "esch", "isres".
const char* OptimizerName(Optimizer o);

/// A line of progress: phase ("ipopt", "random", ...), start k of N (Ipopt), best J so
/// far over every method [m²], elapsed and estimated remaining wall time [s].
struct Progress {
  std::string phase;
  int start{0}, starts{0};
  double best_J{0.0};
  double elapsed{0.0}, eta{0.0};
};

struct SearchSettings {
  std::vector<Optimizer> optimizers{Optimizer::kIpopt, Optimizer::kRandom, Optimizer::kNelderMead,
                                    Optimizer::kCrs2, Optimizer::kEsch};
  int starts{2};
  double budget_seconds{22.0};
  std::uint64_t seed{1};
  int max_iter{60};
  bool gradient_check{true};
  /// Ipopt's log of start k goes to log_stem + "-k.log"; empty: no logs.
  std::string log_stem;
  std::function<void(const Progress&)> progress;
};

/// One method's row of the comparison table.
struct MethodResult {
  Optimizer optimizer{Optimizer::kRandom};
  bool ran{false};
  double best_J{0.0};             ///< [m²]
  Eigen::VectorXd best_p;
  long evaluations{0};            ///< simulations (double evaluations of J)
  long gradients{0};              ///< AutoDiff gradients (Ipopt)
  double simulations{0.0};        ///< evaluations + gradients × measured gradient cost
  int failures{0};                ///< runs stopped by a SimulationError
  int iterations{0};              ///< Ipopt iterations over all starts; NM restarts
  double wall_time{0.0};          ///< [s]
  std::string status;             ///< Ipopt: status of the best start; NLopt: result code
  /// Every method starts from the scenario's own disturbance (AdversaryProblem::NominalPoint,
  /// its first simulation), so best_J ≥ its J. `initial_sample`: the simulations that make up
  /// its start — that point, and a population method's initial population (CRS2 10(n+1),
  /// ISRES 20(n+1)) or Nelder–Mead's first simplex (n + 1); 1 for random search and ESCH,
  /// 0 for Ipopt, whose start points are its starts' x0. `start_best_J`: the best J of them.
  long initial_sample{0};
  double start_best_J{-std::numeric_limits<double>::infinity()};
  long best_evaluation{0};        ///< which of its simulations gave best_J (1-based)
  /// Whether it found a better J than its start (false: its best is a sample's, not a search's).
  bool ImprovedOnStart() const { return best_J > start_best_J; }
};

/// One Ipopt start.
struct IpoptStart {
  int index{0};
  Eigen::VectorXd x0;
  optim::Result result;
  double best_J{0.0};  ///< best J evaluated in this start [m²]
};

/// ∇J of the configured method against central differences at one point, and — when the
/// method is reverse mode — against the forward-mode AutoDiff reference.
struct GradientCheck {
  bool ran{false};
  /// `autodiff`: the gradient of the configured method; `central`: central differences on
  /// the compared components (NaN elsewhere).
  Eigen::VectorXd point, autodiff, central;
  /// The components compared with central differences: all of them up to
  /// kFullCheckSize variables, otherwise a seeded sample (the largest |∂J/∂p_j| and random ones).
  std::vector<int> compared_components;
  /// Adjoint or reverse mode only (NaN otherwise): up to kFullCheckSize variables the whole
  /// forward gradient, max_j |rev_j − fwd_j| / ‖fwd‖_∞; above, one forward pass of 8 directions
  /// (4 unit vectors of the largest components, 4 seeded ±1 vectors v), each compared as
  /// |rev·v − fwd·v| / Σ_j |rev_j v_j|.
  double reverse_vs_forward{std::numeric_limits<double>::quiet_NaN()};
  double relative_step{1e-3};   ///< h_j = relative_step · (upper_j − lower_j) / 2
  /// max_j |AD_j − CD_j| / ‖AD‖_∞ over the components j whose runs at p ± h_j take the
  /// same branches as the run at p (a central difference across a saturation, projection,
  /// rescale or clamp switch, or across the bound |p_j| ≤ d̄_j, measures no derivative);
  /// NaN (null in adversary.json) when every component has such a switch.
  double max_rel_error{0.0};
  /// The components with a switch within ±h_j (their difference is not comparable).
  std::vector<int> switch_components;
  /// The same maximum over those components alone (0 when there are none).
  double max_rel_error_at_switches{0.0};
  double wall_time{0.0};        ///< [s]
};

/// Problems up to this many variables check every component (above it, a sample).
inline constexpr int kFullCheckSize = 64;

/// Ipopt's settings for every start (adversary/search.cpp says why; adversary.json
/// `ipopt_options`): its convergence tolerance on the scaled problem (z in [−1, 1], the
/// objective divided by the largest |∂J/∂z| at start 1's point), the limited-memory update
/// and the barrier strategy.
inline constexpr double kIpoptTol = 1e-7;
inline constexpr const char* kIpoptHessianUpdate = "sr1";
inline constexpr const char* kIpoptMuStrategy = "monotone";

struct SearchReport {
  double nominal_J{0.0};              ///< J of the scenario's own disturbance [m²]
  /// J at AdversaryProblem::NominalPoint, every method's start (equal to nominal_J when the
  /// search's class contains the scenario's disturbance, `nominal_fit`) [m²]; NaN: the run failed.
  double nominal_point_J{std::numeric_limits<double>::quiet_NaN()};
  AdversaryProblem::NominalFit nominal_fit;
  double simulation_time{0.0};        ///< mean wall time of one simulation [s]
  double gradient_time{0.0};          ///< mean wall time of one gradient [s]
  double gradient_cost{0.0};          ///< CPU-time ratio gradient / simulation [simulations]
  int autodiff_passes{0};             ///< ceil(n / 8) per gradient (forward mode)
  GradientMethod gradient_method{GradientMethod::kReverse};
  ReverseStats reverse;               ///< the last reverse-mode gradient's tapes
  AdjointStats adjoint;               ///< the last adjoint gradient's stored stages
  double peak_memory_mb{0.0};         ///< the process's peak resident memory [MB]
  double budget_simulations{0.0};     ///< what each method may spend
  GradientCheck check;
  std::vector<IpoptStart> starts;
  std::vector<MethodResult> methods;  ///< in the order of SearchSettings::optimizers
  Optimizer best_method{Optimizer::kIpopt};
  double best_J{0.0};                 ///< the worst case found [m²]
  Eigen::VectorXd best_p;             ///< inside the bounds
  double wall_time{0.0};              ///< the whole search [s]
  long total_evaluations{0};          ///< every simulation of the search
  long total_gradients{0};
  std::string ipopt_log;              ///< the starts' logs, concatenated
  /// Ctrl-C stopped the search (common/interrupt.hpp): `methods` holds the methods that
  /// finished, best_J / best_p the best point evaluated by any method so far.
  bool interrupted{false};

  const MethodResult* Find(Optimizer o) const;
};

/// The remaining wall time of a stage from its measured rate [s]: `done` of `total` work
/// units took `elapsed` s, and `later` more units of the same cost follow the stage; NaN
/// before the first unit is done (no rate measured yet).
double RemainingTime(double done, double total, double elapsed, double later = 0.0);

/// Ipopt's simulations at its end, projected from its measured rate: `done` of `total`
/// iterations (starts × max_iter) took `elapsed` s and `simulations` simulations (gradients
/// at their measured cost); the rest runs at that rate, at most until `time_cap` s. NaN
/// before the first iteration.
double ProjectedIpoptSimulations(double done, double total, double elapsed, double time_cap, double simulations);

/// The remaining wall time of the search while Ipopt runs [s]: Ipopt's rest at its measured
/// rate (at most `time_cap` − `elapsed`), then each of `baselines` methods spends Ipopt's
/// projected simulations (ProjectedIpoptSimulations) at `simulation_time` s each. NaN before
/// the first iteration.
double SearchRemainingTime(double done, double total, double elapsed, double time_cap, double simulations,
                           int baselines, double simulation_time);

/// Runs the search. Exceptions other than SimulationError (counted as failures)
/// propagate, except Interrupted: the search then returns what it has, interrupted = true.
SearchReport RunSearch(const AdversaryProblem& problem, const SearchSettings& settings);

/// The check alone (also used by the tests).
GradientCheck CheckGradient(const AdversaryProblem& problem, const Eigen::VectorXd& point,
                            double relative_step);

/// A seeded uniform point of the box (k: which one; also used by the tests).
Eigen::VectorXd StartPoint(const AdversaryProblem& problem, std::uint64_t seed, int k);
/// Where Ipopt start k of `starts` begins (before Repair): the last start at the scenario's
/// own disturbance (AdversaryProblem::NominalPoint), the others at StartPoint(problem, seed, k)
/// (so one start is the nominal alone, and more starts keep the seeded ones before it).
Eigen::VectorXd IpoptStartPoint(const AdversaryProblem& problem, std::uint64_t seed, int k, int starts);

}  // namespace adversary
}  // namespace auvform
