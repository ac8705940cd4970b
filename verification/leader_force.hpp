#pragma once
/// @file
/// The follower start points of O4.nn_budget, by the cascade of docs/theory.md §6.4: a
/// follower i of leader j has ζ̈_d = ζ̈_j, whose ν̇_j carries the leader's applied torque
/// τ_j, so F_free,i(x(0)) = F⁰_i + G_ij τ_j with F⁰_i the F_free of i at τ_j = 0 and
/// G_ij τ_j = M_i M_j⁻¹ τ_ζ,j (+ with a rotating offset M_i τ_r,j/(m66,j cθ_j) S R_z(ψ_j)Δᵇ).
/// The applied torque is saturated, |τ_k,j| ≤ τ̄_k,j (model/auv_dynamics.hpp Saturate), so
/// ‖G_ij τ_j‖ ≤ B_ij, the maximum over the 8 corners of that box (a norm of a linear map is
/// convex), enclosed here in Boost.Interval and Arb from the masses, L, the attitudes at
/// t = 0 and the limits; then ‖F_free,i(x(0))‖ ≥ ‖F⁰_i‖ − B_ij.

#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"

namespace auvform {
namespace verification {

/// One follower's start point: F⁰_i enclosed in both arithmetics, and the inputs of B_ij.
struct FollowerStartForce {
  std::string vehicle;              ///< the follower's name
  std::string leader;               ///< its leader's name
  double norm_lower{0.0};           ///< lower end of ‖F⁰_i(x(0))‖₂ in Boost.Interval [N]
  double norm_lower_arb{0.0};       ///< the same lower end in Arb [N]
  Eigen::Vector3d value{0, 0, 0};   ///< F⁰_i in double, for the reader [N]
  double m11{0};           ///< the follower's surge mass m11 [kg]
  double m55{0};           ///< its pitch inertia m55 [kg·m²]
  double m66{0};           ///< its yaw inertia m66 [kg·m²]
  double L{0};             ///< its output point distance L [m]
  double theta{0};         ///< its pitch θ at t = 0 [rad]
  double psi{0};           ///< its yaw ψ at t = 0 [rad]
  double leader_m11{0};    ///< the leader's m11 [kg]
  double leader_m55{0};    ///< the leader's m55 [kg·m²]
  double leader_m66{0};    ///< the leader's m66 [kg·m²]
  double leader_L{0};      ///< the leader's L [m]
  double leader_theta{0};  ///< the leader's θ at t = 0 [rad]
  double leader_psi{0};    ///< the leader's ψ at t = 0 [rad]
  Eigen::Vector3d leader_limits{0, 0, 0};  ///< the leader's torque limits τ̄_u [N], τ̄_q, τ̄_r [N·m]
  bool rotating_offset{false};             ///< the follower's offset rotates with the leader's yaw
  Eigen::Vector3d offset{0, 0, 0};  ///< Δᵇ [m] (with a rotating offset)
};

/// Its entry of O4.nn_budget's inputs ("follower_start_forces").
nlohmann::json FollowerStartForceJson(const FollowerStartForce& f);

/// B_ij from a stored entry, in arithmetic I (Interval or ArbInterval): an enclosure of
/// max over the corners of |τ_k| ≤ τ̄_k of ‖G_ij τ‖₂ [N].
template <class I>
I CalcLeaderForceBound(const nlohmann::json& entry);

/// What a follower's start point gives O4.nn_budget: slack = allowance + B_ij − ‖F⁰_i‖
/// (allowance = ρ_M − d̄_F + W_M√(N_h+1)) in both arithmetics, refuting where both upper
/// ends are < 0, and the claim B_ij the checker re-derives.
struct FollowerSlack {
  Interval slack{0.0};             ///< allowance + B_ij − ‖F⁰_i‖ in Boost.Interval [N]
  ArbInterval slack_arb{0.0};      ///< the same in Arb [N]
  Interval bound{0.0};             ///< B_ij in Boost.Interval [N]
  double free_force_lower{0.0};    ///< lower end of ‖F⁰_i‖ − B_ij (Boost) [N]
  nlohmann::json claim;            ///< {vehicle, leader, leader_force_bound, leader_force_bound_arb_upper}
};
/// The slack of the stored follower entry `entry` against `allowance` (both arithmetics).
FollowerSlack CalcFollowerSlack(const nlohmann::json& entry, const Interval& allowance,
                                const ArbInterval& allowance_arb);

}  // namespace verification
}  // namespace auvform
