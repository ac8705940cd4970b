#pragma once
// Templated implementation of controller/formation_controller.hpp (theory §§3–4),
// compiled once per registered scalar by formation_controller.cpp (explicit
// instantiation, common/scalar.hpp): include it nowhere else.

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "controller/formation_controller.hpp"

namespace auvform {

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
void FormationController::ForwardAdaptive(int i, const ReferenceSample& ref, const VecX<T>& y,
                                          const FleetLayout& layout, VehicleForward<T>* f,
                                          T* dstate) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const EstimateLayout l = Layout(i);
  const T* state = y.data() + (l.size() > 0 ? layout.ControllerOffset(i) : 0);
  AdaptiveTerms<T>& out = f->adaptive;
  if (l.nn) {
    const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
    out.xbar = BuildNnInput(f->s, x, ref.acceleration);
    // The theory §8 size N_h = 10 gets fixed-size matrices (unrolled, vectorised);
    // every other size runs the same code with dynamic sizes on bounded storage.
    // The rates right after the forward, while its hidden layer is at hand.
    auto rates = [&](const auto& nn) {
      if (dstate == nullptr) return;
      using Fwd = std::decay_t<decltype(nn)>;
      Eigen::Map<Eigen::Matrix<T, Fwd::kRowsW, 3>> dW(dstate + l.w_offset(), nn.nh + 1, 3);
      Eigen::Map<typename Fwd::VMatrix> dV(dstate + l.v_offset(), kNnInputs, nn.nh);
      CalcNnRates(cfg, nn, out.xbar, f->s.r, &dW, &dV, true);
    };
    if (cfg.hidden == 10) {
      f->nn10.emplace(cfg, state + l.w_offset(), state + l.v_offset(), out.xbar);
      out.nn_output = f->nn10->out;
      rates(*f->nn10);
    } else {
      f->nnd.emplace(cfg, state + l.w_offset(), state + l.v_offset(), out.xbar);
      out.nn_output = f->nnd->out;
      rates(*f->nnd);
    }
  }
  if (l.robust) {
    f->robust = EvalRobustTerm(cfg, state[l.rho_offset()], f->s.r);
    out.rho_hat = f->robust.rho_hat;
    out.tanh_r_eps = f->robust.tanh_r_eps;
    if (dstate != nullptr) dstate[l.rho_offset()] = CalcRobustRate(cfg, f->robust, f->s.r);
  }
}

template <class T>
AdaptiveTerms<T> FormationController::CalcAdaptiveTerms(int i, const ReferenceSample& ref,
                                                        const VecX<T>& y,
                                                        const FleetLayout& layout,
                                                        const VehicleSignals<T>& s) const {
  VehicleForward<T> f(s);
  ForwardAdaptive(i, ref, y, layout, &f, static_cast<T*>(nullptr));
  return f.adaptive;
}

template <class T>
Vec3<T> FormationController::CalcCompensation(int i, const ReferenceSample& ref, const VecX<T>& y,
                                              const FleetLayout& layout,
                                              const VehicleSignals<T>& s,
                                              const Torque<T>& leader_tau) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
  Vec3<T> acc;
  if (cfg.leader < 0) {
    acc = ref.acceleration.template cast<T>();
  } else {
    // ζ̈_d = ζ̈_j from the leader's measured state and applied torque, with no disturbance:
    // what the leader sends along (docs/theory.md §4.10).
    const int j = cfg.leader;
    const PlantState<T> xj = y.template segment<kPlantSize>(layout.PlantOffset(j));
    DisturbanceVec<T> none;
    for (int k = 0; k < 5; ++k) none[k] = T(0.0);
    const PlantState<T> xj_dot = CalcPlantDerivative(nominal_params(j), xj, leader_tau, none);
    acc = CalcFollowerTargetAcceleration(cfg, xj, xj_dot, leader_L_[static_cast<std::size_t>(i)]);
  }
  return CalcNominalForce(nominal_params(i), cfg, s, x, acc);
}

template <class T>
VehicleForward<T> FormationController::ForwardVehicle(int i, const ReferenceSample& ref,
                                                      const VecX<T>& y,
                                                      const FleetLayout& layout,
                                                      T* dstate) const {
  const VehicleControlConfig& cfg = vehicle(i);
  const EstimateLayout l = Layout(i);
  VehicleForward<T> f(CalcSignals(i, ref, y, layout));
  f.ref = ref;
  ForwardAdaptive(i, ref, y, layout, &f, dstate);
  VehicleSignals<T>& s = f.s;
  if (l.nn) {
    s.nn_output = f.adaptive.nn_output;
    s.tau_zeta_c += s.nn_output;
  }
  if (l.robust) {
    s.rho_hat = f.adaptive.rho_hat;
    for (int k = 0; k < 3; ++k) s.tau_zeta_c[k] -= s.rho_hat * f.adaptive.tanh_r_eps[k];
  }
  if (cfg.compensation) {
    if (cfg.leader >= 0) {
      auto leader = std::make_shared<VehicleForward<T>>(ForwardVehicle(cfg.leader, ref, y, layout));
      f.leader_tau_applied = Saturate(leader->s.tau_c, limits(cfg.leader));
      f.leader = std::move(leader);
    }
    s.compensation = CalcCompensation(i, ref, y, layout, s, f.leader_tau_applied);
    s.tau_zeta_c += s.compensation;
  }
  s.tau_c = CalcBodyTorque(s.T1, s.tau_zeta_c, cfg.L);
  return f;
}

template <class T>
Torque<T> FormationController::CalcVehicle(int i, double t, const VecX<T>& y,
                                           const FleetLayout& layout, VecX<T>* dy,
                                           VehicleProbe* probe) const {
  const ReferenceSample ref = EvalReference(config_.reference, t);
  const EstimateLayout l = Layout(i);
  T* dstate = (dy && l.size() > 0) ? dy->data() + layout.ControllerOffset(i) : nullptr;
  const VehicleForward<T> f = ForwardVehicle(i, ref, y, layout, dstate);
  const VehicleSignals<T>& s = f.s;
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
