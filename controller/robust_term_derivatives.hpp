#pragma once
/// @file
/// Vector–Jacobian product of the robust term −ρ̂ tanh(r/ϵ) and the ρ̂ law
/// (controller/robust_term.hpp, theory §4), beside the forward it transposes. Double only;
/// the branches (clamp, blocking) are those the forward took. Checked against forward-mode
/// AutoDiff (tests/controller/law_derivatives_test.cpp).

#include "controller/robust_term.hpp"

namespace auvform {

/// Given τ̄ (tau_bar, the adjoint of the term's force −ρ̂ tanh(r/ϵ)) and ρ̂̇'s adjoint
/// (rate_bar): adds to r's adjoint r_bar and to the stored ρ̂'s adjoint rho_bar.
inline void AddRobustTermVjp(const VehicleControlConfig& cfg, const RobustTermForward<double>& f,
                             const Eigen::Vector3d& r, const Eigen::Vector3d& tau_bar,
                             double rate_bar, Eigen::Vector3d* r_bar, double* rho_bar) {
  const Eigen::Vector3d& te = f.tanh_r_eps;
  double rho_hat_bar = -tau_bar.dot(te);
  Eigen::Vector3d te_bar = -f.rho_hat * tau_bar;
  const double rate = RobustRateUnblocked(cfg, f, r);
  if (RobustRateBlocked(cfg, f, rate) == Tribool::kFalse) {
    *r_bar += cfg.gamma_rho * rate_bar * te;
    te_bar += cfg.gamma_rho * rate_bar * r;
    rho_hat_bar -= cfg.gamma_rho * cfg.kappa_rho * rate_bar;
  }
  for (int k = 0; k < 3; ++k) (*r_bar)[k] += te_bar[k] * (1.0 - te[k] * te[k]) / cfg.epsilon;
  // The clamp passes ρ̂ through inside [0, ρ_M] (math::Clamp's branches).
  if (!(f.rho_raw > cfg.rho_max) && !(f.rho_raw < 0.0)) *rho_bar += rho_hat_bar;
}

}  // namespace auvform
