#pragma once
/// @file
/// The pieces of the hand-derived adjoint of adversary/adjoint.cpp (AdversaryProblem::
/// AdjointGradient, docs/theory.md §7.3), exposed so that each can be checked on its own
/// against differences of the closed loop it transposes (tests/adversary/adjoint_test.cpp).
#include <Eigen/Core>
#include <vector>

#include "adversary/problem.hpp"
#include "adversary/simulation.hpp"

namespace auvform {
namespace adversary {

/// ȳ += (∂f/∂y)ᵀ k̄ and p̄ += (∂f/∂p)ᵀ k̄ for the closed loop's right-hand side f(t, y; p)
/// (ClosedLoopSystem::CalcDerivative) with the selected channels' knots as p.
void AddRhsAdjoint(const AdversarialSystem<double>& sys, const std::vector<SelectedChannel>& channels,
                   const AdversaryConfig& config, double t, const Eigen::VectorXd& y,
                   const Eigen::VectorXd& kbar, Eigen::VectorXd* ybar, Eigen::VectorXd* pbar);

/// λ ← (∂P/∂y)ᵀ λ for the after-step projection P (rescale of Ŵ, V̂ onto their balls,
/// clamp of ρ̂; FormationController::ProjectEstimates) at the state y_pre it is applied to.
void ApplyPostStepAdjoint(const AdversarialSystem<double>& sys, const Eigen::VectorXd& y_pre,
                          Eigen::VectorXd* lambda);

}  // namespace adversary
}  // namespace auvform
