/// @file
/// Canary tests of the outward-rounded interval (theory §9): they fail when the build
/// loses -frounding-math (g++ -O2 then folds 1/10 to a point), when the rounding policy
/// collapses a quotient, or when decimal parsing is not outward. Also the Tribool
/// comparisons and math::Select hulls.

#include <catch2/catch.hpp>

#include <cfenv>
#include <cmath>
#include <limits>

#include "common/interval.hpp"
#include "common/math.hpp"

namespace auvform {
namespace interval_test_file {

// Rounding-safe sign tests of lower·k − 1 (k a small integer): fma rounds the exact
// product-minus-one once, and rounding to nearest never changes the sign of a nonzero
// result of this size, so the sign is exact. The long double product is exact as well
// (53 + 4 bits fit the 64-bit x87 mantissa), a second, independent reasoning.
static_assert(std::numeric_limits<long double>::digits >= 57,
              "the exact long double check needs a 64-bit mantissa");

bool BelowReciprocal(double x, double k) {
  return std::fma(x, k, -1.0) < 0.0 && static_cast<long double>(x) * k < 1.0L;
}
bool AboveReciprocal(double x, double k) {
  return std::fma(x, k, -1.0) > 0.0 && static_cast<long double>(x) * k > 1.0L;
}

void CheckEnclosesReciprocal(const Interval& q, double k) {
  INFO("enclosure of 1/" << k << ": " << q);
  CHECK_FALSE(q.is_point());
  CHECK(BelowReciprocal(q.lower(), k));  // lower < 1/k exactly
  CHECK(AboveReciprocal(q.upper(), k));  // 1/k < upper exactly
  // Tight: one ulp wide around the true value.
  CHECK(std::nextafter(q.lower(), 1.0) == q.upper());
}

// `flatten` inlines Boost's division into these functions, so the optimiser sees the
// constants: without -frounding-math g++ -O1/-O2/-O3 then folds both bounds to the
// nearest double and the quotient becomes a point (measured; without flatten the
// division stays an out-of-line call and the canary could not see the missing flag).
__attribute__((flatten, noinline)) Interval FoldableTenth() { return Interval(1) / Interval(10); }
__attribute__((flatten, noinline)) Interval FoldableThird() { return Interval(1.0) / Interval(3.0); }
__attribute__((flatten, noinline)) Interval FoldableSum() { return Interval(0.1) + Interval(0.2); }

TEST_CASE("1/10 with foldable constants is a proper enclosure", "[interval][canary]") {
  const Interval tenth = FoldableTenth();
  CheckEnclosesReciprocal(tenth, 10.0);
  CHECK(tenth.contains(0.1));  // the double nearest 1/10 is one of the endpoints
  CheckEnclosesReciprocal(FoldableThird(), 3.0);
  CHECK_FALSE(FoldableSum().is_point());
  CHECK(FoldableSum().contains(0.1 + 0.2));
  // The same at the call site, where the inliner decides.
  CheckEnclosesReciprocal(Interval(1) / Interval(10), 10.0);
}

TEST_CASE("1/10 and 1/3 from values the compiler cannot fold", "[interval][canary]") {
  volatile double one = 1.0;
  volatile double ten = 10.0;
  volatile double three = 3.0;
  CheckEnclosesReciprocal(Interval(one) / Interval(ten), 10.0);
  CheckEnclosesReciprocal(Interval(one) / Interval(three), 3.0);
  // The other operations must be outward too: 0.1 + 0.2 is inexact in binary.
  volatile double a = 0.1, b = 0.2;
  const Interval sum = Interval(a) + Interval(b);
  CHECK_FALSE(sum.is_point());
  CHECK(sum.contains(0.1 + 0.2));
  const Interval product = Interval(a) * Interval(b);
  CHECK_FALSE(product.is_point());
}

TEST_CASE("the interval operations leave the rounding mode at nearest", "[interval][canary]") {
  volatile double three = 3.0;
  const Interval third = Interval(1.0) / Interval(three);
  CHECK(third.width() > 0);
  CHECK(std::fegetround() == FE_TONEAREST);
  volatile double one = 1.0;
  CHECK(one / three == 1.0 / 3.0);  // nearest, as the double path expects
}

TEST_CASE("FromDecimal encloses decimal text outward", "[interval][canary]") {
  const Interval tenth = Interval::FromDecimal("0.1");
  CheckEnclosesReciprocal(tenth, 10.0);
  CHECK(tenth.contains(0.1));
  CHECK(Interval::FromDecimal("0.5").is_point());
  CHECK(Interval::FromDecimal("0.5").lower() == 0.5);
  CHECK(Interval::FromDecimal(" -3.25e-2 ").contains(-3.25e-2));
  CHECK_FALSE(Interval::FromDecimal("-3.25e-2").is_point());
  const Interval range = Interval::Parse("[0.1, 0.3]");
  CHECK(BelowReciprocal(range.lower(), 10.0));
  CHECK(range.upper() > 0.3);  // 0.3 as a double is below 3/10, so RU(3/10) > 0.3
  CHECK_THROWS_AS(Interval::FromDecimal("0.1x"), std::invalid_argument);
  CHECK_THROWS_AS(Interval::Parse("[0.1 0.3]"), std::invalid_argument);
  CHECK_THROWS_AS(Interval(2.0, 1.0), std::invalid_argument);
}

TEST_CASE("Pi encloses pi", "[interval]") {
  const Interval pi = Interval::Pi();
  const long double pi_ld = 3.141592653589793238462643383279502884L;
  CHECK(static_cast<long double>(pi.lower()) < pi_ld);
  CHECK(pi_ld < static_cast<long double>(pi.upper()));
  CHECK(std::nextafter(pi.lower(), 4.0) == pi.upper());
}

TEST_CASE("Tribool comparisons decide only what holds for every point", "[interval]") {
  const Interval a(1.0, 2.0), b(1.5, 3.0), c(2.5, 4.0);
  CHECK(Less(a, b) == Tribool::kUnknown);
  CHECK(LessEqual(a, b) == Tribool::kUnknown);
  CHECK(math::Greater(b, a) == Tribool::kUnknown);
  CHECK(Less(a, c) == Tribool::kTrue);
  CHECK(Less(c, a) == Tribool::kFalse);
  CHECK(math::Greater(c, a) == Tribool::kTrue);
  CHECK(math::Greater(a, c) == Tribool::kFalse);
  // Touching intervals: a < [2, 3] is undecided (2 < 2 fails), a <= [2, 3] holds.
  CHECK(Less(a, Interval(2.0, 3.0)) == Tribool::kUnknown);
  CHECK(LessEqual(a, Interval(2.0, 3.0)) == Tribool::kTrue);
  CHECK(math::Greater(1.0, 2.0) == Tribool::kFalse);
  CHECK((Tribool::kUnknown && Tribool::kFalse) == Tribool::kFalse);
  CHECK((Tribool::kUnknown || Tribool::kTrue) == Tribool::kTrue);
  CHECK((!Tribool::kUnknown) == Tribool::kUnknown);
}

TEST_CASE("math::Select hulls an undecided branch", "[interval]") {
  const Interval x(-1.0, 2.0);
  const Interval positive_branch(10.0, 11.0), negative_branch(-5.0, -4.0);
  const Tribool cond = math::Greater(x, Interval(0.0));
  REQUIRE(cond == Tribool::kUnknown);
  const Interval r = math::Select(cond, positive_branch, negative_branch);
  CHECK(r.lower() == -5.0);
  CHECK(r.upper() == 11.0);
  CHECK(math::Select(Tribool::kTrue, positive_branch, negative_branch).lower() == 10.0);
  CHECK(math::Select(Tribool::kFalse, positive_branch, negative_branch).upper() == -4.0);
  CHECK(math::Select(math::Greater(3.0, 0.0), 1.0, 2.0) == 1.0);
  // Clamp of a box straddling the limit keeps both sides.
  const Interval clamped = math::Clamp(Interval(250.0, 350.0), -300.0, 300.0);
  CHECK(clamped.lower() == 250.0);
  CHECK(clamped.upper() == 300.0);
}

}  // namespace interval_test_file
}  // namespace auvform
