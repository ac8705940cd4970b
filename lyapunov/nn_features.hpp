#pragma once
/// @file
/// The adaptive terms of the control law (theory §4) re-evaluated from a closed-loop
/// state, in double, for the Lyapunov checks (theory §5, O5): the NN input x̄, the hidden
/// layer σ̄(V̂ᵀx̄) and the output Ŵᵀσ̄ with the clamped estimates, and ρ̂ as used.
///
/// The law's own functions compute them (FormationController::CalcAdaptiveTerms,
/// EvalHiddenLayer, BuildNnInput): there is one implementation of each §4 piece.

#include <Eigen/Core>

#include "controller/formation_controller.hpp"

namespace auvform {
namespace lyapunov {

using NnInput = Eigen::Matrix<double, kNnInputs, 1>;

/// σ̄ = [1; σ(s_V V̂ᵀx̄)], s_V = min(1, V_M/‖V̂‖_F) the clamp of theory §4.
/// @param v_hat V̂ (n_x × N_h)
Eigen::VectorXd HiddenLayer(const Eigen::Ref<const Eigen::MatrixXd>& v_hat, double v_max,
                            const NnInput& xbar);

/// Ŵ and V̂ of vehicle i read from the stacked state y (controller layout of
/// controller/formation_controller.hpp), unclamped.
Eigen::MatrixXd ReadOutputWeights(const FormationController& controller, int i,
                                  const Eigen::VectorXd& y, const FleetLayout& layout);
Eigen::MatrixXd ReadInputWeights(const FormationController& controller, int i,
                                 const Eigen::VectorXd& y, const FleetLayout& layout);

/// Ŵᵀσ̄(V̂ᵀx̄), ρ̂ and x̄ of vehicle i exactly as the law applies them at (ref, y): the
/// controller's own evaluation (FormationController::CalcAdaptiveTerms).
AdaptiveTerms<double> EvalAdaptiveTerms(const FormationController& controller, int i,
                                        const ReferenceSample& ref,
                                        const VehicleSignals<double>& signals,
                                        const Eigen::VectorXd& y, const FleetLayout& layout);

}  // namespace lyapunov
}  // namespace auvform
