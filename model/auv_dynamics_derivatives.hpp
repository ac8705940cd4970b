#pragma once
/// @file
/// Vector–Jacobian products of model/auv_dynamics.hpp, beside the functions they transpose:
/// the plant's right-hand side CalcPlantDerivative and the actuator saturation Saturate
/// (theory §1). Used by the hand-derived adjoint of the worst-case search (theory §7.3);
/// each is checked against forward-mode AutoDiff of its forward function
/// (tests/model/dynamics_derivatives_test.cpp). Double only.

#include <cmath>

#include "model/auv_dynamics.hpp"

namespace auvform {

/// cθ, sθ, cψ, sψ of a plant state: the entries of T₁ (controller/transformation.hpp),
/// passed in so that no trigonometric function is evaluated again.
struct AttitudeTrig {
  double cth{1.0};  ///< cos θ
  double sth{0.0};  ///< sin θ
  double cps{1.0};  ///< cos ψ
  double sps{0.0};  ///< sin ψ
};

/// Adds ḡᵀ ∂f/∂x to x_bar, ḡᵀ ∂f/∂τ_s to tau_s_bar and ḡᵀ ∂f/∂τ_w to tau_w_bar, where
/// f = CalcPlantDerivative(p, s, τ_s, τ_w) (f is affine in τ_s and τ_w, so neither enters)
/// and ḡ = ds_bar. `trig` holds the attitude's cosines and sines of s.
inline void AddPlantDerivativeVjp(const AuvParams<double>& p, const PlantState<double>& s,
                                  const AttitudeTrig& trig, const double* ds_bar, double* x_bar,
                                  Torque<double>* tau_s_bar, DisturbanceVec<double>* tau_w_bar) {
  using namespace plant;
  const double* gb = ds_bar;
  double* xb = x_bar;
  Torque<double>& ts_bar = *tau_s_bar;
  DisturbanceVec<double>& w_bar = *tau_w_bar;
  const double u = s[kU], v = s[kV], w = s[kW], q = s[kQ], r = s[kR];
  const double cth = trig.cth, sth = trig.sth, cps = trig.cps, sps = trig.sps;
  // Kinematics: η̇₁ = T₁ [u, v, w]ᵀ, θ̇ = q, ψ̇ = r / cθ.
  xb[kU] += gb[kX] * cps * cth + gb[kY] * sps * cth - gb[kZ] * sth;
  xb[kV] += -gb[kX] * sps + gb[kY] * cps;
  xb[kW] += gb[kX] * sth * cps + gb[kY] * sth * sps + gb[kZ] * cth;
  xb[kTheta] += gb[kX] * (-cps * sth * u + cth * cps * w) +
                gb[kY] * (-sps * sth * u + cth * sps * w) + gb[kZ] * (-cth * u - sth * w);
  xb[kPsi] += gb[kX] * (-sps * cth * u - cps * v - sth * sps * w) +
              gb[kY] * (cps * cth * u - sps * v + sth * cps * w);
  xb[kQ] += gb[kTheta];
  xb[kR] += gb[kPsi] / cth;
  xb[kTheta] += gb[kPsi] * r * sth / (cth * cth);
  // Dynamics, eq. (3): the slope of Damping is d + 2 d_q |x|.
  auto slope = [](double d, double dq, double z) { return d + 2.0 * dq * std::fabs(z); };
  const double g5 = gb[kU] / p.m11, g6 = gb[kV] / p.m22, g7 = gb[kW] / p.m33;
  const double g8 = gb[kQ] / p.m55, g9 = gb[kR] / p.m66;
  xb[kV] += g5 * p.m22 * r;
  xb[kR] += g5 * p.m22 * v;
  xb[kW] -= g5 * p.m33 * q;
  xb[kQ] -= g5 * p.m33 * w;
  xb[kU] -= g5 * slope(p.d11, p.d11q, u);
  ts_bar[0] += g5;
  w_bar[0] -= g5;
  xb[kU] -= g6 * p.m11 * r;
  xb[kR] -= g6 * p.m11 * u;
  xb[kV] -= g6 * slope(p.d22, p.d22q, v);
  w_bar[1] -= g6;
  xb[kU] += g7 * p.m11 * q;
  xb[kQ] += g7 * p.m11 * u;
  xb[kW] -= g7 * slope(p.d33, p.d33q, w);
  w_bar[2] -= g7;
  xb[kU] += g8 * (p.m33 - p.m11) * w;
  xb[kW] += g8 * (p.m33 - p.m11) * u;
  xb[kQ] -= g8 * slope(p.d55, p.d55q, q);
  xb[kTheta] -= g8 * p.rho_g_nabla_gml * cth;
  ts_bar[1] += g8;
  w_bar[3] -= g8;
  xb[kU] += g9 * (p.m11 - p.m22) * v;
  xb[kV] += g9 * (p.m11 - p.m22) * u;
  xb[kR] -= g9 * slope(p.d66, p.d66q, r);
  ts_bar[2] += g9;
  w_bar[4] -= g9;
}

/// τ̄_c of Saturate: τ̄_s where the clip passes τ_c through, 0 where it clips (the branches
/// math::Clamp takes; at τ_c = ±limit exactly the clip passes).
inline Torque<double> SaturateVjp(const Torque<double>& tau_c, const ActuatorLimits& lim,
                                  const Torque<double>& tau_s_bar) {
  const Eigen::Vector3d l = lim.AsVector();
  Torque<double> tc_bar;
  for (int k = 0; k < 3; ++k) {
    const bool passes = !(tau_c[k] > l[k]) && !(tau_c[k] < -l[k]);
    tc_bar[k] = passes ? tau_s_bar[k] : 0.0;
  }
  return tc_bar;
}

}  // namespace auvform
