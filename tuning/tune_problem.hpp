#pragma once
/// @file
/// The optimisation problem of `auvform tune --objective certified` (docs/theory.md §8.8),
/// written once over the scalar so that Ipopt gets exact derivatives by AutoDiff.
///
/// Variables: the 19 design parameters of controller/gains.hpp (k_p, k_d, λ per axis, γ_W,
/// κ_W, W_M, γ_V, κ_V, V_M, γ, κ_ρ, ρ_M, ϵ), then the level v (V̄* ≥ the root of
/// α(V̄)V̄ = c), the rate a (≤ α(v)) and the epigraph t of the objective. Frozen parameters have equal bounds.
/// Constraints, each in the form g ≥ 0 unless noted:
///   sat_k     sup|τ_c,k| / τ̄_k ≤ 1 − margin    (O3, joint NN bound, exact sup, §4.8)
///   crit_ij   λ_i k_pj − (1 + margin) c          (the O4 criterion, min·min split)
///   rho       ρ_M − (1 + margin) d_F              (A_ρ)
///   budget_p  W_M√(N_h+1) + ρ_M − d_F − (1 + margin)‖F_free,p(λ)‖  (O4.nn_budget at start
///             point p: F_free there is affine in λ, a_p + B_p λ; unused rows are 1)
///   wstar     W_M − (1 + margin) ‖W*‖_F           (the sampled A_NN check)
///   beta_ik   β(ē_k(v)) λ_i − a,  ē_k = arccosh(exp(v/k_pk))
///   kd_i      2 k_di tanh(r̄)/(r̄ m₂) − a,  r̄ = √(2v/m₁)
///   adapt_*   κ_Wγ_W − a, κ_Vγ_V − a, κ_ργ − a
///   level     a v − c
///   epi_k     t − arccosh(exp(c/(a k_pk)))                  (branch 0, the level bound)
///             λ_k tanh t − r_∞, r_∞ = √(2c/(a m₁))           (branch 1, the filtered-error bound
///             t ≥ artanh(r_∞/λ_k), written without artanh's pole)
/// The objective is t. e_∞ of §5.7 is the smaller of the two bounds, a min that is not
/// smooth: the solve runs once per branch and keeps the better (tune.cpp). c, ē, β, r̄,
/// the k_d rate, r_∞ and the level bound of e_∞ are lyapunov/constants.hpp's, the
/// formulas O4 certifies.

#include <cmath>
#include <string>
#include <vector>

#include "common/math.hpp"
#include "controller/gains.hpp"
#include "lyapunov/constants.hpp"

namespace auvform {
namespace tuning {

/// Variable indices: the kTuneVariable gains of controller/gains.hpp in their order (per
/// axis x, y, z), then the level, the rate and the bound.
namespace var {
inline constexpr int kKp = TuneVariableIndex(&VehicleControlConfig::kp);          ///< k_p x, y, z
inline constexpr int kKd = TuneVariableIndex(&VehicleControlConfig::kd);          ///< k_d x, y, z
inline constexpr int kLambda = TuneVariableIndex(&VehicleControlConfig::lambda);  ///< λ x, y, z
inline constexpr int kGammaW = TuneVariableIndex(&VehicleControlConfig::gamma_w);
inline constexpr int kKappaW = TuneVariableIndex(&VehicleControlConfig::kappa_w);
inline constexpr int kWMax = TuneVariableIndex(&VehicleControlConfig::w_max);
inline constexpr int kGammaV = TuneVariableIndex(&VehicleControlConfig::gamma_v);
inline constexpr int kKappaV = TuneVariableIndex(&VehicleControlConfig::kappa_v);
inline constexpr int kVMax = TuneVariableIndex(&VehicleControlConfig::v_max);
inline constexpr int kGammaRho = TuneVariableIndex(&VehicleControlConfig::gamma_rho);
inline constexpr int kKappaRho = TuneVariableIndex(&VehicleControlConfig::kappa_rho);
inline constexpr int kRhoMax = TuneVariableIndex(&VehicleControlConfig::rho_max);
inline constexpr int kEpsilon = TuneVariableIndex(&VehicleControlConfig::epsilon);
inline constexpr int kDesign = TuneVariableCount();  ///< number of design variables
inline constexpr int kLevel = kDesign;               ///< v
inline constexpr int kRate = kDesign + 1;            ///< a
inline constexpr int kBound = kDesign + 2;           ///< t
inline constexpr int kCount = kDesign + 3;
// Every gain the constraints name is a tune variable of controller/gains.hpp.
static_assert(kKp >= 0 && kKd >= 0 && kLambda >= 0 && kGammaW >= 0 && kKappaW >= 0 && kWMax >= 0 &&
                  kGammaV >= 0 && kKappaV >= 0 && kVMax >= 0 && kGammaRho >= 0 && kKappaRho >= 0 &&
                  kRhoMax >= 0 && kEpsilon >= 0,
              "a gain of the constraints is not a kTuneVariable of controller/gains.hpp");
}  // namespace var

/// The numbers the constraints use that `tune` does not change.
struct TuneConstants {
  double theta_max{1.4};               ///< attitude envelope [rad]
  double tau_limit[3]{300, 150, 150};  ///< τ̄ [N, N·m, N·m]
  int hidden{10};                      ///< N_h
  double L{1.0};                       ///< output-point offset [m]
  double m1{80}, m2{215};              ///< min/max of Λ_M [kg]
  double d_f{0.0};                     ///< certified bound of the disturbance part of F [N]
  double w_star{0.0};                  ///< fitted ‖W*‖_F of the run [-]
  double saturation_margin{0.02}, criterion_margin{0.05}, rho_margin{0.02}, w_star_margin{0.1};
  /// Which e_∞ bound the epigraph holds: 0 the level bound, 1 the filtered-error bound.
  int branch{0};
  /// Start points of O4.nn_budget the solve keeps within the budget (at most kStartPoints).
  static constexpr int kStartPoints = 4;
  int start_points{0};                 ///< rows in use
  double start_a[kStartPoints][3]{};   ///< F_free at λ = 0 [N]
  double start_b[kStartPoints][3][3]{};  ///< ∂F_free,k/∂λ_j [N·s]
};


/// Number of constraints and their names, in order.
inline constexpr int kConstraintCount = 3 + 9 + 1 + TuneConstants::kStartPoints + 1 + 9 + 3 + 3 + 1 + 3;
std::vector<std::string> ConstraintNames();

/// sup over θ ∈ [−θ_m, θ_m] of a cos θ + b |sin θ| for a, b ≥ 0.
template <class T>
T SupCosSin(const T& a, const T& b, double theta_max) {
  const double at = std::atan2(math::Value(b), math::Value(a));
  const T norm_sq = a * a + b * b;
  if (at <= theta_max) return math::sqrt(norm_sq);
  return a * T(std::cos(theta_max)) + b * T(std::sin(theta_max));
}

/// c of docs/theory.md §5 at the design x (lyapunov::ConstantC).
template <class V>
typename V::Scalar ConstantC(const V& x) {
  return lyapunov::ConstantC(x[var::kKappaW], x[var::kWMax], x[var::kKappaV], x[var::kVMax],
                             x[var::kKappaRho], x[var::kRhoMax], x[var::kEpsilon]);
}

/// The exact sup of |τ_c,k| over the attitude envelope and the admissible τ_ζ,c with the
/// joint NN bound (docs/theory.md §4.8): box weights w_j = k_pj + k_dj + ρ_M, ball
/// n = W_M √(N_h + 1).
template <class V>
typename V::Scalar TorqueSup(const V& x, const TuneConstants& k, int channel) {
  using T = typename V::Scalar;
  T w[3];
  for (int j = 0; j < 3; ++j) w[j] = x[var::kKp + j] + x[var::kKd + j] + x[var::kRhoMax];
  const T n = x[var::kWMax] * T(std::sqrt(k.hidden + 1.0));
  const T horizontal_sq = w[0] * w[0] + w[1] * w[1];
  const T horizontal = math::sqrt(horizontal_sq);
  if (channel == 0) return SupCosSin<T>(horizontal, w[2], k.theta_max) + n;           // J(:,0) = T1 e1
  if (channel == 1) return T(k.L) * (SupCosSin<T>(w[2], horizontal, k.theta_max) + n);  // −L T1 e3
  return T(k.L) * (horizontal + n);                                                // L T1 e2
}

/// g(x) in the order of ConstraintNames (see the file comment for the forms and bounds).
template <class V>
void EvalConstraints(const V& x, const TuneConstants& k, V* g) {
  using T = typename V::Scalar;
  g->resize(kConstraintCount);
  int i = 0;
  const T c = ConstantC(x);
  for (int ch = 0; ch < 3; ++ch) (*g)[i++] = TorqueSup(x, k, ch) / T(k.tau_limit[ch]);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      (*g)[i++] = x[var::kLambda + a] * x[var::kKp + b] - T(1.0 + k.criterion_margin) * c;
    }
  }
  (*g)[i++] = x[var::kRhoMax] - T((1.0 + k.rho_margin) * k.d_f);
  const T budget = x[var::kWMax] * T(std::sqrt(k.hidden + 1.0)) + x[var::kRhoMax] - T(k.d_f);
  for (int p = 0; p < TuneConstants::kStartPoints; ++p) {
    if (p >= k.start_points) {
      (*g)[i++] = T(1.0);  // unused: a constant row kept inactive (at 0 it would be active with no gradient)
      continue;
    }
    T norm_sq(1e-12);  // keeps the root smooth at 0
    for (int r = 0; r < 3; ++r) {
      T f(k.start_a[p][r]);
      for (int j = 0; j < 3; ++j) f = f + T(k.start_b[p][r][j]) * x[var::kLambda + j];
      norm_sq = norm_sq + f * f;
    }
    (*g)[i++] = budget - T(1.0 + k.rho_margin) * math::sqrt(norm_sq);
  }
  (*g)[i++] = x[var::kWMax] - T((1.0 + k.w_star_margin) * k.w_star);
  const T& v = x[var::kLevel];
  const T& rate = x[var::kRate];
  for (int axis = 0; axis < 3; ++axis) {
    const T e_bar = lyapunov::LevelError(v, x[var::kKp + axis]);
    const T beta = lyapunov::Beta(e_bar);
    for (int a = 0; a < 3; ++a) (*g)[i++] = beta * x[var::kLambda + a] - rate;
  }
  const T r_bar = lyapunov::LevelFilteredError(v, T(k.m1));
  for (int a = 0; a < 3; ++a) {
    (*g)[i++] = lyapunov::FilteredErrorRate(x[var::kKd + a], r_bar, T(k.m2)) - rate;
  }
  (*g)[i++] = x[var::kKappaW] * x[var::kGammaW] - rate;
  (*g)[i++] = x[var::kKappaV] * x[var::kGammaV] - rate;
  (*g)[i++] = x[var::kKappaRho] * x[var::kGammaRho] - rate;
  (*g)[i++] = rate * v - c;
  const T r_inf = lyapunov::UltimateFilteredError(c, rate, T(k.m1));
  for (int axis = 0; axis < 3; ++axis) {
    if (k.branch == 0) {
      (*g)[i++] = x[var::kBound] - lyapunov::UltimateLevelError(c, rate, x[var::kKp + axis]);
    } else {
      (*g)[i++] = x[var::kLambda + axis] * math::tanh(x[var::kBound]) - r_inf;
    }
  }
}

}  // namespace tuning
}  // namespace auvform
