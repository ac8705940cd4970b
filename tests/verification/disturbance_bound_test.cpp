/// @file
/// The bound of the disturbance part of F (verification::CalcDisturbancePartBound, the d̄ of
/// O7) against the exact part (lyapunov::CalcDisturbancePartsOfF) sampled over attitudes
/// and disturbance vertices: no sample exceeds it, and a follower's samples exceed the
/// theory §3 F_dist bound that the follower's F was once given.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "scenario/scenario.hpp"
#include "lyapunov/second_order.hpp"
#include "verification/inputs.hpp"

namespace auvform {
namespace verification {
namespace disturbance_bound_test_file {

/// max over `samples` random attitudes of vehicles 0..n−1 (|θ| ≤ θ_max, ψ ∈ [−π, π]) and
/// random vertices ±d̄ of every channel, of ‖part_i‖_∞ per vehicle.
std::vector<double> SampledMax(const Scenario& sc, int samples, std::uint32_t seed) {
  const std::size_t n = sc.fleet.size();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> theta(-sc.integrator.theta_max, sc.integrator.theta_max);
  std::uniform_real_distribution<double> psi(-M_PI, M_PI);
  std::bernoulli_distribution sign(0.5);
  std::vector<AuvParams<double>> params;
  for (const auto& v : sc.fleet) params.push_back(v.params);
  std::vector<double> worst(n, 0.0);
  std::vector<PlantState<double>> x(n, PlantState<double>::Zero());
  std::vector<DisturbanceVec<double>> w(n);
  for (int s = 0; s < samples; ++s) {
    for (std::size_t i = 0; i < n; ++i) {
      x[i][plant::kTheta] = theta(rng);
      x[i][plant::kPsi] = psi(rng);
      for (int k = 0; k < 5; ++k) {
        w[i][k] = (sign(rng) ? 1.0 : -1.0) * sc.fleet[i].disturbance.bound[k];
      }
    }
    const auto parts = lyapunov::CalcDisturbancePartsOfF(params, sc.formation.vehicles, x, w);
    for (std::size_t i = 0; i < n; ++i) worst[i] = std::max(worst[i], parts[i].lpNorm<Eigen::Infinity>());
  }
  return worst;
}

TEST_CASE("verification groups the compensated vehicles apart and knows when their model is the plant",
          "[verification][inputs]") {
  Scenario sc = LoadBuiltinScenario();
  const std::size_t plain = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups.size();
  sc.formation.vehicles[2].compensation = true;
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  int compensated = 0;
  for (const VehicleGroup& g : in.groups) {
    for (int v : g.vehicles) CHECK(g.compensation == (v == 2));  // never grouped with the paper's law
    compensated += g.compensation ? 1 : 0;
    CHECK(g.model_exact);
  }
  CHECK(compensated == 1);
  CHECK(in.groups.size() >= plain);
  sc.fleet[2].nominal = sc.fleet[2].params;
  sc.fleet[2].nominal->d11 *= 1.1;  // a nominal model that is not the plant: no identity
  for (const VehicleGroup& g : MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups) {
    if (g.compensation) {
      CHECK_FALSE(g.model_exact);
      CHECK(g.nominal.d11 == sc.fleet[2].nominal->d11);
    }
  }
}

TEST_CASE("verification refuses a declared model-uncertainty class instead of certifying one point of it", "[verification][inputs]") {
  Scenario sc = LoadBuiltinScenario();
  sc.fleet[1].nominal = sc.fleet[1].params;
  sc.fleet[1].params.m11 *= 1.02;  // a plant that differs, no class: the stated plant is certified
  CHECK_NOTHROW(MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max));
  sc.fleet[1].uncertainty.hi[0] = 0.05;
  try {
    MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
    FAIL("accepted a class the certificate does not cover");
  } catch (const std::invalid_argument& e) {
    CHECK(std::string(e.what()).find("vehicle " + sc.fleet[1].name + " declares a model-uncertainty class") !=
          std::string::npos);
  }
}

TEST_CASE("default scenario: 15.80 N for the leader, 35.87 N for a follower, by hand", "[verification][inputs]") {
  const Scenario sc = LoadBuiltinScenario();
  // §3: b̄ = [15, 2/1 + 80·5/265, 2/1 + 80·5/265], ‖b̄‖ = 15.80 N.
  const double side = 2.0 + 80.0 * 5.0 / 265.0;
  const double own = std::sqrt(225.0 + 2 * side * side);
  const Interval leader = CalcDisturbancePartBound(sc.fleet, sc.formation, 0, sc.integrator.theta_max);
  CHECK(leader.contains(own));
  CHECK(leader.upper() == Approx(15.80).epsilon(1e-3));
  // Follower of the leader: + m₂ ‖Λ_M⁻¹ b̄‖ with Λ_M = diag(215, 80, 80), m₂ = 215.
  const double follower = own + 215.0 * std::sqrt(std::pow(15.0 / 215.0, 2) + 2 * std::pow(side / 80.0, 2));
  for (int i = 1; i < 4; ++i) {
    const Interval b = CalcDisturbancePartBound(sc.fleet, sc.formation, i, sc.integrator.theta_max);
    CHECK(b.contains(follower));
    CHECK(b.upper() == Approx(35.87).epsilon(1e-3));
  }
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  REQUIRE(in.groups.size() == 1);  // equal gains and masses: one group, its d̄ the largest
  CHECK(in.groups[0].f_dist_bound >= follower);
  CHECK(in.groups[0].f_dist_bound == Approx(follower).epsilon(1e-12));
  CHECK(in.groups[0].f_dist_bound_source == "follower");
}

TEST_CASE("no sampled disturbance part of F exceeds its bound, and followers exceed the F_dist bound", "[verification][inputs]") {
  Scenario sc = LoadBuiltinScenario();
  // Fraction of the bound the samples reach (measured 0.97–0.98; with rotating offsets the
  // 1/cos θ term is large only near θ_max: 0.85–0.92).
  double attained = 0.9;
  SECTION("the default formation") {}
  SECTION("a chain with a rotating offset") {
    attained = 0.75;
    sc.formation.vehicles[3].leader = 1;
    sc.formation.vehicles[2].rotating_offset = true;
    sc.formation.vehicles[3].rotating_offset = true;
  }
  const std::vector<double> worst = SampledMax(sc, 20000, 7);
  const double own = CalcDisturbancePartBound(sc.fleet, sc.formation, 0, sc.integrator.theta_max).upper();
  for (std::size_t i = 0; i < worst.size(); ++i) {
    const double bound =
        CalcDisturbancePartBound(sc.fleet, sc.formation, static_cast<int>(i), sc.integrator.theta_max).upper();
    INFO("vehicle " << i << ": sampled " << worst[i] << " N, bound " << bound << " N");
    CHECK(worst[i] <= bound);
    if (i == 0) {
      CHECK(worst[i] >= 0.9 * bound);  // the leader's bound is nearly attained
    } else {
      CHECK(worst[i] > 1.2 * own);  // the follower's F needs more than theory §3's F_dist bound
      CHECK(worst[i] >= attained * bound);  // and the bound is not loose
    }
  }
}

TEST_CASE("a rotating offset adds the leader's yaw-acceleration term to the bound", "[verification][inputs]") {
  Scenario sc = LoadBuiltinScenario();
  const double fixed = CalcDisturbancePartBound(sc.fleet, sc.formation, 1, sc.integrator.theta_max).upper();
  sc.formation.vehicles[1].rotating_offset = true;
  const double rotating = CalcDisturbancePartBound(sc.fleet, sc.formation, 1, sc.integrator.theta_max).upper();
  // m₂ d̄_r ‖(Δx, Δy)‖ / (m66 cos θ_max) = 215 · 2 · √72 / (80 cos 1.4).
  CHECK(rotating - fixed == Approx(215.0 * 2.0 * std::sqrt(72.0) / (80.0 * std::cos(1.4))).epsilon(1e-9));
  CHECK_THROWS_AS(CalcDisturbancePartBound(sc.fleet, sc.formation, 1, 1.6), std::invalid_argument);
}

}  // namespace disturbance_bound_test_file
}  // namespace verification
}  // namespace auvform
