#pragma once
/// @file
/// Internals of the search (adversary/search.cpp, adversary/baselines.cpp): the shared
/// tally of simulations, wall time and the best point seen by any method. Not a public API.

#include <time.h>

#include <chrono>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "adversary/search.hpp"

namespace auvform {
namespace adversary {
namespace detail {

using Clock = std::chrono::steady_clock;

inline double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// CPU time of the calling thread [s]: the cost of a simulation or a gradient, unaffected
/// by other processes sharing the machine (wall time is what the budget and ETA use).
inline double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

class Tally {
 public:
  Tally(const AdversaryProblem& problem, const SearchSettings& settings)
      : problem_(problem), settings_(settings), start_(Clock::now()), stage_start_(start_) {}

  /// J(p) in double, counted for `method`; a SimulationError is counted and rethrown.
  double Evaluate(const Eigen::VectorXd& p, MethodResult* method) {
    const auto t0 = Clock::now();
    const double c0 = ThreadCpuSeconds();
    evaluations_++;
    if (method) method->evaluations++;
    double J = 0.0;
    try {
      J = problem_.Evaluate<double>(p);
    } catch (const SimulationError&) {
      if (method) method->failures++;
      throw;
    }
    evaluation_time_ += Seconds(t0);
    evaluation_cpu_ += ThreadCpuSeconds() - c0;
    timed_evaluations_++;
    // With a rate limit, Ipopt's iterates may step outside it: such a point is no result.
    if (problem_.HasRateLimit() && !problem_.WithinLimits(p)) return J;
    if (method && method->evaluations <= method->initial_sample && J > method->start_best_J) {
      method->start_best_J = J;  // a point of the method's start (MethodResult::initial_sample)
    }
    if (method && J > method->best_J) {  // methods start at best_J = −∞
      method->best_J = J;
      method->best_p = p;
      method->best_evaluation = method->evaluations;
    }
    if (method && J > best_J_) {  // gradient-check points are not a method's result
      best_J_ = J;
      best_p_ = p;
      best_method_ = method->optimizer;
    }
    return J;
  }

  /// The diagnostic run at p (its J equals Evaluate's bit for bit), counted but not timed
  /// (it records more than a plain simulation). A SimulationError is rethrown.
  WitnessRun EvaluateWitness(const Eigen::VectorXd& p) {
    evaluations_++;
    return problem_.RunWitness(p);
  }

  /// J with the scenario's own disturbance, counted and timed like any simulation.
  double EvaluateNominal() {
    const auto t0 = Clock::now();
    const double c0 = ThreadCpuSeconds();
    const double J = problem_.EvaluateNominal();
    evaluation_time_ += Seconds(t0);
    evaluation_cpu_ += ThreadCpuSeconds() - c0;
    timed_evaluations_++;
    evaluations_++;
    return J;
  }

  /// ∇J (value returned) by the configured method, counted and timed.
  double Gradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad, MethodResult* method) {
    const auto t0 = Clock::now();
    const double c0 = ThreadCpuSeconds();
    double value = 0.0;
    if (Method() == GradientMethod::kAdjoint) {
      AdjointStats stats;
      value = problem_.AdjointGradient(p, grad, 0, &stats);
      adjoint_stats_ = stats;
    } else if (Method() == GradientMethod::kReverse) {
      ReverseStats stats;
      value = problem_.ReverseGradient(p, grad, problem_.config().checkpoint_steps, &stats);
      reverse_stats_ = stats;
    } else {
      value = ForwardGradient(p, grad);
    }
    gradient_time_ += Seconds(t0);
    gradient_cpu_ += ThreadCpuSeconds() - c0;
    gradients_++;
    if (method) method->gradients++;
    return value;
  }

  /// The gradient method in use (the configured one, auto resolved for this problem).
  GradientMethod Method() const {
    return ResolveGradientMethod(problem_.config().gradient_method, problem_.size(),
                                 problem_.AdjointSupported());
  }
  /// ∇J by forward-mode AutoDiff (the reference), not counted.
  double ForwardGradient(const Eigen::VectorXd& p, Eigen::VectorXd* grad) const {
    auto f = [this](const VecX<AutoDiff>& x) { return problem_.Evaluate<AutoDiff>(x); };
    return optim::AutoDiffGradient(f, p, grad);
  }
  /// The last reverse-mode gradient's tape figures.
  const ReverseStats& reverse_stats() const { return reverse_stats_; }
  /// The last adjoint gradient's storage figures.
  const AdjointStats& adjoint_stats() const { return adjoint_stats_; }

  void Report(const std::string& phase, int start, int starts, double eta) const {
    if (!settings_.progress) return;
    Progress p;
    p.phase = phase;
    p.start = start;
    p.starts = starts;
    p.best_J = best_J_;
    p.elapsed = Seconds(start_);
    p.eta = eta;
    settings_.progress(p);
  }

  /// Mean wall time of a simulation and of a gradient so far [s].
  double SimulationTime() const {
    return timed_evaluations_ ? evaluation_time_ / static_cast<double>(timed_evaluations_) : 0.0;
  }
  double GradientTime() const {
    return gradients_ ? gradient_time_ / static_cast<double>(gradients_) : 0.0;
  }
  /// (CPU time of a gradient) / (CPU time of a simulation): the measured gradient cost in
  /// simulations (0 before both were measured).
  double GradientCost() const {
    if (!gradients_ || !timed_evaluations_ || evaluation_cpu_ <= 0) return 0.0;
    return (gradient_cpu_ / static_cast<double>(gradients_)) /
           (evaluation_cpu_ / static_cast<double>(timed_evaluations_));
  }

  /// A uniform point of the box from generator `rng`, repaired into the rate limit
  /// (AdversaryProblem::Repair) when there is one.
  Eigen::VectorXd RandomPoint(std::mt19937_64* rng) const {
    const Eigen::VectorXd lo = problem_.Lower(), hi = problem_.Upper();
    Eigen::VectorXd p(lo.size());
    for (Eigen::Index j = 0; j < p.size(); ++j) {
      p[j] = std::uniform_real_distribution<double>(lo[j], hi[j])(*rng);
    }
    return problem_.Repair(p);
  }

  const AdversaryProblem& problem() const { return problem_; }
  const SearchSettings& settings() const { return settings_; }
  /// A baseline begins: `later` simulations of the baselines still to run after it (for
  /// the ETA, with the rate measured in this stage).
  void BeginStage(long later) {
    later_simulations_ = later;
    stage_start_ = Clock::now();
  }
  long later_simulations() const { return later_simulations_; }
  double stage_elapsed() const { return Seconds(stage_start_); }
  double elapsed() const { return Seconds(start_); }
  long evaluations() const { return evaluations_; }
  long gradients() const { return gradients_; }
  double best_J() const { return best_J_; }
  const Eigen::VectorXd& best_p() const { return best_p_; }
  Optimizer best_method() const { return best_method_; }

 private:
  const AdversaryProblem& problem_;
  const SearchSettings& settings_;
  Clock::time_point start_, stage_start_;
  ReverseStats reverse_stats_;
  AdjointStats adjoint_stats_;
  long evaluations_{0}, timed_evaluations_{0}, gradients_{0};
  long later_simulations_{0};
  double evaluation_time_{0.0}, gradient_time_{0.0};  // wall [s]
  double evaluation_cpu_{0.0}, gradient_cpu_{0.0};    // thread CPU [s]
  double best_J_{-std::numeric_limits<double>::infinity()};
  Eigen::VectorXd best_p_;
  Optimizer best_method_{Optimizer::kIpopt};
};

/// A generator for purpose `salt` of the search seed (SplitMix64 of both).
inline std::mt19937_64 Generator(std::uint64_t seed, std::uint64_t salt) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (salt + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return std::mt19937_64(z ^ (z >> 31));
}

/// The fewest simulations Nelder–Mead runs with: its start, then a first simplex of n + 1.
inline long NelderMeadMinimum(int n) { return static_cast<long>(n) + 3; }

/// The baselines among `optimizers` that run at a budget of `budget` simulations for n
/// variables (all but Ipopt, and Nelder–Mead only from NelderMeadMinimum(n) on).
inline int RunningBaselines(const std::vector<Optimizer>& optimizers, double budget, int n) {
  int count = 0;
  for (Optimizer o : optimizers) {
    if (o == Optimizer::kIpopt) continue;
    if (o == Optimizer::kNelderMead && budget < static_cast<double>(NelderMeadMinimum(n))) continue;
    ++count;
  }
  return count;
}

/// The baselines (adversary/baselines.cpp), each spending at most `budget` simulations,
/// the first of them on x0 (the scenario's own disturbance, repaired), their start.
void RunRandomSearch(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out);
void RunNelderMead(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out);
void RunCrs2(Tally* tally, long budget, const Eigen::VectorXd& x0, MethodResult* out);
/// NLopt's GN_ESCH or GN_ISRES (`o`), seeded, from x0, within `budget` simulations.
void RunGlobalEvolution(Tally* tally, Optimizer o, long budget, const Eigen::VectorXd& x0, MethodResult* out);

}  // namespace detail
}  // namespace adversary
}  // namespace auvform
