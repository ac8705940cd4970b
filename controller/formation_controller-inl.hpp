#pragma once
// Templated implementation of controller/formation_controller.hpp (theory §§3–4),
// compiled once per registered scalar by formation_controller.cpp (explicit
// instantiation, common/scalar.hpp): include it nowhere else.

#include <algorithm>
#include <cmath>

#include "controller/formation_controller.hpp"

namespace auvform {

template <class T>
T BallScale(const T& norm2, double max) {
  if constexpr (math::IsInterval<T>::value) {
    // min(1, max/√n) is decreasing in n: enclose it from the ends of n.
    const double m2 = max * max;
    auto at = [&](double n) { return n <= m2 ? Interval(1.0) : Interval(max) / sqrt(Interval(n)); };
    return Hull(at(norm2.lower()), at(norm2.upper()));
  } else {
    if (math::Value(norm2) <= max * max) return T(1.0);
    return T(max) / math::sqrt(norm2);
  }
}

template <class T>
void RescaleToBall(T* a, int n, double max) {
  Eigen::Map<Eigen::Matrix<T, Eigen::Dynamic, 1>> v(a, n);
  const T norm2 = v.squaredNorm();
  if (math::Value(norm2) <= max * max) return;
  const T factor = T(max) / math::sqrt(norm2);
  v *= factor;
}

template <class T>
void FormationController::ProjectEstimates(int i, T* state) const {
  const VehicleControlConfig& v = vehicle(i);
  const EstimateLayout l = Layout(i);
  if (l.nn) {
    RescaleToBall(state + l.w_offset(), l.w_size(), v.w_max);
    RescaleToBall(state + l.v_offset(), l.v_size(), v.v_max);
  }
  if (l.robust) {
    T& rho = state[l.rho_offset()];
    rho = math::Clamp(rho, 0.0, v.rho_max);
  }
}

template <class T>
Eigen::Matrix<T, kNnInputs, 1> BuildNnInput(const VehicleSignals<T>& s, const PlantState<T>& x,
                                            const Eigen::Vector3d& a_ff) {
  Eigen::Matrix<T, kNnInputs, 1> xbar;
  xbar[0] = T(1.0);
  for (int k = 0; k < 3; ++k) {
    xbar[1 + k] = s.tanh_e[k];
    xbar[4 + k] = s.e_dot[k];
    xbar[7 + k] = s.target.velocity[k];
    xbar[10 + k] = T(a_ff[k]);
  }
  xbar[13] = -s.T1(2, 0);  // sθ
  xbar[14] = s.T1(2, 2);   // cθ
  xbar[15] = -s.T1(0, 1);  // sψ
  xbar[16] = s.T1(1, 1);   // cψ
  for (int k = 0; k < 5; ++k) xbar[17 + k] = x[plant::kU + k];
  return xbar;
}

template <class T>
FormationTarget<T> FormationController::CalcTarget(int i, const ReferenceSample& ref,
                                                   const VecX<T>& y,
                                                   const FleetLayout& layout) const {
  const VehicleControlConfig& cfg = vehicle(i);
  if (cfg.leader < 0) {
    return {(ref.position + cfg.offset).template cast<T>(), ref.velocity.template cast<T>()};
  }
  const PlantState<T> xj = y.template segment<kPlantSize>(layout.PlantOffset(cfg.leader));
  const double Lj = leader_L_[static_cast<std::size_t>(i)];
  const Mat3<T> T1j = CalcRotationT1(xj[plant::kTheta], xj[plant::kPsi]);
  FormationTarget<T> target{CalcOutputPoint(T1j, xj, Lj), CalcOutputVelocity(T1j, xj, Lj)};
  if (!cfg.rotating_offset) {
    target.position += cfg.offset.template cast<T>();
    return target;
  }
  // Rotating offset Δ(t) = R_z(ψ_j) Δᵇ, Δ̇ = (r_j / cθ_j) R_z(ψ_j) S Δᵇ (theory §3);
  // cψ = T₁(1,1), sψ = −T₁(0,1), cθ = T₁(2,2).
  const T& cp = T1j(1, 1);
  const T sp = -T1j(0, 1);
  const Vec3<T> d = cfg.offset.template cast<T>();
  const Vec3<T> rot(cp * d[0] - sp * d[1], sp * d[0] + cp * d[1], d[2]);
  const T yaw_rate = xj[plant::kR] / T1j(2, 2);
  target.position += rot;
  target.velocity += Vec3<T>(-rot[1] * yaw_rate, rot[0] * yaw_rate, T(0.0));
  return target;
}

template <class T>
VehicleSignals<T> FormationController::CalcSignals(int i, const ReferenceSample& ref,
                                                   const VecX<T>& y,
                                                   const FleetLayout& layout) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
  VehicleSignals<T> s;
  s.T1 = CalcRotationT1(x[plant::kTheta], x[plant::kPsi]);
  s.zeta = CalcOutputPoint(s.T1, x, cfg.L);
  s.zeta_dot = CalcOutputVelocity(s.T1, x, cfg.L);
  s.target = CalcTarget(i, ref, y, layout);
  // Errors of theory §3 with s = tanh at unit scale.
  s.e = s.zeta - s.target.position;
  s.e_dot = s.zeta_dot - s.target.velocity;
  for (int k = 0; k < 3; ++k) {
    s.tanh_e[k] = math::tanh(s.e[k]);
    s.r[k] = s.e_dot[k] + T(cfg.lambda[k]) * s.tanh_e[k];
    s.tanh_r[k] = math::tanh(s.r[k]);
  }
  // τ_ζ,c without the adaptive terms (theory §4); the NN and robust terms are added by
  // CalcVehicle, which owns the estimates.
  for (int k = 0; k < 3; ++k) {
    s.tau_zeta_c[k] = -T(cfg.kp[k]) * s.tanh_e[k] - T(cfg.kd[k]) * s.tanh_r[k];
  }
  return s;
}

template <class T>
Vec3<T> FormationController::CalcNnTerm(int i, const T* state,
                                        const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                                        const Vec3<T>& r, T* dstate) const {
  // The theory §8 size N_h = 10 gets fixed-size matrices (unrolled, vectorised);
  // every other size runs the same code with dynamic sizes on bounded storage.
  if (vehicle(i).hidden == 10) return CalcNnTermSized<T, 10>(i, state, xbar, r, dstate);
  return CalcNnTermSized<T, Eigen::Dynamic>(i, state, xbar, r, dstate);
}

template <class T, int NH>
Vec3<T> FormationController::CalcNnTermSized(int i, const T* state,
                                             const Eigen::Matrix<T, kNnInputs, 1>& xbar,
                                             const Vec3<T>& r, T* dstate) const {
  constexpr int kRowsW = NH == Eigen::Dynamic ? Eigen::Dynamic : NH + 1;
  constexpr int kMaxRowsW = NH == Eigen::Dynamic ? kMaxHidden + 1 : NH + 1;
  constexpr int kMaxNh = NH == Eigen::Dynamic ? kMaxHidden : NH;
  using HiddenVec = Eigen::Matrix<T, NH, 1, 0, kMaxNh, 1>;
  using HiddenBarVec = Eigen::Matrix<T, kRowsW, 1, 0, kMaxRowsW, 1>;
  using WMap = Eigen::Map<const Eigen::Matrix<T, kRowsW, 3>>;
  using VMap = Eigen::Map<const Eigen::Matrix<T, kNnInputs, NH>>;
  const VehicleControlConfig& cfg = vehicle(i);
  const int nh = cfg.hidden;
  const EstimateLayout l = Layout(i);
  const WMap W(state + l.w_offset(), nh + 1, 3);  // Ŵ, (N_h+1)×3
  const VMap V(state + l.v_offset(), kNnInputs, nh);  // V̂, n_x×N_h
  // Clamp both estimates to their balls for this evaluation (theory §4).
  const T w2 = W.squaredNorm();
  const T v2 = V.squaredNorm();
  const T sw = BallScale(w2, cfg.w_max);
  const T sv = BallScale(v2, cfg.v_max);
  HiddenVec z(nh), dsigma(nh);
  HiddenBarVec sigma_bar(nh + 1);
  EvalHiddenLayer(V, sv, xbar, &z, &sigma_bar, &dsigma);
  const Vec3<T> out = sw * (W.transpose() * sigma_bar);
  if (dstate == nullptr) return out;
  // Ŵ law: Y_W = −γ_W [(σ̄ − σ̂′V̂ᵀx̄) rᵀ + κ_W Ŵ]; V̂ law: Y_V = −γ_V [x̄ rᵀŴᵀσ̂′ + κ_V V̂].
  HiddenBarVec a(nh + 1);
  HiddenVec b(nh);
  a[0] = T(1.0);
  a.tail(nh) = sigma_bar.tail(nh) - dsigma.cwiseProduct(z);
  b = sw * (W.bottomRows(nh) * r).cwiseProduct(dsigma);  // σ̂′ᵀ Ŵ r
  Eigen::Map<Eigen::Matrix<T, kRowsW, 3>> dW(dstate + l.w_offset(), nh + 1, 3);
  Eigen::Map<Eigen::Matrix<T, kNnInputs, NH>> dV(dstate + l.v_offset(), kNnInputs, nh);
  // Leakage plus the rank-one term, one pass per coefficient (the outer product lazily, no
  // temporary): the same roundings as the leakage first and the rank-one term added after.
  const HiddenBarVec ga = T(-cfg.gamma_w) * a;
  const HiddenVec gb = T(-cfg.gamma_v) * b;
  dW.noalias() = (T(-cfg.gamma_w * cfg.kappa_w) * sw) * W + ga.lazyProduct(r.transpose());
  dV.noalias() = (T(-cfg.gamma_v * cfg.kappa_v) * sv) * V + xbar.lazyProduct(gb.transpose());
  // Proj(Â, Y; A_M): remove the outward component on or past the boundary (theory §4).
  // The direction of Â is that of the clamped estimate, so tr(ÂᵀY)/‖Â‖² Â is the same.
  auto project = [](auto& dA, const auto& A, const T& norm2, double max) {
    const Tribool outside = math::GreaterEqual(norm2, T(max * max));
    if (outside == Tribool::kFalse) return;  // inside the ball: Y unchanged, skip tr(ÂᵀY)
    const T tr = A.cwiseProduct(dA).sum();
    const Tribool on_boundary = outside && math::Greater(tr, T(0.0));
    if (on_boundary == Tribool::kFalse) return;
    const T f = tr / norm2;
    for (Eigen::Index k = 0; k < dA.size(); ++k) {
      const T projected = dA.data()[k] - f * A.data()[k];
      dA.data()[k] = math::Select<T>(on_boundary, projected, dA.data()[k]);
    }
  };
  project(dW, W, w2, cfg.w_max);
  project(dV, V, v2, cfg.v_max);
  return out;
}

template <class T>
T FormationController::CalcRobustRate(int i, const T& rho_used, const T& rho_raw,
                                      const Vec3<T>& r, const Vec3<T>& tanh_r_eps) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const T rt = r.dot(tanh_r_eps);
  // ρ̂̇ = γ [rᵀ tanh(r/ϵ) − κ_ρ ρ̂], zero when it would leave [0, ρ_M] (theory §4).
  const T rate = T(cfg.gamma_rho) * (rt - T(cfg.kappa_rho) * rho_used);
  const Tribool up_blocked = math::GreaterEqual(rho_raw, T(cfg.rho_max)) &&
                             math::Greater(rate, T(0.0));
  const Tribool down_blocked = math::GreaterEqual(T(0.0), rho_raw) &&
                               math::Greater(T(0.0), rate);
  return math::Select(up_blocked || down_blocked, T(0.0), rate);
}

template <class T>
AdaptiveTerms<T> FormationController::CalcAdaptive(int i, const ReferenceSample& ref,
                                                   const VecX<T>& y, const FleetLayout& layout,
                                                   const VehicleSignals<T>& s,
                                                   T* dstate) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const EstimateLayout l = Layout(i);
  const T* state = y.data() + (l.size() > 0 ? layout.ControllerOffset(i) : 0);
  AdaptiveTerms<T> out;
  if (l.nn) {
    const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
    out.xbar = BuildNnInput(s, x, ref.acceleration);
    out.nn_output = CalcNnTerm(i, state, out.xbar, s.r, dstate);
  }
  if (l.robust) {
    const int off = l.rho_offset();
    out.rho_hat = math::Clamp(state[off], 0.0, cfg.rho_max);
    for (int k = 0; k < 3; ++k) out.tanh_r_eps[k] = math::tanh(s.r[k] / T(cfg.epsilon));
    if (dstate) dstate[off] = CalcRobustRate(i, out.rho_hat, state[off], s.r, out.tanh_r_eps);
  }
  return out;
}

template <class T>
AdaptiveTerms<T> FormationController::CalcAdaptiveTerms(int i, const ReferenceSample& ref,
                                                        const VecX<T>& y,
                                                        const FleetLayout& layout,
                                                        const VehicleSignals<T>& s) const {
  return CalcAdaptive<T>(i, ref, y, layout, s, nullptr);
}

template <class T>
Torque<T> FormationController::CalcVehicle(int i, double t, const VecX<T>& y,
                                           const FleetLayout& layout, VecX<T>* dy,
                                           VehicleProbe* probe) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const ReferenceSample ref = EvalReference(config_.reference, t);
  VehicleSignals<T> s = CalcSignals(i, ref, y, layout);
  const EstimateLayout l = Layout(i);
  T* dstate = (dy && l.size() > 0) ? dy->data() + layout.ControllerOffset(i) : nullptr;
  const AdaptiveTerms<T> adaptive = CalcAdaptive(i, ref, y, layout, s, dstate);
  if (l.nn) {
    s.nn_output = adaptive.nn_output;
    s.tau_zeta_c += s.nn_output;
  }
  if (l.robust) {
    s.rho_hat = adaptive.rho_hat;
    for (int k = 0; k < 3; ++k) s.tau_zeta_c[k] -= s.rho_hat * adaptive.tanh_r_eps[k];
  }
  s.tau_c = CalcBodyTorque(s.T1, s.tau_zeta_c, cfg.L);
  if (probe) {
    for (int k = 0; k < 3; ++k) {
      probe->zeta[k] = math::Value(s.zeta[k]);
      probe->zeta_d[k] = math::Value(s.target.position[k]);
      probe->error[k] = math::Value(s.e[k]);
      probe->filtered_error[k] = math::Value(s.r[k]);
    }
    probe->rho_hat = math::Value(s.rho_hat);
    probe->w_norm = probe->v_norm = 0.0;
    if (l.nn) {
      const T* state = y.data() + layout.ControllerOffset(i);
      double w2 = 0.0, v2 = 0.0;
      for (int k = 0; k < l.w_size(); ++k) w2 += math::Square(math::Value(state[l.w_offset() + k]));
      for (int k = 0; k < l.v_size(); ++k) v2 += math::Square(math::Value(state[l.v_offset() + k]));
      probe->w_norm = std::sqrt(w2);
      probe->v_norm = std::sqrt(v2);
    }
  }
  return s.tau_c;
}

}  // namespace auvform
