// The two identities of O5 (theory §3, §5): F_model = F_sim and dV_e/dt (AutoDiff) = the
// §5 right-hand side, to rounding on random scenarios, and failing when the control law
// or the J̇ term is wrong.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "lyapunov/point_check.hpp"
#include "tests/common/rc_support.hpp"
#include "tests/controller/faulty_controller.hpp"
#include "tests/lyapunov/lyapunov_fixtures.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace identity_test_file {

constexpr double kHorizon = 5.0;  // s

constexpr int kNumbers = 4 * (10 + 5 * 5);

/// Disturbance bounds of theory §8 (N, N, N, N·m, N·m).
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
          RC_ASSERT(v.f_check.verdict == Verdict::kNotRefuted);
          RC_ASSERT(v.dvdt_check.verdict == Verdict::kNotRefuted);
        }
      },
      16);
}

/// Every vehicle's checks after a run of the default scenario whose simulated law has a
/// wrong sign (the test-only wrapper tests/controller/faulty_controller.hpp); the monitor
/// checks against the correct law.
test::MonitoredRun RunWithFault(test::LawFault fault) {
  const test::FormationScenario sc = test::DefaultScenario(kHorizon);
  const ClosedLoopSystem<test::FaultyController> sys(
      sc.fleet, test::FaultyController(FormationController(sc.formation, sc.fleet), fault));
  return test::RunMonitoredSystem(sc, sys, kHorizon, &lyapunov::CalcSecondOrderModel);
}

/// CalcSecondOrderModel with the sign of Ṫ₁g in J̇ν + δ̇ reversed (theory §2): h and F
/// change by +2MṪ₁g, Ṫ₁g = T₁[Ω]×g.
lyapunov::SecondOrderModel WrongJdotModel(const AuvParams<double>& params,
                                          const VehicleControlConfig& gains,
                                          const VehicleSignals<double>& signals,
                                          const PlantState<double>& x,
                                          const PlantState<double>& x_dot,
                                          const DisturbanceVec<double>& tau_w,
                                          const Eigen::Vector3d& target_acceleration) {
  lyapunov::SecondOrderModel m = lyapunov::CalcSecondOrderModel(
      params, gains, signals, x, x_dot, tau_w, target_acceleration);
  const Eigen::Vector3d jdot_g =
      signals.T1 * (CrossMatrix(CalcBodyAngularVelocity(x)) * CalcOutputBodyVelocity(x, gains.L));
  m.h += 2.0 * m.M * jdot_g;
  m.F += 2.0 * m.M * jdot_g;
  return m;
}

TEST_CASE("a wrong sign of the K_d term makes the dV_e/dt identity check fail") {
  const test::MonitoredRun run = RunWithFault(test::LawFault::kFlipKd);
  REQUIRE(run.result.vehicles.size() == 4);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kRefuted);
    CHECK(v.dvdt_check.residual.value > 1e-3);
    CHECK(v.f_check.verdict == Verdict::kNotRefuted);  // the plant algebra is still right
  }
}

TEST_CASE("a wrong sign of the NN output makes the dV_e/dt identity check fail") {
  const test::MonitoredRun run = RunWithFault(test::LawFault::kFlipNnOutput);
  REQUIRE(run.result.vehicles.size() == 4);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kRefuted);
    CHECK(v.dvdt_check.residual.value > 1e-3);
    CHECK(v.f_check.verdict == Verdict::kNotRefuted);
  }
}

TEST_CASE("a wrong sign in the W tuning law leaves both identities intact") {
  // The identities involve the control law, not the tuning laws: the checks are specific.
  const test::MonitoredRun run = RunWithFault(test::LawFault::kFlipWLaw);
  REQUIRE(run.result.vehicles.size() == 4);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.dvdt_check.verdict == Verdict::kNotRefuted);
    CHECK(v.f_check.verdict == Verdict::kNotRefuted);
  }
}

TEST_CASE("a wrong sign of the J-dot term in F_model makes the F check fail") {
  const test::MonitoredRun run =
      test::RunMonitored(test::DefaultScenario(kHorizon), kHorizon, &WrongJdotModel);
  REQUIRE(run.result.vehicles.size() == 4);
  for (const auto& v : run.result.vehicles) {
    INFO(v.name);
    CHECK(v.f_check.verdict == Verdict::kRefuted);
    CHECK(v.f_check.residual.value > 1e-3);
  }
}

/// Runs `sc` and compares, at every output instant, lyapunov::CalcDisturbancePartsOfF with
/// F_model − F_model(τ_w ≡ 0) of every vehicle; returns the largest relative mismatch and
/// counts the comparisons in *checked.
double MaxDisturbancePartMismatch(const test::FormationScenario& sc, int* checked) {
  const lyapunov::PointEvaluator ev(sc.fleet, sc.formation);
  const test::FormationSystem sys = test::MakeSystem(sc);
  std::vector<AuvParams<double>> params;
  for (const auto& v : sc.fleet) params.push_back(v.params);
  double worst = 0.0;
  auto observe = [&](double t, const Eigen::VectorXd& y, const FleetProbe& probe, bool output) {
    if (!output) return;
    const lyapunov::InstantInputs in = ev.Prepare(t, y, probe);
    std::vector<PlantState<double>> x;
    std::vector<DisturbanceVec<double>> tau_w;
    for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
      x.push_back(y.segment<kPlantSize>(ev.layout().PlantOffset(static_cast<int>(i))));
      tau_w.push_back(probe[i].tau_w);
    }
    const std::vector<Eigen::Vector3d> parts =
        lyapunov::CalcDisturbancePartsOfF(params, sc.formation.vehicles, x, tau_w);
    for (std::size_t i = 0; i < sc.fleet.size(); ++i) {
      const lyapunov::PointCheck pc = ev.Evaluate(static_cast<int>(i), in);
      const Eigen::Vector3d part = pc.f_model - pc.f_free;
      worst = std::max(worst, (part - parts[i]).norm() / (1.0 + part.norm()));
      ++*checked;
    }
  };
  Eigen::VectorXd y = sys.InitialState();
  try {
    Simulate(sys, &y, test::ShortIntegrator(kHorizon), observe);
  } catch (const SimulationError&) {
    // a random scenario may leave the envelope; the instants before it were compared
  }
  return worst;
}

TEST_CASE("the disturbance part of F: F_dist for the leader, F_dist,i - M_i M_j^-1 F_dist,j for a follower") {
  const test::FormationScenario sc = test::DefaultScenario(kHorizon);
  int checked = 0;
  CHECK(MaxDisturbancePartMismatch(sc, &checked) <= 1e-11);
  CHECK(checked == 4 * 51);

  // The same formula by hand at one attitude, for the leader and one follower: the
  // follower's part is not its own F_dist (theory §3 names F_dist only).
  std::vector<AuvParams<double>> params(2, sc.fleet[0].params);
  std::vector<VehicleControlConfig> cfg(2, sc.formation.vehicles[1]);
  cfg[0].leader = -1;
  cfg[1].leader = 0;
  std::vector<PlantState<double>> x(2, PlantState<double>::Zero());
  x[0][plant::kTheta] = 0.3;
  x[0][plant::kPsi] = 0.7;
  x[1][plant::kTheta] = -0.2;
  x[1][plant::kPsi] = -1.1;
  std::vector<DisturbanceVec<double>> w(2);
  w[0] << 15, -5, 5, 2, -2;
  w[1] << -15, 5, 5, -2, 2;
  const auto parts = lyapunov::CalcDisturbancePartsOfF(params, cfg, x, w);
  const Eigen::Matrix3d T0 = CalcRotationT1(0.3, 0.7), T1 = CalcRotationT1(-0.2, -1.1);
  const Eigen::Vector3d lm = CalcLambdaM<double>(params[0], cfg[0].L);
  const Eigen::Matrix3d M0 = CalcInertiaM(T0, lm), M1 = CalcInertiaM(T1, lm);
  const Eigen::Vector3d f0 = lyapunov::CalcDisturbanceForce(params[0], 1.0, T0, w[0]);
  const Eigen::Vector3d f1 = lyapunov::CalcDisturbanceForce(params[1], 1.0, T1, w[1]);
  CHECK((parts[0] - f0).norm() <= 1e-12 * f0.norm());
  const Eigen::Vector3d expected = f1 - M1 * M0.inverse() * f0;
  CHECK((parts[1] - expected).norm() <= 1e-12 * expected.norm());
  CHECK((parts[1] - f1).norm() > 1.0);
}

TEST_CASE("the disturbance part of F matches F - F(tau_w = 0) with rotating offsets and chains") {
  test::FixedProp(
      "random scenarios, rotating offsets and a chain of leaders",
      [] {
        const RandomScenario r = *GenScenario();
        int checked = 0;
        const double worst = MaxDisturbancePartMismatch(r.Build(), &checked);
        RC_LOG() << "rotating " << r.rotating << ", chain " << r.chain << ": " << worst << "\n";
        RC_ASSERT(checked > 0);
        RC_ASSERT(worst <= 1e-10);
      },
      8);
}

}  // namespace identity_test_file
}  // namespace auvform
