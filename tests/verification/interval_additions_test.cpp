/// @file
/// Soundness of what verification needs of common/interval.hpp — sinh, the decimal/binary hull
/// of configuration values, the integer constructor — and Eigen matrices of intervals
/// (products, transposes) as used by O2/O3 (theory §9). For random boxes and random points
/// in them the interval result contains the long double result at the point.

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include "common/interval.hpp"
#include "common/math.hpp"
#include "controller/transformation.hpp"
#include "tests/common/rc_support.hpp"

namespace auvform {
namespace interval_additions_test_file {

using test::LogUniform;
using test::Uniform;
using test::Unit;

TEST_CASE("sinh encloses the long double value and is inclusion isotone", "[interval][rapidcheck]") {
  test::FixedProp("sinh", [] {
    const double c = *rc::gen::oneOf(LogUniform(-12.0, 0.0), Uniform(-700.0, 700.0));
    const double h = std::max(std::fabs(c), 1.0) * std::pow(10.0, *Uniform(-17.0, -0.5));
    const Interval box(c - h, c + h);
    const double x = box.lower() + box.width() * *Unit();
    const Interval sub(std::min(x, c), std::max(x, c));
    const long double truth = std::sinh(static_cast<long double>(x));
    const Interval big = sinh(box), small = sinh(sub);
    RC_ASSERT(big.lower() <= truth);
    RC_ASSERT(truth <= big.upper());
    RC_ASSERT(big.contains(small));
  }, 400);
}

TEST_CASE("a configuration value encloses its double and its decimal", "[interval][rapidcheck]") {
  CHECK(!EncloseDecimalAndBinary(0.4).is_point());  // 0.4 has no exact double
  CHECK(EncloseDecimalAndBinary(0.4).contains(0.4));
  CHECK(EncloseDecimalAndBinary(0.4).contains(Interval::FromDecimal("0.4")));
  CHECK(EncloseDecimalAndBinary(40.0).is_point());
  CHECK(ShortestDecimal(0.1) == "0.1");
  CHECK(ShortestDecimal(1.0 / 3.0).size() == 18);  // "0.3333333333333333" (16 digits)
  test::FixedProp("hull", [] {
    const double x = *rc::gen::oneOf(LogUniform(-300.0, 300.0), Uniform(-1e6, 1e6));
    const std::string text = ShortestDecimal(x);
    RC_ASSERT(std::strtod(text.c_str(), nullptr) == x);
    const Interval e = EncloseDecimalAndBinary(x);
    RC_ASSERT(e.contains(x));
    RC_ASSERT(e.contains(Interval::FromDecimal(text)));
    RC_ASSERT(e.width() <= 2 * std::fabs(x) * std::numeric_limits<double>::epsilon());
  }, 400);
}

TEST_CASE("an integer without an exact double is enclosed, not rounded", "[interval]") {
  const std::int64_t big = (std::int64_t{1} << 53) + 1;  // 9007199254740993
  const Interval i(big);
  CHECK(!i.is_point());
  CHECK(static_cast<long double>(i.lower()) <= static_cast<long double>(big));
  CHECK(static_cast<long double>(big) <= static_cast<long double>(i.upper()));
  CHECK(Interval(std::int64_t{1} << 53).is_point());
  CHECK(Interval(7).is_point());
}

TEST_CASE("Eigen products of interval matrices enclose the double products", "[interval][eigen][rapidcheck]") {
  test::FixedProp("T1 products", [] {
    const double theta = *Uniform(-1.5, 1.5), psi = *Uniform(-4.0, 4.0);
    const double h = std::pow(10.0, *Uniform(-12.0, -1.0));
    const Interval th(theta - h, theta + h), ps(psi - h, psi + h);
    const double t = theta + h * (2 * *Unit() - 1), p = psi + h * (2 * *Unit() - 1);
    const Mat3<Interval> R = CalcRotationT1(th, ps);
    const Mat3<double> Rd = CalcRotationT1(t, p);
    const Vec3<Interval> v(Interval(1.0), Interval::FromDecimal("0.1"), Interval(-2.0, 2.0));
    const Vec3<double> vd(1.0, 0.1, 2 * *Unit() - 2 + 1);
    const Vec3<Interval> Rv = R * v;
    const Mat3<Interval> gram = R.transpose() * R;
    const Mat3<Interval> M = CalcInertiaM(R, Vec3<Interval>(Interval(215.0), Interval(80.0), Interval(80.0)));
    const Vec3<double> Rvd = Rd * vd;
    const Mat3<double> gramd = Rd.transpose() * Rd;
    const Mat3<double> Md = CalcInertiaM(Rd, Vec3<double>(215.0, 80.0, 80.0));
    for (int i = 0; i < 3; ++i) {
      RC_ASSERT(Rv[i].contains(Rvd[i]));
      for (int j = 0; j < 3; ++j) {
        RC_ASSERT(gram(i, j).contains(gramd(i, j)));
        RC_ASSERT(gram(i, j).contains(i == j ? 1.0 : 0.0));
        RC_ASSERT(M(i, j).contains(Md(i, j)));
      }
    }
  }, 200);
}

TEST_CASE("undecidable comparisons are Tribool::kUnknown", "[interval]") {
  const Interval a(0.0, 2.0), b(1.0, 3.0);
  CHECK(Less(a, b) == Tribool::kUnknown);
  CHECK(Less(a, Interval(2.5)) == Tribool::kTrue);
  CHECK(Less(b, Interval(1.0)) == Tribool::kFalse);
  CHECK(math::Select(math::Greater(a, b), a, b).contains(Hull(a, b)));
}

}  // namespace interval_additions_test_file
}  // namespace auvform
