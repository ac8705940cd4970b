#pragma once
/// @file
/// The pointwise checks of theory §3, §5 (obligation O5 of §6) at one instant (t, y) of a
/// closed-loop formation run, for one vehicle:
///  * F two ways: F_model from the formulas (lyapunov/second_order.hpp) and
///    F_sim = τ_ζ − Mṙ − ½Ṁr, where ṙ and Ṁ are forward-mode AutoDiff directional
///    derivatives of r(y, t) and M(y) along the closed-loop vector field f(t, y), plus the
///    explicit time dependence of r through the reference (∂ζ_d/∂t = ζ̇_r,
///    ∂ζ̇_d/∂t = ζ̈_r), added exactly — no finite differences.
///  * dV_e/dt two ways: the AutoDiff directional derivative of
///    V_e = ½rᵀMr + Σ k_pk ln cosh e_k (plus its explicit time part), and the right-hand
///    side of the identity of theory §5 evaluated with F_model and the control law's
///    correct signs.

#include <Eigen/Core>

#include "controller/closed_loop.hpp"
#include "controller/formation_controller.hpp"
#include "lyapunov/nn_features.hpp"
#include "lyapunov/second_order.hpp"

namespace auvform {
namespace lyapunov {

using FormationSystem = ClosedLoopSystem<FormationController>;

/// Floors of the relative residuals (denominators never drop below these) [N], [W].
inline constexpr double kForceFloor = 1e-9;
inline constexpr double kPowerFloor = 1e-12;

/// Everything shared by the vehicles at one instant.
struct InstantInputs {
  double t{0.0};
  ReferenceSample ref;
  const Eigen::VectorXd* y{nullptr};
  const FleetProbe* probe{nullptr};
  Eigen::VectorXd y_dot;       ///< plant slots: f(t, y) with τ_s and τ_w of the probe
  Eigen::VectorXd y_dot_free;  ///< plant slots: the same with τ_w ≡ 0
  VecX<AutoDiff> y_ad;         ///< y, derivative direction 0 seeded with y_dot
};

/// The terms of the §5 identity
/// dV_e/dt = −s(e)ᵀK_pΛs(e) − rᵀK_d s(r) + rᵀ(Ŵᵀσ̄̂ − F) − ρ̂ rᵀtanh(r/ϵ) + rᵀJ⁻ᵀ(τ_s − τ_c)
/// (+ rᵀF̂ with the nominal-model compensation, docs/theory.md §4.10) [W].
struct IdentityTerms {
  double error_decay{0.0};  ///< −s(e)ᵀK_pΛs(e)
  double damping{0.0};      ///< −rᵀK_d s(r)
  double nn{0.0};           ///< rᵀŴᵀσ̄̂
  double model{0.0};        ///< −rᵀF
  double robust{0.0};       ///< −ρ̂ rᵀtanh(r/ϵ)
  double saturation{0.0};   ///< rᵀJ⁻ᵀ(τ_s − τ_c)
  double compensation{0.0}; ///< rᵀF̂ (0 without the compensation)
  double Sum() const {
    return error_decay + damping + nn + model + robust + saturation + compensation;
  }
  double AbsSum() const;
};

/// The result for one vehicle at one instant.
struct PointCheck {
  VehicleSignals<double> signals;  ///< e, ė, r, ζ, ζ_d, ... as the controller computes them
  AdaptiveTerms<double> adaptive;  ///< Ŵᵀσ̄̂, ρ̂, x̄ as used
  Eigen::Matrix3d M;               ///< M [kg]
  double v_e{0.0};                 ///< V_e [J]
  Eigen::Vector3d f_model, f_sim;  ///< F two ways [N]
  Eigen::Vector3d f_free;          ///< F_model with τ_w ≡ 0 on every vehicle [N]
  /// F̂, the law's nominal-model compensation (0 when off; docs/theory.md §4.10) [N].
  Eigen::Vector3d compensation{Eigen::Vector3d::Zero()};
  /// ‖F_model − F_sim‖₂ / max(‖F_model‖₂, ‖F_sim‖₂, kForceFloor).
  double f_residual{0.0};
  double dvdt_ad{0.0};             ///< dV_e/dt by AutoDiff [W]
  IdentityTerms identity;          ///< the §5 right-hand side, term by term
  /// |dV_e/dt_AD − Σ terms| / max(|dV_e/dt_AD|, Σ|terms|, kPowerFloor): relative to the
  /// size of the terms that cancel, since dV_e/dt itself crosses zero.
  double dvdt_residual{0.0};
};

/// Evaluates the checks along a run of one formation scenario.
class PointEvaluator {
 public:
  /// Builds the same closed loop as the simulation (throws std::invalid_argument as the
  /// controller does for a bad configuration).
  /// `model` is the second-order model of the F check (CalcSecondOrderModel but in tests).
  PointEvaluator(const Fleet& fleet, const FormationConfig& config,
                 SecondOrderModelFn model = &CalcSecondOrderModel);

  const FormationSystem& system() const { return system_; }
  const FormationController& controller() const { return system_.controller(); }
  const FleetLayout& layout() const { return system_.layout(); }

  /// The vector field and the seeded AutoDiff state at (t, y). `probe` must be the probe
  /// of CalcDerivative(t, y) (as a StepObserver receives it); both must outlive the result.
  InstantInputs Prepare(double t, const Eigen::VectorXd& y, const FleetProbe& probe) const;

  /// The checks of vehicle i at the prepared instant.
  PointCheck Evaluate(int i, const InstantInputs& in) const;

  /// V_e of vehicle i at (t, y) (theory §5) [J].
  double CalcVe(int i, double t, const Eigen::VectorXd& y) const;

 private:
  PlantState<double> PlantDerivative(int j, const Eigen::VectorXd& y, const VehicleProbe& p,
                                     bool with_disturbance) const;
  void EvaluateAutoDiff(int i, const InstantInputs& in, PointCheck* out) const;
  IdentityTerms CalcIdentity(int i, const InstantInputs& in, const PointCheck& pc) const;

  FormationSystem system_;
  SecondOrderModelFn model_;
};

}  // namespace lyapunov
}  // namespace auvform
