#pragma once
/// @file
/// The second-order model of theory §3 evaluated from its formulas ("F_model"):
///   h = J⁻ᵀ(C₁ν + D₁ν + G₁ + τ_w1) − M(J̇ν + δ̇) − ½Ṁζ̇,
///   F = h + ½Ṁ(ζ̇_d − Λs(e)) + Mζ̈_d − MΛs′(e)ė,
/// with ζ̈_d the true acceleration of the target (the reference's ζ̈_r for a vehicle
/// following the reference, the leader's actual ζ̈_j = Jν̇ + J̇ν + δ̇ for a follower, plus
/// the ψ̈_j terms of a rotating offset). Double precision; the independent route
/// F_sim = τ_ζ − Mṙ − ½Ṁr is in lyapunov/point_check.hpp.

#include <vector>

#include <Eigen/Core>

#include "controller/formation_controller.hpp"
#include "controller/second_order_terms.hpp"

namespace auvform {
namespace lyapunov {

/// ζ̈ of a vehicle's output point from its plant state x and derivative ẋ (theory §2):
/// ζ̈ = Jν̇ + J̇ν + δ̇ = T₁(B_L ν̇ + [Ω]×g + [0, v̇, ẇ]ᵀ) [m/s²].
Eigen::Vector3d CalcOutputAcceleration(const PlantState<double>& x,
                                       const PlantState<double>& x_dot, double L);

/// ζ̈_d of vehicle i (theory §3). `y_dot` holds the plant derivatives of every vehicle
/// at (t, y) in the plant slots of the stacked layout (the controller slots are unused).
Eigen::Vector3d CalcTargetAcceleration(const FormationController& controller, int i,
                                       const ReferenceSample& ref, const Eigen::VectorXd& y,
                                       const Eigen::VectorXd& y_dot, const FleetLayout& layout);

/// The terms of the second-order model (their one home: controller/second_order_terms.hpp).
using ::auvform::SecondOrderTerms;
/// h and F of theory §3 over the scalar T (controller/second_order_terms.hpp):
/// CalcSecondOrderModel is its double instance.
using ::auvform::CalcSecondOrderTerms;

/// The terms in double precision.
using SecondOrderModel = SecondOrderTerms<double>;

/// F with τ_w ≡ 0 (F_free, the part the NN is meant to approximate, theory §5.1) of a
/// vehicle whose target is the reference (no leader), from the stacked state `y` at the
/// reference sample `ref` alone: the sway and heave accelerations it needs do not depend
/// on the torque. Over T = double, Interval, ArbInterval (the witnesses of O4.nn_budget).
/// Throws std::invalid_argument for a follower (its F carries the leader's applied force).
template <class T>
Vec3<T> CalcFreeForceOnReference(const FormationController& controller, int i,
                                 const ReferenceSample& ref, const VecX<T>& y,
                                 const FleetLayout& layout, const AuvParams<double>& params);

/// F_free of a follower i of leader j with j's applied torque set to 0 (the cascade of
/// docs/theory.md §6.4): ζ̈_d = ζ̈_j = Jν̇ + J̇ν + δ̇ and ν̇_j carries M_j⁻¹τ_ζ,j, so
/// F_free,i = [this] + M_i M_j⁻¹τ_ζ,j (+ with a rotating offset M_i τ_r,j/(m66,j cθ_j) S R_zΔᵇ),
/// the last term linear in τ_j; from the stacked state `y` alone, over T = double, Interval,
/// ArbInterval. Throws std::invalid_argument for a vehicle on the reference.
template <class T>
Vec3<T> CalcFollowerFreeForceWithoutLeaderTorque(const FormationController& controller, int i,
                                                 const ReferenceSample& ref, const VecX<T>& y,
                                                 const FleetLayout& layout, const AuvParams<double>& params,
                                                 const AuvParams<double>& leader_params);

/// h and F of theory §3 for one vehicle.
/// @param x, x_dot  the vehicle's plant state and derivative (x_dot with the same τ_w)
/// @param tau_w     the disturbance [τ_wu, τ_wv, τ_ww, τ_wq, τ_wr] used in x_dot
/// @param target_acceleration ζ̈_d [m/s²]
SecondOrderModel CalcSecondOrderModel(const AuvParams<double>& params,
                                      const VehicleControlConfig& gains,
                                      const VehicleSignals<double>& signals,
                                      const PlantState<double>& x,
                                      const PlantState<double>& x_dot,
                                      const DisturbanceVec<double>& tau_w,
                                      const Eigen::Vector3d& target_acceleration);

/// The second-order model the F check compares the simulation against: CalcSecondOrderModel
/// (the tests pass a deliberately wrong one to show that the check can fail).
using SecondOrderModelFn = SecondOrderModel (*)(const AuvParams<double>&,
                                                const VehicleControlConfig&,
                                                const VehicleSignals<double>&,
                                                const PlantState<double>&,
                                                const PlantState<double>&,
                                                const DisturbanceVec<double>&,
                                                const Eigen::Vector3d&);

/// F_dist = T₁[τ_wu, τ_wr/L + m66τ_wv/(L²m22), −τ_wq/L + m55τ_ww/(L²m33)]ᵀ, the
/// disturbance part of h (theory §3) [N]. For a follower F also carries its leader's
/// disturbances through ζ̈_j; the checks take the disturbance-free part of F as F
/// evaluated with τ_w ≡ 0 on every vehicle instead (exact, F is affine in τ_w).
Eigen::Vector3d CalcDisturbanceForce(const AuvParams<double>& params, double L,
                                     const Eigen::Matrix3d& T1,
                                     const DisturbanceVec<double>& tau_w);

/// The whole disturbance-driven part of every vehicle's F at one instant [N]. theory §3
/// calls F_dist "the disturbance-driven part of F", which holds only for a vehicle that
/// tracks the reference. A follower i of j has ζ̈_d = ζ̈_j, and ζ̈_j carries −M_j⁻¹F_dist,j,
/// so its part is F_dist,i − M_i M_j⁻¹ F_dist,j; with a rotating offset ζ̈_d also carries
/// ψ̈_j S R_z(ψ_j)Δᵇ, whose disturbance part is −τ_wr,j/(m66,j cθ_j) (plant eq. of ṙ_j), so
/// −M_i τ_wr,j/(m66,j cθ_j) S R_z(ψ_j)Δᵇ is added. F is affine in the τ_w of all vehicles,
/// so this equals F − F(τ_w ≡ 0) exactly (tests/lyapunov/identity_test.cpp checks it).
/// Indexed like the fleet; `vehicles[i].leader` must be < 0 or a valid index.
std::vector<Eigen::Vector3d> CalcDisturbancePartsOfF(
    const std::vector<AuvParams<double>>& params, const std::vector<VehicleControlConfig>& vehicles,
    const std::vector<PlantState<double>>& x, const std::vector<DisturbanceVec<double>>& tau_w);

}  // namespace lyapunov
}  // namespace auvform
