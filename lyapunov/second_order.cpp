#include "lyapunov/second_order.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "controller/formation_controller-inl.hpp"
#include "model/auv_dynamics.hpp"

namespace auvform {
namespace lyapunov {
namespace {

/// J̇ν + δ̇ = Ṫ₁g + T₁[0, v̇, ẇ]ᵀ (theory §2).
template <class T>
Vec3<T> CalcAccelerationBias(const Mat3<T>& T1, const PlantState<T>& x, const T& v_dot,
                             const T& w_dot, double L) {
  return CalcOutputAccelerationBias(T1, CalcBodyAngularVelocity(x), CalcOutputBodyVelocity(x, L),
                                    v_dot, w_dot);
}

/// Rotation of a yaw-frame offset: R_z(ψ)Δᵇ.
template <class T>
Vec3<T> RotateYaw(const T& psi, const Eigen::Vector3d& d) {
  const T c = math::cos(psi), s = math::sin(psi);
  return Vec3<T>(c * T(d[0]) - s * T(d[1]), s * T(d[0]) + c * T(d[1]), T(d[2]));
}

/// ζ̈ = T₁ B_L ν̇ + J̇ν + δ̇ of an output point (theory §2), over the scalar T.
template <class T>
Vec3<T> OutputAcceleration(const PlantState<T>& x, const PlantState<T>& x_dot, double L) {
  const Mat3<T> T1 = CalcRotationT1(x[plant::kTheta], x[plant::kPsi]);
  // B_L ν̇ = [u̇, L ṙ, −L q̇]ᵀ (theory §2).
  const Vec3<T> bl_nu_dot(x_dot[plant::kU], T(L) * x_dot[plant::kR], -T(L) * x_dot[plant::kQ]);
  return T1 * bl_nu_dot + CalcAccelerationBias(T1, x, x_dot[plant::kV], x_dot[plant::kW], L);
}

/// ζ̈_d of a follower from its leader's state and derivative: the leader's ζ̈_j, plus
/// with a rotating offset Δ(t) = R_z(ψ_j)Δᵇ its Δ̈ = ψ̈_j S R_zΔᵇ + ψ̇_j² S² R_zΔᵇ, with
/// ψ̇ = r/cθ and ψ̈ = ṙ/cθ + r q sθ/cθ² (theory §1, §3).
template <class T>
Vec3<T> FollowerTargetAcceleration(const VehicleControlConfig& cfg, const PlantState<T>& xj,
                                   const PlantState<T>& xj_dot, double leader_L) {
  Vec3<T> acc = OutputAcceleration(xj, xj_dot, leader_L);
  if (!cfg.rotating_offset) return acc;
  const T ct = math::cos(xj[plant::kTheta]), st = math::sin(xj[plant::kTheta]);
  const T yaw_rate = xj[plant::kR] / ct;
  const T yaw_acc = xj_dot[plant::kR] / ct + xj[plant::kR] * xj_dot[plant::kTheta] * st / (ct * ct);
  const Vec3<T> rot = RotateYaw(xj[plant::kPsi], cfg.offset);
  const Vec3<T> s_rot(-rot[1], rot[0], T(0.0));
  const Vec3<T> s2_rot(-rot[0], -rot[1], T(0.0));
  return acc + (yaw_acc * s_rot + yaw_rate * yaw_rate * s2_rot);  // the sum as before, to the bit
}

}  // namespace

Eigen::Vector3d CalcOutputAcceleration(const PlantState<double>& x,
                                       const PlantState<double>& x_dot, double L) {
  return OutputAcceleration(x, x_dot, L);
}

Eigen::Vector3d CalcTargetAcceleration(const FormationController& ctl, int i,
                                       const ReferenceSample& ref, const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& y_dot, const FleetLayout& layout) {
  const VehicleControlConfig& cfg = ctl.vehicle(i);
  if (cfg.leader < 0) return ref.acceleration;
  const int j = cfg.leader;
  const PlantState<double> xj = y.segment<kPlantSize>(layout.PlantOffset(j));
  const PlantState<double> xj_dot = y_dot.segment<kPlantSize>(layout.PlantOffset(j));
  return FollowerTargetAcceleration(cfg, xj, xj_dot, ctl.vehicle(j).L);
}

template <class T>
SecondOrderTerms<T> CalcSecondOrderTerms(const AuvParams<double>& p, const VehicleControlConfig& cfg,
                                         const VehicleSignals<T>& s, const PlantState<T>& x,
                                         const T& v_dot, const T& w_dot,
                                         const DisturbanceVec<T>& tau_w,
                                         const Vec3<T>& target_acceleration) {
  using namespace plant;
  const double L = cfg.L;
  const T &u = x[kU], &v = x[kV], &w = x[kW], &q = x[kQ], &r = x[kR];
  const T m11(p.m11), m22(p.m22), m33(p.m33);
  // Paper eq. (6) in the order ν = [u, q, r] (theory §1).
  const Torque<T> coriolis(-m22 * v * r + m33 * w * q, -(m33 - m11) * u * w, -(m11 - m22) * u * v);
  const Torque<T> damping(Damping(T(p.d11), T(p.d11q), u), Damping(T(p.d55), T(p.d55q), q),
                          Damping(T(p.d66), T(p.d66q), r));
  const Torque<T> gravity(T(0.0), T(p.rho_g_nabla_gml) * math::sin(x[kTheta]), T(0.0));
  const Torque<T> tau_w1(tau_w[0], tau_w[3], tau_w[4]);
  const Vec3<T> lambda_m = CalcLambdaM<T>(p, L);
  const Vec3<T> omega = CalcBodyAngularVelocity(x);
  SecondOrderTerms<T> m;
  m.M = CalcInertiaM(s.T1, lambda_m);
  m.M_dot = CalcInertiaMDot(s.T1, lambda_m, omega);
  const Vec3<T> bias = CalcAccelerationBias(s.T1, x, v_dot, w_dot, L);
  // h = J⁻ᵀ(C₁ν + D₁ν + G₁ + τ_w1) − M(J̇ν + δ̇) − ½Ṁζ̇ (theory §3).
  m.h = CalcOutputForce(s.T1, Torque<T>(coriolis + damping + gravity + tau_w1), L) - m.M * bias -
        T(0.5) * m.M_dot * s.zeta_dot;
  // F = h + ½Ṁ(ζ̇_d − Λs(e)) + Mζ̈_d − MΛs′(e)ė, s′ = 1 − tanh² (theory §3).
  Vec3<T> lambda_s, lambda_ds_edot;
  for (int k = 0; k < 3; ++k) {
    const T lambda(cfg.lambda[k]);
    lambda_s[k] = lambda * s.tanh_e[k];
    lambda_ds_edot[k] = lambda * (T(1.0) - s.tanh_e[k] * s.tanh_e[k]) * s.e_dot[k];
  }
  m.F = m.h + T(0.5) * m.M_dot * (s.target.velocity - lambda_s) + m.M * target_acceleration -
        m.M * lambda_ds_edot;
  return m;
}

SecondOrderModel CalcSecondOrderModel(const AuvParams<double>& p, const VehicleControlConfig& cfg,
                                      const VehicleSignals<double>& s,
                                      const PlantState<double>& x,
                                      const PlantState<double>& x_dot,
                                      const DisturbanceVec<double>& tau_w,
                                      const Eigen::Vector3d& target_acceleration) {
  return CalcSecondOrderTerms<double>(p, cfg, s, x, x_dot[plant::kV], x_dot[plant::kW], tau_w,
                                      target_acceleration);
}

template <class T>
Vec3<T> CalcFreeForceOnReference(const FormationController& controller, int i,
                                 const ReferenceSample& ref, const VecX<T>& y,
                                 const FleetLayout& layout, const AuvParams<double>& params) {
  const VehicleControlConfig& cfg = controller.vehicle(i);
  if (cfg.leader >= 0) {
    throw std::invalid_argument("F_free from the state alone: vehicle " + std::to_string(i) +
                                " follows a leader, whose applied force enters its F");
  }
  const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
  const VehicleSignals<T> s = controller.CalcSignals<T>(i, ref, y, layout);
  // v̇ and ẇ do not depend on the torque (theory §1.3): any τ gives the same two rows.
  const DisturbanceVec<T> none = DisturbanceVec<T>::Constant(T(0.0));
  const Torque<T> no_torque = Torque<T>::Constant(T(0.0));
  const PlantState<T> x_dot = CalcPlantDerivative(params, x, no_torque, none);
  const Vec3<T> acc(T(ref.acceleration[0]), T(ref.acceleration[1]), T(ref.acceleration[2]));
  return CalcSecondOrderTerms<T>(params, cfg, s, x, x_dot[plant::kV], x_dot[plant::kW], none, acc).F;
}

template <class T>
Vec3<T> CalcFollowerFreeForceWithoutLeaderTorque(const FormationController& controller, int i,
                                                 const ReferenceSample& ref, const VecX<T>& y,
                                                 const FleetLayout& layout, const AuvParams<double>& params,
                                                 const AuvParams<double>& leader_params) {
  const VehicleControlConfig& cfg = controller.vehicle(i);
  if (cfg.leader < 0) {
    throw std::invalid_argument("F_free without the leader's torque: vehicle " + std::to_string(i) +
                                " tracks the reference (use CalcFreeForceOnReference)");
  }
  const int j = cfg.leader;
  const DisturbanceVec<T> none = DisturbanceVec<T>::Constant(T(0.0));
  const Torque<T> no_torque = Torque<T>::Constant(T(0.0));
  const PlantState<T> x = y.template segment<kPlantSize>(layout.PlantOffset(i));
  const PlantState<T> xj = y.template segment<kPlantSize>(layout.PlantOffset(j));
  // The follower's v̇, ẇ do not depend on its torque; the leader's ν̇ is taken at τ_j = 0.
  const PlantState<T> x_dot = CalcPlantDerivative(params, x, no_torque, none);
  const PlantState<T> xj_dot = CalcPlantDerivative(leader_params, xj, no_torque, none);
  const Vec3<T> acc = FollowerTargetAcceleration(cfg, xj, xj_dot, controller.vehicle(j).L);
  const VehicleSignals<T> s = controller.CalcSignals<T>(i, ref, y, layout);
  return CalcSecondOrderTerms<T>(params, cfg, s, x, x_dot[plant::kV], x_dot[plant::kW], none, acc).F;
}

#define AUVFORM_INSTANTIATE_FREE_FORCE(T)                                                        \
  template SecondOrderTerms<T> CalcSecondOrderTerms<T>(                                         \
      const AuvParams<double>&, const VehicleControlConfig&, const VehicleSignals<T>&,          \
      const PlantState<T>&, const T&, const T&, const DisturbanceVec<T>&, const Vec3<T>&);      \
  template Vec3<T> CalcFreeForceOnReference<T>(const FormationController&, int,                 \
                                               const ReferenceSample&, const VecX<T>&,          \
                                               const FleetLayout&, const AuvParams<double>&);  \
  template Vec3<T> CalcFollowerFreeForceWithoutLeaderTorque<T>(                                  \
      const FormationController&, int, const ReferenceSample&, const VecX<T>&, const FleetLayout&, \
      const AuvParams<double>&, const AuvParams<double>&);
AUVFORM_INSTANTIATE_FREE_FORCE(double)
AUVFORM_INSTANTIATE_FREE_FORCE(Interval)
AUVFORM_INSTANTIATE_FREE_FORCE(ArbInterval)
#undef AUVFORM_INSTANTIATE_FREE_FORCE

Eigen::Vector3d CalcDisturbanceForce(const AuvParams<double>& p, double L,
                                     const Eigen::Matrix3d& T1,
                                     const DisturbanceVec<double>& d) {
  const double l2 = L * L;
  return T1 * Eigen::Vector3d(d[0], d[4] / L + p.m66 * d[1] / (l2 * p.m22),
                              -d[3] / L + p.m55 * d[2] / (l2 * p.m33));
}

std::vector<Eigen::Vector3d> CalcDisturbancePartsOfF(
    const std::vector<AuvParams<double>>& params, const std::vector<VehicleControlConfig>& vehicles,
    const std::vector<PlantState<double>>& x, const std::vector<DisturbanceVec<double>>& tau_w) {
  const std::size_t n = vehicles.size();
  std::vector<Eigen::Matrix3d> T1(n);
  std::vector<Eigen::Vector3d> lambda_m(n), own(n);
  for (std::size_t i = 0; i < n; ++i) {
    T1[i] = CalcRotationT1(x[i][plant::kTheta], x[i][plant::kPsi]);
    lambda_m[i] = CalcLambdaM<double>(params[i], vehicles[i].L);
    own[i] = CalcDisturbanceForce(params[i], vehicles[i].L, T1[i], tau_w[i]);
  }
  std::vector<Eigen::Vector3d> parts(n);
  for (std::size_t i = 0; i < n; ++i) {
    parts[i] = own[i];
    if (vehicles[i].leader < 0) continue;
    const auto j = static_cast<std::size_t>(vehicles[i].leader);
    const Eigen::Matrix3d M_i = CalcInertiaM(T1[i], lambda_m[i]);
    // M_j⁻¹ = T₁,j Λ_M,j⁻¹ T₁,jᵀ (T₁ orthonormal, theory §2).
    const Eigen::Vector3d leader_acc =
        T1[j] * (T1[j].transpose() * own[j]).cwiseQuotient(lambda_m[j]);
    parts[i] -= M_i * leader_acc;
    if (vehicles[i].rotating_offset) {
      // The plant has m66 ṙ = … − τ_wr (model/auv_dynamics.hpp), so ψ̈_j carries −τ_wr,j/(m66 cθ_j).
      const double yaw_acc = -tau_w[j][4] / (params[j].m66 * std::cos(x[j][plant::kTheta]));
      const Eigen::Vector3d rot = RotateYaw(x[j][plant::kPsi], vehicles[i].offset);
      parts[i] += M_i * (yaw_acc * Eigen::Vector3d(-rot[1], rot[0], 0.0));
    }
  }
  return parts;
}

}  // namespace lyapunov
}  // namespace auvform
