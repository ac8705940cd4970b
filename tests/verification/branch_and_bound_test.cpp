/// @file
/// The interval branch and bound of verification/branch_and_bound.hpp: a true inequality
/// is PROVED (and every leaf re-evaluates true and the leaves tile the domain), a false one
/// is REFUTED with a witness that really is false, a tangent case (touching at a point)
/// terminates — PROVED with a tangent handler, INCONCLUSIVE within its budget without one
/// — and the tree does not depend on the number of threads.

#include <catch2/catch.hpp>

#include <cmath>

#include "verification/branch_and_bound.hpp"
#include "verification/split_tree.hpp"

namespace auvform {
namespace verification {
namespace branch_and_bound_test_file {

BoxVerdict AtLeastZero(const Interval& s) {
  if (s.lower() >= 0) return {Tribool::kTrue, s.lower(), {}};
  if (s.upper() < 0) return {Tribool::kFalse, s.upper(), "negative"};
  return {Tribool::kUnknown, s.lower(), "straddles 0"};
}

/// x² − x + 1 ≥ 0 on [−10, 10] (minimum 3/4 at x = ½), written with a dependency so the
/// root box is undecided.
Predicate Quadratic() {
  Predicate p;
  p.evaluate = [](const Box& b) { return AtLeastZero(b[0] * b[0] - b[0] + Interval(1.0)); };
  p.point_slack = [](const Point& x) { return x[0] * x[0] - x[0] + 1.0; };
  return p;
}

/// e^x + y² − 1 − x ≥ 0, touching 0 at (0, 0).
Predicate Tangent(bool with_handler) {
  Predicate p;
  p.evaluate = [](const Box& b) {
    return AtLeastZero(exp(b[0]) + square(b[1]) - Interval(1.0) - b[0]);
  };
  p.point_slack = [](const Point& x) { return std::exp(x[0]) + x[1] * x[1] - 1.0 - x[0]; };
  if (with_handler) {
    // e^x − 1 − x = (e^ξ − 1)·x with ξ between 0 and x: on each side of 0 a product of
    // same-sign factors; y² ≥ 0.
    p.tangent = [](const Box& b) -> std::optional<BoxVerdict> {
      if (!(b[0].lower() <= 0 && 0 <= b[0].upper())) return std::nullopt;
      const Interval pos(0.0, b[0].upper()), neg(b[0].lower(), 0.0);
      const Interval fp = Intersect(exp(pos) - Interval(1.0), Interval(0.0, 1e308)) * pos;
      const Interval fn = Intersect(exp(neg) - Interval(1.0), Interval(-1.0, 0.0)) * neg;
      return AtLeastZero(min(fp, fn) + square(b[1]));
    };
  }
  return p;
}

/// x² − 2xy + y² ≥ 0, i.e. (x − y)² ≥ 0 written so that interval evaluation cannot see it:
/// every box on the diagonal x = y stays undecided, so each level of the search keeps a
/// few hundred boxes at depth 16 (enough to be shared among threads).
Predicate Diagonal() {
  Predicate p;
  p.evaluate = [](const Box& b) {
    return AtLeastZero(b[0] * b[0] - Interval(2.0) * b[0] * b[1] + b[1] * b[1]);
  };
  p.point_slack = [](const Point& x) { return (x[0] - x[1]) * (x[0] - x[1]); };
  return p;
}

double TotalVolume(const std::vector<Leaf>& leaves) {
  double v = 0;
  for (const auto& l : leaves) v += Volume(l.box);
  return v;
}

TEST_CASE("a true inequality is PROVED and its certificate replays", "[verification][bnb]") {
  const Box domain{Interval(-10.0, 10.0)};
  const Predicate p = Quadratic();
  const BnbResult r = RunBranchAndBound(domain, p);
  REQUIRE(r.verdict == Verdict::kProved);
  CHECK(r.undecided == 0);
  CHECK(r.margin > 0.0);
  CHECK(r.margin <= 0.75);
  CHECK(TotalVolume(r.leaves) == Approx(20.0));
  const std::vector<Leaf> replay = ReplayTree(domain, r.tree);
  REQUIRE(replay.size() == r.leaves.size());
  for (std::size_t i = 0; i < replay.size(); ++i) {
    CHECK(replay[i].box[0].lower() == r.leaves[i].box[0].lower());
    CHECK(replay[i].box[0].upper() == r.leaves[i].box[0].upper());
    CHECK(p.evaluate(replay[i].box).value == Tribool::kTrue);
  }
}

TEST_CASE("a false inequality is REFUTED with a genuine witness", "[verification][bnb]") {
  Predicate p;  // x² ≥ 2 on [0, 3] fails on [0, √2)
  p.evaluate = [](const Box& b) { return AtLeastZero(square(b[0]) - Interval(2.0)); };
  p.point_slack = [](const Point& x) { return x[0] * x[0] - 2.0; };
  const BnbResult r = RunBranchAndBound({Interval(0.0, 3.0)}, p);
  REQUIRE(r.verdict == Verdict::kRefuted);
  REQUIRE(r.witness);
  const double x = r.witness->point[0];
  CHECK(x >= 0.0);
  CHECK(x * x < 2.0);               // false in floating point
  CHECK(r.witness->float_slack < 0);
  CHECK(p.evaluate({Interval(x)}).value == Tribool::kFalse);  // and as a point interval
  CHECK(ConfirmWitness(p, r.witness->point));
}

TEST_CASE("a tangent point is PROVED by the tangent handler", "[verification][bnb]") {
  const Box domain{Interval(-2.0, 2.0), Interval(-1.0, 1.0)};
  const BnbResult r = RunBranchAndBound(domain, Tangent(true));
  REQUIRE(r.verdict == Verdict::kProved);
  CHECK(r.tangent > 0);
  CHECK(r.margin == 0.0);  // the claim is tight at the origin
  CHECK(TotalVolume(r.leaves) == Approx(8.0));
}

TEST_CASE("without a handler the tangent case stops within its budget", "[verification][bnb]") {
  BnbOptions options;
  options.max_depth = 30;
  options.time_budget = 5.0;
  const BnbResult r = RunBranchAndBound({Interval(-2.0, 2.0), Interval(-1.0, 1.0)}, Tangent(false), options);
  CHECK(r.verdict == Verdict::kInconclusive);
  CHECK(r.undecided > 0);
  CHECK(r.max_depth <= 30);
  bool origin_undecided = false;
  for (const Leaf& l : r.leaves) {
    if (l.kind != LeafKind::kUndecided) continue;
    origin_undecided = origin_undecided || (l.box[0].contains(0.0) && l.box[1].contains(0.0));
    CHECK(l.box[0].mag() < 0.1);  // only boxes next to the tangent point stay undecided
    CHECK(l.box[1].mag() < 0.1);
  }
  CHECK(origin_undecided);
  CHECK(r.undecided_volume < 1e-3);
}

TEST_CASE("a wall-time budget that runs out leaves boxes undecided, never proved", "[verification][bnb]") {
  BnbOptions options;
  options.time_budget = 0.0;
  const BnbResult r = RunBranchAndBound({Interval(-10.0, 10.0)}, Quadratic(), options);
  CHECK(r.verdict == Verdict::kInconclusive);
  CHECK(r.budget_exhausted);
  CHECK(r.blocking == "not evaluated (budget)");
}

TEST_CASE("the tree and verdict do not depend on the thread count", "[verification][bnb]") {
  // The diagonal keeps hundreds of boxes per level, so the levels are shared among threads
  // (the tangent case decides its root box at once and would never start a thread).
  const Box domain{Interval(-2.0, 2.0), Interval(-1.0, 1.0)};
  BnbOptions one, two;
  one.threads = 1;
  two.threads = 2;
  one.max_depth = two.max_depth = 16;
  one.time_budget = two.time_budget = 60.0;
  const BnbResult a = RunBranchAndBound(domain, Diagonal(), one);
  const BnbResult b = RunBranchAndBound(domain, Diagonal(), two);
  CHECK(a.parallel_levels == 0);
  CHECK(b.parallel_levels > 0);
  REQUIRE_FALSE(a.budget_exhausted);
  REQUIRE_FALSE(b.budget_exhausted);
  CHECK(a.tree == b.tree);
  CHECK(a.proved == b.proved);
  CHECK(a.undecided == b.undecided);
  CHECK(a.margin == b.margin);
  CHECK(a.verdict == b.verdict);
}

TEST_CASE("slack tightness refines proved boxes towards the true margin", "[verification][bnb]") {
  BnbOptions loose, tight;
  tight.slack_tightness = 0.9;
  const BnbResult a = RunBranchAndBound({Interval(-10.0, 10.0)}, Quadratic(), loose);
  const BnbResult b = RunBranchAndBound({Interval(-10.0, 10.0)}, Quadratic(), tight);
  REQUIRE(b.verdict == Verdict::kProved);
  CHECK(b.margin >= 0.9 * 0.75 * 0.99);
  CHECK(b.margin <= 0.75);
  CHECK(b.margin >= a.margin);
}

TEST_CASE("malformed split trees are rejected", "[verification][bnb]") {
  const Box domain{Interval(0.0, 1.0)};
  CHECK(ReplayTree(domain, "0TT").size() == 2);
  CHECK_THROWS_AS(ReplayTree(domain, "0T"), std::invalid_argument);    // truncated
  CHECK_THROWS_AS(ReplayTree(domain, "0TTT"), std::invalid_argument);  // trailing
  CHECK_THROWS_AS(ReplayTree(domain, "1TT"), std::invalid_argument);   // no dimension 1
  CHECK_THROWS_AS(ReplayTree(domain, "0TX"), std::invalid_argument);   // unknown kind
  CHECK_THROWS_AS(ReplayTree(domain, ""), std::invalid_argument);
}

TEST_CASE("an unbounded domain is refused", "[verification][bnb]") {
  CHECK_THROWS_AS(RunBranchAndBound({Interval(0.0, INFINITY)}, Quadratic()), std::invalid_argument);
}

}  // namespace branch_and_bound_test_file
}  // namespace verification
}  // namespace auvform
