#pragma once
/// @file
/// Obligation O6 of theory §6 (adversarial consistency): the worst case J* found by the
/// search of §7 against the bound the finite-time envelope of §5 implies for the same
/// horizon and window,
///   B = Σ_i Σ_k sup_{t ∈ [T_h − T_w, T_h]} ē_k,i(t)²,   ē_k,i(t) = arccosh(exp(V_env,i(t)/k_pk,i)),
/// valid for every objective of §7 (each is at most the window's max of Σ_i‖e_i‖²).
///  * some vehicle fails the semi-global condition (c ≥ min λ · min k_p, O4 INCONCLUSIVE)
///    → INCONCLUSIVE, with c and the threshold;
///  * J* > B → REFUTED, the disturbance is the witness; the result records whether the
///    witness run saturated (H_sat void) or needed ρ > ρ_M (the §5 residual bound void),
///    since either voids a hypothesis rather than the algebra;
///  * else NOT REFUTED (sampled), with the tightness ratio J*/B: a search that stays below
///    the bound proves nothing, so O6 is never PROVED.
/// Arithmetic: floating (the envelope in double, J from the double simulation).

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "adversary/o6_result.hpp"
#include "adversary/problem.hpp"
#include "common/verdict.hpp"

namespace auvform {
namespace adversary {

/// O6 for the witness p (its run `witness`, whose J is J*).
O6Result EvaluateO6(const AdversaryProblem& problem, const Eigen::VectorXd& p,
                    const WitnessRun& witness);

}  // namespace adversary
}  // namespace auvform
