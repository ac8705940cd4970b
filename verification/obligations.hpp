#pragma once
/// @file
/// The proof obligations O1–O4 and O7 of theory §6, each returned as Obligation values
/// (verification/obligation.hpp) ready for certificate.json.

#include <limits>
#include <string>
#include <functional>
#include <optional>
#include <vector>

#include "verification/branch_and_bound.hpp"
#include "verification/inputs.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

/// +∞, the slack of a box the predicate need not decide.
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The sector bounds of O1 need a box |e| ≤ ē, |r| ≤ r̄ and where it came from.
struct SectorBox {
  /// ē, bound of each |e_k| [m].
  double e_bar{1.0};
  /// r̄, bound of each |r_k| [m/s].
  double r_bar{1.0};
  std::string source;  ///< "semi-global level V̄ of O4", "O7 box B", ...
};

/// O1 (§5/§6): x tanh x ≥ 0, ln cosh x ≥ ½tanh²x, |x| − x tanh(x/ϵ) ≤ 0.2785ϵ and the
/// Frobenius-norm identity.
std::vector<Obligation> RunO1General(const BnbOptions& options);

/// O1 sector bounds tanh²e ≥ β(ē) ln cosh e on |e| ≤ ē and r tanh r ≥ (tanh r̄/r̄) r² on
/// |r| ≤ r̄ for the box `sector`; ids get `suffix`.
std::vector<Obligation> RunO1Sectors(const SectorBox& sector, const std::string& suffix,
                                     const BnbOptions& options);

/// O2 (§2): det J = L² ∌ 0, T₁ᵀT₁ = I, m₁I ≤ M ≤ m₂I over |θ| ≤ θ_max, ψ ∈ [−π, π].
std::vector<Obligation> RunO2(const VerificationInputs& in, const VehicleGroup& group,
                              const BnbOptions& options);

/// O3 (theory §4.8, §6.3): the saturation bound per channel u, q, r — the box variant
/// (O3.tau_k) and the joint-NN variant (O3.joint_k).
std::vector<Obligation> RunO3(const VerificationInputs& in, const VehicleGroup& group,
                              const BnbOptions& options);

/// O4 (§5): the certified constants, the semi-global condition and the ultimate bounds.
/// `saturation_free`: O3 proved for every channel (H_sat certified).
Obligation RunO4(const VehicleGroup& group, bool saturation_free);

/// The checker's second arithmetic for O4 (docs/theory.md §9.7): re-evaluates the §5
/// formulas in ArbInterval at the levels V̄, V̄* the claims name and returns one line per
/// certified interval that does not contain Arb's enclosure (Arb's is the tighter one), or
/// per decision (criterion, level certification) Arb does not confirm. Empty: confirmed.
/// `evaluated`, if set, is raised by the number of intervals compared.
std::vector<std::string> CrossCheckO4InArb(const nlohmann::json& inputs, const nlohmann::json& claims,
                                           long* evaluated = nullptr);

/// O4.nn_budget (§5.1, §6.4): A_NN with the budget A_rho leaves it, refuted at a start
/// state on the reference where ||F_free|| - W_M sqrt(N_h+1) > rho_M - d_F in both
/// arithmetics. When Omega is stated (O4's level box and a PROVED `o8`, the group's O8 with its
/// verdict and claims; verification/nn_budget_omega.hpp), W = 0 is declared and a branch and
/// bound bounds sup over Omega of ||F_free||: PROVED below rho_M - d_F in both arithmetics,
/// REFUTED at a point of Omega above rho_M - d_F + W_M sqrt(N_h+1), else INCONCLUSIVE with the
/// bound and the best point.
Obligation RunNnBudget(const VehicleGroup& group, const Obligation& o8, const BnbOptions& options);
/// The start states' test alone (no O8 run, so no Omega): what `tune` asks.
Obligation RunNnBudget(const VehicleGroup& group);
/// RunNnBudget without its evaluation.
Obligation DescribeNnBudget(const VehicleGroup& group, const Obligation& o8);
/// The evaluation of RunNnBudget for an obligation whose id, recipe and inputs are set.
void SearchNnBudget(const BnbOptions& options, Obligation* o);

/// The bound S_k of the paper's terms of |tau_c,k| that O3.comp_k adds the compensation to:
/// the smaller certified sup of O3.tau_k and O3.joint_k among the PROVED ones.
struct CompensationBase {
  std::optional<double> sup;  ///< S_k [N or N*m]; empty when neither is PROVED
  std::string from;           ///< the id it comes from ("" when empty)
};
/// CompensationBase of channel k (0 = u, 1 = q, 2 = r) of the group with `suffix`, from the
/// verdicts and claims of its O3 channels.
CompensationBase FindCompensationBase(const std::string& suffix, int k,
                                      const std::function<Verdict(const std::string&)>& verdict_of,
                                      const std::function<nlohmann::json(const std::string&)>& claims_of);
/// O3.comp_k (docs/theory.md §4.10, §6.3): with the nominal-model compensation, S_k + sup over
/// Omega of |J(:,k)^T F_hat| <= tau_bar_k by branch and bound over Omega (`o8`: the group's O8
/// with its verdict and claims); INCONCLUSIVE without a base or without Omega; never REFUTED.
/// Without its search.
Obligation DescribeO3Comp(const VehicleGroup& group, const Obligation& o8, int k, const CompensationBase& base);
/// The search and verdict of an O3.comp obligation whose id, recipe and inputs are set.
void SearchO3Comp(const BnbOptions& options, Obligation* o);

/// O7 (§6): region certificate of the saturated core loop (simplified loop, per axis).
std::vector<Obligation> RunO7(const VehicleGroup& group, const BnbOptions& options);

// The same obligations described without their searches (id, recipe, statement, section,
// method, arithmetic, hypothesis, margin unit, inputs): what check-certificate compares a
// certificate with when it re-derives the obligations from the scenario.
/// RunO1General without its searches.
std::vector<Obligation> DescribeO1General();
/// RunO1Sectors without its searches.
std::vector<Obligation> DescribeO1Sectors(const SectorBox& sector, const std::string& suffix);
/// RunO2 without its searches.
std::vector<Obligation> DescribeO2(const VerificationInputs& in, const VehicleGroup& group);
/// RunO3 without its searches.
std::vector<Obligation> DescribeO3(const VerificationInputs& in, const VehicleGroup& group);
/// RunO7 without its searches.
std::vector<Obligation> DescribeO7(const VehicleGroup& group);

/// The default O7 box B = 2 × the smallest box holding the group's initial core states,
/// per ζ axis: ē_k = 2 max|e_k(0)|, r̄_k = 2 max|r_k(0)| (at least 0.1 m, 0.1 m/s).
void DefaultCoreBox(const VehicleGroup& group, Eigen::Vector3d* e_bar, Eigen::Vector3d* r_bar);

/// Suffix "/tag" for groups of a multi-group scenario, "" otherwise.
std::string GroupSuffix(const VehicleGroup& group);

}  // namespace verification
}  // namespace auvform
