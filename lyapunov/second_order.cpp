#include "lyapunov/second_order.hpp"

#include <cmath>

#include "model/auv_dynamics.hpp"

namespace auvform {
namespace lyapunov {
namespace {

/// J̇ν + δ̇ = Ṫ₁g + T₁[0, v̇, ẇ]ᵀ (theory §2).
Eigen::Vector3d CalcAccelerationBias(const Eigen::Matrix3d& T1, const PlantState<double>& x,
                                     const PlantState<double>& x_dot, double L) {
  const Eigen::Vector3d omega = CalcBodyAngularVelocity(x);
  const Eigen::Vector3d g = CalcOutputBodyVelocity(x, L);
  return T1 * (CrossMatrix(omega) * g +
               Eigen::Vector3d(0.0, x_dot[plant::kV], x_dot[plant::kW]));
}

/// Rotation of a yaw-frame offset: R_z(ψ)Δᵇ.
Eigen::Vector3d RotateYaw(double psi, const Eigen::Vector3d& d) {
  const double c = std::cos(psi), s = std::sin(psi);
  return {c * d[0] - s * d[1], s * d[0] + c * d[1], d[2]};
}

}  // namespace

Eigen::Vector3d CalcOutputAcceleration(const PlantState<double>& x,
                                       const PlantState<double>& x_dot, double L) {
  const Eigen::Matrix3d T1 = CalcRotationT1(x[plant::kTheta], x[plant::kPsi]);
  // B_L ν̇ = [u̇, L ṙ, −L q̇]ᵀ (theory §2).
  const Eigen::Vector3d bl_nu_dot(x_dot[plant::kU], L * x_dot[plant::kR], -L * x_dot[plant::kQ]);
  return T1 * bl_nu_dot + CalcAccelerationBias(T1, x, x_dot, L);
}

Eigen::Vector3d CalcTargetAcceleration(const FormationController& ctl, int i,
                                       const ReferenceSample& ref, const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& y_dot, const FleetLayout& layout) {
  const VehicleControlConfig& cfg = ctl.vehicle(i);
  if (cfg.leader < 0) return ref.acceleration;
  const int j = cfg.leader;
  const PlantState<double> xj = y.segment<kPlantSize>(layout.PlantOffset(j));
  const PlantState<double> xj_dot = y_dot.segment<kPlantSize>(layout.PlantOffset(j));
  Eigen::Vector3d acc = CalcOutputAcceleration(xj, xj_dot, ctl.vehicle(j).L);
  if (!cfg.rotating_offset) return acc;
  // Δ(t) = R_z(ψ_j)Δᵇ: Δ̈ = ψ̈_j S R_zΔᵇ + ψ̇_j² S² R_zΔᵇ, with ψ̇ = r/cθ and
  // ψ̈ = ṙ/cθ + r q sθ/cθ² (theory §1, §3).
  const double ct = std::cos(xj[plant::kTheta]), st = std::sin(xj[plant::kTheta]);
  const double yaw_rate = xj[plant::kR] / ct;
  const double yaw_acc = xj_dot[plant::kR] / ct + xj[plant::kR] * xj_dot[plant::kTheta] * st / (ct * ct);
  const Eigen::Vector3d rot = RotateYaw(xj[plant::kPsi], cfg.offset);
  const Eigen::Vector3d s_rot(-rot[1], rot[0], 0.0);
  const Eigen::Vector3d s2_rot(-rot[0], -rot[1], 0.0);
  acc += yaw_acc * s_rot + yaw_rate * yaw_rate * s2_rot;
  return acc;
}

SecondOrderModel CalcSecondOrderModel(const AuvParams<double>& p, const VehicleControlConfig& cfg,
                                      const VehicleSignals<double>& s,
                                      const PlantState<double>& x,
                                      const PlantState<double>& x_dot,
                                      const DisturbanceVec<double>& tau_w,
                                      const Eigen::Vector3d& target_acceleration) {
  using namespace plant;
  const double L = cfg.L;
  const double u = x[kU], v = x[kV], w = x[kW], q = x[kQ], r = x[kR];
  // Paper eq. (6) in the order ν = [u, q, r] (theory §1).
  const Torque<double> coriolis(-p.m22 * v * r + p.m33 * w * q, -(p.m33 - p.m11) * u * w,
                                -(p.m11 - p.m22) * u * v);
  const Torque<double> damping(Damping(p.d11, p.d11q, u), Damping(p.d55, p.d55q, q),
                               Damping(p.d66, p.d66q, r));
  const Torque<double> gravity(0.0, p.rho_g_nabla_gml * std::sin(x[kTheta]), 0.0);
  const Torque<double> tau_w1(tau_w[0], tau_w[3], tau_w[4]);
  const Eigen::Vector3d lambda_m = CalcLambdaM<double>(p, L);
  const Eigen::Vector3d omega = CalcBodyAngularVelocity(x);
  SecondOrderModel m;
  m.M = CalcInertiaM(s.T1, lambda_m);
  m.M_dot = CalcInertiaMDot(s.T1, lambda_m, omega);
  const Eigen::Vector3d bias = CalcAccelerationBias(s.T1, x, x_dot, L);
  // h = J⁻ᵀ(C₁ν + D₁ν + G₁ + τ_w1) − M(J̇ν + δ̇) − ½Ṁζ̇ (theory §3).
  m.h = CalcOutputForce(s.T1, Torque<double>(coriolis + damping + gravity + tau_w1), L) -
        m.M * bias - 0.5 * m.M_dot * s.zeta_dot;
  // F = h + ½Ṁ(ζ̇_d − Λs(e)) + Mζ̈_d − MΛs′(e)ė, s′ = 1 − tanh² (theory §3).
  const Eigen::Vector3d lambda_s = cfg.lambda.cwiseProduct(s.tanh_e);
  Eigen::Vector3d lambda_ds_edot;
  for (int k = 0; k < 3; ++k) {
    lambda_ds_edot[k] = cfg.lambda[k] * (1.0 - s.tanh_e[k] * s.tanh_e[k]) * s.e_dot[k];
  }
  m.F = m.h + 0.5 * m.M_dot * (s.target.velocity - lambda_s) + m.M * target_acceleration -
        m.M * lambda_ds_edot;
  return m;
}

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
