// The Ipopt::TNLP behind optim/ipopt_adapter.hpp (the only file that includes Ipopt).
#include "optim/ipopt_adapter.hpp"

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpSolveStatistics.hpp>
#include <coin/IpTNLP.hpp>

#include <chrono>
#include <cmath>
#include <exception>

namespace auvform {
namespace optim {
namespace {

using Clock = std::chrono::steady_clock;
using Ipopt::Index;
using Ipopt::Number;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

double IpoptBound(double b) {
  if (std::isinf(b)) return b > 0 ? 1e19 : -1e19;
  return b;
}

/// Values computed at the current x (Ipopt's new_x protocol).
struct PointCache {
  VectorXd x;
  bool has_f{false}, has_grad{false}, has_g{false}, has_jac{false};
  double f{0.0};
  VectorXd grad, g;
  MatrixXd jac;
};

class AdapterNlp : public Ipopt::TNLP {
 public:
  AdapterNlp(const Problem& problem, const Options& options, Result* result)
      : p_(problem), opt_(options), out_(result), start_(Clock::now()) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = static_cast<Index>(p_.x0.size());
    m = Count();
    nnz_jac = n * m;
    nnz_h = 0;
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index j = 0; j < n; ++j) {
      x_l[j] = IpoptBound(p_.lower[j]);
      x_u[j] = IpoptBound(p_.upper[j]);
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = IpoptBound(p_.g_lower[i]);
      g_u[i] = IpoptBound(p_.g_upper[i]);
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (!init_x) return false;
    for (Index j = 0; j < n; ++j) x[j] = p_.x0[j];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool new_x, Number& f) override {
    return Guard([&] {
      Update(n, x, new_x);
      if (!cache_.has_f) {
        const auto t0 = Clock::now();
        cache_.f = p_.objective.value(cache_.x);
        out_->objective_time += Seconds(t0);
        out_->objective_evaluations++;
        cache_.has_f = true;
      }
      f = cache_.f;
    });
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad) override {
    return Guard([&] {
      Update(n, x, new_x);
      if (!cache_.has_grad) {
        const auto t0 = Clock::now();
        p_.objective.gradient(cache_.x, &cache_.grad);
        out_->gradient_time += Seconds(t0);
        out_->gradient_evaluations++;
        cache_.has_grad = true;
      }
      for (Index j = 0; j < n; ++j) grad[j] = cache_.grad[j];
    });
  }

  bool eval_g(Index n, const Number* x, bool new_x, Index m, Number* g) override {
    if (m == 0) return true;
    return Guard([&] {
      Update(n, x, new_x);
      if (!cache_.has_g) {
        p_.constraints->value(cache_.x, &cache_.g);
        out_->constraint_evaluations++;
        cache_.has_g = true;
      }
      for (Index i = 0; i < m; ++i) g[i] = cache_.g[i];
    });
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (m == 0) return true;
    if (values == nullptr) {  // structure: dense, row-major
      for (Index i = 0, k = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) {
          rows[k] = i;
          cols[k] = j;
        }
      }
      return true;
    }
    return Guard([&] {
      Update(n, x, new_x);
      if (!cache_.has_jac) {
        p_.constraints->jacobian(cache_.x, &cache_.jac);
        out_->jacobian_evaluations++;
        cache_.has_jac = true;
      }
      for (Index i = 0, k = 0; i < m; ++i) {
        for (Index j = 0; j < n; ++j, ++k) values[k] = cache_.jac(i, j);
      }
    });
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number obj, Number, Number inf_du,
                             Number mu, Number, Number, Number, Number, Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    out_->iterations = iter;
    out_->dual_infeasibility = inf_du;
    out_->barrier_mu = mu;
    if (opt_.on_iteration) Guard([&] { opt_.on_iteration(iter, obj); });
    if (error_) return false;  // stop now; Solve() rethrows
    if (Seconds(start_) > opt_.max_wall_time) {
      wall_time_exceeded_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number obj,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    Commit();
    out_->x = Eigen::Map<const VectorXd>(x, n);
    out_->objective = obj;
  }

  const std::exception_ptr& error() const { return error_; }
  bool wall_time_exceeded() const { return wall_time_exceeded_; }

 private:
  Index Count() const { return p_.constraints ? p_.constraints->count : 0; }

  /// Runs a callback body: EvaluationFailure → failed evaluation; other exceptions are kept.
  template <class Body>
  bool Guard(Body&& body) {
    if (error_) return false;
    try {
      body();
      return true;
    } catch (const EvaluationFailure&) {
      out_->failed_evaluations++;
      return false;
    } catch (...) {
      error_ = std::current_exception();
      return false;
    }
  }

  /// Keeps the cache while x is unchanged (also when Ipopt announces an equal x as new).
  void Update(Index n, const Number* x, bool) {
    const Eigen::Map<const VectorXd> xm(x, n);
    if (cache_.x.size() == n && cache_.x == xm) return;
    Commit();
    cache_ = PointCache{};
    cache_.x = xm;
  }

  /// Records the cached point as the best so far if it is feasible and better.
  void Commit() {
    if (!cache_.has_f || !std::isfinite(cache_.f) || cache_.f >= out_->best_objective) return;
    for (Eigen::Index j = 0; j < cache_.x.size(); ++j) {
      if (cache_.x[j] < p_.lower[j] || cache_.x[j] > p_.upper[j]) return;
    }
    if (Count() > 0) {
      if (!cache_.has_g) {
        try {
          p_.constraints->value(cache_.x, &cache_.g);
          cache_.has_g = true;
        } catch (...) {
          return;
        }
      }
      for (Index i = 0; i < Count(); ++i) {
        const double tol = opt_.constraint_tolerance;
        if (cache_.g[i] < p_.g_lower[i] - tol || cache_.g[i] > p_.g_upper[i] + tol) return;
      }
    }
    out_->has_best = true;
    out_->best_x = cache_.x;
    out_->best_objective = cache_.f;
  }

  const Problem& p_;
  const Options& opt_;
  Result* out_;
  Clock::time_point start_;
  PointCache cache_;
  std::exception_ptr error_;
  bool wall_time_exceeded_{false};
};

void CheckSizes(const Problem& p) {
  const Eigen::Index n = p.x0.size();
  if (p.lower.size() != n || p.upper.size() != n) {
    throw std::invalid_argument("optim::Solve: x0, lower and upper must have the same size");
  }
  if (!p.objective.value || !p.objective.gradient) {
    throw std::invalid_argument("optim::Solve: the objective needs a value and a gradient");
  }
  if (p.constraints) {
    const int m = p.constraints->count;
    if (m < 0 || p.g_lower.size() != m || p.g_upper.size() != m || !p.constraints->value ||
        !p.constraints->jacobian) {
      throw std::invalid_argument("optim::Solve: constraint bounds must have size m");
    }
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (!(p.lower[j] <= p.upper[j])) {
      throw std::invalid_argument("optim::Solve: lower bound above upper bound for x[" +
                                  std::to_string(j) + "]");
    }
  }
}

void SetOptions(Ipopt::IpoptApplication& app, const Options& o) {
  Ipopt::OptionsList& list = *app.Options();
  list.SetStringValue("sb", "yes");  // no banner on the terminal
  list.SetIntegerValue("print_level", 0);
  // MUMPS reserves 100 % more than its estimated workspace (Ipopt's default: 1000 %). The
  // factorization is the same; a solve that needs more grows it and refactorizes. Large
  // blocks cost a fresh mapping each under AddressSanitizer: 15 % of the tuning tests' time.
  list.SetIntegerValue("mumps_mem_percent", 100);
  list.SetStringValue("hessian_approximation", "limited-memory");
  list.SetIntegerValue("limited_memory_max_history", o.lbfgs_memory);
  list.SetIntegerValue("max_iter", o.max_iter);
  list.SetNumericValue("max_cpu_time", o.max_cpu_time);
  list.SetNumericValue("tol", o.tol);
  if (o.strict_bounds) list.SetNumericValue("bound_relax_factor", 0.0);
  list.SetStringValue("honor_original_bounds", "yes");
  if (!o.output_file.empty()) {
    list.SetStringValue("output_file", o.output_file);
    list.SetIntegerValue("file_print_level", o.file_print_level);
  }
  for (const auto& [k, v] : o.string_options) list.SetStringValue(k, v);
  for (const auto& [k, v] : o.integer_options) list.SetIntegerValue(k, v);
  for (const auto& [k, v] : o.numeric_options) list.SetNumericValue(k, v);
}

}  // namespace

const char* StatusName(Status s) {
  switch (s) {
    case Status::kSolveSucceeded: return "Solve_Succeeded";
    case Status::kSolvedToAcceptableLevel: return "Solved_To_Acceptable_Level";
    case Status::kInfeasibleProblemDetected: return "Infeasible_Problem_Detected";
    case Status::kSearchDirectionBecomesTooSmall: return "Search_Direction_Becomes_Too_Small";
    case Status::kDivergingIterates: return "Diverging_Iterates";
    case Status::kUserRequestedStop: return "User_Requested_Stop";
    case Status::kFeasiblePointFound: return "Feasible_Point_Found";
    case Status::kMaximumIterationsExceeded: return "Maximum_Iterations_Exceeded";
    case Status::kRestorationFailed: return "Restoration_Failed";
    case Status::kErrorInStepComputation: return "Error_In_Step_Computation";
    case Status::kMaximumCpuTimeExceeded: return "Maximum_CpuTime_Exceeded";
    case Status::kNotEnoughDegreesOfFreedom: return "Not_Enough_Degrees_Of_Freedom";
    case Status::kInvalidProblemDefinition: return "Invalid_Problem_Definition";
    case Status::kInvalidOption: return "Invalid_Option";
    case Status::kInvalidNumberDetected: return "Invalid_Number_Detected";
    case Status::kUnrecoverableException: return "Unrecoverable_Exception";
    case Status::kNonIpoptExceptionThrown: return "NonIpopt_Exception_Thrown";
    case Status::kInsufficientMemory: return "Insufficient_Memory";
    case Status::kInternalError: return "Internal_Error";
    case Status::kWallTimeExceeded: return "Wall_Time_Exceeded";
  }
  return "Internal_Error";
}

std::optional<Status> StatusFromName(const std::string& name) {
  for (Status s : {Status::kSolveSucceeded, Status::kSolvedToAcceptableLevel, Status::kInfeasibleProblemDetected,
                   Status::kSearchDirectionBecomesTooSmall, Status::kDivergingIterates, Status::kUserRequestedStop,
                   Status::kFeasiblePointFound, Status::kMaximumIterationsExceeded, Status::kRestorationFailed,
                   Status::kErrorInStepComputation, Status::kMaximumCpuTimeExceeded,
                   Status::kNotEnoughDegreesOfFreedom, Status::kInvalidProblemDefinition, Status::kInvalidOption,
                   Status::kInvalidNumberDetected, Status::kUnrecoverableException,
                   Status::kNonIpoptExceptionThrown, Status::kInsufficientMemory, Status::kInternalError,
                   Status::kWallTimeExceeded}) {
    if (name == StatusName(s)) return s;
  }
  return std::nullopt;
}

bool IsSuccess(Status s) {
  return s == Status::kSolveSucceeded || s == Status::kSolvedToAcceptableLevel;
}

Result Solve(const Problem& problem, const Options& options) {
  CheckSizes(problem);
  Result result;
  const auto start = Clock::now();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  SetOptions(*app, options);
  // Initialize("") reads no option file (never a stray ./ipopt.opt).
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    throw std::runtime_error("Ipopt could not be initialised (bad option or output file '" +
                             options.output_file + "')");
  }
  AdapterNlp* nlp = new AdapterNlp(problem, options, &result);
  Ipopt::SmartPtr<Ipopt::TNLP> owner(nlp);
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(owner);
  result.wall_time = Seconds(start);
  if (nlp->error()) std::rethrow_exception(nlp->error());
  result.status = static_cast<Status>(static_cast<int>(status));
  if (nlp->wall_time_exceeded() && status == Ipopt::User_Requested_Stop) {
    result.status = Status::kWallTimeExceeded;
  }
  result.status_name = StatusName(result.status);
  if (Ipopt::IsValid(app->Statistics())) result.iterations = app->Statistics()->IterationCount();
  if (result.x.size() == 0) result.x = problem.x0;  // Ipopt stopped before finalising
  return result;
}

}  // namespace optim
}  // namespace auvform
