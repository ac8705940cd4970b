#pragma once
/// @file
/// The robust term of the law, −ρ̂ tanh(r/ϵ), and the ρ̂ law of theory §4 as forward
/// functions that keep what their derivative needs. Templated over the scalar;
/// FormationController composes them and controller/robust_term_derivatives.hpp holds the
/// vector–Jacobian product.

#include "common/math.hpp"
#include "controller/formation_config.hpp"
#include "model/auv_state.hpp"

namespace auvform {

/// The forward robust term of one vehicle at (ρ̂, r).
template <class T>
struct RobustTermForward {
  T rho_raw{0.0};                       ///< ρ̂ as stored in the controller state [N]
  T rho_hat{0.0};                       ///< clamp(ρ̂, 0, ρ_M), as the law uses it [N]
  Vec3<T> tanh_r_eps{Vec3<T>::Zero()};  ///< tanh(r/ϵ), componentwise
};

/// Evaluates ρ̂'s clamp and tanh(r/ϵ) (theory §4); the term is −rho_hat · tanh_r_eps.
template <class T>
RobustTermForward<T> EvalRobustTerm(const VehicleControlConfig& cfg, const T& rho_state,
                                    const Vec3<T>& r) {
  RobustTermForward<T> f;
  f.rho_raw = rho_state;
  f.rho_hat = math::Clamp(rho_state, 0.0, cfg.rho_max);
  for (int k = 0; k < 3; ++k) f.tanh_r_eps[k] = math::tanh(r[k] / T(cfg.epsilon));
  return f;
}

/// The unblocked ρ̂ rate γ [rᵀ tanh(r/ϵ) − κ_ρ ρ̂] of theory §4.
template <class T>
T RobustRateUnblocked(const VehicleControlConfig& cfg, const RobustTermForward<T>& f,
                      const Vec3<T>& r) {
  const T rt = r.dot(f.tanh_r_eps);
  return T(cfg.gamma_rho) * (rt - T(cfg.kappa_rho) * f.rho_hat);
}

/// Whether the ρ̂ law is blocked: the rate would take ρ̂ out of [0, ρ_M].
template <class T>
Tribool RobustRateBlocked(const VehicleControlConfig& cfg, const RobustTermForward<T>& f,
                          const T& rate) {
  const Tribool up_blocked = math::GreaterEqual(f.rho_raw, T(cfg.rho_max)) &&
                             math::Greater(rate, T(0.0));
  const Tribool down_blocked = math::GreaterEqual(T(0.0), f.rho_raw) &&
                               math::Greater(T(0.0), rate);
  return up_blocked || down_blocked;
}

/// ρ̂̇ = γ [rᵀ tanh(r/ϵ) − κ_ρ ρ̂], zero when it would leave [0, ρ_M] (theory §4).
template <class T>
T CalcRobustRate(const VehicleControlConfig& cfg, const RobustTermForward<T>& f,
                 const Vec3<T>& r) {
  const T rate = RobustRateUnblocked(cfg, f, r);
  return math::Select(RobustRateBlocked(cfg, f, rate), T(0.0), rate);
}

}  // namespace auvform
