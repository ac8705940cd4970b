#pragma once
/// @file
/// How each obligation's predicates are rebuilt from its stored inputs — shared by
/// `auvform verify` (which searches) and `auvform check-certificate` (which only replays
/// the stored split trees), so both evaluate the very same interval predicates.

#include <nlohmann/json.hpp>

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "verification/branch_and_bound.hpp"
#include "verification/obligation.hpp"

namespace auvform {
namespace verification {

/// One part of an obligation: its domain and predicate. A domain with an infinite bound
/// is a tail: it is never split, its predicate encodes a monotonicity/asymptotic argument.
struct PartSpec {
  /// The part's name in the certificate ("core", "tail+", ...).
  std::string name;
  /// The box the part's claim is proved over.
  Box domain;
  /// The claim on boxes of the domain.
  Predicate predicate;
};

/// A stored part after replay: its leaves re-evaluated by the checker.
struct ReplayedPart {
  /// The part's name, as stored.
  std::string name;
  std::vector<Leaf> leaves;  ///< kinds as stored; slack recomputed
  bool proved{false};        ///< every leaf T or H
  double margin{0.0};        ///< recomputed minimum slack
  /// The stored part's blocking term, checked against the widest undecided leaf ("" when
  /// it has none): what O7's details repeat.
  std::string blocking;
};

/// What one arithmetic evaluated for an expectation besides the leaves.
struct EvaluationCounts {
  long witnesses{0};  ///< witness points (or attitudes, replays) re-evaluated
  long derived{0};    ///< derived numbers re-evaluated (attained values, levels, bounds, limits)
};

/// What the checker expects the stored obligation to say.
struct Expectation {
  /// The verdict the stored obligation must state.
  Verdict verdict{Verdict::kInconclusive};
  /// The margin it must state (in its margin_unit).
  double margin{0.0};
  std::vector<std::string> problems;  ///< mismatches found by the recipe itself
  EvaluationCounts boost;  ///< evaluated in Boost.Interval
  EvaluationCounts arb;    ///< evaluated in Arb
  /// The stored fields the recipe re-derives, each the whole value verify writes there: the
  /// checker compares them with the stored "claims", "details" and "witness" key for key
  /// (null: the recipe does not re-derive that field, and the checker says so).
  nlohmann::json claims;
  nlohmann::json details;  ///< see `claims` ("downgraded" is the checker's own)
  nlohmann::json witness;  ///< see `claims`; re-derived only when the stored one is confirmed
  bool witness_derived{false};  ///< `witness` holds the re-derived witness (null: none)
  /// Keys of "details" that are a record of verify's search and not re-derivable (O7's
  /// bisection history): compared for their presence only, and listed as not vouched for.
  std::vector<std::string> unvouched_details;
};

/// How to rebuild and judge one kind of obligation (looked up by Obligation::recipe).
struct Recipe {
  /// The parts (domains and predicates) rebuilt from the stored inputs and claims.
  std::function<std::vector<PartSpec>(const nlohmann::json& inputs, const nlohmann::json& claims)>
      parts;
  /// Verdict and margin re-derived from the inputs, claims, witness and replayed parts.
  std::function<Expectation(const nlohmann::json& obligation, const std::vector<PartSpec>& specs,
                            const std::vector<ReplayedPart>& replayed)>
      expect;
};

/// The recipe registered under `name`, or nullptr.
const Recipe* FindRecipe(const std::string& name);

/// Expectation of an obligation whose claim is the conjunction of its parts: PROVED when
/// every part is proved, REFUTED when the stored witness lies in its part's domain, in no
/// leaf the part proves, and is confirmed on its part's predicate in both arithmetics
/// (Boost.Interval and Arb), else INCONCLUSIVE; margin = the minimum part margin.
Expectation ExpectAllParts(const nlohmann::json& obligation, const std::vector<PartSpec>& specs,
                           const std::vector<ReplayedPart>& replayed);

/// Verify side: runs every part (branch and bound, or a single evaluation for a tail) and
/// fills o->parts, verdict (as ExpectAllParts would), margin, witness and seconds.
void RunParts(const std::vector<PartSpec>& specs, const BnbOptions& options, Obligation* o);

/// How both arithmetics judge one stored leaf.
struct LeafCheck {
  /// The Boost.Interval evaluation (its slack is the leaf's re-evaluated slack).
  BoxVerdict boost;
  /// The Arb evaluation of the same predicate (or tangent handler).
  BoxVerdict arb;
  bool boost_ok{false};  ///< Boost decides the leaf as its kind says (T/H true, F false)
  bool arb_ok{false};    ///< Arb decides it so too
  /// Whether the predicate has an Arb evaluation at all (every recipe's has).
  bool has_arb{false};
};

/// Re-evaluates a leaf of kind T, H or F in both arithmetics (U leaves are not judged).
LeafCheck CheckLeaf(const Predicate& predicate, const Leaf& leaf);

/// Whether `point` lies in `box` (closed; same dimension).
bool InBox(const Box& box, const Point& point);

/// How both arithmetics judge a witness point: Boost.Interval (ConfirmWitness: the point
/// box certainly false and the floating slack negative) and Arb (the point box certainly
/// false), with Arb's reason when it does not confirm.
struct WitnessCheck {
  std::optional<Witness> boost;  ///< set when Boost.Interval confirms it
  bool arb_false{false};         ///< Arb's evaluation of the point box is certainly false
  std::string arb_reason;        ///< Arb's blocking term when it is not
};
/// Evaluates a witness point in both arithmetics.
WitnessCheck CheckWitness(const Predicate& predicate, const Point& point);

/// A tail (or any box that is not split): one evaluation, tree "T"/"H"/"F"/"U".
BnbResult EvaluateSingleBox(const Box& domain, const Predicate& predicate);

/// Witness JSON {part, point, float_slack, reason}.
nlohmann::json WitnessJson(const std::string& part, const Witness& w);

// Registration hooks of the obligation files.
/// Each adds the recipes of its obligation (O1, O2, O3, O4, O4.nn_budget, O7; defined in
/// obligations_oN.cpp and obligations_nn_budget.cpp) to `table`, keyed by recipe name.
///@{
void AddO1Recipes(std::vector<std::pair<std::string, Recipe>>* table);
void AddO2Recipes(std::vector<std::pair<std::string, Recipe>>* table);
void AddO3Recipes(std::vector<std::pair<std::string, Recipe>>* table);
void AddO4Recipes(std::vector<std::pair<std::string, Recipe>>* table);
/// O3.comp's recipe (verification/obligations_o3_comp.cpp).
void AddO3CompRecipes(std::vector<std::pair<std::string, Recipe>>* table);
void AddNnBudgetRecipes(std::vector<std::pair<std::string, Recipe>>* table);
void AddO7Recipes(std::vector<std::pair<std::string, Recipe>>* table);
///@}

}  // namespace verification
}  // namespace auvform
