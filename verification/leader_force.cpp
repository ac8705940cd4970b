// The cascade of docs/theory.md §6.4 (verification/leader_force.hpp): a follower's start
// point for O4.nn_budget with its leader's applied force bounded by the leader's saturation.
#include "verification/leader_force.hpp"

#include <algorithm>

#include "common/math.hpp"
#include "controller/transformation.hpp"
#include "verification/obligation.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace {

using nlohmann::json;

template <class I>
I LiftKey(const json& j, const char* key) {
  return I::DecimalAndBinary(j.at(key).get<double>());
}

template <class I>
I NormOf(const Vec3<I>& v) {
  return sqrt(square(v[0]) + square(v[1]) + square(v[2]));
}

}  // namespace

json FollowerStartForceJson(const FollowerStartForce& f) {
  return {{"vehicle", f.vehicle},
          {"leader", f.leader},
          {"norm_lower", NumberJson(f.norm_lower)},
          {"norm_lower_arb", NumberJson(f.norm_lower_arb)},
          {"F_free_without_leader_torque_double", {f.value[0], f.value[1], f.value[2]}},
          {"m11", f.m11}, {"m55", f.m55}, {"m66", f.m66}, {"L", f.L}, {"theta", f.theta}, {"psi", f.psi},
          {"leader_m11", f.leader_m11}, {"leader_m55", f.leader_m55}, {"leader_m66", f.leader_m66},
          {"leader_L", f.leader_L}, {"leader_theta", f.leader_theta}, {"leader_psi", f.leader_psi},
          {"leader_limits", {f.leader_limits[0], f.leader_limits[1], f.leader_limits[2]}},
          {"rotating_offset", f.rotating_offset ? json{f.offset[0], f.offset[1], f.offset[2]} : json(nullptr)}};
}

template <class I>
I CalcLeaderForceBound(const json& e) {
  // M_i = T₁,i Λ_M,i T₁,iᵀ (§2) at the follower's attitude at t = 0 (binary doubles).
  const I L = LiftKey<I>(e, "L"), L2 = L * L;
  const Vec3<I> lambda_i(LiftKey<I>(e, "m11"), LiftKey<I>(e, "m66") / L2, LiftKey<I>(e, "m55") / L2);
  const Mat3<I> T1_i = CalcRotationT1(I(e.at("theta").get<double>()), I(e.at("psi").get<double>()));
  const Mat3<I> M_i = T1_i * lambda_i.asDiagonal() * T1_i.transpose();
  const I theta_j(e.at("leader_theta").get<double>()), psi_j(e.at("leader_psi").get<double>());
  const Mat3<I> T1_j = CalcRotationT1(theta_j, psi_j);
  const I Lj = LiftKey<I>(e, "leader_L"), m11j = LiftKey<I>(e, "leader_m11"), m55j = LiftKey<I>(e, "leader_m55"),
          m66j = LiftKey<I>(e, "leader_m66");
  const json& lim = e.at("leader_limits");
  const I tau_u = I::DecimalAndBinary(lim.at(0).get<double>()), tau_q = I::DecimalAndBinary(lim.at(1).get<double>()),
          tau_r = I::DecimalAndBinary(lim.at(2).get<double>());
  // With a rotating offset ψ̈_j carries τ_r,j/(m66,j cθ_j): S R_z(ψ_j)Δᵇ per unit of it.
  Vec3<I> yaw_dir(I(0.0), I(0.0), I(0.0));
  if (!e.at("rotating_offset").is_null()) {
    const json& d = e.at("rotating_offset");
    const I c = math::cos(psi_j), s = math::sin(psi_j);
    const I dx = I::DecimalAndBinary(d.at(0).get<double>()), dy = I::DecimalAndBinary(d.at(1).get<double>());
    const Vec3<I> rot(c * dx - s * dy, s * dx + c * dy, I(0.0));
    yaw_dir = Vec3<I>(-rot[1], rot[0], I(0.0)) / (m66j * math::cos(theta_j));
  }
  I best(0.0);
  for (int corner = 0; corner < 8; ++corner) {  // the sup of a convex function over the box
    const I su = (corner & 1) ? tau_u : -tau_u, sq = (corner & 2) ? tau_q : -tau_q, sr = (corner & 4) ? tau_r : -tau_r;
    // M_j⁻¹τ_ζ,j = T₁,j [τ_u/m11, L τ_r/m66, −L τ_q/m55]ᵀ (B_L ν̇ of the torque, §2).
    const Vec3<I> acc = T1_j * Vec3<I>(su / m11j, Lj * sr / m66j, -(Lj * sq / m55j)) + sr * yaw_dir;
    best = max(best, NormOf<I>(M_i * acc));
  }
  return best;
}

template Interval CalcLeaderForceBound<Interval>(const json&);
template ArbInterval CalcLeaderForceBound<ArbInterval>(const json&);

FollowerSlack CalcFollowerSlack(const json& e, const Interval& allowance, const ArbInterval& allowance_arb) {
  FollowerSlack f;
  f.bound = CalcLeaderForceBound<Interval>(e);
  const ArbInterval bound_arb = CalcLeaderForceBound<ArbInterval>(e);
  // ‖F_free,i‖ ≥ ‖F⁰_i‖ − ‖G_ij τ_j‖ ≥ ‖F⁰_i‖ − B_ij: the leader's force can at most cancel B_ij.
  f.slack = allowance + f.bound - Interval(e.at("norm_lower").get<double>());
  f.slack_arb = allowance_arb + bound_arb - ArbInterval(e.at("norm_lower_arb").get<double>());
  f.free_force_lower = (Interval(e.at("norm_lower").get<double>()) - f.bound).lower();
  f.claim = {{"vehicle", e.at("vehicle")},
             {"leader", e.at("leader")},
             {"leader_force_bound", IntervalClaim{f.bound.lower(), f.bound.upper()}.ToJson()},
             {"leader_force_bound_arb_upper", NumberJson(bound_arb.upper())}};
  return f;
}

}  // namespace verification
}  // namespace auvform
