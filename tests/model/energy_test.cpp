/// @file
/// The energy identity of theory §1: d(E+P)/dt = input power − dissipation −
/// disturbance power, pointwise (the Coriolis terms cancel exactly) and along open-loop
/// runs; with zero input and zero disturbance E+P never increases.

#include <catch2/catch.hpp>

#include <cmath>

#include "model/auv_dynamics.hpp"
#include "tests/model/model_fixtures.hpp"

namespace auvform {
namespace energy_test_file {

/// Σ_i |ν_i|·(Σ |forces of equation i|) + |ρg∇GM_L sθ q|: the size of the terms that
/// cancel in d(E+P)/dt, so rounding errors are a small multiple of ε times this.
double PowerScale(const AuvParams<double>& p, const PlantState<double>& s, const Torque<double>& tau,
                  const DisturbanceVec<double>& w) {
  using namespace plant;
  const double u = s[kU], v = s[kV], ww = s[kW], q = s[kQ], r = s[kR];
  auto damp = [](double d, double dq, double x) { return std::fabs(d * x) + std::fabs(dq * x * x); };
  const double fu = std::fabs(p.m22 * v * r) + std::fabs(p.m33 * ww * q) + damp(p.d11, p.d11q, u) +
                    std::fabs(tau[0]) + std::fabs(w[0]);
  const double fv = std::fabs(p.m11 * u * r) + damp(p.d22, p.d22q, v) + std::fabs(w[1]);
  const double fw = std::fabs(p.m11 * u * q) + damp(p.d33, p.d33q, ww) + std::fabs(w[2]);
  const double fq = std::fabs((p.m33 - p.m11) * u * ww) + damp(p.d55, p.d55q, q) +
                    std::fabs(p.rho_g_nabla_gml * std::sin(s[kTheta])) + std::fabs(tau[1]) + std::fabs(w[3]);
  const double fr = std::fabs((p.m11 - p.m22) * u * v) + damp(p.d66, p.d66q, r) + std::fabs(tau[2]) +
                    std::fabs(w[4]);
  return std::fabs(u) * fu + std::fabs(v) * fv + std::fabs(ww) * fw + std::fabs(q) * fq + std::fabs(r) * fr +
         std::fabs(p.rho_g_nabla_gml * std::sin(s[kTheta]) * q);
}

TEST_CASE("d(E+P)/dt along the dynamics equals CalcEnergyRate at random states", "[model][energy][rapidcheck]") {
  test::FixedProp("AutoDiff directional derivative of E+P along f", [] {
    const bool quadratic = *rc::gen::arbitrary<bool>();
    const AuvParams<double> p = quadratic ? test::QuadraticDampingParams() : AuvParams<double>();
    const PlantState<double> x = *test::GenState();
    const Torque<double> tau = Saturate(*test::GenTorque(), ActuatorLimits());
    const DisturbanceVec<double> w = *test::GenDisturbance();
    const PlantState<double> f = CalcPlantDerivative(p, x, tau, w);
    // Seed direction 0 with f: the derivative of E+P in that direction is ∇(E+P)·f.
    PlantState<AutoDiff> x_ad;
    for (int k = 0; k < kPlantSize; ++k) {
      x_ad[k] = AutoDiff(x[k], AutoDiff::DerType::Zero());
      x_ad[k].derivatives()[0] = f[k];
    }
    const double along_flow = CalcMechanicalEnergy(p, x_ad).derivatives()[0];
    const double rate = CalcEnergyRate(p, x, tau, w);
    const double scale = PowerScale(p, x, tau, w);
    RC_LOG() << "d(E+P)/dt = " << along_flow << ", CalcEnergyRate = " << rate << ", scale " << scale << "\n";
    // Each side is a sum of ≈ 30 rounded terms bounded by `scale`: 64 ε·scale is rounding.
    RC_ASSERT(std::fabs(along_flow - rate) <= 64 * 2.22e-16 * scale);
  }, 500);
}

/// |(E+P)(T) − (E+P)(0) − ∫ CalcEnergyRate dt| for every vehicle, the integral taken by
/// Simpson's rule on the RK4 steps; also the energy throughput ∫ |rate| dt.
struct EnergyBalance {
  double max_defect{0.0};
  double throughput{0.0};
};

EnergyBalance CheckBalance(const test::OpenLoopSystem& sys, double dt, double t_final) {
  const std::vector<test::Sample> run = test::Record(sys, test::Rk4(dt, t_final));
  REQUIRE(run.size() % 2 == 1);  // an even number of steps for Simpson's rule
  EnergyBalance out;
  for (int i = 0; i < sys.vehicle_count(); ++i) {
    const AuvParams<double>& p = sys.fleet()[static_cast<std::size_t>(i)].params;
    auto state = [&](const test::Sample& s) {
      return PlantState<double>(s.y.segment<kPlantSize>(sys.PlantOffset(i)));
    };
    double integral = 0.0, throughput = 0.0;
    for (std::size_t n = 0; n < run.size(); ++n) {
      const VehicleProbe& probe = run[n].probe[static_cast<std::size_t>(i)];
      const double rate = CalcEnergyRate(p, state(run[n]), probe.tau_s, probe.tau_w);
      const double weight = (n == 0 || n + 1 == run.size()) ? 1.0 : (n % 2 ? 4.0 : 2.0);
      integral += weight * rate * dt / 3.0;
      throughput += weight * std::fabs(rate) * dt / 3.0;
    }
    const double change = CalcMechanicalEnergy(p, state(run.back())) - CalcMechanicalEnergy(p, state(run.front()));
    out.max_defect = std::max(out.max_defect, std::fabs(change - integral));
    out.throughput = std::max(out.throughput, throughput);
  }
  return out;
}

TEST_CASE("the energy identity holds along an open-loop run to integrator accuracy", "[model][energy]") {
  // Two AUVs (the second with quadratic damping) under sinusoidal torques and waves.
  const double t_final = 20.0;
  const test::OpenLoopSystem sys = test::MakeOpenLoop(2, 1.0, t_final);
  const EnergyBalance coarse = CheckBalance(sys, 0.04, t_final);
  const EnergyBalance fine = CheckBalance(sys, 0.02, t_final);
  INFO("defect at dt 0.04: " << coarse.max_defect << " J, at dt 0.02: " << fine.max_defect
                             << " J, throughput " << fine.throughput << " J");
  // Both sides are fourth-order accurate (RK4 states, Simpson quadrature). The fastest
  // rate in the run is λ ≈ 1 s⁻¹ (damping d/m ≤ 0.63 s⁻¹, forcing ω ≤ 0.9 rad/s), so the
  // relative defect is of order (λ dt)⁴ / 120 ≈ 1.3e-9 at dt = 0.02 s; we allow 1e-8 of
  // the energy throughput, and require that halving dt shrinks the defect by about
  // 2⁴ = 16 (at least 8), which shows it is truncation error. A wrong sign of a Coriolis
  // or restoring term, or τ_wv in heave, gives an O(1) defect that does not shrink.
  CHECK(fine.throughput > 100.0);
  CHECK(fine.max_defect <= 1e-8 * fine.throughput);
  CHECK(coarse.max_defect >= 8.0 * fine.max_defect);
}

/// E+P of vehicle i at every step of a run.
std::vector<double> EnergyHistory(const test::OpenLoopSystem& sys, int i, const IntegratorSettings& st) {
  std::vector<double> energy;
  for (const test::Sample& s : test::Record(sys, st)) {
    energy.push_back(CalcMechanicalEnergy(sys.fleet()[static_cast<std::size_t>(i)].params,
                                          PlantState<double>(s.y.segment<kPlantSize>(sys.PlantOffset(i)))));
  }
  return energy;
}

TEST_CASE("with zero input and zero disturbance E+P never increases", "[model][energy]") {
  PlantState<double> initial = PlantState<double>::Zero();
  initial[plant::kTheta] = 0.8;
  initial[plant::kU] = 2.0; initial[plant::kV] = 0.5; initial[plant::kW] = -0.3;
  initial[plant::kQ] = 0.4; initial[plant::kR] = 0.6;
  const test::OpenLoopSystem sys = test::MakeOpenLoop(2, 0.0, 60.0, initial);  // scale 0: free
  for (int i = 0; i < 2; ++i) {
    INFO("vehicle " << i << (i % 2 ? " (quadratic damping)" : " (linear damping)"));
    const std::vector<double> energy = EnergyHistory(sys, i, test::Rk4(0.01, 60.0));
    REQUIRE(energy.size() == 6001);
    int increases = 0;
    for (std::size_t n = 1; n < energy.size(); ++n) {
      // Evaluating E+P rounds to about 4 ε relative; anything above is a real increase.
      if (energy[n] > energy[n - 1] * (1.0 + 8 * 2.22e-16)) ++increases;
    }
    CHECK(increases == 0);
    CHECK(energy.back() < 0.05 * energy.front());  // and it does dissipate
  }
}

}  // namespace energy_test_file
}  // namespace auvform
