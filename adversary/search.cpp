// Multi-start Ipopt, the gradient check and the budget accounting of the search (theory §7).
#include "adversary/search.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <limits>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <sys/resource.h>

#include "common/interrupt.hpp"
#include "adversary/search_detail.hpp"

namespace auvform {
namespace adversary {

using detail::Clock;
using detail::Seconds;
using detail::Tally;

const char* OptimizerName(Optimizer o) {
  switch (o) {
    case Optimizer::kIpopt: return "ipopt";
    case Optimizer::kRandom: return "random";
    case Optimizer::kNelderMead: return "neldermead";
    case Optimizer::kCrs2: return "crs2";
    case Optimizer::kEsch: return "esch";
    case Optimizer::kIsres: return "isres";
  }
  return "ipopt";
}

const MethodResult* SearchReport::Find(Optimizer o) const {
  for (const MethodResult& m : methods) {
    if (m.optimizer == o && m.ran) return &m;
  }
  return nullptr;
}

Eigen::VectorXd StartPoint(const AdversaryProblem& problem, std::uint64_t seed, int k) {
  std::mt19937_64 rng = detail::Generator(seed, 1000 + static_cast<std::uint64_t>(k));
  const Eigen::VectorXd lo = problem.Lower(), hi = problem.Upper();
  Eigen::VectorXd p(lo.size());
  for (Eigen::Index j = 0; j < p.size(); ++j) {
    p[j] = std::uniform_real_distribution<double>(lo[j], hi[j])(rng);
  }
  return p;
}

Eigen::VectorXd IpoptStartPoint(const AdversaryProblem& problem, std::uint64_t seed, int k, int starts) {
  return k == starts - 1 ? problem.NominalPoint() : StartPoint(problem, seed, k);
}

double RemainingTime(double done, double total, double elapsed, double later) {
  if (!(done > 0)) return std::numeric_limits<double>::quiet_NaN();
  return elapsed / done * (std::max(0.0, total - done) + later);
}

namespace {

/// Ipopt's remaining wall time at its measured rate, at most until the cap [s].
double IpoptRemaining(double done, double total, double elapsed, double time_cap) {
  return std::min(RemainingTime(done, total, elapsed), std::max(0.0, time_cap - elapsed));
}

}  // namespace

double ProjectedIpoptSimulations(double done, double total, double elapsed, double time_cap, double simulations) {
  if (!(done > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double ipopt = IpoptRemaining(done, total, elapsed, time_cap);
  // The iterations it reaches at the rate so far (all of them, or the cap's share).
  const double iterations = std::min(total, done * (elapsed + ipopt) / std::max(elapsed, 1e-300));
  return simulations / done * iterations;
}

double SearchRemainingTime(double done, double total, double elapsed, double time_cap, double simulations,
                           int baselines, double simulation_time) {
  if (!(done > 0)) return std::numeric_limits<double>::quiet_NaN();
  const double projected = ProjectedIpoptSimulations(done, total, elapsed, time_cap, simulations);
  return IpoptRemaining(done, total, elapsed, time_cap) + static_cast<double>(baselines) * projected * simulation_time;
}

namespace {

/// The components a gradient check compares: all up to kFullCheckSize, else the 8 largest
/// |g_j| and 8 seeded random others; `order` gets the indices by decreasing |g_j| (or in
/// order for a small problem).
std::vector<int> ComparedComponents(const Eigen::VectorXd& g, std::uint64_t seed,
                                    std::vector<int>* order_out) {
  const int n = static_cast<int>(g.size());
  std::vector<int>& order = *order_out;
  order.resize(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) order[static_cast<std::size_t>(j)] = j;
  if (n <= kFullCheckSize) return order;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return std::fabs(g[a]) > std::fabs(g[b]); });
  std::vector<int> compared(order.begin(), order.begin() + 8);
  std::mt19937_64 rng = detail::Generator(seed, 77);
  std::vector<int> rest(order.begin() + 8, order.end());
  std::shuffle(rest.begin(), rest.end(), rng);
  compared.insert(compared.end(), rest.begin(), rest.begin() + 8);
  return compared;
}

/// The reverse (or adjoint) gradient g against forward AutoDiff: in full up to
/// kFullCheckSize, else along 8 directions of one forward pass (the 4 largest components'
/// unit vectors, 4 seeded ±1 vectors).
double ReverseVsForward(Tally* tally, const Eigen::VectorXd& point, const Eigen::VectorXd& g,
                        const std::vector<int>& order) {
  const int n = static_cast<int>(point.size());
  if (n <= kFullCheckSize) {
    Eigen::VectorXd forward;
    tally->ForwardGradient(point, &forward);
    return (g - forward).lpNorm<Eigen::Infinity>() / std::max(forward.lpNorm<Eigen::Infinity>(), 1e-300);
  }
  Eigen::MatrixXd directions = Eigen::MatrixXd::Zero(n, kAutoDiffChunk);
  std::mt19937_64 rng = detail::Generator(tally->settings().seed, 78);
  for (int d = 0; d < kAutoDiffChunk; ++d) {
    if (d < kAutoDiffChunk / 2) {
      directions(order[static_cast<std::size_t>(d)], d) = 1.0;
    } else {
      for (int j = 0; j < n; ++j) directions(j, d) = (rng() & 1u) ? 1.0 : -1.0;
    }
  }
  VecX<AutoDiff> xa(n);
  for (int j = 0; j < n; ++j) xa[j] = AutoDiff(point[j], directions.row(j).transpose());
  const AutoDiff forward = tally->problem().Evaluate<AutoDiff>(xa);
  double worst = 0.0;
  for (int d = 0; d < kAutoDiffChunk; ++d) {
    const double rev = g.dot(directions.col(d));
    const double size = g.cwiseProduct(directions.col(d)).lpNorm<1>();
    worst = std::max(worst, std::fabs(rev - forward.derivatives()[d]) / std::max(size, 1e-300));
  }
  return worst;
}

GradientCheck Check(Tally* tally, const Eigen::VectorXd& point, double relative_step) {
  const AdversaryProblem& problem = tally->problem();
  GradientCheck c;
  const auto t0 = Clock::now();
  c.ran = true;
  c.point = point;
  c.relative_step = relative_step;
  tally->Gradient(point, &c.autodiff, nullptr);
  const Eigen::VectorXd half = 0.5 * (problem.Upper() - problem.Lower());
  const Eigen::VectorXd lower = problem.Lower(), upper = problem.Upper();
  const std::uint64_t at_p = tally->EvaluateWitness(point).branch_signature;
  std::vector<int> order;
  c.compared_components = ComparedComponents(c.autodiff, tally->settings().seed, &order);
  if (tally->Method() != GradientMethod::kForward) {
    c.reverse_vs_forward = ReverseVsForward(tally, point, c.autodiff, order);
  }
  c.central = Eigen::VectorXd::Constant(point.size(), std::numeric_limits<double>::quiet_NaN());
  const double scale = std::max(c.autodiff.lpNorm<Eigen::Infinity>(), 1e-300);
  for (const int j : c.compared_components) {
    const double h = relative_step * half[j];
    Eigen::VectorXd plus = point, minus = point;
    plus[j] += h;
    minus[j] -= h;
    const WitnessRun up = tally->EvaluateWitness(plus), down = tally->EvaluateWitness(minus);
    c.central[j] = (up.J - down.J) / (2.0 * h);
    const bool at_bound = plus[j] > upper[j] || minus[j] < lower[j];
    const bool switched = at_bound || up.branch_signature != at_p || down.branch_signature != at_p;
    const double error = std::fabs(c.autodiff[j] - c.central[j]) / scale;
    if (switched) {
      c.switch_components.push_back(static_cast<int>(j));
      c.max_rel_error_at_switches = std::max(c.max_rel_error_at_switches, error);
    } else {
      c.max_rel_error = std::max(c.max_rel_error, error);
    }
  }
  if (c.switch_components.size() == c.compared_components.size()) {
    c.max_rel_error = std::numeric_limits<double>::quiet_NaN();  // nothing comparable
  }
  c.wall_time = Seconds(t0);
  return c;
}

std::string TakeLog(const std::string& path, int start) {
  std::ifstream in(path);
  if (!in) return "";
  std::ostringstream s;
  s << "===== Ipopt start " << start << " =====\n" << in.rdbuf();
  in.close();
  std::remove(path.c_str());
  return s.str();
}

/// Ipopt works on z ∈ [−1, 1]ⁿ with p = mid + half ∘ z and minimises −J(p)/scale, where
/// scale makes the largest z-gradient component 1 at a reference point: the barrier and
/// the objective then have comparable sizes.
struct Scaling {
  Eigen::VectorXd mid, half;
  double scale{1.0};
  Eigen::VectorXd ToP(const Eigen::VectorXd& z, const AdversaryProblem& problem) const {
    return problem.Project(mid + half.cwiseProduct(z));
  }
};

/// The rate limits p_{j+1} − p_j within ±rate·Δt_k as linear constraints in z.
void AddRateLimitConstraints(const AdversaryProblem& problem, const Scaling& scaling,
                             optim::Problem* nlp) {
  // p_{j+1} − p_j within ±rate·Δt_k: linear in z (p = mid + half ∘ z inside the box).
  const int m = problem.RateRows();
  Eigen::MatrixXd jac = Eigen::MatrixXd::Zero(m, problem.size());
  Eigen::VectorXd limit(m);
  int row = 0;
  for (const SelectedChannel& c : problem.channels()) {
    for (int j = 1; j < problem.config().KnotCount(); ++j, ++row) {
      jac(row, c.offset + j) = scaling.half[c.offset + j];
      jac(row, c.offset + j - 1) = -scaling.half[c.offset + j - 1];
      limit[row] = problem.config().KnotStepLimit(c.channel);
    }
  }
  optim::Constraints g;
  g.count = m;
  g.value = [&problem, &scaling](const Eigen::VectorXd& z, Eigen::VectorXd* out) {
    *out = problem.KnotSteps(scaling.mid + scaling.half.cwiseProduct(z));
  };
  g.jacobian = [jac](const Eigen::VectorXd&, Eigen::MatrixXd* out) { *out = jac; };
  nlp->constraints = g;
  nlp->g_lower = -limit;
  nlp->g_upper = limit;
}

/// Ipopt's options for start k (docs/theory.md §7.4): the iteration budget, the wall-time
/// cap, tol, the Hessian update and the barrier, the start's log file.
optim::Options IpoptOptions(const SearchSettings& s, double wall_limit, int k) {
  optim::Options options;
  options.max_iter = s.max_iter;
  options.max_wall_time = wall_limit;
  options.tol = kIpoptTol;
  // Measured on the default 820-variable search (docs/theory.md §7.4), one start of 300
  // iterations: BFGS updates with the adaptive barrier J = 0.4149 m² (μ at its 1e-11 floor by
  // iteration 75, then steps cut to 1e-3..1e-4 by the fraction-to-boundary rule), SR1 updates
  // 0.4252, SR1 with the monotone (Fiacco–McCormick) barrier 0.4271 with the dual
  // infeasibility at 3e-4..7e-4; at the default 2 × 40 iterations 0.3916 and 0.4210. SR1
  // updates may model the negative curvature a maximisation meets; BFGS updates stay
  // positive definite.
  options.string_options.push_back({"mu_strategy", kIpoptMuStrategy});
  options.string_options.push_back({"limited_memory_update_type", kIpoptHessianUpdate});
  if (!s.log_stem.empty()) options.output_file = s.log_stem + "-" + std::to_string(k) + ".log";
  return options;
}

/// One Ipopt start maximising J.
IpoptStart RunIpoptStart(Tally* tally, int k, double wall_limit, const Scaling& scaling,
                         const std::function<double()>& eta, int* iterations, MethodResult* method,
                         std::string* log) {
  const AdversaryProblem& problem = tally->problem();
  const SearchSettings& s = tally->settings();
  IpoptStart start;
  start.index = k;
  start.x0 = problem.Repair(IpoptStartPoint(problem, s.seed, k, s.starts));
  // Ipopt first pushes x0 off the bounds (bound_push), which may also break a rate limit, and
  // its iterates meet the limit only to its tolerance: the start point itself is evaluated
  // first, so that every start has a result and start 0 at least the scenario's own J.
  double J0 = -std::numeric_limits<double>::infinity();
  try {
    J0 = tally->Evaluate(start.x0, method);
  } catch (const SimulationError&) {
  }
  method->start_best_J = std::max(method->start_best_J, J0);
  optim::Problem nlp;
  nlp.lower = Eigen::VectorXd::Constant(problem.size(), -1.0);
  nlp.upper = Eigen::VectorXd::Constant(problem.size(), 1.0);
  nlp.x0 = (start.x0 - scaling.mid).cwiseQuotient(scaling.half);
  if (problem.HasRateLimit()) AddRateLimitConstraints(problem, scaling, &nlp);
  nlp.objective.value = [&](const Eigen::VectorXd& z) {
    try {
      return -tally->Evaluate(scaling.ToP(z, problem), method) / scaling.scale;
    } catch (const SimulationError& e) {
      throw optim::EvaluationFailure(e.what());
    }
  };
  nlp.objective.gradient = [&](const Eigen::VectorXd& z, Eigen::VectorXd* g) {
    try {
      const double value = tally->Gradient(scaling.ToP(z, problem), g, method);
      *g = -g->cwiseProduct(scaling.half) / scaling.scale;
      return -value / scaling.scale;
    } catch (const SimulationError& e) {
      throw optim::EvaluationFailure(e.what());
    }
  };
  optim::Options options = IpoptOptions(s, wall_limit, k);
  options.on_iteration = [&](int iteration, double) {
    *iterations = iteration;
    tally->Report("ipopt", k + 1, s.starts, eta());
  };
  start.result = optim::Solve(nlp, options);
  start.best_J = start.result.has_best ? -start.result.best_objective * scaling.scale : 0.0;
  if (problem.HasRateLimit()) {
    // Ipopt satisfies the limits to its tolerance only: its best point, repaired into them
    // exactly, is the start's result (one more simulation).
    const Eigen::VectorXd& z = start.result.has_best ? start.result.best_x : start.result.x;
    start.best_J = 0.0;
    if (z.size() == problem.size()) {
      try {
        start.best_J = tally->Evaluate(problem.Repair(scaling.ToP(z, problem)), method);
      } catch (const SimulationError&) {
      }
    }
  }
  start.best_J = std::max(start.best_J, J0);
  if (!options.output_file.empty()) *log += TakeLog(options.output_file, k + 1);
  return start;
}

void RunIpopt(Tally* tally, SearchReport* report, MethodResult* method) {
  const SearchSettings& s = tally->settings();
  const AdversaryProblem& problem = tally->problem();
  Scaling scaling;
  scaling.mid = 0.5 * (problem.Upper() + problem.Lower());
  scaling.half = 0.5 * (problem.Upper() - problem.Lower());
  Eigen::VectorXd reference = report->check.autodiff;  // ∇J at the check's seeded point
  if (!report->check.ran) tally->Gradient(StartPoint(problem, s.seed, 0), &reference, method);
  // The scenario's own disturbance first, whatever stops the starts (its J is Ipopt's floor).
  try {
    method->start_best_J = tally->Evaluate(problem.Repair(problem.NominalPoint()), method);
  } catch (const SimulationError&) {
  }
  // The wall-time budget is the starts' (the reference gradient and the nominal point above
  // count as simulations).
  const auto t0 = Clock::now();
  const double largest = reference.cwiseProduct(scaling.half).lpNorm<Eigen::Infinity>();
  scaling.scale = largest > 0 && std::isfinite(largest) ? largest : 1.0;
  // The ETA at the measured rate of Ipopt's iterations (those of the starts done and of this
  // one); each baseline that will run gets Ipopt's projected simulations.
  int current_iterations = 0;
  const std::function<double()> eta = [&] {
    const double done = method->iterations + current_iterations, total = static_cast<double>(s.starts) * s.max_iter;
    const double simulations = static_cast<double>(method->evaluations) +
                               static_cast<double>(method->gradients) * tally->GradientCost();
    const double projected = ProjectedIpoptSimulations(done, total, Seconds(t0), s.budget_seconds, simulations);
    return SearchRemainingTime(done, total, Seconds(t0), s.budget_seconds, simulations,
                               detail::RunningBaselines(s.optimizers, projected, problem.size()),
                               tally->SimulationTime());
  };

  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < s.starts; ++k) {
    const double remaining = s.budget_seconds - Seconds(t0);
    if (remaining <= 0) break;
    tally->Report("ipopt", k + 1, s.starts, eta());
    current_iterations = 0;
    IpoptStart start = RunIpoptStart(tally, k, remaining / (s.starts - k), scaling, eta, &current_iterations,
                                     method, &report->ipopt_log);
    current_iterations = 0;
    method->iterations += start.result.iterations;
    if (start.result.has_best && start.best_J > best) {
      best = start.best_J;
      method->status = start.result.status_name;
    }
    report->starts.push_back(std::move(start));
  }
  method->wall_time = Seconds(t0);
}

MethodResult NewMethod(Optimizer o) {
  MethodResult m;
  m.optimizer = o;
  m.ran = true;
  m.best_J = -std::numeric_limits<double>::infinity();
  return m;
}

bool Wants(const SearchSettings& s, Optimizer o) {
  for (Optimizer x : s.optimizers) {
    if (x == o) return true;
  }
  return false;
}

}  // namespace

GradientCheck CheckGradient(const AdversaryProblem& problem, const Eigen::VectorXd& point,
                            double relative_step) {
  const SearchSettings settings;
  Tally tally(problem, settings);
  return Check(&tally, point, relative_step);
}

namespace {

/// The phases of the search (nominal, gradient check, Ipopt, the baselines) into *report.
void RunPhases(const AdversaryProblem& problem, const SearchSettings& settings, Tally& tally,
               SearchReport& report) {
  const int n = problem.size();
  report.autodiff_passes = (n + kAutoDiffChunk - 1) / kAutoDiffChunk;
  tally.Report("nominal", 0, settings.starts, std::numeric_limits<double>::quiet_NaN());
  report.nominal_J = tally.EvaluateNominal();
  // Every method's start: the scenario's own disturbance at the knots (repaired into a rate limit).
  const Eigen::VectorXd x0 = problem.Repair(problem.NominalPoint());
  report.nominal_fit = problem.FitNominal();
  try {
    report.nominal_point_J = tally.Evaluate(x0, nullptr);
  } catch (const SimulationError&) {
  }
  if (settings.gradient_check) {
    tally.Report("gradient check", 0, settings.starts, std::numeric_limits<double>::quiet_NaN());
    report.check = Check(&tally, StartPoint(problem, settings.seed, 0), 1e-3);
  }
  MethodResult ipopt = NewMethod(Optimizer::kIpopt);
  ipopt.ran = Wants(settings, Optimizer::kIpopt);
  if (ipopt.ran) RunIpopt(&tally, &report, &ipopt);
  report.simulation_time = tally.SimulationTime();
  report.gradient_time = tally.GradientTime();
  report.gradient_cost = tally.GradientCost();  // thread CPU time ratio
  if (ipopt.ran) {
    ipopt.simulations = static_cast<double>(ipopt.evaluations) +
                        static_cast<double>(ipopt.gradients) * report.gradient_cost;
    report.budget_simulations = ipopt.simulations;
  } else {
    report.budget_simulations = report.simulation_time > 0
                                    ? settings.budget_seconds / report.simulation_time
                                    : 0.0;
  }
  const long budget = static_cast<long>(std::floor(report.budget_simulations));
  long baselines_left = detail::RunningBaselines(settings.optimizers, static_cast<double>(budget), n);
  for (Optimizer o : settings.optimizers) {
    if (o == Optimizer::kIpopt) {
      report.methods.push_back(ipopt);
      continue;
    }
    if (detail::RunningBaselines({o}, static_cast<double>(budget), n) > 0) --baselines_left;
    tally.BeginStage(baselines_left * budget);  // the ETA covers the ones after it too
    MethodResult m = NewMethod(o);
    const auto t0 = Clock::now();
    if (o == Optimizer::kRandom) detail::RunRandomSearch(&tally, budget, x0, &m);
    if (o == Optimizer::kNelderMead) detail::RunNelderMead(&tally, budget, x0, &m);
    if (o == Optimizer::kCrs2) detail::RunCrs2(&tally, budget, x0, &m);
    if (o == Optimizer::kEsch || o == Optimizer::kIsres) detail::RunGlobalEvolution(&tally, o, budget, x0, &m);
    m.wall_time = Seconds(t0);
    m.simulations = static_cast<double>(m.evaluations);
    report.methods.push_back(std::move(m));
  }
}

}  // namespace

SearchReport RunSearch(const AdversaryProblem& problem, const SearchSettings& settings) {
  Tally tally(problem, settings);
  SearchReport report;
  try {
    RunPhases(problem, settings, tally, report);
  } catch (const Interrupted&) {  // Ctrl-C: keep the best point seen so far
    report.interrupted = true;
  }
  const Eigen::VectorXd x0 = problem.Repair(problem.NominalPoint());
  report.best_method = tally.best_method();
  report.best_J = tally.best_J();
  report.best_p = tally.best_p().size() ? problem.Project(tally.best_p()) : x0;
  report.wall_time = tally.elapsed();
  report.total_evaluations = tally.evaluations();
  report.total_gradients = tally.gradients();
  report.gradient_method = tally.Method();
  report.reverse = tally.reverse_stats();
  report.adjoint = tally.adjoint_stats();
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  report.peak_memory_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss in kB
  return report;
}

}  // namespace adversary
}  // namespace auvform
