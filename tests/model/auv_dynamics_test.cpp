/// @file
/// The plant of theory §1 under every scalar: the three instantiations agree at a point,
/// the Interval dynamics of a box encloses the double dynamics at every point of it, and
/// AutoDiff derivatives match central differences.

#include <catch2/catch.hpp>

#include <random>

#include "model/auv_dynamics.hpp"
#include "tests/model/model_fixtures.hpp"

namespace auvform {
namespace auv_dynamics_test_file {

template <class T, int N>
Eigen::Matrix<T, N, 1> Convert(const Eigen::Matrix<double, N, 1>& x) {
  Eigen::Matrix<T, N, 1> out;
  for (int k = 0; k < N; ++k) out[k] = T(x[k]);
  return out;
}

/// `value` (of scalar T) agrees with the double result `expected`: identical for
/// double, the same to 1e-14 for AutoDiff, and for a point Interval an enclosure no
/// wider than 1e-12 relative (a few roundings of each operation).
template <class T>
void CheckAgrees(const T& value, double expected) {
  if constexpr (math::IsInterval<T>::value) {
    INFO(value << " vs " << expected);
    CHECK(value.contains(expected));
    CHECK(value.width() <= 1e-12 * std::max(1.0, std::fabs(expected)));
  } else if constexpr (std::is_same_v<T, double>) {
    CHECK(value == expected);
  } else {
    CHECK(math::Value(value) == Approx(expected).epsilon(1e-14).margin(1e-300));
  }
}

TEMPLATE_LIST_TEST_CASE("every scalar evaluates the plant and saturation alike", "[model]",
                        auvform::AllScalars) {
  using T = TestType;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const AuvParams<double> params = trial % 2 ? test::QuadraticDampingParams() : AuvParams<double>();
    const PlantState<double> x = test::RandomState(&rng);
    const Torque<double> tau_c(400 * unit(rng), 200 * unit(rng), 200 * unit(rng));
    DisturbanceVec<double> w;
    for (int k = 0; k < 5; ++k) w[k] = 30 * unit(rng);
    const ActuatorLimits limits;

    const Torque<double> tau_s = Saturate(tau_c, limits);
    const Torque<T> tau_s_t = Saturate(Convert<T>(tau_c), limits);
    for (int k = 0; k < 3; ++k) CheckAgrees(tau_s_t[k], tau_s[k]);
    CHECK(std::fabs(tau_s[0]) <= limits.tau_u);
    CHECK(tau_s[1] == std::max(-limits.tau_q, std::min(limits.tau_q, tau_c[1])));

    const PlantState<double> dx = CalcPlantDerivative(params, x, tau_s, w);
    const PlantState<T> dx_t =
        CalcPlantDerivative(params, Convert<T>(x), Convert<T>(tau_s), Convert<T>(w));
    for (int k = 0; k < kPlantSize; ++k) CheckAgrees(dx_t[k], dx[k]);

    const PlantState<T> dx_tp = CalcPlantDerivative(params.template Cast<T>(), Convert<T>(x),
                                                    Convert<T>(tau_s), Convert<T>(w));
    for (int k = 0; k < kPlantSize; ++k) CheckAgrees(dx_tp[k], dx[k]);

    CheckAgrees(CalcMechanicalEnergy(params, Convert<T>(x)), CalcMechanicalEnergy(params, x));
    CheckAgrees(CalcEnergyRate(params, Convert<T>(x), Convert<T>(tau_s), Convert<T>(w)),
                CalcEnergyRate(params, x, tau_s, w));
  }
}

TEST_CASE("the plant derivative matches a hand evaluation of eqs. (1)-(3)", "[model]") {
  // θ = 0, ψ = 0 make every trigonometric factor 0 or 1, so eq. (3) can be done by hand.
  AuvParams<double> p;
  PlantState<double> x = PlantState<double>::Zero();
  x[plant::kU] = 1.0; x[plant::kV] = 0.5; x[plant::kW] = -0.25; x[plant::kQ] = 0.2; x[plant::kR] = 0.4;
  const Torque<double> tau(100.0, 10.0, -20.0);
  DisturbanceVec<double> w;
  w << 5.0, -4.0, 3.0, 2.0, -1.0;
  const PlantState<double> dx = CalcPlantDerivative(p, x, tau, w);
  CHECK(dx[plant::kX] == Approx(1.0));                     // u
  CHECK(dx[plant::kY] == Approx(0.5));                     // v
  CHECK(dx[plant::kZ] == Approx(-0.25));                   // w
  CHECK(dx[plant::kTheta] == Approx(0.2));
  CHECK(dx[plant::kPsi] == Approx(0.4));
  // 215 u̇ = 265·0.5·0.4 − 265·(−0.25)·0.2 − 70 + 100 − 5 = 53 + 13.25 + 25
  CHECK(dx[plant::kU] == Approx(91.25 / 215.0));
  // 265 v̇ = −215·0.4 − 50 + 4 = −132
  CHECK(dx[plant::kV] == Approx(-132.0 / 265.0));
  // 265 ẇ = 215·0.2 + 25 − 3 = 65 (τ_ww, not τ_wv, drives heave)
  CHECK(dx[plant::kW] == Approx(65.0 / 265.0));
  // 80 q̇ = 50·(−0.25) − 10 + 10 − 2 = −14.5
  CHECK(dx[plant::kQ] == Approx(-14.5 / 80.0));
  // 80 ṙ = (−50)·0.5 − 20 − 20 + 1 = −64
  CHECK(dx[plant::kR] == Approx(-64.0 / 80.0));
}

/// Interval box of half-widths rel·(|c| + 1) around c, and a point at fractions s of it.
template <int N>
Eigen::Matrix<Interval, N, 1> BoxAround(const Eigen::Matrix<double, N, 1>& c, double rel) {
  Eigen::Matrix<Interval, N, 1> box;
  for (int k = 0; k < N; ++k) {
    const double h = rel * (std::fabs(c[k]) + 1.0);
    box[k] = Interval(c[k] - h, c[k] + h);
  }
  return box;
}
template <int N>
Eigen::Matrix<double, N, 1> PointIn(const Eigen::Matrix<Interval, N, 1>& box) {
  Eigen::Matrix<double, N, 1> x;
  for (int k = 0; k < N; ++k) {
    const double s = *test::Unit();
    x[k] = std::min(box[k].upper(), std::max(box[k].lower(), box[k].lower() + s * box[k].width()));
  }
  return x;
}

TEST_CASE("the Interval dynamics of a box encloses the double dynamics in it", "[model][rapidcheck]") {
  test::FixedProp("random boxes, random points", [] {
    const bool quadratic = *rc::gen::arbitrary<bool>();
    const AuvParams<double> params = quadratic ? test::QuadraticDampingParams() : AuvParams<double>();
    const double rel = std::pow(10.0, *test::Uniform(-9.0, -1.5));
    const PlantState<double> x_c = *test::GenState();
    const Torque<double> tau_c = Saturate(*test::GenTorque(), ActuatorLimits());
    const DisturbanceVec<double> w_c = *test::GenDisturbance();
    // Masses and damping as ranges too: ±rel around the parameters.
    AuvParams<Interval> p_box = params.Cast<Interval>();
    p_box.m11 = Interval(params.m11 * (1 - rel), params.m11 * (1 + rel));
    p_box.d55 = Interval(params.d55 * (1 - rel), params.d55 * (1 + rel));
    const auto x_box = BoxAround<kPlantSize>(x_c, rel);
    const auto tau_box = BoxAround<3>(tau_c, rel);
    const auto w_box = BoxAround<5>(w_c, rel);
    const PlantState<Interval> enclosure = CalcPlantDerivative(p_box, x_box, tau_box, w_box);

    AuvParams<double> p_point = params;
    p_point.m11 = p_box.m11.lower() + *test::Unit() * p_box.m11.width();
    p_point.d55 = p_box.d55.lower() + *test::Unit() * p_box.d55.width();
    const PlantState<double> x = PointIn<kPlantSize>(x_box);
    const PlantState<double> dx = CalcPlantDerivative(p_point, x, PointIn<3>(tau_box), PointIn<5>(w_box));
    for (int k = 0; k < kPlantSize; ++k) {
      RC_LOG() << plant::kNames[k] << "': " << dx[k] << " in " << enclosure[k] << "\n";
      RC_ASSERT(enclosure[k].contains(dx[k]));
    }
    // Inclusion isotonicity: a sub-box (ten times narrower, same centre, point
    // parameters) has an enclosure inside the box's.
    const PlantState<Interval> narrow = CalcPlantDerivative(
        params, BoxAround<kPlantSize>(x_c, rel / 10), BoxAround<3>(tau_c, rel / 10),
        BoxAround<5>(w_c, rel / 10));
    for (int k = 0; k < kPlantSize; ++k) RC_ASSERT(enclosure[k].contains(narrow[k]));
  }, 300);
}

using Jacobian = Eigen::Matrix<double, kPlantSize, kPlantSize + 8>;

/// ∂f/∂(x, τ_s, τ_w) by forward-mode AutoDiff, in chunks of kAutoDiffChunk directions.
Jacobian AutoDiffJacobian(const AuvParams<double>& p, const PlantState<double>& x,
                          const Torque<double>& tau, const DisturbanceVec<double>& w) {
  Eigen::Matrix<double, kPlantSize + 8, 1> z;
  z << x, tau, w;
  Jacobian jac;
  for (int start = 0; start < z.size(); start += kAutoDiffChunk) {
    Eigen::Matrix<AutoDiff, kPlantSize + 8, 1> zad;
    for (int k = 0; k < z.size(); ++k) {
      zad[k] = AutoDiff(z[k], AutoDiff::DerType::Zero());
      if (k >= start && k < start + kAutoDiffChunk) zad[k].derivatives()[k - start] = 1.0;
    }
    const PlantState<AutoDiff> f = CalcPlantDerivative(
        p, PlantState<AutoDiff>(zad.head<kPlantSize>()), Torque<AutoDiff>(zad.segment<3>(kPlantSize)),
        DisturbanceVec<AutoDiff>(zad.tail<5>()));
    for (int k = start; k < std::min<int>(start + kAutoDiffChunk, z.size()); ++k) {
      for (int i = 0; i < kPlantSize; ++i) jac(i, k) = f[i].derivatives()[k - start];
    }
  }
  return jac;
}

TEST_CASE("AutoDiff derivatives of the plant match central differences", "[model]") {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const AuvParams<double> p = trial % 2 ? test::QuadraticDampingParams() : AuvParams<double>();
    const PlantState<double> x = test::RandomState(&rng);
    const Torque<double> tau(300 * unit(rng), 150 * unit(rng), 150 * unit(rng));
    DisturbanceVec<double> w;
    for (int k = 0; k < 5; ++k) w[k] = 40 * unit(rng);
    const Jacobian jac = AutoDiffJacobian(p, x, tau, w);
    Eigen::Matrix<double, kPlantSize + 8, 1> z;
    z << x, tau, w;
    auto f = [&](const Eigen::Matrix<double, kPlantSize + 8, 1>& zz) {
      return CalcPlantDerivative(p, PlantState<double>(zz.head<kPlantSize>()),
                                 Torque<double>(zz.segment<3>(kPlantSize)), DisturbanceVec<double>(zz.tail<5>()));
    };
    const PlantState<double> f0 = f(z);
    for (int k = 0; k < z.size(); ++k) {
      // h = 1e-6·max(1, |z_k|): truncation h²|f'''|/6 ≈ 1e-12; rounding ε|f|/h ≤ 2.2e-10·|f|.
      const double h = 1e-6 * std::max(1.0, std::fabs(z[k]));
      Eigen::Matrix<double, kPlantSize + 8, 1> zp = z, zm = z;
      zp[k] += h;
      zm[k] -= h;
      const PlantState<double> fd = (f(zp) - f(zm)) / (zp[k] - zm[k]);
      for (int i = 0; i < kPlantSize; ++i) {
        INFO("trial " << trial << " d f_" << plant::kNames[i] << " / d z_" << k);
        CHECK(jac(i, k) == Approx(fd[i]).epsilon(1e-6).margin(1e-8 * std::max(1.0, std::fabs(f0[i]))));
      }
    }
  }
}

}  // namespace auv_dynamics_test_file
}  // namespace auvform
