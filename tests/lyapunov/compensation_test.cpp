// The nominal-model compensation (docs/theory.md §4.10) with the controller's nominal model
// equal to the plant: what it leaves of F is the disturbance-driven part alone, on random
// states of a fleet with a chain of leaders, rotating offsets and quadratic damping, by
// both routes of F (the formulas and F_sim = τ_ζ − Mṙ − ½Ṁr), and the dV_e/dt identity
// carries its term rᵀF̂.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "lyapunov/point_check.hpp"
#include "tests/common/vjp_check.hpp"
#include "tests/controller/default_scenario.hpp"

namespace auvform {
namespace compensation_test_file {

test::FormationScenario CompensatedScenario(bool quadratic) {
  test::FormationScenario sc = test::DefaultScenario(20.0);
  for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
    VehicleControlConfig& c = sc.formation.vehicles[i];
    c.compensation = true;
    c.rotating_offset = c.leader >= 0 && i % 2 == 1;
    if (quadratic) {
      AuvParams<double>& p = sc.fleet[i].params;
      p.d11q = 40; p.d22q = 120; p.d33q = 110; p.d55q = 30; p.d66q = 25;
    }
  }
  sc.formation.vehicles[3].leader = 1;  // 0 → 1 → 3: a follower of a follower
  return sc;
}

double RelativeGap(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double scale) {
  return (a - b).norm() / std::max(scale, 1.0);
}

TEST_CASE("with an exact nominal model the compensation leaves only the disturbance part of F") {
  int samples = 0;
  double worst_model = 0.0, worst_free = 0.0, worst_sim = 0.0, worst_identity = 0.0;
  double smallest_compensation = 1e300, largest_part = 0.0;
  for (int quadratic = 0; quadratic < 2; ++quadratic) {
    const test::FormationScenario sc = CompensatedScenario(quadratic != 0);
    const lyapunov::PointEvaluator ev(sc.fleet, sc.formation);
    const auto& sys = ev.system();
    std::mt19937_64 rng(static_cast<std::uint64_t>(41 + quadratic));
    std::uniform_real_distribution<double> time(0.0, 20.0);
    for (int n = 0; n < 25; ++n) {
      Eigen::VectorXd y = sys.InitialState();
      y += test::NormalVector(y.size(), &rng, 0.3);
      const double t = time(rng);
      Eigen::VectorXd dy(y.size());
      FleetProbe probe(static_cast<std::size_t>(sys.vehicle_count()));
      sys.CalcDerivative(t, y, &dy, &probe);
      const lyapunov::InstantInputs in = ev.Prepare(t, y, probe);
      std::vector<PlantState<double>> x;
      std::vector<DisturbanceVec<double>> tau_w;
      std::vector<AuvParams<double>> params;
      for (int j = 0; j < sys.vehicle_count(); ++j) {
        x.push_back(y.segment<kPlantSize>(sys.layout().PlantOffset(j)));
        tau_w.push_back(probe[static_cast<std::size_t>(j)].tau_w);
        params.push_back(sc.fleet[static_cast<std::size_t>(j)].params);
      }
      const std::vector<Eigen::Vector3d> parts =
          lyapunov::CalcDisturbancePartsOfF(params, sc.formation.vehicles, x, tau_w);
      for (int i = 0; i < sys.vehicle_count(); ++i) {
        const lyapunov::PointCheck pc = ev.Evaluate(i, in);
        // The monitor's F_hat is the law's own (the leader's applied torque from the probe).
        const VehicleForward<double> f = ev.controller().ForwardVehicle(i, in.ref, y, sys.layout());
        REQUIRE((f.s.compensation - pc.compensation).norm() <= 1e-12 * pc.compensation.norm());
        const double scale = pc.f_model.norm();
        worst_model = std::max(worst_model, RelativeGap(pc.f_model - pc.compensation, parts[static_cast<std::size_t>(i)], scale));
        worst_free = std::max(worst_free, RelativeGap(pc.f_free, pc.compensation, scale));
        worst_sim = std::max(worst_sim, RelativeGap(pc.f_sim - pc.compensation, parts[static_cast<std::size_t>(i)], scale));
        worst_identity = std::max(worst_identity, pc.dvdt_residual);
        smallest_compensation = std::min(smallest_compensation, pc.compensation.norm());
        largest_part = std::max(largest_part, parts[static_cast<std::size_t>(i)].norm());
        ++samples;
      }
    }
  }
  INFO("worst relative gaps: formulas " << worst_model << ", F_free " << worst_free << ", F_sim "
       << worst_sim << ", identity " << worst_identity);
  CHECK(samples == 200);
  CHECK(smallest_compensation > 1.0);   // F_hat is there on every sample, not negligible [N]
  CHECK(largest_part > 5.0);            // and the disturbance part is there to be left [N]
  CHECK(worst_model <= 1e-12);
  CHECK(worst_free <= 1e-12);
  CHECK(worst_sim <= 1e-9);
  CHECK(worst_identity <= 1e-9);
}

TEST_CASE("the compensation is off by default and the law without it is the paper's") {
  test::FormationScenario sc = test::DefaultScenario(20.0);
  for (const auto& v : sc.formation.vehicles) CHECK_FALSE(v.compensation);
  const test::FormationSystem off = test::MakeSystem(sc);
  for (auto& v : sc.formation.vehicles) v.compensation = true;
  const test::FormationSystem on = test::MakeSystem(sc);
  const Eigen::VectorXd y = off.InitialState();
  const ReferenceSample ref = EvalReference(sc.formation.reference, 0.0);
  for (int i = 0; i < off.vehicle_count(); ++i) {
    const VehicleForward<double> a = off.controller().ForwardVehicle(i, ref, y, off.layout());
    const VehicleForward<double> b = on.controller().ForwardVehicle(i, ref, y, on.layout());
    CHECK(a.s.compensation.norm() == 0.0);
    // τ_ζ,c differs by F_hat exactly (the same sum, one term more).
    CHECK((b.s.tau_zeta_c - a.s.tau_zeta_c - b.s.compensation).norm() <= 1e-12 * b.s.tau_zeta_c.norm());
    CHECK(b.s.compensation.norm() > 10.0);
  }
}

}  // namespace compensation_test_file
}  // namespace auvform
