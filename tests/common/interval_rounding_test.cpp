/// @file
/// The interval's rounding policy (common/interval_rounding.hpp) against Boost's default
/// policy for double, bit for bit: every directed operation on edge-case operands (zeros,
/// subnormals, the fallback thresholds, the largest doubles, infinities) and on many drawn
/// ones over the whole exponent range, and the interval operations built on them.

#include <catch2/catch.hpp>

#include <cfenv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "common/interval.hpp"

namespace auvform {
namespace interval_rounding_test_file {

using interval_detail::BoostRounding;
using interval_detail::NearestRounding;

std::uint64_t Bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

double FromBits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

/// Operands where the error terms or the fallback change: zeros, subnormals, the thresholds
/// 2^-900, 2^900, 2^1000 and their neighbours, ulp neighbours of 1, the largest doubles.
std::vector<double> EdgeOperands() {
  const double inf = std::numeric_limits<double>::infinity();
  const double base[] = {0.0, std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(),
                         0x1p-969, 0x1p-900, 0x1p-450, 0.1, 1.0 / 3, 1.0, 1.5, 3.0, 0x1p52, 0x1p450,
                         0x1p900, 0x1p1000, std::numeric_limits<double>::max(), inf};
  std::vector<double> out;
  for (double b : base) {
    for (double x : {b, std::nextafter(b, inf), std::nextafter(b, 0.0)}) {
      out.push_back(x);
      out.push_back(-x);
    }
  }
  return out;
}

/// Doubles of every exponent (random bit patterns, NaNs left out) and moderate ones
/// whose sums and products round (random significands near 1).
std::vector<double> DrawnOperands(std::size_t n) {
  std::mt19937_64 gen(20261224);  // fixed seed: the same operands every run
  std::uniform_real_distribution<double> near_one(0.5, 2.0);
  std::vector<double> out;
  while (out.size() < n) {
    const double x = FromBits(gen());
    if (!std::isnan(x)) out.push_back(x);
    out.push_back((gen() & 1 ? 1 : -1) * near_one(gen) * std::ldexp(1.0, static_cast<int>(gen() % 64) - 32));
  }
  return out;
}

/// `op` in Boost's policy, out of line (inlined, g++ may reuse the other policy's
/// round-to-nearest sqrt inside Boost's directed-mode code, see interval_rounding.hpp).
template <class Op>
[[gnu::noinline]] double Reference(Op op, double x, double y) {
  BoostRounding reference;
  return op(reference, x, y);
}

/// The number of pairs (x, y) where the two policies' results of `op` differ in any bit.
template <class Op>
long Mismatches(const std::vector<double>& xs, const std::vector<double>& ys, Op op) {
  long bad = 0;
  for (double x : xs) {
    for (double y : ys) {
      NearestRounding fast;
      const double a = op(fast, x, y), b = Reference(op, x, y);
      if (Bits(a) != Bits(b) && !(std::isnan(a) && std::isnan(b))) {
        if (++bad <= 5) UNSCOPED_INFO("x = " << x << ", y = " << y << ": " << a << " vs Boost's " << b);
      }
    }
  }
  return bad;
}

/// Each directed operation of both policies over all pairs of `xs` × `ys`.
void CompareAllOperations(const std::vector<double>& xs, const std::vector<double>& ys) {
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.add_down(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.add_up(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.sub_down(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.sub_up(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.mul_down(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.mul_up(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.div_down(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.div_up(x, y); }) == 0);
  CHECK(Mismatches(xs, ys, [](auto& r, double x, double y) { return r.median(x, y); }) == 0);
  CHECK(Mismatches(xs, {0.0}, [](auto& r, double x, double) { return x < 0 ? 0.0 : r.sqrt_down(x); }) == 0);
  CHECK(Mismatches(xs, {0.0}, [](auto& r, double x, double) { return x < 0 ? 0.0 : r.sqrt_up(x); }) == 0);
}

TEST_CASE("the rounding policy gives Boost's default policy's results bit for bit", "[interval][rounding]") {
  SECTION("on edge-case operands") {
    const std::vector<double> edge = EdgeOperands();
    CompareAllOperations(edge, edge);
  }
  SECTION("on drawn operands of every exponent") {
    const std::vector<double> drawn = DrawnOperands(300);
    CompareAllOperations(drawn, drawn);
  }
  SECTION("with the rounding mode upward (the policy then defers to Boost's)") {
    const std::vector<double> drawn = DrawnOperands(100);
    std::fesetround(FE_UPWARD);
    CompareAllOperations(drawn, drawn);
    std::fesetround(FE_TONEAREST);
  }
  CHECK(std::fegetround() == FE_TONEAREST);
}

/// [lo, hi] from two drawn doubles (ordered); sometimes a point, sometimes across zero.
std::vector<boost::numeric::interval<double>> DrawnIntervals(std::size_t n) {
  std::mt19937_64 gen(1224);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::vector<boost::numeric::interval<double>> out;
  for (std::size_t i = 0; i < n; ++i) {
    double a = u(gen) * std::ldexp(1.0, static_cast<int>(gen() % 40) - 20);
    double b = i % 5 == 0 ? a : u(gen) * std::ldexp(1.0, static_cast<int>(gen() % 40) - 20);
    if (i % 7 == 0) b = 0.0;
    if (a > b) std::swap(a, b);
    out.emplace_back(a, b);
  }
  return out;
}

TEST_CASE("Interval's operations give those of boost::numeric::interval<double> bit for bit", "[interval][rounding]") {
  const auto drawn = DrawnIntervals(300);
  long bad = 0;
  auto same = [&](const Interval& got, const boost::numeric::interval<double>& want) {
    if (Bits(got.lower()) != Bits(want.lower()) || Bits(got.upper()) != Bits(want.upper())) {
      if (++bad <= 5) UNSCOPED_INFO(got << " vs Boost's [" << want.lower() << ", " << want.upper() << "]");
    }
  };
  for (const auto& x : drawn) {
    const Interval ix(x.lower(), x.upper());
    same(square(ix), boost::numeric::square(x));
    for (const auto& y : drawn) {
      const Interval iy(y.lower(), y.upper());
      same(ix + iy, x + y);
      same(ix - iy, x - y);
      same(ix * iy, x * y);
      if (!boost::numeric::zero_in(y)) same(ix / iy, x / y);
    }
    CHECK(Bits(ix.mid()) == Bits(boost::numeric::median(x)));
    CHECK(Bits(ix.width()) == Bits(boost::numeric::width(x)));
  }
  CHECK(bad == 0);
  CHECK(std::fegetround() == FE_TONEAREST);
}

}  // namespace interval_rounding_test_file
}  // namespace auvform
