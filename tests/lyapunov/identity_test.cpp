// The two identities of O5 (SPEC.md §3, §5): F_model = F_sim and dV_e/dt (AutoDiff) = the
// §5 right-hand side, to rounding on random scenarios, and failing when the control law
// or the J̇ term is wrong.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "lyapunov/point_check.hpp"
#include "tests/common/rc_support.hpp"
#include "tests/lyapunov/lyapunov_fixtures.hpp"

namespace auvform {
namespace {

using lyapunov::Verdict;
constexpr double kHorizon = 5.0;  // s

constexpr int kNumbers = 4 * (10 + 5 * 5);

/// Disturbance bounds of SPEC.md §8 (N, N, N, N·m, N·m).
const double kBound[5] = {15, 5, 5, 2, 2};

/// Maps uniform numbers in [0, 1] to a random scenario: initial conditions, sinusoidal
/// disturbances within the §8 bounds, quadratic damping, rotating offsets, a chain of
/// leaders, the default or semi-global gains, and optionally follower 2 without the NN and
/// follower 3 without the robust term.
struct RandomScenario {
  std::vector<double> u;  // kNumbers: 4 vehicles × (10 initial + 5 channels × 5) numbers
  bool quadratic_damping, rotating, chain, semi_global_gains, adaptive_off;

  test::FormationScenario Build() const {
    test::FormationScenario sc =
        semi_global_gains ? test::SemiGlobalScenario(kHorizon) : test::DefaultScenario(kHorizon);
    std::size_t n = 0;
    auto next = [&] { return u[n++]; };
    for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
      VehicleConfig& veh = sc.fleet[i];
      PlantState<double>& x = veh.initial;
      for (int k = 0; k < 3; ++k) x[k] += 10.0 * (next() - 0.5);
      x[plant::kPsi] = 2.0 * M_PI * (next() - 0.5);
      x[plant::kTheta] = 0.6 * (next() - 0.5);
      x[plant::kU] = next();
      for (int k = plant::kV; k <= plant::kR; ++k) x[k] = 0.4 * (next() - 0.5);
      for (int k = 0; k < 5; ++k) {
        SinusoidSignal s;
        s.offset = (2.0 * next() - 1.0) * kBound[k] * next();
        s.terms.push_back({(kBound[k] - std::fabs(s.offset)) * next(), 0.05 + 0.5 * next(),
                           2.0 * M_PI * next()});
        veh.disturbance.channel[k] = DisturbanceChannel(s, kBound[k], kHorizon);
      }
      if (quadratic_damping) {
        veh.params.d11q = 40; veh.params.d22q = 120; veh.params.d33q = 110;
        veh.params.d55q = 30; veh.params.d66q = 25;
      }
      if (i > 0) sc.formation.vehicles[i].rotating_offset = rotating;
    }
    if (chain) sc.formation.vehicles[3].leader = 1;  // 0 → 1 → 3
    if (adaptive_off) {
      sc.formation.vehicles[2].nn_enabled = false;
      sc.formation.vehicles[3].robust_enabled = false;
    }
    return sc;
  }
};

rc::Gen<RandomScenario> GenScenario() {
  return rc::gen::build<RandomScenario>(
      rc::gen::set(&RandomScenario::u, rc::gen::container<std::vector<double>>(kNumbers, test::Unit())),
      rc::gen::set(&RandomScenario::quadratic_damping), rc::gen::set(&RandomScenario::rotating),
      rc::gen::set(&RandomScenario::chain), rc::gen::set(&RandomScenario::semi_global_gains),
      rc::gen::set(&RandomScenario::adaptive_off));
}

TEST_CASE("F and dV_e/dt identities hold to rounding on random scenarios") {
  test::FixedProp(
      "random initial conditions, disturbances, damping, offsets and gains",
      [] {
        const RandomScenario r = *GenScenario();
        const test::MonitoredRun run = test::RunMonitored(r.Build(), kHorizon);
        RC_ASSERT(run.result.steps > 10);
        for (const auto& v : run.result.vehicles) {
          RC_LOG() << v.name << ": F " << v.f_check.residual.value << ", dV/dt "
                   << v.dvdt_check.residual.value << "\n";
          RC_ASSERT(v.f_check.residual.value <= lyapunov::kIdentityTolerance);
          RC_ASSERT(v.dvdt_check.residual.value <= lyapunov::kIdentityTolerance);
          RC_ASSERT(v.f_check.verdict == Verdict::kProved);
          RC_ASSERT(v.dvdt_check.verdict == Verdict::kProved);
        }
      },
      16);
}

/// Every vehicle's checks after a run of the default scenario with a fault.
test::MonitoredRun RunWithFault(SignFlips flips, lyapunov::ModelFaults faults = {}) {
  test::FormationScenario sc = test::DefaultScenario(kHorizon);
  sc.formation.flips = flips;
  return test::RunMonitored(sc, kHorizon, faults);
}

TEST_CASE("a wrong sign of the K_d term makes the dV_e/dt identity check fail") {
  SignFlips flips;
  flips.kd = true;
  const test::MonitoredRun run = RunWithFault(flips);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kRefuted);
    CHECK(v.dvdt_check.residual.value > 1e-3);
    CHECK(v.f_check.verdict == Verdict::kProved);  // the plant algebra is still right
  }
}

TEST_CASE("a wrong sign of the NN output makes the dV_e/dt identity check fail") {
  SignFlips flips;
  flips.nn_output = true;
  const test::MonitoredRun run = RunWithFault(flips);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kRefuted);
    CHECK(v.dvdt_check.residual.value > 1e-3);
    CHECK(v.f_check.verdict == Verdict::kProved);
  }
}

TEST_CASE("a wrong sign in the W tuning law leaves both identities intact") {
  // The identities involve the control law, not the tuning laws: the checks are specific.
  SignFlips flips;
  flips.w_law = true;
  const test::MonitoredRun run = RunWithFault(flips);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kProved);
    CHECK(v.f_check.verdict == Verdict::kProved);
  }
}

TEST_CASE("a wrong sign of the J-dot term in F_model makes the F check fail") {
  lyapunov::ModelFaults faults;
  faults.flip_jdot_term = true;
  const test::MonitoredRun run = RunWithFault(SignFlips{}, faults);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.f_check.verdict == Verdict::kRefuted);
    CHECK(v.f_check.residual.value > 1e-3);
  }
}

TEST_CASE("the disturbance part of F: F_dist for the leader, F_dist,i - M_i M_j^-1 F_dist,j for a follower") {
  const test::FormationScenario sc = test::DefaultScenario(kHorizon);
  const lyapunov::PointEvaluator ev(sc.fleet, sc.formation);
  const test::FormationSystem sys = test::MakeSystem(sc);
  int checked = 0;
  auto observe = [&](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output) {
    if (!output) return;
    const lyapunov::InstantInputs in = ev.Prepare(t, y, probe);
    std::vector<lyapunov::PointCheck> pc;
    std::vector<Eigen::Vector3d> f_dist;
    for (int i = 0; i < 4; ++i) {
      pc.push_back(ev.Evaluate(i, in));
      f_dist.push_back(lyapunov::CalcDisturbanceForce(sc.fleet[i].params, 1.0, pc.back().signals.T1,
                                                      probe[static_cast<std::size_t>(i)].tau_w));
    }
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d part = pc[i].f_model - pc[i].f_free;
      const Eigen::Vector3d expected =
          i == 0 ? f_dist[0] : Eigen::Vector3d(f_dist[i] - pc[i].M * pc[0].M.inverse() * f_dist[0]);
      CHECK((part - expected).norm() <= 1e-11 * (1.0 + expected.norm()));
      ++checked;
    }
  };
  Eigen::VectorXd y = sys.InitialState();
  Simulate(sys, &y, test::ShortIntegrator(kHorizon), observe);
  CHECK(checked == 4 * 51);
}

}  // namespace
}  // namespace auvform
