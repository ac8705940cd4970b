// Each law piece's vector–Jacobian product (controller/*_derivatives.hpp,
// controller/formation_controller_derivatives.cpp, controller/closed_loop_derivatives.hpp)
// against forward-mode AutoDiff of its own forward function, on random states with the
// balls, the projection, the clamps and the saturation active (docs/theory.md §4, §7.3).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "controller/closed_loop_derivatives.hpp"
#include "controller/nn_term_derivatives.hpp"
#include "controller/robust_term_derivatives.hpp"
#include "controller/transformation_derivatives.hpp"
#include "tests/common/vjp_check.hpp"
#include "tests/controller/default_scenario.hpp"

namespace auvform {
namespace law_derivatives_test_file {

using ADVec = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;
constexpr double kTol = 1e-11;  // relative; the products are exact up to rounding

TEST_CASE("the output point, its velocity and T1 have their vector-Jacobian product") {
  std::mt19937_64 rng(3);
  double worst = 0.0;
  for (int n = 0; n < 100; ++n) {
    Eigen::VectorXd x = test::NormalVector(kPlantSize, &rng, 2.0);
    x[plant::kTheta] *= 0.5;
    const double L = 0.5 + 0.1 * n / 10.0;
    const Eigen::VectorXd ybar = test::NormalVector(15, &rng);  // ζ̄, ζ̇̄, T̄₁ (column-major)
    const PlantState<double> xs = x;
    const Eigen::Matrix3d T1 = CalcRotationT1(xs[plant::kTheta], xs[plant::kPsi]);
    Eigen::VectorXd vjp = Eigen::VectorXd::Zero(kPlantSize);
    AddOutputVjp(xs, T1, L, ybar.segment<3>(0), ybar.segment<3>(3),
                 Eigen::Map<const Eigen::Matrix3d>(ybar.data() + 6), vjp.data());
    auto f = [&](const ADVec& xa) {
      const PlantState<AutoDiff> s = xa;
      const Mat3<AutoDiff> R = CalcRotationT1(s[plant::kTheta], s[plant::kPsi]);
      ADVec out(15);
      out.segment<3>(0) = CalcOutputPoint(R, s, L);
      out.segment<3>(3) = CalcOutputVelocity(R, s, L);
      out.segment<9>(6) = Eigen::Map<const Eigen::Matrix<AutoDiff, 9, 1>>(R.data());
      return out;
    };
    worst = std::max(worst, test::WorstVjpMismatch(x, ybar, vjp, f, &rng));
  }
  CHECK(worst <= kTol);
}

TEST_CASE("tau_c = J^T tau_zeta,c has its vector-Jacobian product in theta, psi and the force") {
  std::mt19937_64 rng(4);
  double worst = 0.0;
  for (int n = 0; n < 100; ++n) {
    const Eigen::VectorXd z = test::NormalVector(5, &rng, 3.0);  // θ, ψ, τ_ζ
    const double L = 1.3;
    const Eigen::VectorXd tbar = test::NormalVector(3, &rng);
    const Eigen::Matrix3d T1 = CalcRotationT1(z[0], z[1]);
    Eigen::Vector3d tz_bar;
    Eigen::Matrix3d T1bar;
    BodyTorqueVjp(T1, z.tail<3>(), L, tbar, &tz_bar, &T1bar);
    Eigen::VectorXd vjp = Eigen::VectorXd::Zero(5);
    AddRotationT1Vjp(T1, T1bar, &vjp[0], &vjp[1]);
    vjp.tail<3>() = tz_bar;
    auto f = [&](const ADVec& a) {
      const Mat3<AutoDiff> R = CalcRotationT1(a[0], a[1]);
      return ADVec(CalcBodyTorque(R, Vec3<AutoDiff>(a.tail<3>()), L));
    };
    worst = std::max(worst, test::WorstVjpMismatch(z, tbar, vjp, f, &rng));
  }
  CHECK(worst <= kTol);
}

// The NN term and its laws: inputs [Ŵ, V̂, x̄, r], outputs [s_W Ŵᵀσ̄, Ŵ̇, V̂̇] (projected).
template <int NH>
void CheckNnTerm(int hidden) {
  VehicleControlConfig cfg;
  cfg.hidden = hidden;
  cfg.w_max = 3.0;
  cfg.v_max = 4.0;
  const int nw = 3 * (hidden + 1), nv = kNnInputs * hidden;
  const int n = nw + nv + kNnInputs + 3;
  std::mt19937_64 rng(static_cast<std::uint64_t>(hidden));
  int w_outside = 0, v_outside = 0, projected = 0, unprojected_outside = 0;
  double worst = 0.0;
  for (int c = 0; c < 64; ++c) {
    Eigen::VectorXd z = test::NormalVector(n, &rng, 0.3);
    Eigen::Map<Eigen::VectorXd> W(z.data(), nw), V(z.data() + nw, nv);
    // Inside, or 1.5× outside, each ball (not on the spheres: two-sided derivatives).
    W *= (c & 1 ? 1.5 * cfg.w_max : 0.5 * cfg.w_max) / W.norm();
    V *= (c & 2 ? 1.5 * cfg.v_max : 0.5 * cfg.v_max) / V.norm();
    // Large r (c & 4) makes tr(ŴᵀY) > 0 likely, so that Proj acts.
    z.tail<3>() *= (c & 4) ? 300.0 : 3.0;
    z[nw + nv] = 1.0;
    const NnInput<double> xbar = z.segment<kNnInputs>(nw + nv);
    const Eigen::Vector3d r = z.tail<3>();
    const NnTermForward<double, NH> f(cfg, z.data(), z.data() + nw, xbar);
    // Which branches this case takes (for the tally below).
    Eigen::Matrix<double, Eigen::Dynamic, 3> dW(hidden + 1, 3);
    Eigen::MatrixXd dV(kNnInputs, hidden);
    CalcNnRates(cfg, f, xbar, r, &dW, &dV, false);
    const bool w_out = f.w2 > cfg.w_max * cfg.w_max, v_out = f.v2 > cfg.v_max * cfg.v_max;
    w_outside += w_out;
    v_outside += v_out;
    const int proj = (w_out && f.W.cwiseProduct(dW).sum() > 0.0) +
                     (v_out && f.V.cwiseProduct(dV).sum() > 0.0);
    projected += proj;
    unprojected_outside += (w_out + v_out) - proj;
    const Eigen::VectorXd ybar = test::NormalVector(3 + nw + nv, &rng);
    Eigen::VectorXd vjp = Eigen::VectorXd::Zero(n);
    NnInput<double> xbar_bar = NnInput<double>::Zero();
    Eigen::Vector3d r_bar = Eigen::Vector3d::Zero();
    AddNnTermVjp(cfg, f, xbar, r, ybar.head<3>(), ybar.data() + 3, ybar.data() + 3 + nw,
                 vjp.data(), vjp.data() + nw, &xbar_bar, &r_bar);
    vjp.segment<kNnInputs>(nw + nv) = xbar_bar;
    vjp.tail<3>() = r_bar;
    auto fwd = [&](const ADVec& a) {
      const NnInput<AutoDiff> xa = a.segment<kNnInputs>(nw + nv);
      const Vec3<AutoDiff> ra = a.tail<3>();
      const NnTermForward<AutoDiff, NH> fa(cfg, a.data(), a.data() + nw, xa);
      ADVec out(3 + nw + nv);
      out.head<3>() = fa.out;
      Eigen::Map<Eigen::Matrix<AutoDiff, NnTermForward<AutoDiff, NH>::kRowsW, 3>> dWa(
          out.data() + 3, hidden + 1, 3);
      Eigen::Map<Eigen::Matrix<AutoDiff, kNnInputs, NH>> dVa(out.data() + 3 + nw, kNnInputs, hidden);
      CalcNnRates(cfg, fa, xa, ra, &dWa, &dVa, true);
      return out;
    };
    worst = std::max(worst, test::WorstVjpMismatch(z, ybar, vjp, fwd, &rng));
  }
  INFO("N_h " << hidden);
  CHECK(w_outside == 32);
  CHECK(v_outside == 32);
  CHECK(projected >= 8);            // Proj acted ...
  CHECK(unprojected_outside >= 8);  // ... and outside the ball without it
  CHECK(worst <= kTol);
}

TEST_CASE("the NN term and its laws have their vector-Jacobian product, balls and Proj on") {
  CheckNnTerm<10>(10);               // the fixed-size path of the default N_h
  CheckNnTerm<Eigen::Dynamic>(7);    // the bounded dynamic path
}

TEST_CASE("the robust term and the rho law have their vector-Jacobian product, clamps on") {
  VehicleControlConfig cfg;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int blocked = 0, clamped = 0, free_cases = 0;
  double worst = 0.0;
  for (int c = 0; c < 300; ++c) {
    Eigen::VectorXd z(4);  // ρ̂, r
    z[0] = cfg.rho_max * (0.5 + 0.8 * unit(rng));  // below 0, inside, above ρ_M
    z.tail<3>() = test::NormalVector(3, &rng, c % 2 ? 0.05 : 2.0);
    const Eigen::Vector3d r = z.tail<3>();
    const RobustTermForward<double> f = EvalRobustTerm(cfg, z[0], r);
    const double rate = RobustRateUnblocked(cfg, f, r);
    const bool is_blocked = RobustRateBlocked(cfg, f, rate) == Tribool::kTrue;
    const bool is_clamped = z[0] > cfg.rho_max || z[0] < 0.0;
    blocked += is_blocked;
    clamped += is_clamped && !is_blocked;
    free_cases += !is_clamped;
    const Eigen::VectorXd ybar = test::NormalVector(4, &rng);
    Eigen::Vector3d r_bar = Eigen::Vector3d::Zero();
    double rho_bar = 0.0;
    AddRobustTermVjp(cfg, f, r, ybar.head<3>(), ybar[3], &r_bar, &rho_bar);
    Eigen::VectorXd vjp(4);
    vjp << rho_bar, r_bar;
    auto fwd = [&](const ADVec& a) {
      const Vec3<AutoDiff> ra = a.tail<3>();
      const RobustTermForward<AutoDiff> fa = EvalRobustTerm(cfg, a[0], ra);
      ADVec out(4);
      out.head<3>() = -fa.rho_hat * fa.tanh_r_eps;
      out[3] = CalcRobustRate(cfg, fa, ra);
      return out;
    };
    worst = std::max(worst, test::WorstVjpMismatch(z, ybar, vjp, fwd, &rng));
  }
  CHECK(blocked >= 10);
  CHECK(clamped >= 20);  // clamped, rate free (it points back into [0, ρ_M])
  CHECK(free_cases >= 20);
  CHECK(worst <= kTol);
}

// Random states of the default fleet around y(0) (followers with turning offsets), with
// the estimates of vehicle `i` inside or outside their balls and ρ̂ beyond ρ_M (mode bits).
Eigen::VectorXd RandomState(const test::FormationSystem& sys, int mode, std::mt19937_64* rng) {
  Eigen::VectorXd y = sys.InitialState();
  y += test::NormalVector(y.size(), rng, 0.2);
  test::ScaleEstimates(sys, mode & 1 ? 1.5 : 0.5, mode & 2 ? 1.5 : 0.5, &y);
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const VehicleControlConfig& cfg = sys.controller().vehicle(i);
    y[sys.layout().ControllerOffset(i) + sys.controller().Layout(i).rho_offset()] =
        mode & 4 ? 1.3 * cfg.rho_max : 0.4 * cfg.rho_max;
  }
  return y;
}

test::FormationScenario TurningScenario() {
  test::FormationScenario sc = test::DefaultScenario(5.0);
  for (auto& v : sc.formation.vehicles) v.rotating_offset = v.leader >= 0;
  return sc;
}

// The largest relative mismatch of vehicle i's law VJP (τ_c and its estimates' rates, at the
// forward record f of y) against forward AutoDiff of CalcVehicle, for a random adjoint.
double VehicleLawMismatch(const FormationController& ctl, const FleetLayout& layout, int i, double t,
                          const VehicleForward<double>& f, const Eigen::VectorXd& y, std::mt19937_64* rng) {
  const int co = layout.ControllerOffset(i), nc = ctl.StateSize(i);
  const Eigen::VectorXd ybar = test::NormalVector(3 + nc, rng);  // τ̄_c, k̄ of i's estimates
  Eigen::VectorXd vjp = Eigen::VectorXd::Zero(y.size());
  double x_bar[kPlantSize] = {0};
  ctl.AddVehicleVjp(i, f, y, layout, ybar.head<3>(), ybar.data() + 3, x_bar, vjp.data());
  auto fwd = [&](const ADVec& ya) {
    ADVec dy = ADVec::Zero(ya.size());
    const Torque<AutoDiff> tau = ctl.CalcVehicle(i, t, ya, layout, &dy, nullptr);
    ADVec out(3 + nc);
    out.head<3>() = tau;
    out.tail(nc) = dy.segment(co, nc);
    return out;
  };
  return test::WorstVjpMismatch(y, ybar, vjp, fwd, rng);
}

TEST_CASE("each vehicle's law has its vector-Jacobian product in the whole stacked state") {
  const test::FormationScenario sc = TurningScenario();
  const test::FormationSystem sys = test::MakeSystem(sc);
  const FormationController& ctl = sys.controller();
  const FleetLayout& layout = sys.layout();
  double worst = 0.0;
  for (int mode = 0; mode < 8; ++mode) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(100 + mode));
    const Eigen::VectorXd y = RandomState(sys, mode, &rng);
    const double t = 0.7 * mode;
    const ReferenceSample ref = EvalReference(ctl.config().reference, t);
    for (int i = 0; i < sys.vehicle_count(); ++i) {
      const VehicleForward<double> f = ctl.ForwardVehicle(i, ref, y, layout);
      INFO("mode " << mode << ", vehicle " << i);
      const double m = VehicleLawMismatch(ctl, layout, i, t, f, y, &rng);
      CHECK(m <= kTol);
      worst = std::max(worst, m);
      // The formation error alone (the worst-case objective's term).
      const VehicleSignals<double> s = ctl.CalcSignals(i, ref, y, layout);
      const Eigen::VectorXd ebar = test::NormalVector(3, &rng);
      Eigen::VectorXd evjp = Eigen::VectorXd::Zero(y.size());
      ctl.AddErrorVjp(i, y, layout, s, ebar, evjp.data());
      auto err = [&](const ADVec& ya) { return ADVec(ctl.CalcSignals(i, ref, ya, layout).e); };
      CHECK(test::WorstVjpMismatch(y, ebar, evjp, err, &rng) <= kTol);
    }
  }
  CHECK(worst <= kTol);
}

TEST_CASE("the nominal-model compensation has its vector-Jacobian product, through the leader's law") {
  // Every vehicle compensates; vehicle 2 follows vehicle 1, which follows the leader, so a
  // follower's F_hat reads a leader whose own law carries a compensation.
  test::FormationScenario sc = TurningScenario();
  for (auto& v : sc.formation.vehicles) v.compensation = true;
  sc.formation.vehicles[2].leader = 1;
  const test::FormationSystem sys = test::MakeSystem(sc);
  const FormationController& ctl = sys.controller();
  const FleetLayout& layout = sys.layout();
  int saturated = 0, free_channels = 0;
  for (int mode = 0; mode < 8; ++mode) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(300 + mode));
    const Eigen::VectorXd y = RandomState(sys, mode, &rng);
    const double t = 0.9 * mode;
    const ReferenceSample ref = EvalReference(ctl.config().reference, t);
    for (int i = 0; i < sys.vehicle_count(); ++i) {
      const VehicleForward<double> f = ctl.ForwardVehicle(i, ref, y, layout);
      REQUIRE(f.s.compensation.norm() > 1.0);  // the term is there and not negligible
      if (f.leader) {
        const Eigen::Vector3d lim = ctl.limits(ctl.vehicle(i).leader).AsVector();
        for (int k = 0; k < 3; ++k) (std::fabs(f.leader->s.tau_c[k]) > lim[k] ? saturated : free_channels)++;
      }
      INFO("mode " << mode << ", vehicle " << i);
      CHECK(VehicleLawMismatch(ctl, layout, i, t, f, y, &rng) <= kTol);
    }
  }
  // Both branches of the leader's saturation were differentiated.
  CHECK(saturated >= 3);
  CHECK(free_channels >= 3);
}

TEST_CASE("the closed loop's and the after-step projection's vector-Jacobian products") {
  const test::FormationScenario sc = TurningScenario();
  const test::FormationSystem sys = test::MakeSystem(sc);
  int saturated = 0;
  for (int mode = 0; mode < 8; ++mode) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(200 + mode));
    const Eigen::VectorXd y = RandomState(sys, mode, &rng);
    const double t = 0.3 + mode;
    FleetProbe probe(static_cast<std::size_t>(sys.vehicle_count()));
    Eigen::VectorXd dy;
    sys.CalcDerivative(t, y, &dy, &probe);
    for (const VehicleProbe& p : probe) {
      for (int k = 0; k < 3; ++k) saturated += p.tau_c[k] != p.tau_s[k];
    }
    const Eigen::VectorXd kbar = test::NormalVector(y.size(), &rng);
    Eigen::VectorXd vjp = Eigen::VectorXd::Zero(y.size());
    std::vector<DisturbanceVec<double>> tw_bar;
    AddClosedLoopVjp(sys, t, y, kbar.data(), vjp.data(), &tw_bar);
    auto f = [&](const ADVec& ya) {
      ADVec out;
      sys.CalcDerivative(t, ya, &out, nullptr);
      return out;
    };
    INFO("mode " << mode);
    CHECK(test::WorstVjpMismatch(y, kbar, vjp, f, &rng) <= kTol);
    // τ_w enters each vehicle's plant with −1/m on the channel's row.
    const AuvParams<double>& p0 = sys.fleet()[0].params;
    CHECK(tw_bar[0][0] == -kbar[plant::kU] / p0.m11);
    // The projection: λ ← (∂P/∂y)ᵀ λ at y, checked through the projection in AutoDiff.
    std::vector<ProjectionRecord> rec(static_cast<std::size_t>(sys.vehicle_count()));
    RecordClosedLoopProjection(sys, y, rec.data());
    Eigen::VectorXd after = y;
    sys.PostStep(&after);
    Eigen::VectorXd lambda = kbar;
    AddClosedLoopProjectionVjp(sys, rec.data(), after, &lambda);
    auto post = [&](const ADVec& ya) {
      ADVec out = ya;
      for (int i = 0; i < sys.vehicle_count(); ++i) {
        sys.controller().ProjectEstimates(i, out.data() + sys.layout().ControllerOffset(i));
      }
      return out;
    };
    CHECK(test::WorstVjpMismatch(y, kbar, lambda, post, &rng) <= kTol);
    CHECK(rec[1].w_factor == ((mode & 1) ? Approx(1.0 / 1.5) : Approx(0.0)));
    CHECK(rec[1].rho_clamped == static_cast<bool>(mode & 4));
  }
  CHECK(saturated > 0);
}

}  // namespace law_derivatives_test_file
}  // namespace auvform
