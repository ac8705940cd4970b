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

Eigen::Vector3d CalcOutputAcceleration(const PlantState<double>& x,
                                       const PlantState<double>& x_dot, double L) {
  return CalcOutputAccelerationOf(x, x_dot, L);
}

Eigen::Vector3d CalcTargetAcceleration(const FormationController& ctl, int i,
                                       const ReferenceSample& ref, const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& y_dot, const FleetLayout& layout) {
  const VehicleControlConfig& cfg = ctl.vehicle(i);
  if (cfg.leader < 0) return ref.acceleration;
  const int j = cfg.leader;
  const PlantState<double> xj = y.segment<kPlantSize>(layout.PlantOffset(j));
  const PlantState<double> xj_dot = y_dot.segment<kPlantSize>(layout.PlantOffset(j));
  return CalcFollowerTargetAcceleration(cfg, xj, xj_dot, ctl.vehicle(j).L);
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
  const Vec3<T> acc(T(ref.acceleration[0]), T(ref.acceleration[1]), T(ref.acceleration[2]));
  // The compensation's formula with the plant's parameters: F with τ_w = 0, v̇ and ẇ at no
  // torque (they do not depend on it, theory §1.3).
  return CalcNominalForce(params, cfg, s, x, acc);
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
  // The leader's ν̇ is taken at τ_j = 0; the follower's v̇, ẇ do not depend on its torque.
  const PlantState<T> xj_dot = CalcPlantDerivative(leader_params, xj, no_torque, none);
  const Vec3<T> acc = CalcFollowerTargetAcceleration(cfg, xj, xj_dot, controller.vehicle(j).L);
  const VehicleSignals<T> s = controller.CalcSignals<T>(i, ref, y, layout);
  return CalcNominalForce(params, cfg, s, x, acc);
}

#define AUVFORM_INSTANTIATE_FREE_FORCE(T)                                                        \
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
