/// @file
/// Soundness of the outward-widened elementary functions of common/interval.hpp and of
/// math::Sigmoid / math::LogCosh (theory §9). For random boxes B (near 0, large
/// arguments, boxes crossing kπ/2, near domain edges), random sub-boxes S ⊆ B and random
/// points x ∈ S: the long double libm value f(x) — about 2^11 times more accurate than
/// the double path, so a good stand-in for the true value — lies in F(S), F(S) ⊆ F(B)
/// (inclusion isotonicity), and a point box gives a tight enclosure (≤ 1e-13 relative),
/// so a function returning [−∞, ∞] would fail too.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "common/interval.hpp"
#include "common/math.hpp"
#include "tests/common/rc_support.hpp"

namespace auvform {
namespace interval_functions_test_file {

using Box = std::pair<double, double>;
using test::LogUniform;
using test::Uniform;
using test::Unit;

/// [c − h, c + h] with h = max(|c|, 1)·10^e, e ∈ [−17, 0.5] (some boxes are points).
rc::Gen<Box> BoxAround(rc::Gen<double> center) {
  return rc::gen::map(rc::gen::pair(center, Uniform(-17.0, 0.5)), [](const std::pair<double, double>& p) {
    const double c = p.first;
    const double h = p.second < -16.5 ? 0.0 : std::max(std::fabs(c), 1.0) * std::pow(10.0, p.second);
    return Box(c - h, c + h);
  });
}

rc::Gen<Box> RealBoxes(double max_exponent) {
  return BoxAround(rc::gen::oneOf(LogUniform(-12.0, 0.0), Uniform(-40.0, 40.0),
                                  LogUniform(0.0, max_exponent)));
}

/// Boxes around k·π/2 (k up to ±7·10^5, so arguments up to about 10^6).
rc::Gen<Box> QuarterPeriodBoxes() {
  const auto center = rc::gen::map(
      rc::gen::pair(rc::gen::resize(rc::kNominalSize, rc::gen::inRange(-700000, 700001)),
                    LogUniform(-14.0, -1.0)),
      [](const std::pair<int, double>& p) { return p.first * (M_PI / 2) + p.second; });
  return rc::gen::map(rc::gen::pair(center, Uniform(-16.0, -1.0)), [](const std::pair<double, double>& p) {
    const double h = std::pow(10.0, p.second);
    return Box(p.first - h, p.first + h);
  });
}

/// Boxes in (0, ∞): centre 10^[−300, 300], relative half-width 10^[−17, −0.01].
rc::Gen<Box> PositiveBoxes() {
  return rc::gen::map(rc::gen::pair(Uniform(-300.0, 300.0), Uniform(-17.0, -0.01)),
                      [](const std::pair<double, double>& p) {
                        const double c = std::pow(10.0, p.first);
                        const double h = c * std::pow(10.0, p.second);
                        return Box(c - h, c + h);
                      });
}

/// Boxes in (−1, 1), many within 10^-15 of ±1.
rc::Gen<Box> OpenUnitBoxes() {
  const auto edge = rc::gen::map(rc::gen::pair(Uniform(1.0, 15.0), rc::gen::arbitrary<bool>()),
                                 [](const std::pair<double, bool>& p) {
                                   const double c = 1.0 - std::pow(10.0, -p.first);
                                   return p.second ? c : -c;
                                 });
  return rc::gen::map(rc::gen::pair(rc::gen::oneOf(Uniform(-0.999, 0.999), edge), Uniform(-17.0, -0.01)),
                      [](const std::pair<double, double>& p) {
                        const double h = (1.0 - std::fabs(p.first)) * std::pow(10.0, p.second);
                        const double inside = std::nextafter(1.0, 0.0);  // c ± h may round to ±1
                        return Box(std::max(-inside, p.first - h), std::min(inside, p.first + h));
                      });
}

/// Boxes in [1, ∞): centre 1 + 10^[−15, 300].
rc::Gen<Box> AboveOneBoxes() {
  return rc::gen::map(rc::gen::pair(Uniform(-15.0, 300.0), Uniform(-17.0, -0.01)),
                      [](const std::pair<double, double>& p) {
                        const double excess = std::pow(10.0, p.first);
                        const double c = 1.0 + excess;
                        const double h = (c - 1.0) * std::pow(10.0, p.second);
                        return Box(std::max(1.0, c - h), c + h);
                      });
}

long double RefLogCosh(long double x) {
  const long double a = std::fabs(x);
  if (a < 1) {
    const long double s = std::sinh(a / 2);
    return std::log1p(2 * s * s);  // cosh a − 1 = 2 sinh²(a/2), no cancellation
  }
  return a + std::log1p(std::exp(-2 * a)) - std::log(2.0L);
}
long double RefSigmoid(long double x) { return 1 / (1 + std::exp(-x)); }

struct Function {
  std::string name;
  std::function<Interval(const Interval&)> enclose;
  std::function<long double(long double)> reference;
};

double PointIn(const Box& b, double s) {
  return std::min(b.second, std::max(b.first, b.first + (b.second - b.first) * s));
}

/// The property: reference value enclosed, sub-box inclusion, tight point boxes.
/// `label` names the family of boxes; Catch needs a distinct section name per call.
void CheckFunction(const Function& f, rc::Gen<Box> boxes, int cases, const std::string& label = "") {
  test::FixedProp(f.name + " encloses the true value and is inclusion isotone" + label, [f, boxes] {
    const Box box = *boxes;
    const double s1 = *Unit(), s2 = *Unit(), s3 = *Unit();
    const double a = PointIn(box, std::min(s1, s2)), b = PointIn(box, std::max(s1, s2));
    const double x = PointIn(Box(a, b), s3);
    const Interval outer = f.enclose(Interval(box.first, box.second));
    const Interval inner = f.enclose(Interval(a, b));
    const Interval point = f.enclose(Interval(x));
    const long double ref = f.reference(x);
    RC_LOG() << f.name << " box [" << box.first << ", " << box.second << "] sub-box [" << a
             << ", " << b << "] x = " << x << " ref = " << static_cast<double>(ref)
             << " F(box) = " << outer << " F(sub) = " << inner << " F(x) = " << point << "\n";
    RC_ASSERT(static_cast<long double>(inner.lower()) <= ref);
    RC_ASSERT(ref <= static_cast<long double>(inner.upper()));
    RC_ASSERT(static_cast<long double>(point.lower()) <= ref);
    RC_ASSERT(ref <= static_cast<long double>(point.upper()));
    RC_ASSERT(outer.contains(inner));
    RC_ASSERT(inner.contains(point));
    if (std::isfinite(point.upper()) && std::isfinite(point.lower())) {
      const double scale = std::max(1.0, std::fabs(static_cast<double>(ref)));
      RC_ASSERT(point.width() <= 1e-13 * scale);
    }
  }, cases);
}

TEST_CASE("exp, tanh, Sigmoid, LogCosh, sinh, cosh, expm1 enclose on the real line", "[interval][rapidcheck]") {
  CheckFunction({"exp", [](const Interval& x) { return exp(x); },
                 [](long double x) { return std::exp(x); }}, RealBoxes(2.85), 400);
  CheckFunction({"expm1", [](const Interval& x) { return expm1(x); },
                 [](long double x) { return std::expm1(x); }}, RealBoxes(2.85), 300);
  CheckFunction({"tanh", [](const Interval& x) { return tanh(x); },
                 [](long double x) { return std::tanh(x); }}, RealBoxes(6.0), 400);
  CheckFunction({"sinh", [](const Interval& x) { return sinh(x); },
                 [](long double x) { return std::sinh(x); }}, RealBoxes(2.85), 300);
  CheckFunction({"cosh", [](const Interval& x) { return cosh(x); },
                 [](long double x) { return std::cosh(x); }}, RealBoxes(2.85), 300);
  CheckFunction({"Sigmoid", [](const Interval& x) { return math::Sigmoid(x); }, RefSigmoid},
                RealBoxes(2.85), 400);
  CheckFunction({"LogCosh", [](const Interval& x) { return math::LogCosh(x); }, RefLogCosh},
                RealBoxes(6.0), 400);
}

TEST_CASE("sin and cos enclose near 0, at large arguments and across k*pi/2", "[interval][rapidcheck]") {
  const Function sine{"sin", [](const Interval& x) { return sin(x); },
                      [](long double x) { return std::sin(x); }};
  const Function cosine{"cos", [](const Interval& x) { return cos(x); },
                        [](long double x) { return std::cos(x); }};
  CheckFunction(sine, RealBoxes(6.0), 400);
  CheckFunction(cosine, RealBoxes(6.0), 400);
  CheckFunction(sine, QuarterPeriodBoxes(), 400, " across k*pi/2");
  CheckFunction(cosine, QuarterPeriodBoxes(), 400, " across k*pi/2");
}

TEST_CASE("log, log1p, sqrt, atanh, acosh enclose on their domains", "[interval][rapidcheck]") {
  CheckFunction({"log", [](const Interval& x) { return log(x); },
                 [](long double x) { return std::log(x); }}, PositiveBoxes(), 400);
  CheckFunction({"log1p", [](const Interval& x) { return log1p(x); },
                 [](long double x) { return std::log1p(x); }}, PositiveBoxes(), 300);
  CheckFunction({"sqrt", [](const Interval& x) { return sqrt(x); },
                 [](long double x) { return std::sqrt(x); }}, PositiveBoxes(), 400);
  CheckFunction({"atanh", [](const Interval& x) { return atanh(x); },
                 [](long double x) { return std::atanh(x); }}, OpenUnitBoxes(), 400);
  CheckFunction({"acosh", [](const Interval& x) { return acosh(x); },
                 [](long double x) { return std::acosh(x); }}, AboveOneBoxes(), 400);
}

TEST_CASE("sin/cos of wide boxes and extrema are exact where they must be", "[interval]") {
  CHECK(sin(Interval(0.0, 7.0)).lower() == -1.0);
  CHECK(sin(Interval(0.0, 7.0)).upper() == 1.0);
  CHECK(cos(Interval(-0.5, 0.5)).upper() == 1.0);
  CHECK(cos(Interval(3.0, 3.5)).lower() == -1.0);  // contains π
  const Interval s = sin(Interval(0.1, 0.2));       // monotone piece: no extremum added
  CHECK(s.upper() < 0.2);
  CHECK(s.lower() > 0.09);
  CHECK_THROWS_AS(log(Interval(-2.0, -1.0)), std::domain_error);
  CHECK(log(Interval(0.0, 1.0)).lower() == -std::numeric_limits<double>::infinity());
  CHECK_THROWS_AS(atanh(Interval(0.5, 1.0)), std::domain_error);
  CHECK_THROWS_AS(acosh(Interval(0.0, 0.5)), std::domain_error);
  CHECK(sqrt(Interval(-1.0, 4.0)).lower() == 0.0);
}

}  // namespace interval_functions_test_file
}  // namespace auvform
