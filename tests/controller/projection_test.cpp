/// @file
/// The projection of the tuning laws (theory §4): with adaptation gains 100× the
/// defaults and small bounds, ‖Ŵ‖_F ≤ W_M, ‖V̂‖_F ≤ V_M and 0 ≤ ρ̂ ≤ ρ_M at every step of
/// the default scenario, with each bound actually reached; and the control law clamps an
/// estimate outside its ball to the ball before using it. Without the post-step rescale
/// the same run leaves the balls, so the bound check is not vacuous.

#include <catch2/catch.hpp>

#include <algorithm>
#include <sstream>
#include <string>

#include "tests/controller/default_scenario.hpp"
#include "model/simulate.hpp"

namespace auvform {
namespace projection_test_file {

constexpr double kWMax = 5.0;    // W_M
constexpr double kRhoMax = 5.0;  // ρ_M [N]
/// Rounding allowance of the post-step rescale v ← v·(max/‖v‖) (a few ulps).
constexpr double kRoundingExcess = 1e-12;

/// ‖Â‖_F of the block [offset, offset + n) of vehicle i's controller states in y.
double BlockNorm(const test::FormationSystem& sys, const Eigen::VectorXd& y, int i, int offset, int n) {
  return y.segment(sys.layout().ControllerOffset(i) + offset, n).norm();
}

/// The default scenario with large gains (γ_W = 2000, γ_V = 200, γ = 500) and bounds
/// W_M = 5, ρ_M = 5 and V_M 2% above the largest ‖V̂(0)‖_F, so V̂(0) starts inside its ball.
test::FormationScenario HighGainScenario() {
  test::FormationScenario sc = test::DefaultScenario();
  const test::FormationSystem initial = test::MakeSystem(sc);
  const Eigen::VectorXd y0 = initial.InitialState();
  const FormationController& c = initial.controller();
  double v0 = 0.0;
  for (int i = 0; i < initial.vehicle_count(); ++i) {
    v0 = std::max(v0, BlockNorm(initial, y0, i, c.VOffset(i), kNnInputs * c.vehicle(i).hidden));
  }
  for (auto& v : sc.formation.vehicles) {
    v.gamma_w = 2000.0;
    v.gamma_v = 200.0;
    v.gamma_rho = 500.0;
    v.w_max = kWMax;
    v.v_max = 1.02 * v0;
    v.rho_max = kRhoMax;
  }
  return sc;
}

/// Peaks of ‖Ŵ‖_F, ‖V̂‖_F, ρ̂ over every step of a run, and the steps past a bound.
struct BallPeaks {
  std::vector<double> w, v, rho, rho_low;
  std::int64_t violations{0}, steps{0};
  std::string first_violation;
};

template <class System>
BallPeaks MeasureBalls(const System& sys, const FormationController& c, double t_final) {
  const int n = sys.vehicle_count();
  BallPeaks b{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0),
              std::vector<double>(n, kRhoMax)};
  auto observe = [&](double t, const Eigen::VectorXd& y, const FleetProbe&, bool) {
    ++b.steps;
    for (int i = 0; i < n; ++i) {
      const VehicleControlConfig& v = c.vehicle(i);
      const int off = sys.layout().ControllerOffset(i);
      const double w = y.segment(off + c.WOffset(i), 3 * (v.hidden + 1)).norm();
      const double vn = y.segment(off + c.VOffset(i), kNnInputs * v.hidden).norm();
      const double rho = y[off + c.RhoOffset(i)];
      const bool ok = w <= v.w_max * (1 + kRoundingExcess) && vn <= v.v_max * (1 + kRoundingExcess) &&
                      rho >= 0.0 && rho <= v.rho_max;
      if (!ok && b.violations++ == 0) {
        std::ostringstream s;
        s.precision(17);
        s << "vehicle " << i << " at t = " << t << " s: |W| = " << w << " (W_M " << v.w_max
          << "), |V| = " << vn << " (V_M " << v.v_max << "), rho = " << rho << " (rho_M " << v.rho_max << ")";
        b.first_violation = s.str();
      }
      b.w[i] = std::max(b.w[i], w);
      b.v[i] = std::max(b.v[i], vn);
      b.rho[i] = std::max(b.rho[i], rho);
      b.rho_low[i] = std::min(b.rho_low[i], rho);
    }
  };
  Eigen::VectorXd y = sys.InitialState();
  Simulate(sys, &y, test::DefaultIntegrator(t_final), observe);
  return b;
}

TEST_CASE("the estimates stay in their balls at every step with large adaptation gains", "[controller]") {
  const test::FormationSystem sys = test::MakeSystem(HighGainScenario());
  const FormationController& c = sys.controller();
  BallPeaks b;
  REQUIRE_NOTHROW(b = MeasureBalls(sys, c, 100.0));
  INFO(b.first_violation);
  CHECK(b.violations == 0);
  CHECK(b.steps == 10001);
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    // The bounds were hit, so the projection was exercised and the checks above can fail.
    INFO("vehicle " << i << ": peak |W| " << b.w[i] << ", |V| " << b.v[i] << ", rho " << b.rho[i]
                    << ", lowest rho " << b.rho_low[i]);
    CHECK(b.w[i] >= 0.999 * c.vehicle(i).w_max);
    CHECK(b.v[i] >= 0.999 * c.vehicle(i).v_max);
    CHECK(b.rho[i] >= 0.999 * c.vehicle(i).rho_max);
  }
}

/// The formation controller with its post-step rescale removed (theory §4 asks for it).
struct WithoutRescale {
  FormationController inner;
  int StateSize(int i) const { return inner.StateSize(i); }
  void InitState(int i, double* out) const { inner.InitState(i, out); }
  void PostStep(int, double*) const {}
  std::string StateName(int i, int k) const { return inner.StateName(i, k); }
  template <class T>
  Torque<T> CalcVehicle(int i, double t, const VecX<T>& y, const FleetLayout& layout, VecX<T>* dy,
                        VehicleProbe* probe) const {
    return inner.CalcVehicle(i, t, y, layout, dy, probe);
  }
};

TEST_CASE("without the post-step rescale the same run leaves the balls (the check can fail)", "[controller]") {
  const test::FormationScenario sc = HighGainScenario();
  const ClosedLoopSystem<WithoutRescale> sys(sc.fleet, WithoutRescale{FormationController(sc.formation, sc.fleet)});
  const BallPeaks b = MeasureBalls(sys, sys.controller().inner, 100.0);
  INFO(b.first_violation);
  CHECK(b.violations > 0);
}

TEST_CASE("the control law uses estimates clamped to their balls", "[controller]") {
  const test::FormationSystem sys = test::MakeSystem(test::DefaultScenario());
  const FormationController& c = sys.controller();
  // A state from the run with nonzero Ŵ, then the estimates pushed outside their balls.
  Eigen::VectorXd y = sys.InitialState();
  Simulate(sys, &y, test::DefaultIntegrator(20.0), nullptr);
  const double t = 20.0;
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleControlConfig& v = c.vehicle(i);
    const int off = sys.layout().ControllerOffset(i);
    const int nw = 3 * (v.hidden + 1), nv = kNnInputs * v.hidden;
    Eigen::VectorXd on_ball = y, outside = y;
    const double w = y.segment(off + c.WOffset(i), nw).norm();
    const double vn = y.segment(off + c.VOffset(i), nv).norm();
    REQUIRE(w > 0.0);
    on_ball.segment(off + c.WOffset(i), nw) *= v.w_max / w;
    on_ball.segment(off + c.VOffset(i), nv) *= v.v_max / vn;
    on_ball[off + c.RhoOffset(i)] = v.rho_max;
    outside.segment(off + c.WOffset(i), nw) *= 3.0 * v.w_max / w;
    outside.segment(off + c.VOffset(i), nv) *= 2.0 * v.v_max / vn;
    outside[off + c.RhoOffset(i)] = 4.0 * v.rho_max;
    FleetLayout layout = sys.layout();
    const Torque<double> tau_ball = c.CalcVehicle<double>(i, t, on_ball, layout, nullptr, nullptr);
    const Torque<double> tau_out = c.CalcVehicle<double>(i, t, outside, layout, nullptr, nullptr);
    const Torque<double> tau_raw = c.CalcVehicle<double>(i, t, y, layout, nullptr, nullptr);
    INFO("vehicle " << i << ": tau on the ball " << tau_ball.transpose() << ", outside "
                    << tau_out.transpose() << ", unclamped state " << tau_raw.transpose());
    CHECK((tau_out - tau_ball).norm() <= 1e-12 * tau_ball.norm());
    CHECK((tau_raw - tau_ball).norm() > 1.0);  // the rescale did change the law
    // ρ̂ below 0 acts as 0.
    Eigen::VectorXd negative = on_ball, zero = on_ball;
    negative[off + c.RhoOffset(i)] = -3.0;
    zero[off + c.RhoOffset(i)] = 0.0;
    CHECK(c.CalcVehicle<double>(i, t, negative, layout, nullptr, nullptr) ==
          c.CalcVehicle<double>(i, t, zero, layout, nullptr, nullptr));
  }
}

}  // namespace projection_test_file
}  // namespace auvform
