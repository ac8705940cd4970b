/// @file
/// The attitude enclosures behind O2 and O3 (verification/attitude.hpp): the hand-written
/// ∂T₁/∂θ, ∂T₁/∂ψ against central differences, the Jacobian columns against the project's
/// CalcBodyTorque, and soundness of the mean-value enclosures (random boxes, random points:
/// the floating value at the point lies in the box's enclosure).

#include <catch2/catch.hpp>

#include <cmath>

#include "common/arb_interval.hpp"
#include "tests/common/rc_support.hpp"
#include "verification/attitude.hpp"

namespace auvform {
namespace verification {
namespace attitude_test_file {

using test::Uniform;
using test::Unit;

TEST_CASE("dT1/dtheta and dT1/dpsi match central differences", "[verification][attitude]") {
  const double h = 1e-6;
  for (double theta : {-1.3, -0.4, 0.0, 0.7, 1.2}) {
    for (double psi : {-3.0, -1.0, 0.3, 2.5}) {
      const Mat3<double> dth = (CalcRotationT1(theta + h, psi) - CalcRotationT1(theta - h, psi)) / (2 * h);
      const Mat3<double> dps = (CalcRotationT1(theta, psi + h) - CalcRotationT1(theta, psi - h)) / (2 * h);
      CHECK((CalcRotationT1DTheta(theta, psi) - dth).cwiseAbs().maxCoeff() < 1e-8);
      CHECK((CalcRotationT1DPsi(theta, psi) - dps).cwiseAbs().maxCoeff() < 1e-8);
    }
  }
}

TEST_CASE("Jacobian columns agree with CalcBodyTorque", "[verification][attitude]") {
  const Mat3<double> t1 = CalcRotationT1(0.4, -2.1);
  const double L = 0.7;
  for (int j = 0; j < 3; ++j) {
    const Torque<double> tau = CalcBodyTorque(t1, Vec3<double>(Vec3<double>::Unit(j)), L);
    for (int k = 0; k < 3; ++k) CHECK(JacobianColumn(t1, k, L)[j] == Approx(tau[k]).margin(1e-15));
  }
}

TEST_CASE("torque-bound and Gram enclosures contain the floating values", "[verification][attitude][rapidcheck]") {
  test::FixedProp("soundness", [] {
    const double theta = *Uniform(-1.5, 1.5), psi = *Uniform(-3.2, 3.2);
    const double h = std::pow(10.0, *Uniform(-9.0, 0.0));
    const Box box{Interval(theta - h, theta + h), Interval(psi - 2 * h, psi + 2 * h)};
    const double t = theta + h * (2 * *Unit() - 1), p = psi + 2 * h * (2 * *Unit() - 1);
    const int k = *rc::gen::inRange(0, 3);
    const double L = *Uniform(0.2, 2.0);
    const Eigen::Vector3d w(*Uniform(0.0, 900.0), *Uniform(0.0, 900.0), *Uniform(0.0, 900.0));
    const double n = *Uniform(0.0, 700.0);
    const Interval f = EncloseTorqueBound(box, k, L, Vec3<Interval>(Interval(w[0]), Interval(w[1]), Interval(w[2])),
                                          Interval(n));
    const double value = TorqueBound(t, p, k, L, w, n);
    RC_ASSERT(f.lower() <= value * (1 + 1e-13) + 1e-12);
    RC_ASSERT(value * (1 - 1e-13) - 1e-12 <= f.upper());
    const Mat3<double> t1 = CalcRotationT1(t, p);
    const Mat3<double> g = t1.transpose() * t1;
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        const Interval gram = EncloseGramEntry(box, i, j);
        RC_ASSERT(gram.lower() <= g(i, j) + 1e-15);
        RC_ASSERT(g(i, j) - 1e-15 <= gram.upper());
        RC_ASSERT(gram.contains(i == j ? 1.0 : 0.0));
      }
    }
  }, 500);
}

/// The Gram enclosure as matrix expressions (natural ∩ mean value, every entry at once): the
/// reference EncloseGramEntry is held to, endpoint for endpoint.
template <class I>
Mat3<I> GramByMatrices(const std::vector<I>& b) {
  const Mat3<I> t1 = CalcRotationT1(b[0], b[1]);
  const Mat3<I> natural = t1.transpose() * t1;
  const std::vector<I> m = MidBox(b);
  const Mat3<I> t1m = CalcRotationT1(m[0], m[1]);
  const Mat3<I> dth = CalcRotationT1DTheta(b[0], b[1]);
  const Mat3<I> dps = CalcRotationT1DPsi(b[0], b[1]);
  const Mat3<I> dp_th = dth.transpose() * t1 + t1.transpose() * dth;
  const Mat3<I> dp_ps = dps.transpose() * t1 + t1.transpose() * dps;
  const Mat3<I> mean_value = t1m.transpose() * t1m + dp_th * (b[0] - m[0]) + dp_ps * (b[1] - m[1]);
  Mat3<I> out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out(i, j) = Intersect(natural(i, j), mean_value(i, j));
  }
  return out;
}

template <class I>
bool EntriesAreTheMatrix(const std::vector<I>& box) {
  const Mat3<I> gram = GramByMatrices(box);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const I e = EncloseGramEntry(box, i, j);
      if (!(e.lower() == gram(i, j).lower() && e.upper() == gram(i, j).upper())) return false;
    }
  }
  return true;
}

TEST_CASE("each Gram entry alone equals the matrix expressions' entry bit for bit", "[verification][attitude]") {
  test::FixedProp("both arithmetics", [] {
    const double theta = *Uniform(-1.5, 1.5), psi = *Uniform(-3.2, 3.2);
    const double h = std::pow(10.0, *Uniform(-9.0, 0.0));
    RC_ASSERT(EntriesAreTheMatrix<Interval>({Interval(theta - h, theta + h), Interval(psi - 2 * h, psi + 2 * h)}));
    RC_ASSERT(EntriesAreTheMatrix<ArbInterval>(
        {ArbInterval(theta - h, theta + h), ArbInterval(psi - 2 * h, psi + 2 * h)}));
  }, 300);
  // The entries are not all equal: a comparison of the wrong entry would fail.
  const Box box{Interval(0.3, 0.5), Interval(1.0, 1.4)};
  CHECK(EncloseGramEntry(box, 0, 0).upper() != EncloseGramEntry(box, 2, 2).upper());
  CHECK(EncloseGramEntry(box, 0, 1).upper() != EncloseGramEntry(box, 1, 1).upper());
}

TEST_CASE("the mean-value form shrinks quadratically at a maximum", "[verification][attitude]") {
  const Vec3<Interval> w(Interval(843.3), Interval(843.3), Interval(843.3));
  const double t0 = std::atan(1 / std::sqrt(2.0)), p0 = M_PI / 4;
  const double w1 = EncloseTorqueBound({Interval(t0 - 1e-2, t0 + 1e-2), Interval(p0 - 1e-2, p0 + 1e-2)}, 0, 1.0, w,
                                       Interval(0.0)).width();
  const double w2 = EncloseTorqueBound({Interval(t0 - 1e-3, t0 + 1e-3), Interval(p0 - 1e-3, p0 + 1e-3)}, 0, 1.0, w,
                                       Interval(0.0)).width();
  CHECK(w2 < w1 / 50);  // linear shrinking would give w1 / 10
}

TEST_CASE("tau_r is never split in theta", "[verification][attitude]") {
  const Vec3<Interval> w(Interval(1.0), Interval(1.0), Interval(1.0));
  CHECK(TorqueSplitDimension({Interval(-1.4, 1.4), Interval(0.1, 0.2)}, 2, 1.0, w) == 1);
  CHECK(TorqueSplitDimension({Interval(-1.4, 1.4), Interval(0.1, 0.2)}, 0, 1.0, w) == 0);
}

}  // namespace attitude_test_file
}  // namespace verification
}  // namespace auvform
