// The mean-value inclusion of the searches over Omega (verification/interval_jet.hpp,
// docs/theory.md §6.4): the jet's derivatives are the derivatives (elementary functions in
// closed form, F_free against central differences), the enclosure holds F_free at random
// points of random boxes in both arithmetics and is never wider than the natural inclusion,
// a comparison the box leaves undecided falls back to the natural inclusion, and the
// random-point check fails on a planted wrong derivative.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "common/arb_interval.hpp"
#include "common/interval.hpp"
#include "common/math.hpp"
#include "verification/interval_jet.hpp"
#include "verification/nn_budget_omega.hpp"

namespace auvform {
namespace verification {
namespace interval_jet_test_file {

/// A deterministic uniform generator on [0, 1).
struct Uniform {
  std::uint64_t state;
  double operator()() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;
  }
};

/// The default plant with L = 1 m and Lambda = 0.4, as F_free on Omega reads them.
OmegaModel Model() {
  OmegaModel m;
  m.gains.L = 1.0;
  m.gains.lambda = Eigen::Vector3d(0.4, 0.4, 0.4);
  return m;
}

/// A box of Omega's 14 coordinates around a vehicle on a helix (every coordinate of width).
Box HelixOmega() {
  return {Interval(-0.3, 0.3), Interval(-0.3, 0.3), Interval(-0.2, 0.2),  // e [m]
          Interval(-0.2, 0.2), Interval(-0.2, 0.2), Interval(-0.1, 0.1),  // r [m/s]
          Interval(-0.1, 0.1), Interval(-0.15, 0.15),                     // theta, beta [rad]
          Interval(-0.1, 0.1), Interval(-0.05, 0.05),                     // v, w [m/s]
          Interval(-3.1, 3.1), Interval(0.9, 1.1), Interval(0.0, 0.05),   // chi_d, V_h, v_z
          Interval(0.04, 0.06)};                                          // chi_dot [rad/s]
}

/// A random sub-box of `b`, each side a random fraction (at most `size`) of b's.
Box RandomSubBox(const Box& b, double size, Uniform* u) {
  Box out;
  for (const Interval& x : b) {
    const double w = x.width() * size * (*u)();
    const double lo = x.lower() + (x.width() - w) * (*u)();
    out.emplace_back(lo, lo + w);
  }
  return out;
}

Point RandomPoint(const Box& b, Uniform* u) {
  Point x;
  for (const Interval& c : b) x.push_back(c.lower() + (*u)() * c.width());
  return x;
}

/// Whether MeanValue<14> of f over `b` in arithmetic I holds f at 200 random points of b.
template <class I, class F>
bool EnclosesAtRandomPoints(const F& f, const Box& b, Uniform* u) {
  std::vector<I> box;
  for (const Interval& x : b) box.emplace_back(x.lower(), x.upper());
  const auto enclosure = MeanValue<kOmegaDims>(box, f);
  for (int n = 0; n < 200; ++n) {
    const auto at = f(RandomPoint(b, u));
    for (std::size_t j = 0; j < at.size(); ++j) {
      if (!(enclosure[j].lower() <= at[j] && at[j] <= enclosure[j].upper())) return false;
    }
  }
  return true;
}

using Jet1 = IntervalJet<Interval, 1>;

/// The derivative at a point x of f through the jet.
template <class F>
double JetDerivative(const F& f, double x) {
  const Jet1 y = f(Jet1::Variable(Interval(x), 0));
  return y.gradient()[0].mid();
}

TEST_CASE("the jet's elementary functions have their derivatives", "[verification][omega][jet]") {
  const double x = 0.37;
  CHECK(JetDerivative([](const Jet1& t) { return math::sin(t); }, x) == Approx(std::cos(x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::cos(t); }, x) == Approx(-std::sin(x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::tanh(t); }, x) == Approx(1.0 - std::tanh(x) * std::tanh(x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::sqrt(t); }, x) == Approx(0.5 / std::sqrt(x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::exp(t); }, x) == Approx(std::exp(x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::log(t); }, x) == Approx(1.0 / x));
  CHECK(JetDerivative([](const Jet1& t) { return math::atanh(t); }, x) == Approx(1.0 / (1.0 - x * x)));
  CHECK(JetDerivative([](const Jet1& t) { return math::Sigmoid(t); }, x) ==
        Approx(std::exp(-x) / ((1.0 + std::exp(-x)) * (1.0 + std::exp(-x)))));
  CHECK(JetDerivative([](const Jet1& t) { return math::abs(t - Jet1(1.0)); }, x) == Approx(-1.0));
  CHECK(JetDerivative([](const Jet1& t) { return Jet1(3.0) / (t * t); }, x) == Approx(-6.0 / (x * x * x)));
  // A quotient whose divisor box holds 0, or the square root of a box holding 0, has no
  // derivative enclosure: the jet says so rather than return one.
  CHECK_THROWS_AS(Jet1(1.0) / Jet1::Variable(Interval(-1.0, 1.0), 0), UndecidedJet);
  CHECK_THROWS_AS(math::sqrt(Jet1::Variable(Interval(0.0, 1.0), 0)), UndecidedJet);
}

TEST_CASE("the jet of F_free on Omega has F_free's partial derivatives", "[verification][omega][jet]") {
  const OmegaModel model = Model();
  const Box omega = HelixOmega();
  Uniform u{7};
  for (int n = 0; n < 20; ++n) {
    const Point x = RandomPoint(omega, &u);
    std::vector<OmegaJet<Interval>> jets;
    for (int k = 0; k < kOmegaDims; ++k) jets.push_back(OmegaJet<Interval>::Variable(Interval(x[k]), k));
    const auto F = FreeForceOnOmega(model, jets);
    for (int k = 0; k < kOmegaDims; ++k) {
      const double h = 1e-6;
      Point lo = x, hi = x;
      lo[k] -= h;
      hi[k] += h;
      const auto Flo = FreeForceOnOmega(model, lo), Fhi = FreeForceOnOmega(model, hi);
      for (int j = 0; j < 3; ++j) {
        const double fd = (Fhi[j] - Flo[j]) / (2 * h);
        INFO("point " << n << ", dF_" << j << "/dx_" << k);
        CHECK(F[j].gradient()[k].mid() == Approx(fd).epsilon(1e-5).margin(1e-4));
        CHECK(F[j].gradient()[k].width() < 1e-6 * (1.0 + std::fabs(fd)));  // a point: a thin enclosure
      }
    }
  }
}

TEST_CASE("the mean-value enclosure holds F_free on random boxes, in both arithmetics, within the natural one",
          "[verification][omega][jet]") {
  const OmegaModel model = Model();
  const auto f = [&model](const auto& x) { return FreeForceOnOmega(model, x); };
  Uniform u{11};
  double natural_width = 0.0, mean_value_width = 0.0;
  for (int n = 0; n < 30; ++n) {
    const Box b = RandomSubBox(HelixOmega(), 0.03, &u);
    INFO("box " << n);
    CHECK(EnclosesAtRandomPoints<Interval>(f, b, &u));
    CHECK(EnclosesAtRandomPoints<ArbInterval>(f, b, &u));
    const auto natural = FreeForceOnOmega(model, b);
    const auto mean_value = MeanValue<kOmegaDims>(b, f);
    for (int j = 0; j < 3; ++j) {
      CHECK(natural[j].lower() <= mean_value[j].lower());
      CHECK(mean_value[j].upper() <= natural[j].upper());
      natural_width += natural[j].width();
      mean_value_width += mean_value[j].width();
    }
  }
  // On small boxes (3 % of the helix box's sides at most) the mean-value form is the tighter
  // one, by a factor of about 3 here.
  CHECK(mean_value_width < 0.5 * natural_width);
}

TEST_CASE("an undecided comparison falls back to the natural inclusion, and the random-point check can fail",
          "[verification][omega][jet]") {
  // |x_0| written as a branch: over a box holding 0 the jet cannot take the branch.
  const auto branch = [](const auto& x) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{math::Select(math::Greater(x[0], S(0.0)), x[0], S(-x[0]))};
  };
  Box b = HelixOmega();
  b[0] = Interval(-1.0, 2.0);
  const auto across = MeanValue<kOmegaDims>(b, branch);
  CHECK(across[0].lower() == -2.0);  // the hull of both branches, as the natural inclusion gives
  CHECK(across[0].upper() == 2.0);
  b[0] = Interval(1.0, 2.0);
  const auto decided = MeanValue<kOmegaDims>(b, branch);
  CHECK(decided[0].lower() >= 1.0);
  CHECK(decided[0].upper() <= 2.0);
  // A jet with a planted wrong derivative (x_0² with derivative 0 at every point): the
  // mean-value form then claims f(m) alone, and the random points find it.
  const auto wrong = [](const auto& x) {
    using S = std::decay_t<decltype(x[0])>;
    if constexpr (std::is_same_v<S, OmegaJet<Interval>>) {
      return std::array<S, 1>{S(square(x[0].value()), typename S::Gradient{})};
    } else {
      return std::array<S, 1>{x[0] * x[0]};
    }
  };
  Box c = HelixOmega();
  c[0] = Interval(0.5, 1.5);
  Uniform u{3};
  CHECK_FALSE(EnclosesAtRandomPoints<Interval>(wrong, c, &u));
  const auto right = [](const auto& x) {
    using S = std::decay_t<decltype(x[0])>;
    return std::array<S, 1>{x[0] * x[0]};
  };
  CHECK(EnclosesAtRandomPoints<Interval>(right, c, &u));
}

}  // namespace interval_jet_test_file
}  // namespace verification
}  // namespace auvform
