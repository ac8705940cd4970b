#pragma once
/// @file
/// What the obligations need from a scenario (theory §6): the attitude envelope, and per
/// group of vehicles that share gains, masses, limits and disturbance bounds, those
/// values plus the initial core states (e(0), r(0), V_e(0)) of §3 and §5.

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "common/arb_interval.hpp"
#include "controller/formation_config.hpp"
#include "model/fleet.hpp"
#include "verification/leader_force.hpp"
#include "verification/obligations_o8.hpp"

namespace auvform {
namespace verification {

/// F_free (F with τ_w ≡ 0, docs/theory.md §5.1) of one vehicle on the reference at t = 0,
/// enclosed in both arithmetics: a point every trajectory of the scenario starts at, so
/// one that O4.nn_budget may take as a witness.
struct StartForce {
  std::string vehicle;         ///< the vehicle's name
  double norm_lower{0.0};      ///< lower end of ‖F_free(x̄(0))‖₂ in Boost.Interval [N]
  double norm_lower_arb{0.0};  ///< the same lower end in Arb [N]
  Eigen::Vector3d value{0, 0, 0};  ///< F_free(x̄(0)) in double, for the reader [N]
};

/// Vehicles with identical verification inputs; obligations O3, O4, O7 run once per group.
struct VehicleGroup {
  std::vector<int> vehicles;           ///< indices into the fleet
  std::string tag;                     ///< "" for a single group, else "auv1,auv2"
  VehicleControlConfig gains;          ///< of the first vehicle (all equal)
  /// Masses, damping and restoring coefficient (all members equal).
  AuvParams<double> params;
  /// Actuator limits τ̄ (all members equal).
  ActuatorLimits limits;
  Eigen::Matrix<double, 5, 1> disturbance_bound;  ///< d̄ (u, v, w, q, r) [N, N, N, N·m, N·m]
  Eigen::Vector3d e0_max{0, 0, 0};     ///< max over the group of |e_k(0)| per ζ axis [m]
  Eigen::Vector3d r0_max{0, 0, 0};     ///< max of |r_k(0)| [m/s]
  double v_e0_max{0.0};                ///< max of V_e(0) = ½rᵀMr + Σ k_p ln cosh e [J]
  double vhat0_frobenius{0.0};         ///< max of ‖V̂(0)‖_F from the controller's initial state
  /// max over the group of the upper end of CalcDisturbancePartBound: the d̄ of O7 [N]
  double f_dist_bound{0.0};
  /// The same maximum of Arb's upper ends (CalcDisturbancePartBoundArb): the checker
  /// requires f_dist_bound >= it, so the derived d̄ does not rest on Boost.Interval alone.
  double f_dist_bound_arb{0.0};
  /// The same maximum of V_e(0) evaluated in Arb: the checker requires v_e0_max >= it.
  double v_e0_max_arb{0.0};
  /// "leader" when every member tracks the reference, else "follower" (its leader's
  /// disturbances enter its F too) — the source of f_dist_bound, for the certificate
  std::string f_dist_bound_source;
  /// F_free at t = 0 of the members on the reference (none for followers, whose F carries
  /// their leader's applied force): the witnesses of O4.nn_budget.
  std::vector<StartForce> start_forces;
  int followers{0};  ///< members that follow a leader (no start force evaluated)
  /// Their start points by the cascade of docs/theory.md §6.4 (F_free without the leader's
  /// applied force, and what bounds that force): O4.nn_budget's follower witnesses.
  std::vector<FollowerStartForce> follower_forces;
  /// The leader's reference (O8 bounds its speed, climb and heading rate).
  ReferenceConfig reference;
  /// The members' initial internal states and roles, for O8 (verification/obligations_o8.hpp).
  InternalGroupInputs internal;
  /// The members' law carries the nominal-model compensation F̂ (docs/theory.md §4.10).
  bool compensation{false};
  /// The controller's nominal model F̂ is computed with (all members equal; `params`
  /// when the scenario states none).
  AuvParams<double> nominal;
  /// Every vehicle whose parameters F̂ of a member reads (the member and its chain of
  /// leaders) has nominal parameters equal to the plant's: F_free − F̂ ≡ 0 then (§4.10).
  bool model_exact{true};
  /// The start T_h − T_w of the scenario's adversary window [s] (O4's e_bound_window); unset
  /// when the inputs come without a scenario's adversary settings.
  std::optional<double> window_start;
};

/// Everything the obligations O1–O4, O7 read from a scenario (docs/theory.md §6).
struct VerificationInputs {
  double theta_max{1.4};               ///< attitude envelope |θ| ≤ θ_max [rad] (A0, §2)
  /// The vehicle groups; O2, O3, O4 and O7 run once per group.
  std::vector<VehicleGroup> groups;
};

/// Sets every group's window_start to `start` [s] (the adversary window's T_h − T_w).
void SetWindowStart(VerificationInputs* in, double start);

/// The initial core state of one vehicle (theory §3): e = ζ − ζ_d, ė = ζ̇ − ζ̇_d,
/// r = ė + Λ tanh e, and V_e(0) (§5).
struct InitialCoreState {
  /// @var e
  /// e(0) = ζ(0) − ζ_d(0), earth frame [m].
  /// @var e_dot
  /// ė(0) = ζ̇(0) − ζ̇_d(0) [m/s].
  /// @var r
  /// r(0) = ė(0) + Λ tanh e(0) [m/s].
  Eigen::Vector3d e, e_dot, r;
  /// Upper end of an interval enclosure of V_e(0) = ½rᵀMr + Σ_k k_p,k ln cosh e_k [J]
  /// (docs/theory.md §5).
  double v_e{0.0};
  double v_e_arb{0.0};         ///< the same upper end from an Arb enclosure
  double vhat_frobenius{0.0};  ///< ‖V̂(0)‖_F (0 when the NN is off)
  /// F_free(x̄(0)) when the vehicle tracks the reference (StartForce::vehicle unset then).
  std::optional<StartForce> start_force;
  /// For a follower: F_free(x̄(0)) without its leader's applied force, and the cascade's inputs.
  std::optional<FollowerStartForce> follower_force;
};

/// Evaluates e(0), r(0), V_e(0) of every vehicle from the fleet's initial states, the
/// reference at t = 0 and the formation graph (followers' ζ_d = ζ_j + Δ, §3).
std::vector<InitialCoreState> CalcInitialCoreStates(const Fleet& fleet,
                                                    const FormationConfig& formation);

/// Why the certificate cannot cover this scenario yet (a vehicle with a declared
/// model-uncertainty class), or empty when it can. The nominal-model compensation with the
/// plant as its model is covered (O3.comp, O4.nn_budget, docs/theory.md §4.10).
std::string UncoveredBy(const Fleet& fleet, const FormationConfig& formation);

/// Groups the vehicles and fills every group's inputs. Throws std::invalid_argument if
/// the fleet and the formation differ in size or the fleet is empty, or with UncoveredBy's
/// reason.
VerificationInputs MakeVerificationInputs(const Fleet& fleet, const FormationConfig& formation,
                                          double theta_max);

/// The §3 bound of every component of a vehicle's own F_dist:
/// ‖b̄‖₂, b̄ = [d̄_u, d̄_r/L + m66 d̄_v/(L²m22), d̄_q/L + m55 d̄_w/(L²m33)], outward-rounded [N].
Interval CalcDisturbanceForceBound(const AuvParams<double>& params, double L,
                                   const Eigen::Matrix<double, 5, 1>& d_bar);

/// Bound of every component of the whole disturbance part of vehicle i's F
/// (lyapunov::CalcDisturbancePartsOfF), over |θ| ≤ θ_max, outward-rounded [N]. theory §3
/// gives only ‖b̄_i‖ (F_dist), which is the whole part only for a vehicle on the reference.
/// A follower i of j also carries −M_i M_j⁻¹F_dist,j, whose norm is at most
/// m₂,i ‖Λ_M,j⁻¹ b̄_j‖₂ (M_j⁻¹F_dist,j = T₁,jΛ_M,j⁻¹[body part], ‖M_i‖ = m₂,i), and with a
/// rotating offset M_i τ_wr,j/(m66,j cθ_j) S R_z Δᵇ, at most
/// m₂,i d̄_r,j ‖(Δᵇ_x, Δᵇ_y)‖₂ / (m66,j cos θ_max). The sum bounds every component.
Interval CalcDisturbancePartBound(const Fleet& fleet, const FormationConfig& formation, int i,
                                  double theta_max);
/// CalcDisturbancePartBound in the checker's second arithmetic (common/arb_interval.hpp).
ArbInterval CalcDisturbancePartBoundArb(const Fleet& fleet, const FormationConfig& formation, int i,
                                        double theta_max);

}  // namespace verification
}  // namespace auvform
