#pragma once
/// @file
/// The one home of the formulas of the Lyapunov analysis (docs/theory.md §5) that more
/// than one module evaluates: c, arccosh∘exp, β, the level box (ē, r̄), the k_d part of
/// the rate α and the ultimate bounds r_∞, e_∞. Header templates over the scalar, so that
/// the same source runs under `double` and `Interval` / `ArbInterval` (lyapunov/bounds.cpp:
/// the trajectory checks, obligation O4 and its re-check) and under forward-mode
/// `AutoDiff` (tuning/tune_problem.hpp: the constraints Ipopt differentiates). Each is
/// written with the operations in one order; every caller gets bit for bit the same
/// value for the same inputs.

#include <type_traits>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "common/math.hpp"

namespace auvform {
namespace lyapunov {

/// x for double (and AutoDiff: a constant, zero derivatives); the enclosure of x and of
/// its printed decimal for Interval and ArbInterval, so a bound holds for the decimal the
/// user wrote ("0.4") and for the double the simulator uses.
template <class T>
T Lift(double x) {
  if constexpr (std::is_same_v<T, Interval>) {
    return EncloseDecimalAndBinary(x);
  } else if constexpr (std::is_same_v<T, ArbInterval>) {
    return ArbInterval::DecimalAndBinary(x);
  } else {
    return T(x);
  }
}

/// The constant of lemma O1.robust, |x| − x tanh(x/ϵ) ≤ 0.2785ϵ, one per ζ channel in c.
inline constexpr double kRobustPerChannel = 0.2785;

/// arccosh(exp(a)) for a ≥ 0, as a + log1p(√(−expm1(−2a))): no overflow for large a,
/// no cancellation for small a (theory §5). Increasing in a.
template <class T>
T ArccoshExp(const T& a) {
  const T one_minus = -math::expm1(T(-2.0) * a);  // 1 − e^{−2a} ∈ [0, 1)
  const T root = math::sqrt(one_minus);
  return a + T(math::log1p(root));
}

/// β(ē) = tanh²ē / ln cosh ē, strictly decreasing on (0, ∞), β(0⁺) = 2 (theory §5).
template <class T>
T Beta(const T& e_bar) {
  const T tanh_e = math::tanh(e_bar);
  return math::Square(tanh_e) / T(math::LogCosh(e_bar));
}

/// c = ½κ_W W_M² + ½κ_V V_M² + ½κ_ρ ρ_M² + 3·0.2785 ρ_M ϵ [W] (theory §5; 3·0.2785 =
/// 0.8355, one 0.2785ϵ per ζ channel from lemma O1.robust).
template <class T>
T ConstantC(const T& kappa_w, const T& w_max, const T& kappa_v, const T& v_max,
            const T& kappa_rho, const T& rho_max, const T& epsilon) {
  const T half(0.5);
  const T robust_per_channel = Lift<T>(kRobustPerChannel);
  return half * kappa_w * math::Square(w_max) + half * kappa_v * math::Square(v_max) +
         half * kappa_rho * math::Square(rho_max) +
         T(3.0) * robust_per_channel * rho_max * epsilon;
}

/// ē = arccosh(exp(V̄/k_p)) [m]: the error bound on the level set {V ≤ V̄} (theory §5).
template <class T>
T LevelError(const T& v_bar, const T& kp) {
  return ArccoshExp(T(v_bar / kp));
}

/// r̄ = √(2V̄/m₁) [m/s]: the filtered-error bound on the level set {V ≤ V̄} (theory §5).
template <class T>
T LevelFilteredError(const T& v_bar, const T& m1) {
  return math::sqrt(T(T(2.0) * v_bar / m1));
}

/// 2 k_d tanh(r̄)/(r̄ m₂) [1/s]: the filtered-error part of the rate α (theory §5).
template <class T>
T FilteredErrorRate(const T& kd, const T& r_bar, const T& m2) {
  return T(2.0) * kd * math::tanh(r_bar) / (r_bar * m2);
}

/// r_∞ = √(2c/(α m₁)) [m/s] (theory §5.7).
template <class T>
T UltimateFilteredError(const T& c, const T& alpha, const T& m1) {
  return math::sqrt(T(T(2.0) * c / (alpha * m1)));
}

/// arccosh(exp(c/(α k_p))) [m]: the level bound of e_∞ (theory §5.7); e_∞ is the smaller
/// of it and artanh(r_∞/λ) when r_∞ < λ.
template <class T>
T UltimateLevelError(const T& c, const T& alpha, const T& kp) {
  return ArccoshExp(T(c / (alpha * kp)));
}

}  // namespace lyapunov
}  // namespace auvform
