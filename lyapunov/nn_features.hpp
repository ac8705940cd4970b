#pragma once
/// @file
/// The adaptive terms of the control law (SPEC.md §4) re-evaluated from a closed-loop
/// state, in double, for the Lyapunov checks (SPEC.md §5, O5): the NN input x̄, the hidden
/// layer σ̄(V̂ᵀx̄) and the output Ŵᵀσ̄ with the clamped estimates, and ρ̂ as used.
///
/// The controller does not expose these numbers; they are recomputed here from the
/// estimates stored in the state with the same clamping rule (BallScale). Any difference
/// from what the controller applied shows up as a failure of the dV_e/dt identity check.

#include <Eigen/Core>

#include "controller/formation_controller.hpp"

namespace auvform {
namespace lyapunov {

using NnInput = Eigen::Matrix<double, kNnInputs, 1>;

/// x̄ = [1; s(e); ė; ζ̇_d; a_ff; sθ; cθ; sψ; cψ; u; v; w; q; r] (SPEC.md §4), a_ff = ζ̈_r.
NnInput BuildNnInput(const VehicleSignals<double>& signals, const PlantState<double>& x,
                     const Eigen::Vector3d& a_ff);

/// σ̄ = [1; σ(s_V V̂ᵀx̄)], s_V = min(1, V_M/‖V̂‖_F) the clamp of SPEC.md §4.
/// @param v_hat V̂ (n_x × N_h)
Eigen::VectorXd HiddenLayer(const Eigen::Ref<const Eigen::MatrixXd>& v_hat, double v_max,
                            const NnInput& xbar);

/// Ŵ and V̂ of vehicle i read from the stacked state y (controller layout of
/// controller/formation_controller.hpp), unclamped.
Eigen::MatrixXd ReadOutputWeights(const FormationController& controller, int i,
                                  const Eigen::VectorXd& y, const FleetLayout& layout);
Eigen::MatrixXd ReadInputWeights(const FormationController& controller, int i,
                                 const Eigen::VectorXd& y, const FleetLayout& layout);

/// The adaptive part of τ_ζ,c as the controller uses it at (t, y).
struct AdaptiveTerms {
  Eigen::Vector3d nn_output{Eigen::Vector3d::Zero()};  ///< Ŵᵀσ̄̂ with clamped Ŵ, V̂ [N]
  double rho_hat{0.0};                                 ///< clamp(ρ̂, 0, ρ_M) [N]
  NnInput xbar{NnInput::Zero()};                       ///< x̄ (zero when the NN is off)
};

/// Ŵᵀσ̄(V̂ᵀx̄) and ρ̂ of vehicle i; zero for a term that is switched off.
AdaptiveTerms EvalAdaptiveTerms(const FormationController& controller, int i,
                                const VehicleSignals<double>& signals,
                                const Eigen::Vector3d& a_ff, const Eigen::VectorXd& y,
                                const FleetLayout& layout);

}  // namespace lyapunov
}  // namespace auvform
