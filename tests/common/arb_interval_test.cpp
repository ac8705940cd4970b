/// @file
/// The checker's second arithmetic (common/arb_interval.hpp) against the first
/// (common/interval.hpp). The arithmetic operations round the same exact values outward
/// to doubles, so they must agree to the bit. Arb's elementary functions are within 1 ulp,
/// Boost's are widened by 4 ulp, so each Arb enclosure must lie inside Boost's and still
/// hold the long double value at random points. Decimal constants must be the tightest
/// double enclosure in both.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <string>
#include <utility>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "common/math.hpp"
#include "tests/common/rc_support.hpp"

namespace auvform {
namespace arb_interval_test_file {

using test::Uniform;

/// [lo, hi] from a centre in ±10^[−3, 3] and a relative half-width 10^[−17, 0].
rc::Gen<std::pair<double, double>> Boxes() {
  return rc::gen::map(rc::gen::tuple(Uniform(-3.0, 3.0), Uniform(-17.0, 0.0), rc::gen::arbitrary<bool>()),
                      [](const std::tuple<double, double, bool>& t) {
                        const double c = (std::get<2>(t) ? 1 : -1) * std::pow(10.0, std::get<0>(t));
                        const double h = std::fabs(c) * std::pow(10.0, std::get<1>(t));
                        return std::make_pair(c - h, c + h);
                      });
}

bool SameEnds(const Interval& a, const ArbInterval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}

bool Inside(const ArbInterval& inner, const Interval& outer) {
  return outer.lower() <= inner.lower() && inner.upper() <= outer.upper();
}

}  // namespace arb_interval_test_file

using namespace arb_interval_test_file;  // NOLINT(build/namespaces)

TEST_CASE("Arb and Boost.Interval arithmetic agree to the bit", "[common][arb]") {
  test::FixedProp("+ - * / on random boxes", [] {
    const auto a = *Boxes();
    const auto b = *Boxes();
    const Interval x(a.first, a.second), y(b.first, b.second);
    const ArbInterval ax(a.first, a.second), ay(b.first, b.second);
    RC_ASSERT(SameEnds(x + y, ax + ay));
    RC_ASSERT(SameEnds(x - y, ax - ay));
    RC_ASSERT(SameEnds(x * y, ax * ay));
    if (!y.contains(0.0)) RC_ASSERT(SameEnds(x / y, ax / ay));
    RC_ASSERT(SameEnds(square(x), square(ax)));
    RC_ASSERT(SameEnds(abs(x), abs(ax)));
  }, 500);
}

TEST_CASE("Arb and Boost.Interval products agree to the bit near underflow and overflow", "[common][arb]") {
  // Endpoints whose products are subnormal, round to zero or overflow: there the product
  // rounded to 53 bits and the double rounded once could part if Arb's were not the same.
  const double ends[] = {0.0, 1.0, 0.75, 3.0, 0x1p-537, 1.5 * 0x1p-540, 0x1p-1000, 0x1.8p-1070,
                         0x1p511, 0x1.fffffffffffffp1023, 0x1p600};
  for (double a : ends) {
    for (double b : ends) {
      for (double c : ends) {
        const Interval x(-a, b), y(c / 2, c);
        const ArbInterval ax(-a, b), ay(c / 2, c);
        INFO("[" << -a << ", " << b << "] * [" << c / 2 << ", " << c << "]");
        CHECK(SameEnds(x * y, ax * ay));
        CHECK(SameEnds(y * y, ay * ay));
      }
    }
  }
}

TEST_CASE("Arb elementary functions lie inside Boost's and hold the true value", "[common][arb]") {
  struct Fn {
    const char* name;
    std::function<Interval(const Interval&)> boost;
    std::function<ArbInterval(const ArbInterval&)> arb;
    std::function<long double(long double)> exact;
    double lo, hi;  // the argument range tested
  };
  const std::vector<Fn> fns = {
      {"tanh", [](const Interval& x) { return tanh(x); }, [](const ArbInterval& x) { return tanh(x); },
       [](long double x) { return tanhl(x); }, -30, 30},
      {"exp", [](const Interval& x) { return exp(x); }, [](const ArbInterval& x) { return exp(x); },
       [](long double x) { return expl(x); }, -50, 50},
      {"log1p", [](const Interval& x) { return log1p(x); }, [](const ArbInterval& x) { return log1p(x); },
       [](long double x) { return log1pl(x); }, -0.9, 50},
      {"sinh", [](const Interval& x) { return sinh(x); }, [](const ArbInterval& x) { return sinh(x); },
       [](long double x) { return sinhl(x); }, -20, 20},
      {"sin", [](const Interval& x) { return sin(x); }, [](const ArbInterval& x) { return sin(x); },
       [](long double x) { return sinl(x); }, -10, 10},
      {"cos", [](const Interval& x) { return cos(x); }, [](const ArbInterval& x) { return cos(x); },
       [](long double x) { return cosl(x); }, -10, 10},
      {"sqrt", [](const Interval& x) { return sqrt(x); }, [](const ArbInterval& x) { return sqrt(x); },
       [](long double x) { return sqrtl(x); }, 0, 1e6},
      {"LogCosh", [](const Interval& x) { return math::LogCosh(x); },
       [](const ArbInterval& x) { return math::LogCosh(x); },
       [](long double x) { return logl(coshl(x)); }, -30, 30},
  };
  for (const Fn& f : fns) {
    test::FixedProp(std::string(f.name) + ": Arb inside Boost, both hold f(x)", [&f] {
      const double a = *Uniform(f.lo, f.hi);
      const double w = std::pow(10.0, *Uniform(-17.0, 0.0)) * std::max(1.0, std::fabs(a));
      const double b = std::min(f.hi, a + w);
      const double t = *Uniform(0.0, 1.0);
      const double x = std::min(b, a + t * (b - a));
      const Interval boost = f.boost(Interval(a, b));
      const ArbInterval arb = f.arb(ArbInterval(a, b));
      RC_ASSERT(Inside(arb, boost));
      const long double fx = f.exact(x);
      const long double slack = 4e-19L * std::max(1.0L, fabsl(fx));  // long double's own error
      RC_ASSERT(arb.lower() <= fx + slack);
      RC_ASSERT(fx - slack <= arb.upper());
      // A point gives a tight enclosure (a function returning [-inf, inf] would fail).
      const ArbInterval point = f.arb(ArbInterval(x));
      RC_ASSERT(point.width() <= 1e-15 * std::max(1.0, point.mag()));
    }, 300);
  }
}

TEST_CASE("Arb sin and cos reach +-1 exactly where an extremum lies inside", "[common][arb]") {
  const ArbInterval pi = ArbInterval::Pi();
  CHECK(pi.lower() == Interval::Pi().lower());
  CHECK(pi.upper() == Interval::Pi().upper());
  CHECK(sin(ArbInterval(1.5, 1.6)).upper() == 1.0);  // π/2 inside
  CHECK(sin(ArbInterval(1.5, 1.6)).lower() > 0.99);
  CHECK(cos(ArbInterval(3.1, 3.2)).lower() == -1.0);  // π inside
  CHECK(cos(ArbInterval(0.1, 0.2)).upper() < 1.0);    // 0 outside
  CHECK(sin(ArbInterval(-1.0, 6.0)).lower() == -1.0);
  CHECK(sin(ArbInterval(-1.0, 6.0)).upper() == 1.0);
}

TEST_CASE("Arb decimal constants are the tightest double enclosure, like Boost's", "[common][arb]") {
  for (const char* text : {"0.1", "0.2785", "-3.25e-2", "150", "1e-07", "0.4"}) {
    INFO(text);
    const Interval b = Interval::FromDecimal(text);
    const ArbInterval a = ArbInterval::FromDecimal(text);
    CHECK(a.lower() == b.lower());
    CHECK(a.upper() == b.upper());
    const Interval db = EncloseDecimalAndBinary(std::stod(text));
    const ArbInterval da = ArbInterval::DecimalAndBinary(std::stod(text));
    CHECK(da.lower() == db.lower());
    CHECK(da.upper() == db.upper());
  }
  CHECK(ArbInterval::FromDecimal("0.1").lower() < ArbInterval::FromDecimal("0.1").upper());
  CHECK_THROWS_AS(ArbInterval::FromDecimal("0.1x"), std::invalid_argument);
  CHECK_THROWS_AS(ArbInterval(2.0, 1.0), std::invalid_argument);
  CHECK_THROWS_AS(log(ArbInterval(-2.0, -1.0)), std::domain_error);
}

}  // namespace auvform
