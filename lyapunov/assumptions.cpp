#include "lyapunov/assumptions.hpp"

#include <Eigen/SVD>

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace auvform {
namespace lyapunov {
namespace {

bool InsideBox(const FitSample& s, const OmegaBox& box) {
  return s.e.cwiseAbs().maxCoeff() <= box.e_bar && s.r.cwiseAbs().maxCoeff() <= box.r_bar;
}

/// The least-squares problem min_W Σ_n ‖F_free,n − Wᵀσ̄_n‖² through the SVD Φ = U S Vᵀ of
/// the sample matrix (rows σ̄_nᵀ): W(μ) = V diag(s/(s² + μ)) UᵀY, μ ≥ 0.
class LeastSquares {
 public:
  LeastSquares(const Eigen::MatrixXd& phi, const Eigen::MatrixXd& target)
      : svd_(phi, Eigen::ComputeThinU | Eigen::ComputeThinV),
        projected_(svd_.matrixU().transpose() * target) {}

  /// μ = 0: the minimum-norm solution (singular values under the default threshold dropped).
  Eigen::MatrixXd Solve(double mu) const {
    const Eigen::VectorXd& s = svd_.singularValues();
    Eigen::VectorXd gain = Eigen::VectorXd::Zero(s.size());
    for (Eigen::Index i = 0; i < svd_.rank(); ++i) gain[i] = s[i] / (s[i] * s[i] + mu);
    return svd_.matrixV() * gain.asDiagonal() * projected_;
  }

  /// The fit with ‖W‖_F ≤ bound: W(0) if it is inside, else W(μ) with ‖W(μ)‖_F = bound
  /// (‖W(μ)‖_F decreases in μ; bisection on log μ).
  Eigen::MatrixXd SolveBounded(double bound) const {
    Eigen::MatrixXd w = Solve(0.0);
    if (w.norm() <= bound) return w;
    const double s_max = svd_.singularValues()[0];
    double lo = 0.0, hi = s_max * s_max;
    while (Solve(hi).norm() > bound) hi *= 4.0;
    for (int it = 0; it < 200 && hi - lo > 1e-14 * hi; ++it) {
      const double mid = lo > 0.0 ? std::sqrt(lo * hi) : 0.5 * hi;
      (Solve(mid).norm() > bound ? lo : hi) = mid;
    }
    return Solve(hi);  // the side with ‖W‖_F ≤ bound
  }

  int rank() const { return static_cast<int>(svd_.rank()); }
  double condition() const {
    const Eigen::VectorXd& s = svd_.singularValues();
    return s[s.size() - 1] > 0.0 ? s[0] / s[s.size() - 1] : std::numeric_limits<double>::infinity();
  }

 private:
  Eigen::BDCSVD<Eigen::MatrixXd> svd_;
  Eigen::MatrixXd projected_;
};

WeightFit Evaluate(const Eigen::MatrixXd& w, const Eigen::MatrixXd& phi,
                   const std::vector<FitSample>& samples, double late_start) {
  WeightFit fit;
  fit.w = w;
  fit.frobenius = w.norm();
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const FitSample& s = samples[k];
    const Eigen::Vector3d approx = w.transpose() * phi.row(static_cast<Eigen::Index>(k)).transpose();
    const Eigen::Vector3d residual = s.f_free - approx;
    fit.eps_n_inf = std::max(fit.eps_n_inf, residual.cwiseAbs().maxCoeff());
    fit.eps_n_2 = std::max(fit.eps_n_2, residual.norm());
    // What ρ must cover: F − Wᵀσ̄ = (F_free − Wᵀσ̄) + (F − F_free).
    const double need = (s.f_model - approx).cwiseAbs().maxCoeff();
    if (need > fit.rho_needed) {
      fit.rho_needed = need;
      fit.rho_needed_time = s.t;
    }
    if (s.t >= late_start) fit.rho_needed_late = std::max(fit.rho_needed_late, need);
  }
  return fit;
}

void FitOutputWeights(const std::vector<FitSample>& samples, const VehicleControlConfig& cfg,
                      const Eigen::MatrixXd& v_hat, double late_start, AssumptionCheck* out) {
  const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
  Eigen::MatrixXd phi(n, cfg.hidden + 1), target(n, 3);
  for (Eigen::Index k = 0; k < n; ++k) {
    const FitSample& s = samples[static_cast<std::size_t>(k)];
    phi.row(k) = HiddenLayer(v_hat, cfg.v_max, s.xbar).transpose();
    target.row(k) = s.f_free.transpose();
  }
  const LeastSquares ls(phi, target);
  out->w_star = Evaluate(ls.Solve(0.0), phi, samples, late_start);
  out->w_bounded = Evaluate(ls.SolveBounded(cfg.w_max), phi, samples, late_start);
  out->rank = ls.rank();
  out->condition_number = ls.condition();
  out->nn_fitted = true;
}

BudgetTest TestBudget(const std::vector<FitSample>& samples, const VehicleControlConfig& cfg) {
  BudgetTest best;
  best.nn_cover = cfg.nn_enabled ? cfg.w_max * std::sqrt(static_cast<double>(cfg.hidden + 1)) : 0.0;
  best.rho_max = cfg.robust_enabled ? cfg.rho_max : 0.0;
  best.excess = -std::numeric_limits<double>::infinity();
  for (const FitSample& s : samples) {
    const double norm = s.f_free.norm();
    const double excess = norm - best.nn_cover - best.rho_max;
    if (excess > best.excess) {
      best.excess = excess;
      best.t = s.t;
      best.free_force_norm = norm;
    }
  }
  best.refutes = best.excess > 0.0;
  return best;
}

}  // namespace

AssumptionCheck CheckAssumptions(const std::vector<FitSample>& samples,
                                 const VehicleControlConfig& cfg,
                                 const Eigen::MatrixXd& v_hat_final, const OmegaBox& omega,
                                 double late_start) {
  if (samples.empty()) throw std::invalid_argument("CheckAssumptions: no samples");
  AssumptionCheck out;
  out.samples = static_cast<int>(samples.size());
  out.w_max = cfg.w_max;
  out.v_max = cfg.v_max;
  out.rho_max = cfg.rho_max;
  if (cfg.nn_enabled) {
    out.v_final_norm = v_hat_final.norm();
    FitOutputWeights(samples, cfg, v_hat_final, late_start, &out);
    out.w_held = out.w_star.frobenius <= cfg.w_max;
    out.rho_needed = out.w_bounded.rho_needed;
    out.rho_needed_time = out.w_bounded.rho_needed_time;
    out.rho_needed_late = out.w_bounded.rho_needed_late;
  } else {
    for (const FitSample& s : samples) {
      const double need = s.f_model.cwiseAbs().maxCoeff();
      if (need > out.rho_needed) {
        out.rho_needed = need;
        out.rho_needed_time = s.t;
      }
      if (s.t >= late_start) out.rho_needed_late = std::max(out.rho_needed_late, need);
    }
  }
  out.rho_held = cfg.robust_enabled && out.rho_needed <= cfg.rho_max;
  out.budget = TestBudget(samples, cfg);
  out.omega = omega;
  int inside = 0;
  for (const FitSample& s : samples) inside += InsideBox(s, omega) ? 1 : 0;
  out.omega_fraction = static_cast<double>(inside) / static_cast<double>(samples.size());
  out.omega_held = inside == out.samples;
  return out;
}

std::string BudgetTest::Text(const std::string& vehicle) const {
  char buf[256];
  std::snprintf(buf, sizeof buf, "at t = %.4g s %s has ||F_free|| = %.4g N > W_M sqrt(N_h+1) + rho_M = %.4g N + %.4g N", t,
                vehicle.c_str(), free_force_norm, nn_cover, rho_max);
  return buf;
}

}  // namespace lyapunov
}  // namespace auvform
