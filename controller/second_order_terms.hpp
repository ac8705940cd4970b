#pragma once
/// @file
/// The one home of the second-order model of theory §3 (docs/theory.md §3):
///   h = J⁻ᵀ(C₁ν + D₁ν + G₁ + τ_w1) − M(J̇ν + δ̇) − ½Ṁζ̇,
///   F = h + ½Ṁ(ζ̇_d − Λs(e)) + Mζ̈_d − MΛs′(e)ė,
/// and of the accelerations it reads (an output point's ζ̈, a follower's ζ̈_d). It lives
/// beside the law because the law's nominal-model compensation (docs/theory.md §4.10)
/// evaluates the same F with the controller's nominal parameters; the Lyapunov monitor,
/// the certificate's O4.nn_budget and the compensation all call these templates (over
/// double, Interval, ArbInterval, AutoDiff and the adversary's taping scalar).

#include "common/math.hpp"
#include "controller/formation_config.hpp"
#include "controller/transformation.hpp"
#include "model/auv_dynamics.hpp"
#include "model/disturbance.hpp"

namespace auvform {

template <class T>
struct VehicleSignals;

/// The terms of the second-order model of one vehicle at one instant, over the scalar T.
template <class T>
struct SecondOrderTerms {
  Mat3<T> M;       ///< M = T₁Λ_M T₁ᵀ [kg]
  Mat3<T> M_dot;   ///< Ṁ = T₁([Ω]×Λ_M − Λ_M[Ω]×)T₁ᵀ [kg/s]
  Vec3<T> h;       ///< h [N]
  Vec3<T> F;       ///< F [N]
};

/// J̇ν + δ̇ = Ṫ₁g + T₁[0, v̇, ẇ]ᵀ of an output point at distance L (theory §2) [m/s²].
template <class T>
Vec3<T> CalcAccelerationBias(const Mat3<T>& T1, const PlantState<T>& x, const T& v_dot,
                             const T& w_dot, double L) {
  return CalcOutputAccelerationBias(T1, CalcBodyAngularVelocity(x), CalcOutputBodyVelocity(x, L),
                                    v_dot, w_dot);
}

/// R_z(ψ)Δᵇ, a yaw-frame offset rotated into the earth frame (theory §3) [m].
template <class T>
Vec3<T> RotateYaw(const T& psi, const Eigen::Vector3d& d) {
  const T c = math::cos(psi), s = math::sin(psi);
  return Vec3<T>(c * T(d[0]) - s * T(d[1]), s * T(d[0]) + c * T(d[1]), T(d[2]));
}

/// ζ̈ = T₁ B_L ν̇ + J̇ν + δ̇ of an output point at distance L from the plant state x and its
/// derivative ẋ (theory §2) [m/s²].
template <class T>
Vec3<T> CalcOutputAccelerationOf(const PlantState<T>& x, const PlantState<T>& x_dot, double L) {
  const Mat3<T> T1 = CalcRotationT1(x[plant::kTheta], x[plant::kPsi]);
  // B_L ν̇ = [u̇, L ṙ, −L q̇]ᵀ (theory §2).
  const Vec3<T> bl_nu_dot(x_dot[plant::kU], T(L) * x_dot[plant::kR], -T(L) * x_dot[plant::kQ]);
  return T1 * bl_nu_dot + CalcAccelerationBias(T1, x, x_dot[plant::kV], x_dot[plant::kW], L);
}

/// ζ̈_d of a follower from its leader's state xj and derivative ẋj: the leader's ζ̈_j, plus
/// with a rotating offset Δ(t) = R_z(ψ_j)Δᵇ its Δ̈ = ψ̈_j S R_zΔᵇ + ψ̇_j² S² R_zΔᵇ, with
/// ψ̇ = r/cθ and ψ̈ = ṙ/cθ + r q sθ/cθ² (theory §1, §3) [m/s²].
template <class T>
Vec3<T> CalcFollowerTargetAcceleration(const VehicleControlConfig& cfg, const PlantState<T>& xj,
                                       const PlantState<T>& xj_dot, double leader_L) {
  Vec3<T> acc = CalcOutputAccelerationOf(xj, xj_dot, leader_L);
  if (!cfg.rotating_offset) return acc;
  const T ct = math::cos(xj[plant::kTheta]), st = math::sin(xj[plant::kTheta]);
  const T yaw_rate = xj[plant::kR] / ct;
  const T yaw_acc = xj_dot[plant::kR] / ct + xj[plant::kR] * xj_dot[plant::kTheta] * st / (ct * ct);
  const Vec3<T> rot = RotateYaw(xj[plant::kPsi], cfg.offset);
  const Vec3<T> s_rot(-rot[1], rot[0], T(0.0));
  const Vec3<T> s2_rot(-rot[0], -rot[1], T(0.0));
  return acc + (yaw_acc * s_rot + yaw_rate * yaw_rate * s2_rot);  // the sum as before, to the bit
}

/// h and F of theory §3 for one vehicle over the scalar T with the parameters p (the
/// plant's in the monitor and the certificate, the controller's nominal ones in the
/// compensation).
/// @param signals  the law's signals at the instant (T₁, ζ̇, ζ̇_d, s(e), ė)
/// @param x        the vehicle's plant state
/// @param v_dot, w_dot  the vehicle's sway and heave accelerations (with the same τ_w)
/// @param tau_w    the disturbance [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr]
/// @param target_acceleration ζ̈_d [m/s²]
template <class T>
SecondOrderTerms<T> CalcSecondOrderTerms(const AuvParams<double>& p, const VehicleControlConfig& cfg,
                                         const VehicleSignals<T>& signals, const PlantState<T>& x,
                                         const T& v_dot, const T& w_dot,
                                         const DisturbanceVec<T>& tau_w,
                                         const Vec3<T>& target_acceleration) {
  using namespace plant;
  const VehicleSignals<T>& s = signals;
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

}  // namespace auvform
