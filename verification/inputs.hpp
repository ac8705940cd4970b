#pragma once
/// @file
/// What the obligations need from a scenario (SPEC.md §6): the attitude envelope, and per
/// group of vehicles that share gains, masses, limits and disturbance bounds, those
/// values plus the initial core states (e(0), r(0), V_e(0)) of §3 and §5.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "controller/formation_config.hpp"
#include "model/fleet.hpp"

namespace auvform {
namespace verification {

/// Vehicles with identical verification inputs; obligations O3, O4, O7 run once per group.
struct VehicleGroup {
  std::vector<int> vehicles;           ///< indices into the fleet
  std::string tag;                     ///< "" for a single group, else "auv1,auv2"
  VehicleControlConfig gains;          ///< of the first vehicle (all equal)
  AuvParams<double> params;
  ActuatorLimits limits;
  Eigen::Matrix<double, 5, 1> disturbance_bound;  ///< d̄ (u, v, w, q, r) [N, N, N, N·m, N·m]
  Eigen::Vector3d e0_max{0, 0, 0};     ///< max over the group of |e_k(0)| per ζ axis [m]
  Eigen::Vector3d r0_max{0, 0, 0};     ///< max of |r_k(0)| [m/s]
  double v_e0_max{0.0};                ///< max of V_e(0) = ½rᵀMr + Σ k_p ln cosh e [J]
  double vhat0_frobenius{0.0};         ///< max of ‖V̂(0)‖_F from the controller's initial state
};

struct VerificationInputs {
  double theta_max{1.4};               ///< attitude envelope |θ| ≤ θ_max [rad] (A0, §2)
  std::vector<VehicleGroup> groups;
};

/// The initial core state of one vehicle (SPEC.md §3): e = ζ − ζ_d, ė = ζ̇ − ζ̇_d,
/// r = ė + Λ tanh e, and V_e(0) (§5).
struct InitialCoreState {
  Eigen::Vector3d e, e_dot, r;
  double v_e{0.0};
  double vhat_frobenius{0.0};  ///< ‖V̂(0)‖_F (0 when the NN is off)
};

/// Evaluates e(0), r(0), V_e(0) of every vehicle from the fleet's initial states, the
/// reference at t = 0 and the formation graph (followers' ζ_d = ζ_j + Δ, §3).
std::vector<InitialCoreState> CalcInitialCoreStates(const Fleet& fleet,
                                                    const FormationConfig& formation);

/// Groups the vehicles and fills every group's inputs. Throws std::invalid_argument if
/// the fleet and the formation differ in size or the fleet is empty.
VerificationInputs MakeVerificationInputs(const Fleet& fleet, const FormationConfig& formation,
                                          double theta_max);

/// The §3 bound of every component of F_dist:
/// ‖[d̄_u, d̄_r/L + m66 d̄_v/(L²m22), d̄_q/L + m55 d̄_w/(L²m33)]‖₂, outward-rounded [N].
Interval CalcDisturbanceForceBound(const VehicleGroup& group);

}  // namespace verification
}  // namespace auvform
