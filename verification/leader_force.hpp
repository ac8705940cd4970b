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
  std::string vehicle, leader;      ///< the follower's and its leader's names
  double norm_lower{0.0};           ///< lower end of ‖F⁰_i(x(0))‖₂ in Boost.Interval [N]
  double norm_lower_arb{0.0};       ///< the same lower end in Arb [N]
  Eigen::Vector3d value{0, 0, 0};   ///< F⁰_i in double, for the reader [N]
  /// The follower's m11, m55, m66 [kg, kg·m², kg·m²], L [m], θ, ψ at t = 0 [rad].
  double m11{0}, m55{0}, m66{0}, L{0}, theta{0}, psi{0};
  /// The leader's, and its torque limits τ̄_u [N], τ̄_q, τ̄_r [N·m].
  double leader_m11{0}, leader_m55{0}, leader_m66{0}, leader_L{0}, leader_theta{0}, leader_psi{0};
  Eigen::Vector3d leader_limits{0, 0, 0};
  bool rotating_offset{false};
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
  Interval slack{0.0};
  ArbInterval slack_arb{0.0};
  Interval bound{0.0};             ///< B_ij in Boost.Interval [N]
  double free_force_lower{0.0};    ///< lower end of ‖F⁰_i‖ − B_ij (Boost) [N]
  nlohmann::json claim;            ///< {vehicle, leader, leader_force_bound, leader_force_bound_arb_upper}
};
FollowerSlack CalcFollowerSlack(const nlohmann::json& entry, const Interval& allowance,
                                const ArbInterval& allowance_arb);

}  // namespace verification
}  // namespace auvform
