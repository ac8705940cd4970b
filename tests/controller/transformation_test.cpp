/// @file
/// The output transformation of theory §2: J = T₁B_L with det J = L² and its closed-form
/// inverse; M = J⁻ᵀM₁J⁻¹ symmetric positive definite with eigenvalues {m11, m66/L²,
/// m55/L²}; and, along the simulated closed loop of theory §8, Ṁ, ζ̇ and
/// ζ̈ = J̇ν + δ̇ + Jν̇ against central differences of M, ζ and ζ̇.

#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>

#include "controller/transformation.hpp"
#include "tests/common/rc_support.hpp"
#include "tests/controller/trajectory_samples.hpp"

namespace auvform {
namespace transformation_test_file {

/// T₁ = R_z(ψ) R_y(θ) built independently of CalcRotationT1, from Eigen's rotations.
Eigen::Matrix3d ReferenceT1(double theta, double psi) {
  return (Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY())).toRotationMatrix();
}

TEST_CASE("J = T1 B_L has det L^2 and the closed-form inverse at random attitudes", "[controller][rapidcheck]") {
  test::FixedProp("random theta, psi, L", [] {
    const double theta = *test::Uniform(-1.4, 1.4);
    const double psi = *test::Uniform(-M_PI, M_PI);
    const double L = std::pow(10.0, *test::Uniform(-1.0, 1.0));
    const Eigen::Matrix3d T1 = CalcRotationT1(theta, psi);
    RC_ASSERT((T1 - ReferenceT1(theta, psi)).cwiseAbs().maxCoeff() <= 1e-15);
    const Eigen::Matrix3d J = CalcJacobian(T1, L);
    const double scale = std::max(1.0, L * L);
    RC_LOG() << "det J = " << J.determinant() << ", L^2 = " << L * L << "\n";
    RC_ASSERT(std::fabs(J.determinant() - L * L) <= 1e-14 * scale);
    // J⁻¹ = B_L⁻¹ T₁ᵀ, B_L⁻¹ = [[1,0,0],[0,0,−1/L],[0,1/L,0]] (theory §2).
    Eigen::Matrix3d BLinv = Eigen::Matrix3d::Zero();
    BLinv(0, 0) = 1.0;
    BLinv(1, 2) = -1.0 / L;
    BLinv(2, 1) = 1.0 / L;
    const Eigen::Matrix3d Jinv = BLinv * T1.transpose();
    RC_ASSERT((Jinv * J - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-14);
    RC_ASSERT((J * Jinv - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-14);
    // τ_c = Jᵀτ_ζ and τ_ζ = J⁻ᵀτ (theory §3–4) are the matrix products.
    const Eigen::Vector3d f(*test::Uniform(-500, 500), *test::Uniform(-500, 500), *test::Uniform(-500, 500));
    RC_ASSERT((CalcBodyTorque(T1, f, L) - J.transpose() * f).norm() <= 1e-12 * scale * f.norm());
    RC_ASSERT((CalcOutputForce(T1, f, L) - Jinv.transpose() * f).norm() <= 1e-12 * f.norm() / std::min(1.0, L));
  }, 300);
}

TEST_CASE("M is symmetric positive definite with eigenvalues m11, m66/L^2, m55/L^2", "[controller][rapidcheck]") {
  test::FixedProp("random attitude, L and inertias", [] {
    const double theta = *test::Uniform(-1.4, 1.4);
    const double psi = *test::Uniform(-M_PI, M_PI);
    const double L = std::pow(10.0, *test::Uniform(-1.0, 1.0));
    AuvParams<double> p;
    p.m11 = *test::Uniform(50, 500);
    p.m55 = *test::Uniform(10, 200);
    p.m66 = *test::Uniform(10, 200);
    const Eigen::Matrix3d T1 = CalcRotationT1(theta, psi);
    const Eigen::Matrix3d M = CalcInertiaM(T1, CalcLambdaM<double>(p, L));
    // M = J⁻ᵀ M₁ J⁻¹ with M₁ = diag(m11, m55, m66), J inverted numerically.
    const Eigen::Matrix3d Jinv = CalcJacobian(T1, L).inverse();
    const Eigen::Matrix3d M_def = Jinv.transpose() * Eigen::Vector3d(p.m11, p.m55, p.m66).asDiagonal() * Jinv;
    const double m2 = std::max({p.m11, p.m55 / (L * L), p.m66 / (L * L)});
    RC_ASSERT((M - M_def).cwiseAbs().maxCoeff() <= 1e-13 * m2);
    RC_ASSERT((M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-14 * m2);
    Eigen::Vector3d expected(p.m11, p.m66 / (L * L), p.m55 / (L * L));
    std::sort(expected.data(), expected.data() + 3);
    const Eigen::Vector3d eig = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues();  // ascending
    RC_LOG() << "eigenvalues " << eig.transpose() << " expected " << expected.transpose() << "\n";
    RC_ASSERT(eig[0] > 0.0);
    RC_ASSERT((eig - expected).cwiseAbs().maxCoeff() <= 1e-12 * m2);
  }, 300);
}

/// States of the default run: the saturated start, the transient and steady formation.
const std::vector<test::StateSample>& Samples() {
  static const std::vector<test::StateSample> samples = test::SampleTrajectory(
      test::MakeSystem(test::DefaultScenario(60.0)), {0.5, 2.5, 7.3, 14.0, 31.1, 59.0});
  return samples;
}

/// FD step: the central-difference truncation error is h²/6·|f'''| ≈ 2e-9·|f'''| and the
/// rounding error ≈ ε|f|/h ≈ 2e-12·|f|, both far below the tolerances used below.
constexpr double kStep = 1e-4;

/// |a − b| ≤ 1e-6·max(1, ‖b‖) entrywise: a wrong sign or factor changes an entry by O(‖b‖).
template <class A, class B>
void CheckClose(const A& fd, const B& formula, const char* what, double t, int vehicle) {
  const double tol = 1e-6 * std::max(1.0, formula.cwiseAbs().maxCoeff());
  INFO(what << " of vehicle " << vehicle << " at t = " << t << " s\nfinite difference:\n"
            << fd << "\nformula:\n" << formula);
  CHECK((fd - formula).cwiseAbs().maxCoeff() <= tol);
}

TEST_CASE("Mdot, zeta_dot and zeta_ddot match central differences along the closed loop", "[controller]") {
  const test::FormationSystem sys = test::MakeSystem(test::DefaultScenario(60.0));
  REQUIRE(Samples().size() == 6);
  for (const test::StateSample& s : Samples()) {
    const Eigen::VectorXd y_plus = test::Advance(sys, s.t, s.y, kStep);
    const Eigen::VectorXd y_minus = test::Advance(sys, s.t, s.y, -kStep);
    Eigen::VectorXd dy(s.y.size());
    sys.CalcDerivative(s.t, s.y, &dy, nullptr);
    for (int i = 0; i < sys.vehicle_count(); ++i) {
      const double L = sys.controller().vehicle(i).L;
      const AuvParams<double>& p = sys.fleet()[static_cast<std::size_t>(i)].params;
      const PlantState<double> x = test::PlantOf(sys, s.y, i);
      const PlantState<double> xp = test::PlantOf(sys, y_plus, i);
      const PlantState<double> xm = test::PlantOf(sys, y_minus, i);
      const Eigen::Matrix3d T1 = CalcRotationT1(x[plant::kTheta], x[plant::kPsi]);
      const Eigen::Vector3d lambda_m = CalcLambdaM<double>(p, L);
      auto inertia = [&](const PlantState<double>& z) {
        return CalcInertiaM(CalcRotationT1(z[plant::kTheta], z[plant::kPsi]), lambda_m);
      };
      auto velocity = [&](const PlantState<double>& z) {
        return CalcOutputVelocity(CalcRotationT1(z[plant::kTheta], z[plant::kPsi]), z, L);
      };
      const Eigen::Vector3d omega = CalcBodyAngularVelocity(x);
      CheckClose((inertia(xp) - inertia(xm)) / (2 * kStep), CalcInertiaMDot(T1, lambda_m, omega),
                 "Mdot", s.t, i);
      CheckClose((CalcOutputPoint(xp, L) - CalcOutputPoint(xm, L)) / (2 * kStep),
                 CalcOutputVelocity(T1, x, L), "zeta_dot", s.t, i);
      // ζ̈ = J̇ν + δ̇ + Jν̇ with v̇, ẇ, ν̇ = (u̇, q̇, ṙ) of the closed loop (theory §2).
      const PlantState<double> xdot = dy.segment<kPlantSize>(sys.PlantOffset(i));
      const Eigen::Vector3d nu_dot(xdot[plant::kU], xdot[plant::kQ], xdot[plant::kR]);
      const Eigen::Vector3d zeta_ddot =
          CalcOutputAccelerationBias(T1, omega, CalcOutputBodyVelocity(x, L), xdot[plant::kV],
                                     xdot[plant::kW]) +
          CalcJacobian(T1, L) * nu_dot;
      CheckClose((velocity(xp) - velocity(xm)) / (2 * kStep), zeta_ddot, "zeta_ddot", s.t, i);
    }
  }
}

}  // namespace transformation_test_file
}  // namespace auvform
