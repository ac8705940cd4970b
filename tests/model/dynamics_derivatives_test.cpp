// The plant's and the saturation's vector–Jacobian products (model/auv_dynamics_derivatives.hpp)
// against forward-mode AutoDiff of CalcPlantDerivative and Saturate (docs/theory.md §1, §7.3).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "model/auv_dynamics_derivatives.hpp"
#include "tests/common/vjp_check.hpp"

namespace auvform {
namespace dynamics_derivatives_test_file {

using ADVec = Eigen::Matrix<AutoDiff, Eigen::Dynamic, 1>;

TEST_CASE("the plant's vector-Jacobian product equals forward AutoDiff on random states") {
  AuvParams<double> p;
  // Quadratic damping on, so that the slope d + 2 d_q |x| is checked too.
  p.d11q = 7.0;
  p.d22q = 11.0;
  p.d33q = 13.0;
  p.d55q = 3.0;
  p.d66q = 5.0;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    // z = [x (10), τ_s (3), τ_w (5)]: |θ| < 1.2 rad, any ψ, speeds of either sign.
    Eigen::VectorXd z(kPlantSize + 8);
    for (int k = 0; k < kPlantSize; ++k) z[k] = 3.0 * unit(rng);
    z[plant::kTheta] = 1.2 * unit(rng);
    z[plant::kPsi] = 4.0 * unit(rng);
    for (int k = 0; k < 8; ++k) z[kPlantSize + k] = 200.0 * unit(rng);
    const PlantState<double> x = z.head<kPlantSize>();
    const Eigen::VectorXd gbar = test::NormalVector(kPlantSize, &rng);
    double x_bar[kPlantSize] = {0};
    Torque<double> ts_bar = Torque<double>::Zero();
    DisturbanceVec<double> tw_bar = DisturbanceVec<double>::Zero();
    const AttitudeTrig trig{std::cos(x[plant::kTheta]), std::sin(x[plant::kTheta]),
                            std::cos(x[plant::kPsi]), std::sin(x[plant::kPsi])};
    AddPlantDerivativeVjp(p, x, trig, gbar.data(), x_bar, &ts_bar, &tw_bar);
    Eigen::VectorXd vjp(z.size());
    for (int k = 0; k < kPlantSize; ++k) vjp[k] = x_bar[k];
    vjp.segment<3>(kPlantSize) = ts_bar;
    vjp.segment<5>(kPlantSize + 3) = tw_bar;
    auto f = [&](const ADVec& za) {
      const PlantState<AutoDiff> xa = za.head<kPlantSize>();
      const Torque<AutoDiff> ts = za.segment<3>(kPlantSize);
      const DisturbanceVec<AutoDiff> tw = za.segment<5>(kPlantSize + 3);
      return ADVec(CalcPlantDerivative(p, xa, ts, tw));
    };
    worst = std::max(worst, test::WorstVjpMismatch(z, gbar, vjp, f, &rng));
  }
  CHECK(worst <= 1e-12);
}

TEST_CASE("the saturation's vector-Jacobian product passes the unclipped channels only") {
  const ActuatorLimits lim;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-2.0, 2.0);
  int clipped = 0, passed = 0;
  double worst = 0.0;
  for (int n = 0; n < 200; ++n) {
    Eigen::VectorXd tc(3);
    for (int k = 0; k < 3; ++k) tc[k] = unit(rng) * lim.AsVector()[k];
    for (int k = 0; k < 3; ++k) (std::fabs(tc[k]) > lim.AsVector()[k] ? clipped : passed)++;
    const Eigen::VectorXd sbar = test::NormalVector(3, &rng);
    const Torque<double> vjp = SaturateVjp(tc, lim, sbar);
    auto f = [&](const ADVec& a) { return ADVec(Saturate(Torque<AutoDiff>(a), lim)); };
    worst = std::max(worst, test::WorstVjpMismatch(tc, sbar, vjp, f, &rng));
  }
  CHECK(clipped > 50);
  CHECK(passed > 50);
  CHECK(worst <= 1e-14);
}

}  // namespace dynamics_derivatives_test_file
}  // namespace auvform
