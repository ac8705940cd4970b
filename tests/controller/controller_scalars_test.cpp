/// @file
/// The closed loop of the formation controller (theory §§2–4) under every scalar: the
/// AutoDiff value equals the double one to rounding and its derivatives w.r.t. plant
/// states (own and leader's) and NN/robust estimates match central differences; the
/// Interval vector field of a box (or a point) around states near the trajectory
/// encloses the double vector field at points of the box.

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>

#include "tests/common/rc_support.hpp"
#include "tests/controller/trajectory_samples.hpp"

namespace auvform {
namespace controller_scalars_test_file {

using test::FormationSystem;

const FormationSystem& System() {
  static const FormationSystem sys = test::MakeSystem(test::DefaultScenario(200.0));
  return sys;
}

/// States along the default run: saturated start, transient, steady formation.
const std::vector<test::StateSample>& Samples() {
  static const std::vector<test::StateSample> samples =
      test::SampleTrajectory(System(), {1.0, 3.0, 6.5, 12.0, 25.0, 60.0, 150.0});
  return samples;
}

Eigen::VectorXd Derivative(double t, const Eigen::VectorXd& y) {
  Eigen::VectorXd dy(y.size());
  System().CalcDerivative(t, y, &dy, nullptr);
  return dy;
}

/// Two chunks of kAutoDiffChunk seeded state entries: vehicle 1's plant states, its
/// leader's (vehicle 0) plant states, and vehicle 1's Ŵ, V̂ and ρ̂ entries.
std::vector<std::array<int, kAutoDiffChunk>> Directions() {
  const FormationSystem& sys = System();
  const FormationController& c = sys.controller();
  const int p1 = sys.PlantOffset(1), p0 = sys.PlantOffset(0);
  const int c1 = sys.layout().ControllerOffset(1);
  const int nh1 = c.vehicle(1).hidden + 1;
  using namespace plant;
  return {{p1 + kX, p1 + kZ, p1 + kTheta, p1 + kPsi, p1 + kU, p1 + kV, p1 + kQ, p1 + kR},
          {p0 + kPsi, p0 + kU, p0 + kW, c1 + c.WOffset(1) + 3 + nh1, c1 + c.WOffset(1) + 2 * nh1,
           c1 + c.VOffset(1) + 5 + 2 * kNnInputs, c1 + c.VOffset(1) + 17 + 7 * kNnInputs,
           c1 + c.RhoOffset(1)}};
}

TEST_CASE("AutoDiff: same value as double, derivatives match central differences", "[controller][autodiff]") {
  const auto directions = Directions();
  // Largest |∂f_k/∂y_j| over all samples, per direction: each direction must reach the
  // vector field somewhere (early on, tanh(e) is saturated and some are tiny).
  std::vector<std::array<double, kAutoDiffChunk>> reach(directions.size());
  for (auto& r : reach) r.fill(0.0);
  for (const test::StateSample& s : Samples()) {
    const Eigen::VectorXd f = Derivative(s.t, s.y);
    for (std::size_t d = 0; d < directions.size(); ++d) {
      const auto& dir = directions[d];
      VecX<AutoDiff> y_ad(s.y.size()), f_ad;
      for (Eigen::Index k = 0; k < s.y.size(); ++k) y_ad[k] = AutoDiff(s.y[k], AutoDiff::DerType::Zero());
      for (int j = 0; j < kAutoDiffChunk; ++j) y_ad[dir[j]].derivatives()[j] = 1.0;
      System().CalcDerivative(s.t, y_ad, &f_ad, nullptr);
      REQUIRE(f_ad.size() == f.size());
      double value_error = 0.0;
      for (Eigen::Index k = 0; k < f.size(); ++k) {
        value_error = std::max(value_error, std::fabs(f_ad[k].value() - f[k]) / std::max(1.0, std::fabs(f[k])));
      }
      INFO("t = " << s.t << " s");
      CHECK(value_error <= 1e-13);
      for (int j = 0; j < kAutoDiffChunk; ++j) {
        // h = 1e-6·max(1, |y_j|): truncation h²|f'''|/6 and rounding ε|f|/h are both
        // about 1e-10 relative, far below the tolerance 1e-6·max(1, |∂f_k/∂y_j|).
        const double h = 1e-6 * std::max(1.0, std::fabs(s.y[dir[j]]));
        Eigen::VectorXd yp = s.y, ym = s.y;
        yp[dir[j]] += h;
        ym[dir[j]] -= h;
        const Eigen::VectorXd fd = (Derivative(s.t, yp) - Derivative(s.t, ym)) / (2 * h);
        double worst = 0.0;
        Eigen::Index worst_k = 0;
        for (Eigen::Index k = 0; k < f.size(); ++k) {
          const double ad = f_ad[k].derivatives()[j];
          const double err = std::fabs(ad - fd[k]) / std::max(1.0, std::fabs(ad));
          reach[d][j] = std::max(reach[d][j], std::fabs(ad));
          if (err > worst) { worst = err; worst_k = k; }
        }
        INFO("d/d " << System().StateName(dir[j]) << ": worst entry " << System().StateName(static_cast<int>(worst_k))
                    << " AutoDiff " << f_ad[worst_k].derivatives()[j] << " vs central difference " << fd[worst_k]);
        CHECK(worst <= 1e-6);
      }
    }
  }
  for (std::size_t d = 0; d < directions.size(); ++d) {
    for (int j = 0; j < kAutoDiffChunk; ++j) {
      INFO("d/d " << System().StateName(directions[d][j]));
      CHECK(reach[d][j] > 1e-2);
    }
  }
}

/// Box of half-widths rel·(|c| + 1) around c (rel = 0: a point).
VecX<Interval> BoxAround(const Eigen::VectorXd& c, double rel) {
  VecX<Interval> box(c.size());
  for (Eigen::Index k = 0; k < c.size(); ++k) {
    const double h = rel * (std::fabs(c[k]) + 1.0);
    box[k] = Interval(c[k] - h, c[k] + h);
  }
  return box;
}

TEST_CASE("Interval: the enclosure of a box near the trajectory contains the double vector field", "[controller][interval][rapidcheck]") {
  test::FixedProp("random states near the trajectory, random boxes and points", [] {
    const auto& samples = Samples();
    const test::StateSample& s = samples[*rc::gen::inRange<std::size_t>(0, samples.size())];
    // A state near the trajectory: every entry moved by up to 1e-3 (|y_k| + 1).
    Eigen::VectorXd centre = s.y;
    for (Eigen::Index k = 0; k < centre.size(); ++k) {
      centre[k] += 1e-3 * (std::fabs(s.y[k]) + 1.0) * *test::Uniform(-1.0, 1.0);
    }
    const bool point = *rc::gen::weightedElement<bool>({{1, true}, {3, false}});
    const double rel = point ? 0.0 : std::pow(10.0, *test::Uniform(-12.0, -5.0));
    const VecX<Interval> box = BoxAround(centre, rel);
    VecX<Interval> enclosure;
    System().CalcDerivative(s.t, box, &enclosure, nullptr);
    RC_ASSERT(enclosure.size() == centre.size());
    Eigen::VectorXd x = centre;
    if (!point) {
      for (Eigen::Index k = 0; k < x.size(); ++k) {
        x[k] = std::clamp(box[k].lower() + *test::Unit() * box[k].width(), box[k].lower(), box[k].upper());
      }
    }
    const Eigen::VectorXd f = Derivative(s.t, x);
    for (Eigen::Index k = 0; k < f.size(); ++k) {
      if (!enclosure[k].contains(f[k])) {
        RC_LOG() << "t = " << s.t << " s, rel = " << rel << ": " << System().StateName(static_cast<int>(k))
                 << " derivative " << f[k] << " not in " << enclosure[k] << "\n";
        RC_FAIL("double vector field outside the Interval enclosure");
      }
      // A point enclosure is only rounding wide.
      if (point) RC_ASSERT(enclosure[k].width() <= 1e-9 * (std::fabs(f[k]) + 1.0));
    }
  }, 60);
}

}  // namespace controller_scalars_test_file
}  // namespace auvform
