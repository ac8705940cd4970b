#pragma once
/// @file
/// The one Ipopt adapter of the project (docs/style.md, "Ipopt behind one adapter"; theory §7).
/// The user writes a templated objective `template <class T> T operator()(const VecX<T>&)`
/// (and optionally templated constraints) plus bounds; MakeAutoDiffObjective turns it into
/// a value in double and an exact gradient by forward-mode AutoDiff in chunks of
/// kAutoDiffChunk directions (fixed-size derivative vectors: no heap per operation).
/// SolveWithIpopt hides the Ipopt::TNLP: limited-memory Hessian, caching on new_x,
/// exceptions thrown by a callback rethrown after the solve, Ipopt's printing sent to a
/// log file, and the best feasible point evaluated kept for failure statuses.
///
/// This header does not include Ipopt; only ipopt_adapter.cpp (target auvform_ipopt) does.

#include <Eigen/Core>

#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "common/scalar.hpp"

namespace auvform {
namespace optim {

using Eigen::MatrixXd;
using Eigen::VectorXd;
/// A dynamic column vector of any scalar (the same as model/simulator.hpp's VecX).
template <class T> using VecX = Eigen::Matrix<T, Eigen::Dynamic, 1>;

/// Thrown by an objective or constraint to say "cannot evaluate here" (e.g. the simulation
/// stopped at the pitch guard). The adapter reports a failed evaluation to Ipopt, which
/// shortens its step; any other exception aborts the solve and is rethrown.
class EvaluationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// f: Rⁿ → R with its exact gradient (type-erased; see MakeAutoDiffObjective).
struct Objective {
  std::function<double(const VectorXd& x)> value;
  /// Writes ∇f(x) into *grad (size n); returns f(x) as the gradient pass computed it.
  std::function<double(const VectorXd& x, VectorXd* grad)> gradient;
};

/// g: Rⁿ → Rᵐ with its dense Jacobian (m × n).
struct Constraints {
  int count{0};
  std::function<void(const VectorXd& x, VectorXd* g)> value;
  std::function<void(const VectorXd& x, MatrixXd* jacobian)> jacobian;
};

/// Seeds directions [first, first + kAutoDiffChunk) of x into an AutoDiff vector.
inline void SeedChunk(const VectorXd& x, Eigen::Index first, VecX<AutoDiff>* xa) {
  xa->resize(x.size());
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    (*xa)[j].value() = x[j];
    (*xa)[j].derivatives().setZero();
    const Eigen::Index d = j - first;
    if (d >= 0 && d < kAutoDiffChunk) (*xa)[j].derivatives()[d] = 1.0;
  }
}

/// ∇f(x) by ceil(n / kAutoDiffChunk) forward-mode passes; returns f from the last pass.
template <class F>
double AutoDiffGradient(const F& f, const VectorXd& x, VectorXd* grad) {
  grad->resize(x.size());
  VecX<AutoDiff> xa;
  double value = std::numeric_limits<double>::quiet_NaN();
  for (Eigen::Index first = 0; first < std::max<Eigen::Index>(x.size(), 1);
       first += kAutoDiffChunk) {
    SeedChunk(x, first, &xa);
    const AutoDiff r = f(xa);
    value = r.value();
    for (Eigen::Index d = 0; d < kAutoDiffChunk && first + d < x.size(); ++d) {
      (*grad)[first + d] = r.derivatives().size() ? r.derivatives()[d] : 0.0;
    }
  }
  return value;
}

/// The Objective of a functor with `template <class T> T operator()(const VecX<T>&) const`.
template <class F>
Objective MakeAutoDiffObjective(F f) {
  Objective o;
  o.value = [f](const VectorXd& x) { return static_cast<double>(f(x)); };
  o.gradient = [f](const VectorXd& x, VectorXd* grad) { return AutoDiffGradient(f, x, grad); };
  return o;
}

/// The Constraints of a functor with
/// `template <class T> void operator()(const VecX<T>& x, VecX<T>* g) const` (g of size m).
template <class F>
Constraints MakeAutoDiffConstraints(int count, F f) {
  Constraints c;
  c.count = count;
  c.value = [f, count](const VectorXd& x, VectorXd* g) {
    g->resize(count);
    f(x, g);
  };
  c.jacobian = [f, count](const VectorXd& x, MatrixXd* jac) {
    jac->resize(count, x.size());
    VecX<AutoDiff> xa, ga(count);
    for (Eigen::Index first = 0; first < x.size(); first += kAutoDiffChunk) {
      SeedChunk(x, first, &xa);
      f(xa, &ga);
      for (int i = 0; i < count; ++i) {
        for (Eigen::Index d = 0; d < kAutoDiffChunk && first + d < x.size(); ++d) {
          (*jac)(i, first + d) = ga[i].derivatives().size() ? ga[i].derivatives()[d] : 0.0;
        }
      }
    }
  };
  return c;
}

/// minimise f(x) subject to lower ≤ x ≤ upper and g_lower ≤ g(x) ≤ g_upper.
/// Infinite bounds are allowed (±∞ → Ipopt's ±1e19).
struct Problem {
  VectorXd lower, upper;  ///< size n
  VectorXd x0;            ///< starting point, size n
  Objective objective;
  std::optional<Constraints> constraints;
  VectorXd g_lower, g_upper;  ///< size m when constraints are given
};

struct Options {
  int max_iter{100};
  double max_cpu_time{1e6};   ///< Ipopt's own CPU-time limit [s]
  /// Wall-clock limit checked after every iteration (stops with kWallTimeExceeded) [s].
  double max_wall_time{std::numeric_limits<double>::infinity()};
  double tol{1e-8};
  double constraint_tolerance{1e-6};  ///< feasibility of a "best point so far"
  int lbfgs_memory{6};                ///< limited_memory_max_history
  /// Ipopt's log: written to this file at file_print_level; empty → no log. The terminal
  /// always gets print_level 0 and no banner.
  std::string output_file;
  int file_print_level{5};
  /// Keep iterates inside the bounds (bound_relax_factor 0); the returned x is inside.
  bool strict_bounds{true};
  /// Called after every iteration with its number and Ipopt's current objective value.
  std::function<void(int iteration, double objective)> on_iteration;
  std::vector<std::pair<std::string, std::string>> string_options;
  std::vector<std::pair<std::string, int>> integer_options;
  std::vector<std::pair<std::string, double>> numeric_options;
};

/// Ipopt's ApplicationReturnStatus (same codes), plus kWallTimeExceeded (ours).
enum class Status : int {
  kSolveSucceeded = 0,
  kSolvedToAcceptableLevel = 1,
  kInfeasibleProblemDetected = 2,
  kSearchDirectionBecomesTooSmall = 3,
  kDivergingIterates = 4,
  kUserRequestedStop = 5,
  kFeasiblePointFound = 6,
  kMaximumIterationsExceeded = -1,
  kRestorationFailed = -2,
  kErrorInStepComputation = -3,
  kMaximumCpuTimeExceeded = -4,
  kNotEnoughDegreesOfFreedom = -10,
  kInvalidProblemDefinition = -11,
  kInvalidOption = -12,
  kInvalidNumberDetected = -13,
  kUnrecoverableException = -100,
  kNonIpoptExceptionThrown = -101,
  kInsufficientMemory = -102,
  kInternalError = -199,
  kWallTimeExceeded = -1000,
};

/// "Solve_Succeeded", "Maximum_Iterations_Exceeded", ..., "Wall_Time_Exceeded".
const char* StatusName(Status s);
/// Inverse of StatusName (for results read back from JSON); nullopt for any other text.
std::optional<Status> StatusFromName(const std::string& name);
/// True for Solve_Succeeded and Solved_To_Acceptable_Level.
bool IsSuccess(Status s);

struct Result {
  Status status{Status::kInternalError};
  std::string status_name;
  VectorXd x;                  ///< Ipopt's final point (inside the bounds)
  double objective{std::numeric_limits<double>::quiet_NaN()};
  int iterations{0};
  /// Ipopt's dual infeasibility and barrier parameter μ at its last iteration (the inf_du
  /// and mu columns of its log; in the scaled problem's units). NaN before the first.
  double dual_infeasibility{std::numeric_limits<double>::quiet_NaN()};
  double barrier_mu{std::numeric_limits<double>::quiet_NaN()};
  int objective_evaluations{0};   ///< double evaluations of f actually computed
  int gradient_evaluations{0};    ///< AutoDiff gradients actually computed
  int constraint_evaluations{0};
  int jacobian_evaluations{0};
  int failed_evaluations{0};      ///< EvaluationFailure thrown
  double wall_time{0.0};          ///< [s]
  double objective_time{0.0};     ///< wall time inside f [s]
  double gradient_time{0.0};      ///< wall time inside ∇f [s]
  /// The lowest f among the feasible points evaluated (always set when one was evaluated).
  bool has_best{false};
  VectorXd best_x;
  double best_objective{std::numeric_limits<double>::infinity()};
};

/// Runs Ipopt. Throws std::invalid_argument for inconsistent sizes, std::runtime_error if
/// Ipopt cannot be initialised; an exception thrown inside a callback (other than
/// EvaluationFailure) stops the solve and is rethrown here.
Result Solve(const Problem& problem, const Options& options);

}  // namespace optim
}  // namespace auvform
