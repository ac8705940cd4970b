#pragma once
/// @file
/// Generic interval branch-and-bound over an n-D box (theory §6, §9).
///
/// A predicate is evaluated in interval arithmetic on a box and answers kTrue (the claim
/// holds at every point of the box), kFalse (it fails at every point) or kUnknown. Unknown
/// boxes are offered to an optional tangent handler (a Taylor-form or monotonicity
/// argument supplied by the obligation, for boxes holding a point where both sides of the
/// inequality meet) and are otherwise bisected at the midpoint of one dimension, until
/// every box is decided or a budget (depth, width, box count, wall time) runs out.
///
/// The result is a value: PROVED (every leaf kTrue), REFUTED (a witness point where the
/// claim is false in floating point and, evaluated as a point interval, certainly false)
/// or INCONCLUSIVE (undecided leaves, their volume and the blocking term). The split tree
/// is returned as a compact preorder string (split_tree.hpp) from which anyone can
/// rebuild every leaf box, so a certificate can be re-checked without a search.
///
/// Boxes of one depth are evaluated by a pool of std::threads pulling from a shared
/// index; each result is stored at its box's slot, so the tree, the verdict and the
/// margin do not depend on thread timing (only a wall-time budget that runs out can
/// change them).

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "verification/split_tree.hpp"
#include "common/verdict.hpp"

namespace auvform {
namespace verification {

/// The blocking term of an undecided leaf that verify never evaluated: its budget ran out,
/// Ctrl-C stopped it, or (O8) an earlier face was already blocked. The checker accepts such
/// a leaf, whatever its re-evaluation decides, only with the weaker verdict it leads to.
inline constexpr const char* kNotEvaluatedTerms[] = {"not evaluated (budget)", "not evaluated (interrupted)",
                                                     "not evaluated (an earlier face is blocked)"};

/// A point of the search domain, one coordinate per box dimension.
using Point = std::vector<double>;

/// The answer of a predicate on one box.
struct BoxVerdict {
  /// kTrue: the claim holds on the whole box; kFalse: it fails on the whole box; else kUnknown.
  Tribool value{Tribool::kUnknown};
  /// For kTrue: a certified lower bound of the claim's slack on the box (how far the
  /// inequality is from failing, in the claim's unit); the obligation's margin is the
  /// minimum over its leaves.
  double slack{0.0};
  /// For kUnknown / kFalse: the term that blocked, e.g. "V̇ upper bound 0.3 ≥ 0".
  std::string blocking;
};

/// A box in the checker's second arithmetic (common/arb_interval.hpp).
using ArbBox = std::vector<ArbInterval>;

/// The same box with the same endpoints (exact).
inline ArbBox ToArb(const Box& b) {
  ArbBox out;
  out.reserve(b.size());
  for (const Interval& x : b) out.emplace_back(x);
  return out;
}

/// A claim over boxes.
struct Predicate {
  /// Interval evaluation on a box (required).
  std::function<BoxVerdict(const Box&)> evaluate;
  /// Degenerate-point argument; returns nullopt where it does not apply (optional).
  std::function<std::optional<BoxVerdict>(const Box&)> tangent;
  /// The same evaluation and tangent argument in Arb, from the same templated source
  /// (recipes.hpp SetEvaluate/SetTangent). `check-certificate` accepts a leaf only when
  /// both arithmetics decide it as stored; the search itself uses `evaluate` alone.
  std::function<BoxVerdict(const ArbBox&)> evaluate_arb;
  /// Arb version of `tangent` (set whenever `tangent` is).
  std::function<std::optional<BoxVerdict>(const ArbBox&)> tangent_arb;
  /// Floating-point slack at a point; negative means the claim fails there (optional;
  /// without it witnesses are taken only from boxes the interval evaluation refutes).
  std::function<double(const Point&)> point_slack;
  /// Which dimension to bisect (optional; default: the widest relative to the domain).
  std::function<int(const Box&)> split_dimension;
};

/// Budgets and settings of one branch-and-bound run (docs/theory.md §6, §9).
struct BnbOptions {
  int max_depth{60};             ///< boxes at this depth are not split
  double min_width{0.0};         ///< boxes whose every side is below this are not split
  double time_budget{10.0};      ///< wall time [s]; boxes left then stay undecided
  /// An absolute end shared by several runs (e.g. all of `auvform verify`), if set.
  std::optional<std::chrono::steady_clock::time_point> deadline;
  long max_boxes{4'000'000};     ///< total boxes evaluated
  /// Worker threads that evaluate the boxes of one depth (one for a depth of < 16 boxes).
  int threads{2};
  bool stop_on_refutation{true}; ///< stop at the first confirmed witness
  /// A proved box whose certified slack is below this fraction of the floating slack at
  /// its midpoint is split further (while the budgets allow), so the reported margin is
  /// within that factor of the true one; 0 accepts any proved box.
  double slack_tightness{0.0};
  std::string label;             ///< shown in progress lines
  double progress_after{2.0};    ///< print progress on stderr once a run is this long [s]
};

/// A point where the claim is false: in floating point (slack < 0) and confirmed by the
/// interval evaluation of the point box (kFalse).
struct Witness {
  /// The refuting point.
  Point point;
  /// The claim's floating-point slack there (negative).
  double float_slack{0.0};
  /// Why it refutes (the blocking term of the point box).
  std::string reason;
};

/// Outcome of one branch-and-bound run: verdict, split tree, leaves, counts and margin.
struct BnbResult {
  /// PROVED (every leaf T or H), REFUTED (a confirmed witness) or INCONCLUSIVE.
  Verdict verdict{Verdict::kInconclusive};
  /// The box that was searched.
  Box domain;
  std::string tree;            ///< preorder split tree (split_tree.hpp)
  std::vector<Leaf> leaves;    ///< leaves in preorder, with kind and slack
  /// The confirmed counterexample, if one was found.
  std::optional<Witness> witness;
  /// @var proved
  /// Leaves proved by the interval evaluation (T).
  /// @var tangent
  /// Leaves proved by the tangent handler (H).
  /// @var refuted
  /// Leaves refuted on the whole box (F).
  /// @var undecided
  /// Leaves left undecided (U).
  long proved{0}, tangent{0}, refuted{0}, undecided{0};
  /// Total volume of the undecided leaves (product of widths, in the domain's units).
  double undecided_volume{0.0};
  std::string blocking;        ///< from the widest undecided leaf
  /// The widest undecided leaf (the one `blocking` comes from).
  Box blocking_box;
  /// Deepest node of the split tree (the root is depth 0).
  int max_depth{0};
  /// Boxes evaluated by the predicate.
  long evaluations{0};
  int parallel_levels{0};      ///< depths whose boxes were shared among several threads
  /// Wall time of the run [s].
  double seconds{0.0};
  double margin{0.0};          ///< minimum slack over proved leaves (+inf if none)
  /// Whether a budget (time, boxes, deadline) ran out before every box was decided.
  bool budget_exhausted{false};
};

/// Runs the search over `domain` (every bound finite).
BnbResult RunBranchAndBound(const Box& domain, const Predicate& predicate,
                            const BnbOptions& options = {});

/// Evaluates the predicate at a point as a point interval and, if it is certainly false
/// there, returns the witness (used by the search and by obligations' own witnesses).
std::optional<Witness> ConfirmWitness(const Predicate& predicate, const Point& point);

/// The reason of a witness found at the midpoint of an undecided box whose point evaluation
/// names no blocking term.
inline constexpr char kUndecidedWitnessReason[] = "point of an undecided box";

/// The box's centre, each side's SplitPoint (the point its bisection would cut at).
Point Midpoint(const Box& box);

/// Product of the widths.
double Volume(const Box& box);

}  // namespace verification
}  // namespace auvform
