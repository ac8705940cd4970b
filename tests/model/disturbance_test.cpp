/// @file
/// Disturbance classes of theory §1: each respects its bound d̄ on a dense time grid,
/// a signal that can exceed its bound is refused, and the Gauss–Markov current is
/// reproducible from its seed with plausible statistics.

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <numeric>

#include "common/scalar.hpp"
#include "model/disturbance.hpp"
#include "tests/common/rc_support.hpp"

namespace auvform {
namespace disturbance_test_file {

using test::LogUniform;
using test::Uniform;

/// max |d(t)| over t = −1 s … horizon + 5 s in steps of 1 ms (beyond both ends too).
double MaxOnGrid(const DisturbanceChannel& channel, double horizon) {
  double m = 0.0;
  for (double t = -1.0; t <= horizon + 5.0; t += 1e-3) m = std::max(m, std::fabs(channel.Eval(t)));
  return m;
}

/// The bound is sharp: a bound one ulp below the signal's magnitude must be refused.
void CheckBoundIsEnforced(const SignalSpec& spec, double magnitude, double horizon) {
  if (magnitude > 0) {
    RC_ASSERT_THROWS_AS(DisturbanceChannel(spec, std::nextafter(magnitude, 0.0), horizon),
                        std::invalid_argument);
  }
}

TEST_CASE("constant, sinusoid and piecewise-linear signals stay within their bound", "[model][disturbance][rapidcheck]") {
  const double horizon = 10.0;
  test::FixedProp("constant", [=] {
    const ConstantSignal c{*Uniform(-100.0, 100.0)};
    const double bound = std::fabs(c.value);
    const DisturbanceChannel channel(c, bound, horizon);
    RC_ASSERT(MaxOnGrid(channel, horizon) <= bound);
    RC_ASSERT(channel.Eval(3.0) == c.value);
    CheckBoundIsEnforced(c, bound, horizon);
  }, 50);
  test::FixedProp("sum of sinusoids", [=] {
    SinusoidSignal s;
    s.offset = *Uniform(-20.0, 20.0);
    const int terms = *rc::gen::inRange(1, 5);
    for (int j = 0; j < terms; ++j) {
      s.terms.push_back({*Uniform(-30.0, 30.0), *Uniform(0.0, 6.0), *Uniform(-M_PI, M_PI)});
    }
    double bound = std::fabs(s.offset);  // the class's stated bound |offset| + Σ|a_j|
    for (const auto& term : s.terms) bound += std::fabs(term.amplitude);
    const DisturbanceChannel channel(s, bound, horizon);
    RC_ASSERT(channel.Magnitude() <= bound);
    RC_ASSERT(MaxOnGrid(channel, horizon) <= bound);
    CheckBoundIsEnforced(s, channel.Magnitude(), horizon);
  }, 100);
  test::FixedProp("piecewise linear", [=] {
    PiecewiseLinearSignal<double> p;
    p.knot_dt = *Uniform(0.05, 2.0);
    const int knots = *rc::gen::inRange(1, 12);
    const double level = *Uniform(0.1, 100.0);
    for (int k = 0; k < knots; ++k) p.points.push_back(*Uniform(-level, level));
    double bound = 0.0;
    for (double v : p.points) bound = std::max(bound, std::fabs(v));
    const DisturbanceChannel channel(p, bound, horizon);
    RC_ASSERT(MaxOnGrid(channel, horizon) <= bound);
    // At a knot the signal is its control point (k·knot_dt / knot_dt may round to just
    // below k, so up to a rounding of the interpolation).
    for (int k = 0; k < knots; ++k) {
      const double expected = p.points[static_cast<std::size_t>(k)];
      RC_ASSERT(std::fabs(channel.Eval(k * p.knot_dt) - expected) <= 1e-14 * level);
    }
    CheckBoundIsEnforced(p, bound, horizon);
  }, 100);
}

TEST_CASE("piecewise-linear and sinusoid values computed by hand", "[model][disturbance]") {
  PiecewiseLinearSignal<double> p{0.5, {0.0, 2.0, -2.0}};
  CHECK(p.Eval(-1.0) == 0.0);
  CHECK(p.Eval(0.25) == Approx(1.0));   // halfway from 0 to 2
  CHECK(p.Eval(0.5) == Approx(2.0));
  CHECK(p.Eval(0.875) == Approx(-1.0)); // three quarters from 2 to −2
  CHECK(p.Eval(7.0) == -2.0);           // held after the last knot
  SinusoidSignal s{1.0, {{2.0, M_PI / 2, 0.0}, {0.5, M_PI, M_PI / 2}}};
  const DisturbanceChannel channel(s, 3.5, 10.0);
  CHECK(channel.Eval(1.0) == Approx(1.0 + 2.0 * 1.0 + 0.5 * -1.0));  // sin(π/2), sin(3π/2)
  CHECK(channel.Eval(0.0) == Approx(1.0 + 0.0 + 0.5));
}

TEST_CASE("piecewise-linear control points differentiate and enclose (adversary path)", "[model][disturbance]") {
  // theory §7 differentiates the disturbance with respect to its control points.
  PiecewiseLinearSignal<AutoDiff> p;
  p.knot_dt = 2.0;
  for (int k = 0; k < 3; ++k) {
    p.points.push_back(AutoDiff(1.0 + k, AutoDiff::DerType::Unit(k)));
  }
  const AutoDiff d = p.Eval(2.5);  // a quarter of the way from p_1 to p_2
  CHECK(d.value() == Approx(2.25));
  CHECK(d.derivatives()[0] == 0.0);
  CHECK(d.derivatives()[1] == Approx(0.75));
  CHECK(d.derivatives()[2] == Approx(0.25));
  PiecewiseLinearSignal<AutoDiff> flat{1.0, {AutoDiff(-0.1, AutoDiff::DerType::Unit(0)),
                                             AutoDiff(-0.1, AutoDiff::DerType::Unit(1))}};
  const AutoDiff f = flat.Eval(0.3);
  CHECK(std::fabs(f.value()) <= 0.1);
  CHECK(f.derivatives().sum() == Approx(1.0));  // a shift of both points shifts d(t)
  PiecewiseLinearSignal<Interval> box{1.0, {Interval(0.0, 1.0), Interval(2.0, 3.0)}};
  const Interval e = box.Eval(0.5);
  CHECK(e.contains(Interval(1.0, 2.0)));
  CHECK(e.lower() >= 1.0 - 1e-15);
  CHECK(e.upper() <= 2.0 + 1e-15);
}

TEST_CASE("tied control points at ±d̄ differentiate as the convex combination", "[model][disturbance]") {
  // Two equal adjacent knots (a bang-bang optimum at the bound): the interpolated value can
  // round an ulp out of its segment and is put back on it; the derivative must stay
  // (1 − f)·da + f·db, not collapse to da or db.
  for (const double bound : {15.0, -15.0, 5.0, -2.0, 0.1}) {
    PiecewiseLinearSignal<AutoDiff> tied;
    tied.knot_dt = 1.0;
    tied.points = {AutoDiff(bound, AutoDiff::DerType::Unit(0)),
                   AutoDiff(bound, AutoDiff::DerType::Unit(1))};
    int out_of_segment = 0;
    for (int n = 1; n < 1000; ++n) {
      const double t = n / 1000.0;
      const double f = t;  // knot_dt = 1
      if (std::fabs(bound * (1.0 - f) + bound * f) > std::fabs(bound)) ++out_of_segment;
      const AutoDiff d = tied.Eval(t);
      INFO("bound " << bound << ", t = " << t);
      CHECK(std::fabs(d.value()) <= std::fabs(bound));  // the bound holds exactly
      CHECK(d.derivatives()[0] == Approx(1.0 - f).margin(1e-15));
      CHECK(d.derivatives()[1] == Approx(f).margin(1e-15));
    }
    if (std::fabs(bound) == 15.0) CHECK(out_of_segment > 0);  // the case the fix is about occurs
  }
}

GaussMarkovSignal RandomGaussMarkov(double bound) {
  GaussMarkovSignal g;
  g.mean = *Uniform(-bound, bound);
  g.sigma = bound * std::pow(10.0, *Uniform(-2.0, 1.0));  // up to 10 d̄: many reflections
  g.time_constant = *Uniform(0.1, 20.0);
  g.sample_dt = *Uniform(0.01, 1.0);
  g.initial = *Uniform(-bound, bound);
  g.seed = *rc::gen::arbitrary<std::uint64_t>();
  return g;
}

TEST_CASE("the Gauss-Markov current stays within its bound", "[model][disturbance][rapidcheck]") {
  const double horizon = 20.0;
  test::FixedProp("reflected at the bound", [=] {
    const double bound = std::fabs(*LogUniform(-1.0, 2.0));
    const GaussMarkovSignal g = RandomGaussMarkov(bound);
    const DisturbanceChannel channel(g, bound, horizon);
    RC_ASSERT(channel.Magnitude() <= bound);
    RC_ASSERT(MaxOnGrid(channel, horizon) <= bound);
    RC_ASSERT(channel.Eval(0.0) == g.initial);
  }, 100);
}

TEST_CASE("the Gauss-Markov current is reproducible from its seed", "[model][disturbance]") {
  GaussMarkovSignal g{0.0, 2.0, 5.0, 0.1, 0.0, 42};
  const DisturbanceChannel a(g, 10.0, 100.0), b(g, 10.0, 100.0);
  g.seed = 43;
  const DisturbanceChannel c(g, 10.0, 100.0);
  int differ = 0;
  for (double t = 0.0; t <= 100.0; t += 0.05) {
    CHECK(a.Eval(t) == b.Eval(t));
    if (a.Eval(t) != c.Eval(t)) ++differ;
  }
  CHECK(differ > 1900);  // all but t = 0 (both start at `initial`)
}

TEST_CASE("Gauss-Markov sample statistics are plausible", "[model][disturbance]") {
  // d̄ = 100σ: reflection practically never happens, so the stationary law N(mean, σ²)
  // and the autocorrelation e^{−lag/τ} of theory §1 apply. 10^5 samples over 10^4 s with
  // τ = 1 s and lag-one correlation ρ = e^{−0.1}: the standard error of the mean is
  // σ√((1+ρ)/((1−ρ)n)) ≈ 0.014σ, that of σ̂ ≈ 0.007σ, of the lag-τ correlation ≈ 0.008
  // (Bartlett). The limits below are 7 standard errors: no false alarms, yet a wrong noise
  // gain (σ instead of σ√(1 − a²) gives σ̂ ≈ 2.3σ) or decay factor (e^{−Δ/2τ} gives a
  // lag-τ correlation of 0.61) fails by a wide margin.
  const double sigma = 1.5, mean = 0.7, tau = 1.0, sample_dt = 0.1, horizon = 1e4;
  const DisturbanceChannel channel(GaussMarkovSignal{mean, sigma, tau, sample_dt, mean, 2016}, 100 * sigma, horizon);
  std::vector<double> x;
  for (int k = 0; k * sample_dt <= horizon; ++k) x.push_back(channel.Eval(k * sample_dt));
  const double n = static_cast<double>(x.size());
  const double m = std::accumulate(x.begin(), x.end(), 0.0) / n;
  double var = 0.0, cov = 0.0;
  const std::size_t lag = static_cast<std::size_t>(std::lround(tau / sample_dt));
  for (std::size_t k = 0; k < x.size(); ++k) {
    var += (x[k] - m) * (x[k] - m);
    if (k + lag < x.size()) cov += (x[k] - m) * (x[k + lag] - m);
  }
  var /= n;
  cov /= n - static_cast<double>(lag);
  INFO("mean " << m << ", std " << std::sqrt(var) << ", lag-tau correlation " << cov / var);
  CHECK(std::fabs(m - mean) < 0.1 * sigma);
  CHECK(std::fabs(std::sqrt(var) / sigma - 1.0) < 0.05);
  CHECK(std::fabs(cov / var - std::exp(-1.0)) < 0.06);
}

TEST_CASE("signals that can exceed their bound, or are not numbers, are refused", "[model][disturbance]") {
  CHECK_THROWS_AS(DisturbanceChannel(ConstantSignal{5.0}, 4.9, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(ConstantSignal{-5.0}, 4.9, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(SinusoidSignal{1.0, {{2.0, 1.0, 0.0}, {-1.5, 2.0, 0.0}}}, 4.0, 10.0),
                  std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(PiecewiseLinearSignal<double>{1.0, {0.0, 3.0, -6.0}}, 5.0, 10.0),
                  std::invalid_argument);
  GaussMarkovSignal g{0.0, 1.0, 5.0, 0.1, 3.0, 1};
  CHECK_THROWS_AS(DisturbanceChannel(g, 2.0, 10.0), std::invalid_argument);  // starts above d̄
  g.initial = 0.0;
  CHECK_THROWS_AS(DisturbanceChannel(g, std::numeric_limits<double>::infinity(), 10.0), std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(g, 0.0, 10.0), std::invalid_argument);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(DisturbanceChannel(ConstantSignal{nan}, 1.0, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(SinusoidSignal{0.0, {{nan, 1.0, 0.0}}}, 1.0, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(DisturbanceChannel(ConstantSignal{0.5}, nan, 10.0), std::invalid_argument);
}

TEST_CASE("malformed signal parameters are refused instead of crashing", "[model][disturbance]") {
  CHECK_THROWS_AS(DisturbanceChannel(PiecewiseLinearSignal<double>{0.0, {1.0, 2.0}}, 5.0, 10.0),
                  std::invalid_argument);
  GaussMarkovSignal g{0.0, 1.0, 5.0, 0.0, 0.0, 1};  // sample_dt = 0
  CHECK_THROWS_AS(DisturbanceChannel(g, 2.0, 10.0), std::invalid_argument);
  g.sample_dt = 0.1;
  g.time_constant = -1.0;
  CHECK_THROWS_AS(DisturbanceChannel(g, 2.0, 10.0), std::invalid_argument);
  g.time_constant = 5.0;
  CHECK_THROWS_AS(DisturbanceChannel(g, 2.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST_CASE("a vehicle disturbance evaluates its five channels", "[model][disturbance]") {
  VehicleDisturbance d;
  for (int k = 0; k < 5; ++k) d.channel[k] = DisturbanceChannel(ConstantSignal{k + 1.0}, 10.0, 1.0);
  const DisturbanceVec<double> v = d.Eval(0.3);
  for (int k = 0; k < 5; ++k) CHECK(v[k] == k + 1.0);
}

TEST_CASE("SameSignal holds for the same signal only, bit for bit", "[model][disturbance]") {
  SinusoidSignal wave;
  wave.offset = 1.0;
  wave.terms = {{2.0, 0.2, 0.0}, {1.0, 0.1, 0.5}};
  const DisturbanceChannel a(wave, 10.0, 5.0);
  CHECK(a.SameSignal(DisturbanceChannel(wave, 20.0, 50.0)));  // bound and horizon do not matter
  SinusoidSignal other = wave;
  other.terms[1].phase = std::nextafter(0.5, 1.0);  // one ulp
  CHECK_FALSE(a.SameSignal(DisturbanceChannel(other, 10.0, 5.0)));
  other = wave;
  other.terms.pop_back();
  CHECK_FALSE(a.SameSignal(DisturbanceChannel(other, 10.0, 5.0)));
  CHECK_FALSE(a.SameSignal(DisturbanceChannel(ConstantSignal{1.0}, 10.0, 5.0)));
  // +0 and -0 evaluate differently (the sign of a zero disturbance): not the same.
  CHECK_FALSE(DisturbanceChannel(ConstantSignal{0.0}, 1.0, 1.0).SameSignal(DisturbanceChannel(ConstantSignal{-0.0}, 1.0, 1.0)));
  PiecewiseLinearSignal<double> pl;
  pl.knot_dt = 1.0;
  pl.points = {0.0, 1.0, -1.0};
  const DisturbanceChannel p(pl, 2.0, 3.0);
  CHECK(p.SameSignal(DisturbanceChannel(pl, 2.0, 3.0)));
  pl.points[2] = -0.5;
  CHECK_FALSE(p.SameSignal(DisturbanceChannel(pl, 2.0, 3.0)));
  // Gauss-Markov: the realisation decides, so another seed is another signal.
  GaussMarkovSignal gm;
  gm.sigma = 0.5;
  const DisturbanceChannel g(gm, 5.0, 20.0);
  CHECK(g.SameSignal(DisturbanceChannel(gm, 5.0, 20.0)));
  gm.seed = 2;
  CHECK_FALSE(g.SameSignal(DisturbanceChannel(gm, 5.0, 20.0)));
  // A vehicle: all five channels.
  VehicleDisturbance u, v;
  for (int k = 0; k < 5; ++k) u.channel[k] = v.channel[k] = a;
  CHECK(u.SameSignals(v));
  v.channel[4] = p;
  CHECK_FALSE(u.SameSignals(v));
}

}  // namespace disturbance_test_file
}  // namespace auvform
