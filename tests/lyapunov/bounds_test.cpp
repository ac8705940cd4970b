/// @file
/// The §5 constants of lyapunov/bounds.hpp against values computed here step by step with
/// plain double formulas (theory §5), and the Interval instantiation against the double
/// one (it must enclose it).

#include <catch2/catch.hpp>

#include <cmath>

#include "lyapunov/bounds.hpp"
#include "tests/common/rc_support.hpp"

namespace auvform {
namespace lyapunov {
namespace bounds_test_file {

VehicleControlConfig DefaultGains() { return VehicleControlConfig{}; }  // theory §8

/// A configuration for which the semi-global condition holds (c < min λ · min k_p).
VehicleControlConfig SmallGains() {
  VehicleControlConfig g;
  g.kp = {30, 30, 30};
  g.kd = {20, 20, 20};
  g.lambda = {1.0, 1.0, 1.0};
  g.w_max = 10;
  g.v_max = 5;
  g.rho_max = 10;
  g.gamma_w = 20;
  g.kappa_w = 0.01;
  g.gamma_v = 10;
  g.kappa_v = 0.01;
  g.gamma_rho = 5;
  g.kappa_rho = 0.05;
  g.epsilon = 0.2;
  return g;
}

/// The §5 formulas, written out independently of bounds.cpp.
double HandC(const VehicleControlConfig& g) {
  return 0.5 * g.kappa_w * g.w_max * g.w_max + 0.5 * g.kappa_v * g.v_max * g.v_max +
         0.5 * g.kappa_rho * g.rho_max * g.rho_max + 0.8355 * g.rho_max * g.epsilon;
}
double HandAlpha(const VehicleControlConfig& g, double m2, double e_bar, double r_bar) {
  const double beta = std::pow(std::tanh(e_bar), 2) / std::log(std::cosh(e_bar));
  return std::min({beta * g.lambda.minCoeff(), 2 * g.kd.minCoeff() * std::tanh(r_bar) / (r_bar * m2),
                   g.kappa_w * g.gamma_w, g.kappa_v * g.gamma_v, g.kappa_rho * g.gamma_rho});
}
/// α(V̄)V̄ − c with ē = acosh(exp(V̄/k_p)), r̄ = √(2V̄/m₁).
double HandExcess(const VehicleControlConfig& g, double m1, double m2, double v) {
  const double e_bar = std::acosh(std::exp(v / g.kp.minCoeff()));
  const double r_bar = std::sqrt(2 * v / m1);
  return HandAlpha(g, m2, e_bar, r_bar) * v - HandC(g);
}

TEST_CASE("arccosh(exp(a)) is finite for large a and accurate for small a", "[lyapunov][bounds]") {
  const double big = ArccoshExp(1e3);
  REQUIRE(std::isfinite(big));
  CHECK(big == Approx(1e3 + std::log(2.0)).epsilon(1e-15));
  CHECK(std::isinf(std::acosh(std::exp(1e3))));  // the naive formula overflows
  for (double a : {1e-8, 1e-3, 0.1, 1.0, 5.0, 30.0}) {
    // long double reference: acosh(1 + x) loses digits near x = 0 even there, but 2^-64
    // of 1 + 10^-8 still leaves ~11 correct digits.
    const long double reference = std::acosh(std::exp(static_cast<long double>(a)));
    CHECK(ArccoshExp(a) == Approx(static_cast<double>(reference)).epsilon(1e-10));
    CHECK(ArccoshExp(Interval(a)).contains(ArccoshExp(a)));
  }
  CHECK(ArccoshExp(0.0) == 0.0);
}

TEST_CASE("beta decreases from 2", "[lyapunov][bounds]") {
  CHECK(Beta(1e-4) == Approx(2.0).epsilon(1e-7));
  double previous = 2.0;
  for (double e = 0.1; e < 20; e += 0.7) {
    CHECK(Beta(e) < previous);
    previous = Beta(e);
  }
  CHECK(Beta(15.8) == Approx(std::pow(std::tanh(15.8), 2) / std::log(std::cosh(15.8))));
}

TEST_CASE("the masses m1 and m2 of docs/theory.md §2", "[lyapunov][bounds]") {
  VehicleControlConfig g = DefaultGains();
  const auto in = MakeBoundInputs<double>(g, AuvParams<double>{});
  CHECK(in.m1 == 80.0);   // min(215, 80/1, 80/1)
  CHECK(in.m2 == 215.0);
  g.L = 0.5;
  const auto half = MakeBoundInputs<double>(g, AuvParams<double>{});
  CHECK(half.m1 == 215.0);  // min(215, 320, 320)
  CHECK(half.m2 == 320.0);
}

TEST_CASE("at the §8 defaults c = 304.526 and the semi-global condition fails", "[lyapunov][bounds]") {
  const VehicleControlConfig g = DefaultGains();
  const auto in = MakeBoundInputs<double>(g, AuvParams<double>{});
  const double hand_c = 200.0 + 4.5 + 90.0 + 0.8355 * 60 * 0.2;
  CHECK(CalcConstantC(in) == Approx(hand_c).epsilon(1e-14));
  CHECK(CalcConstantC(in) == Approx(HandC(g)).epsilon(1e-14));
  CHECK(CalcSemiGlobalThreshold(in) == Approx(0.4 * 40));
  const auto b = CalcSemiGlobalBounds<double>(in, 100.0, 7.0);
  CHECK(b.exists == Tribool::kFalse);
  const auto bi = CalcSemiGlobalBounds<Interval>(MakeBoundInputs<Interval>(g, AuvParams<double>{}),
                                                 Interval(100.0), Interval(7.0));
  CHECK(bi.exists == Tribool::kFalse);
  CHECK(bi.c.contains(hand_c));
  CHECK(bi.c.width() < 1e-10);
  // V̄₀ = V_e(0) + ½W_M²/γ_W + ½(V_M + ‖V̂(0)‖)²/γ_V + ½ρ_M²/γ
  CHECK(b.v_bar0 == Approx(100.0 + 0.5 * 40000 / 20 + 0.5 * 37 * 37 / 1 + 0.5 * 3600 / 5));
}

TEST_CASE("decay rate alpha(e_bar, r_bar) against the hand formula", "[lyapunov][bounds]") {
  const VehicleControlConfig g = SmallGains();
  const auto in = MakeBoundInputs<double>(g, AuvParams<double>{});
  for (double e_bar : {0.3, 2.0, 9.0}) {
    for (double r_bar : {0.1, 1.0, 4.0}) {
      CHECK(CalcDecayRate(in, e_bar, r_bar) == Approx(HandAlpha(g, 215.0, e_bar, r_bar)).epsilon(1e-12));
    }
  }
}

TEST_CASE("semi-global level, ultimate bounds and envelope in a case where they exist", "[lyapunov][bounds]") {
  const VehicleControlConfig g = SmallGains();
  const AuvParams<double> p;
  const double c = HandC(g);  // 0.5 + 0.125 + 2.5 + 1.671 = 4.796
  REQUIRE(c < g.lambda.minCoeff() * g.kp.minCoeff());
  // Independent bisection of α(V̄)V̄ = c on a log scale.
  double lo = 1e-6, hi = 1e6;
  for (int i = 0; i < 300; ++i) {
    const double mid = std::sqrt(lo * hi);
    (HandExcess(g, 80.0, 215.0, mid) < 0 ? lo : hi) = mid;
  }
  // V̄₀ = V_e(0) + ½W_M²/γ_W + ½(V_M + ‖V̂(0)‖)²/γ_V + ½ρ_M²/γ = V_e(0) + 14.95, above V̄*.
  const double v_e0 = 100.0, vhat = 2.0;
  const double v_bar0 = v_e0 + 0.5 * 100 / 20 + 0.5 * 49 / 10 + 0.5 * 100 / 5;
  REQUIRE(v_bar0 > hi);
  const double v_bar = std::max(v_bar0, hi);
  const double e_bar = std::acosh(std::exp(v_bar / 30));
  const double alpha = HandAlpha(g, 215.0, e_bar, std::sqrt(2 * v_bar / 80));
  const double r_inf = std::sqrt(2 * c / (alpha * 80));
  double e_inf = std::acosh(std::exp(c / (alpha * 30)));
  if (r_inf < 1.0) e_inf = std::min(e_inf, std::atanh(r_inf / 1.0));

  const auto b = CalcSemiGlobalBounds<double>(MakeBoundInputs<double>(g, p), v_e0, vhat);
  REQUIRE(b.exists == Tribool::kTrue);
  REQUIRE(b.level_certified);
  CHECK(b.v_bar_star == Approx(hi).epsilon(1e-9));
  CHECK(b.v_bar == Approx(v_bar).epsilon(1e-9));
  CHECK(b.alpha == Approx(alpha).epsilon(1e-9));
  CHECK(b.r_inf == Approx(r_inf).epsilon(1e-9));
  CHECK(b.e_inf[0] == Approx(e_inf).epsilon(1e-9));

  const auto bi = CalcSemiGlobalBounds<Interval>(MakeBoundInputs<Interval>(g, p), Interval(v_e0), Interval(vhat));
  REQUIRE(bi.exists == Tribool::kTrue);
  REQUIRE(bi.level_certified);
  CHECK(bi.v_bar >= b.v_bar);  // certified level is at or above the double root
  CHECK(bi.alpha.lower() <= alpha);
  CHECK(bi.r_inf.upper() >= r_inf * (1 - 1e-12));
  CHECK(bi.e_inf[0].upper() >= e_inf * (1 - 1e-12));
  CHECK(bi.r_inf.upper() == Approx(r_inf).epsilon(1e-8));

  // Starting below V̄*, the level is V̄* itself, where α(V̄*)V̄* = c.
  const auto at_root = CalcSemiGlobalBounds<double>(MakeBoundInputs<double>(g, p), 1.0, vhat);
  CHECK(at_root.v_bar == Approx(hi).epsilon(1e-9));
  CHECK(c / at_root.alpha == Approx(at_root.v_bar).epsilon(1e-9));

  // Envelope: V̄ at t = 0, c/α as t → ∞, decreasing in between (V̄ > c/α here).
  CHECK(CalcEnvelope(v_bar, alpha, c, 0.0) == Approx(v_bar));
  CHECK(CalcEnvelope(v_bar, alpha, c, 1e4 / alpha) == Approx(c / alpha));
  CHECK(CalcEnvelope(v_bar, alpha, c, 1.0) < v_bar);
  CHECK(CalcEnvelopeErrorBound(CalcEnvelope(v_bar, alpha, c, 0.0), 30.0) == Approx(e_bar));
  CHECK(CalcEnvelope(Interval(v_bar), Interval(alpha), Interval(c), 3.0).contains(CalcEnvelope(v_bar, alpha, c, 3.0)));
}

TEST_CASE("Interval bounds enclose the double ones for random gains", "[lyapunov][bounds][rapidcheck]") {
  test::FixedProp("enclosure", [] {
    VehicleControlConfig g;
    g.kp.setConstant(*test::Uniform(1.0, 100.0));
    g.kd.setConstant(*test::Uniform(1.0, 100.0));
    g.lambda.setConstant(*test::Uniform(0.05, 3.0));
    g.w_max = *test::Uniform(0.0, 50.0);
    g.rho_max = *test::Uniform(0.0, 30.0);
    const double e_bar = *test::Uniform(1e-3, 30.0), r_bar = *test::Uniform(1e-3, 10.0);
    const auto d = MakeBoundInputs<double>(g, AuvParams<double>{});
    const auto i = MakeBoundInputs<Interval>(g, AuvParams<double>{});
    RC_ASSERT(CalcConstantC(i).contains(CalcConstantC(d)));
    RC_ASSERT(CalcDecayRate(i, Interval(e_bar), Interval(r_bar)).contains(CalcDecayRate(d, e_bar, r_bar)));
    const double a = *test::Uniform(0.0, 700.0);
    RC_ASSERT(ArccoshExp(Interval(a)).contains(ArccoshExp(a)));
  });
}

}  // namespace bounds_test_file
}  // namespace lyapunov
}  // namespace auvform
