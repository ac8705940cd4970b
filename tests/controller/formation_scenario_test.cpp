/// @file
/// The default scenario of theory §8: every vehicle's ‖e‖ below 0.5 m from
/// t = 100 s to 400 s; the NN-off ablation clearly worse; each test-only sign flip (K_d
/// term, NN output, Ŵ law) clearly worse or divergent; and runs are bit-reproducible.

#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <sstream>

#include "tests/controller/default_scenario.hpp"
#include "tests/controller/faulty_controller.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace formation_scenario_test_file {

constexpr double kHorizon = 400.0;  // s (theory §8)
/// A wrong controller must be at least this many times worse in late error.
constexpr double kClearlyWorse = 3.0;

std::string Describe(const test::RunFigures& f) {
  std::ostringstream s;
  if (f.diverged) s << "diverged at t = " << f.t_end << " s: " << f.failure << "\n";
  for (std::size_t i = 0; i < f.vehicles.size(); ++i) {
    const test::VehicleFigures& v = f.vehicles[i];
    s << "vehicle " << i << ": |e(0)| " << v.initial_error << " m, late " << v.late_error
      << " m, max after 100 s " << v.error_after_100 << " m, settle " << v.settle_time
      << " s, peak tau_c " << v.peak_tau.transpose() << ", saturated " << v.saturated_time.transpose()
      << " s, max |theta| " << v.max_abs_theta << " rad\n";
  }
  return s.str();
}

/// 400 s runs of the default scenario and its variants, each simulated once per process.
enum class Variant { kFull, kNnOff, kFlipKd, kFlipNnOutput, kFlipWLaw };

const test::RunFigures& Run(Variant variant) {
  static std::map<Variant, test::RunFigures> cache;
  const auto found = cache.find(variant);
  if (found != cache.end()) return found->second;
  test::FormationScenario sc = test::DefaultScenario(kHorizon);
  // A wrong sign is injected by the test-only wrapper tests/controller/faulty_controller.hpp.
  auto faulty = [&](test::LawFault fault) {
    const ClosedLoopSystem<test::FaultyController> sys(
        sc.fleet, test::FaultyController(FormationController(sc.formation, sc.fleet), fault));
    return test::RunSystem(sys, kHorizon);
  };
  test::RunFigures figures;
  switch (variant) {
    case Variant::kFull: figures = test::RunScenario(sc, kHorizon); break;
    case Variant::kNnOff:
      for (auto& v : sc.formation.vehicles) v.nn_enabled = false;
      figures = test::RunScenario(sc, kHorizon);
      break;
    case Variant::kFlipKd: figures = faulty(test::LawFault::kFlipKd); break;
    case Variant::kFlipNnOutput: figures = faulty(test::LawFault::kFlipNnOutput); break;
    case Variant::kFlipWLaw: figures = faulty(test::LawFault::kFlipWLaw); break;
  }
  return cache.emplace(variant, std::move(figures)).first->second;
}

TEST_CASE("default scenario: every vehicle holds its slot within 0.5 m from t = 100 s to 400 s", "[controller][scenario]") {
  const test::RunFigures& f = Run(Variant::kFull);
  INFO(Describe(f));
  REQUIRE_FALSE(f.diverged);
  REQUIRE(f.t_end == Approx(kHorizon));
  REQUIRE(f.vehicles.size() == 4);
  for (std::size_t i = 0; i < f.vehicles.size(); ++i) {
    const test::VehicleFigures& v = f.vehicles[i];
    CAPTURE(i);
    CHECK(v.initial_error > 5.0);  // the run starts far from the formation (theory §8)
    CHECK(v.error_after_100 < test::kFormationTolerance);
    CHECK(v.late_error < test::kFormationTolerance);
    CHECK(v.late_error <= v.error_after_100);
    CHECK(v.settle_time <= 100.0);  // NaN (never settled) fails too
    CHECK(v.max_abs_theta < 1.4);
  }
}

TEST_CASE("NN-off ablation: the late formation error is clearly larger", "[controller][scenario]") {
  const test::RunFigures& full = Run(Variant::kFull);
  const test::RunFigures& off = Run(Variant::kNnOff);
  INFO("full controller:\n" << Describe(full) << "NN off:\n" << Describe(off));
  REQUIRE_FALSE(full.diverged);
  REQUIRE_FALSE(off.diverged);
  CHECK(off.MaxLateError() >= kClearlyWorse * full.MaxLateError());
  for (std::size_t i = 0; i < off.vehicles.size(); ++i) {
    CAPTURE(i);
    CHECK(off.vehicles[i].late_error >= kClearlyWorse * full.vehicles[i].late_error);
  }
}

/// A flipped sign must make the late error ≥ 3× the correct one's or stop the run.
void CheckFlipDegrades(Variant flipped, const char* name) {
  const test::RunFigures& correct = Run(Variant::kFull);
  const test::RunFigures& wrong = Run(flipped);
  INFO("flip of " << name << ":\n" << Describe(wrong) << "correct signs:\n" << Describe(correct));
  REQUIRE_FALSE(correct.diverged);
  CHECK(correct.MaxLateError() < test::kFormationTolerance);
  CHECK((wrong.diverged || wrong.MaxLateError() >= kClearlyWorse * correct.MaxLateError()));
}

TEST_CASE("flipping the sign of the K_d term is caught", "[controller][scenario][signs]") {
  CheckFlipDegrades(Variant::kFlipKd, "-K_d s(r)");
}

TEST_CASE("flipping the sign of the NN output is caught", "[controller][scenario][signs]") {
  CheckFlipDegrades(Variant::kFlipNnOutput, "+W^T sigma");
}

TEST_CASE("flipping the sign of the W tuning law is caught", "[controller][scenario][signs]") {
  CheckFlipDegrades(Variant::kFlipWLaw, "the W law");
}

TEST_CASE("two runs of the default scenario are bit-identical", "[controller][scenario]") {
  auto record = [] {
    const test::FormationSystem sys = test::MakeSystem(test::DefaultScenario(40.0));
    std::vector<Eigen::VectorXd> states;
    std::vector<Torque<double>> torques;
    Eigen::VectorXd y = sys.InitialState();
    Simulate(sys, &y, test::DefaultIntegrator(40.0),
             [&](double, const Eigen::VectorXd& yt, const FleetProbe& probe, bool output) {
               if (output) states.push_back(yt);
               for (const VehicleProbe& p : probe) torques.push_back(p.tau_c);
             });
    states.push_back(y);
    return std::make_pair(states, torques);
  };
  const auto first = record();
  const auto second = record();
  REQUIRE(first.first.size() == 42);  // t = 0, 1, ..., 40 s and the final state
  REQUIRE(first.first.size() == second.first.size());
  REQUIRE(first.second.size() == second.second.size());
  std::size_t differing = 0;
  for (std::size_t k = 0; k < first.first.size(); ++k) {
    const Eigen::VectorXd& a = first.first[k];
    const Eigen::VectorXd& b = second.first[k];
    REQUIRE(a.size() == b.size());
    if (std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) != 0) ++differing;
  }
  for (std::size_t k = 0; k < first.second.size(); ++k) {
    if (std::memcmp(first.second[k].data(), second.second[k].data(), sizeof(double) * 3) != 0) ++differing;
  }
  CHECK(differing == 0);
  // The run moved: the state at 40 s is far from the initial one.
  CHECK((first.first.back() - first.first.front()).norm() > 10.0);
}

}  // namespace formation_scenario_test_file
}  // namespace auvform
