#pragma once
/// @file
/// The hypotheses each verdict rests on (docs/theory.md §6.9), derived the same way by
/// `auvform verify` and by `auvform check-certificate`: from the obligation's own inputs and
/// the verdicts of the obligations before it in the certificate. Only O4 rests on
/// hypotheses; the other obligations claim facts over their stated domains.

#include <nlohmann/json.hpp>

#include <limits>
#include <map>
#include <string>
#include <vector>

#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

/// What the derivation needs of an obligation that came earlier.
struct EarlierObligation {
  Verdict verdict{Verdict::kInconclusive};  ///< its (re-checked) verdict
  nlohmann::json inputs;                    ///< its inputs
  nlohmann::json claims;                    ///< its claims (O8's blocking face for A0's evidence)
  double margin{std::numeric_limits<double>::quiet_NaN()};  ///< its margin (NaN: not known)
};

/// Earlier obligations by id.
using EarlierObligations = std::map<std::string, EarlierObligation>;

/// The hypotheses of the obligation `id` of recipe `recipe` with `inputs`, given the
/// obligations before it. O4 (docs/theory.md §5.1, §6.4, §10.6):
///  * H_sat — PROVED by the three O3 channels of its group (box or joint variant), else
///    INCONCLUSIVE with O3's verdicts and margins (the bounds hold while the run stays
///    unsaturated);
///  * A_rho — its checkable part ρ_M ≥ d̄_F, the certified bound of the whole disturbance
///    part of F (inputs "rho_max", "disturbance_part_bound"): PROVED or REFUTED with the
///    margin (INCONCLUSIVE when the enclosures overlap);
///  * A_NN — ideal weights within W_M, V_M with ε_N + |ω| ≤ ρ_M − d̄_F on Ω_x: REFUTED
///    when O4.nn_budget of the group is (a start state no admissible W covers), else
///    INCONCLUSIVE with O4.nn_budget's numbers;
///  * A0 — the closed loop stays in the attitude envelope with v, w bounded: PROVED by
///    O8.invariant_box of its group, REFUTED when O8 is, else INCONCLUSIVE with O8's reason;
///  * the lemmas it uses — O1.robust, O1.frobenius, O1.sector_e/r of its group on the box
///    of its level set, O2.M_bounds of its group — PROVED by those obligations, REFUTED when
///    one is REFUTED, INCONCLUSIVE (with the reason) otherwise.
/// None is ASSUMED: a PROVED derivation with an INCONCLUSIVE hypothesis is INCONCLUSIVE.
std::vector<Hypothesis> DeriveHypotheses(const std::string& recipe_id, const std::string& id,
                                         const nlohmann::json& inputs,
                                         const nlohmann::json& claims,
                                         const EarlierObligations& earlier);

/// The checker's second look at the numbers behind the hypotheses: A_rho's margin
/// rho_M - d_F again in Arb, which must give the status Boost.Interval gave (PROVED: the
/// margin certainly >= 0, REFUTED: certainly < 0). Returns the problem, or "" when Arb
/// agrees or the obligation has no such hypothesis. `evaluated` is raised by the margins
/// compared.
std::string CrossCheckHypothesesInArb(const nlohmann::json& inputs, const std::vector<Hypothesis>& hypotheses,
                                      long* evaluated);

}  // namespace verification
}  // namespace auvform
