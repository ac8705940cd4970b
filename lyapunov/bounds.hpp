#pragma once
/// @file
/// The constants and bounds of the Lyapunov analysis, theory §5 (reconstruction [R]),
/// as templates over the scalar: `double` for the Lyapunov module's trajectory checks and
/// `Interval` for the certified values of obligation O4 (theory §6). Instantiated for
/// both in bounds.cpp.
///
/// Everything here is conditional on hypothesis H_sat (no saturation, §5) and on the NN
/// approximation assumptions of §5 (‖W‖_F ≤ W_M, ‖V‖_F ≤ V_M, residual ≤ ρ_M).
///
/// Under `Interval`, every configuration value is lifted with EncloseDecimalAndBinary, so
/// a bound holds for the decimal the user wrote ("0.4") and for the double the simulator
/// uses; decimal constants of the formulas (0.2785) are entered as decimal text. The
/// formulas shared with `auvform tune` (c, arccosh∘exp, β, ē, r̄, r_∞, e_∞) are those of
/// lyapunov/constants.hpp, which the functions here call.

#include "common/interval.hpp"
#include "controller/formation_config.hpp"
#include "lyapunov/constants.hpp"
#include "model/auv_params.hpp"
#include "model/auv_state.hpp"

namespace auvform {
namespace lyapunov {

/// The gains of one vehicle and its masses, lifted into T.
template <class T>
struct BoundInputs {
  Vec3<T> kp, kd, lambda;         ///< K_p [N], K_d [N], Λ [1/s] (diagonals)
  T gamma_w, kappa_w, w_max;      ///< γ_W, κ_W, W_M
  T gamma_v, kappa_v, v_max;      ///< γ_V, κ_V, V_M
  T gamma_rho, kappa_rho, rho_max;///< γ, κ_ρ, ρ_M
  T epsilon;                      ///< ϵ [m/s]
  T m1, m2;                       ///< min/max of Λ_M = diag(m11, m66/L², m55/L²) [kg] (§2)
  /// The NN term is on. Off, Ŵ = V̂ = 0 and the ideal W = V = 0 are declared (ε = F_free),
  /// so V has no weight terms and c, α and V̄₀ drop theirs (docs/theory.md §5.4, "With the NN off").
  bool nn{true};
};

/// Lifts the §4 gains and the §2 masses m₁, m₂ of one vehicle.
template <class T>
BoundInputs<T> MakeBoundInputs(const VehicleControlConfig& gains, const AuvParams<double>& params);

/// c = ½κ_W W_M² + ½κ_V V_M² + ½κ_ρ ρ_M² + 3·0.2785 ρ_M ϵ (theory §5; 3·0.2785 = 0.8355,
/// one 0.2785ϵ per ζ channel from lemma O1.robust); with the NN off, without the W and V terms.
template <class T>
T CalcConstantC(const BoundInputs<T>& in);

/// α(ē, r̄) = min{β(ē) min λ, 2 min k_d tanh(r̄)/(r̄ m₂), κ_Wγ_W, κ_Vγ_V, κ_ργ} [1/s] (§5);
/// with the NN off, without κ_Wγ_W and κ_Vγ_V.
template <class T>
T CalcDecayRate(const BoundInputs<T>& in, const T& e_bar, const T& r_bar);

/// min_k λ_k · min_k k_pk: an admissible V̄ exists iff c is below it (§5) [W].
template <class T>
T CalcSemiGlobalThreshold(const BoundInputs<T>& in);

/// The box of the level set {V ≤ V̄}: r̄ = √(2V̄/m₁) [m/s], ē = arccosh(exp(V̄/min k_p)) [m].
template <class T>
struct LevelBox {
  T e_bar;
  T r_bar;
};
template <class T>
LevelBox<T> CalcLevelBox(const BoundInputs<T>& in, double v_bar);

/// α(V̄) = α(ē(V̄), r̄(V̄)) [1/s].
template <class T>
T CalcRateAtLevel(const BoundInputs<T>& in, double v_bar);

/// V̄₀ = V_e(0) + ½W_M²/γ_W + ½(V_M + ‖V̂(0)‖_F)²/γ_V + ½ρ_M²/γ, an upper bound of V(0)
/// with Ŵ(0) = 0, ρ̂(0) = 0 (§5); with the NN off V_e(0) + ½ρ_M²/γ. v_e0: the computable
/// part V_e(0) [J].
template <class T>
T CalcInitialLevel(const BoundInputs<T>& in, const T& v_e0, const T& vhat0_frobenius);

/// r_∞ = √(2c/(α m₁)) [m/s] (§5).
template <class T>
T CalcUltimateFilteredError(const T& c, const T& alpha, const T& m1);

/// e_∞,k = min{arccosh(exp(c/(α k_pk))), artanh(r_∞/λ_k) if r_∞ < λ_k certainly} [m] (§5).
template <class T>
T CalcUltimateError(const T& c, const T& alpha, const T& kp_k, const T& r_inf, const T& lambda_k);

/// V_env(t) = V̄ e^{−αt} + (c/α)(1 − e^{−αt}) [J] (§5, finite-time envelope).
template <class T>
T CalcEnvelope(const T& v_bar, const T& alpha, const T& c, double t);

/// |e_k(t)| ≤ arccosh(exp(V_env(t)/k_pk)) [m] (§5).
template <class T>
T CalcEnvelopeErrorBound(const T& v_env, const T& kp_k);

/// The semi-global result of §5 for one vehicle.
template <class T>
struct SemiGlobalBounds {
  T c;                        ///< §5 constant c
  T threshold;                ///< min λ · min k_p
  Tribool exists{Tribool::kUnknown};  ///< c < threshold (certain for Interval)
  // The rest is meaningful only when exists == kTrue.
  double v_bar_star{0.0};     ///< a V̄ ≥ the root of α(V̄)V̄ = c with c ≤ α(V̄)V̄ certain
  T v_bar0;                   ///< V̄₀, bound of V(0)
  double v_bar{0.0};          ///< V̄ = max(V̄₀ (upper end), V̄*), the invariant level
  T alpha;                    ///< α(V̄): the rate of the transient envelope from V̄
  T e_bar, r_bar;             ///< the box of {V ≤ V̄}
  /// α(V̄*) ≤ α at the root of α(V̄)V̄ = c (α is non-increasing in V̄): the rate of the
  /// ultimate bounds, since limsup V ≤ the root whatever V̄₀ (§5.7).
  T alpha_star;
  T r_inf;                    ///< r_∞ = √(2c/(α(V̄*) m₁)) [m/s]
  Vec3<T> e_inf;              ///< e_∞ per channel, from α(V̄*) [m]
  /// The same bounds with the rate α(V̄) of the initial level, as computed before the
  /// fixed-point argument: never smaller than r_inf, e_inf; reported for comparison.
  T r_inf_at_v_bar;
  Vec3<T> e_inf_at_v_bar;     ///< e_∞ per channel from α(V̄) [m]
  bool level_certified{false};///< c ≤ α(V̄)V̄ holds for the chosen V̄ (certain for Interval)
};

/// The existence criterion, V̄* by bisection of the increasing α(V̄)V̄ − c, V̄ =
/// max(V̄₀, V̄*), α(V̄) for the transient envelope, and the ultimate bounds from α(V̄*)
/// (§5.7). v_e0 and vhat0_frobenius as in CalcInitialLevel.
template <class T>
SemiGlobalBounds<T> CalcSemiGlobalBounds(const BoundInputs<T>& in, const T& v_e0,
                                         const T& vhat0_frobenius);

/// The same with V̄* given instead of solved for (the checker's second arithmetic
/// re-evaluates O4 at the levels the first one chose). level_certified then also needs
/// c ≤ α(V̄*)V̄* to hold certainly in T.
template <class T>
SemiGlobalBounds<T> CalcSemiGlobalBoundsAtLevel(const BoundInputs<T>& in, const T& v_e0,
                                                const T& vhat0_frobenius, double v_bar_star);

}  // namespace lyapunov
}  // namespace auvform
