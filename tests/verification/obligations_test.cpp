/// @file
/// Obligations O1–O4, O7 on the default scenario (theory §8) against values computed here
/// independently: the initial core states from the §8 numbers, the closed-form sup of the
/// saturation bound, c of §5, and a dense sampling of the core loop's dV/dt ≥ 0 set.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "scenario/scenario.hpp"
#include "verification/obligations.hpp"
#include "verification/trig_identity.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace obligations_test_file {

using nlohmann::json;

using fixtures::DefaultInputs;

const Obligation& Find(const std::vector<Obligation>& list, const std::string& id) {
  for (const auto& o : list) {
    if (o.id == id) return o;
  }
  FAIL("no obligation " << id);
  return list.front();
}

TEST_CASE("initial core states of the default scenario match docs/theory.md §8 by hand", "[verification][inputs]") {
  const VerificationInputs& in = DefaultInputs();
  REQUIRE(in.groups.size() == 1);
  const VehicleGroup& g = in.groups[0];
  CHECK(in.theta_max == 1.4);
  // ζ = centre + L[cψ, sψ, 0] (θ = 0); leader target ζ_r(0) = (20, 0, 10), followers ζ_0 + Δ.
  const Eigen::Vector3d zr(20, 0, 10), z0 = zr + Eigen::Vector3d(3, -3, 2) + Eigen::Vector3d(1, 0, 0);
  const Eigen::Vector3d offsets[3] = {{-6, 6, 0}, {-6, -6, 0}, {-12, 0, 3}};
  const Eigen::Vector3d slot_offsets[3] = {{-4, 2, -1}, {2, 4, 1}, {-3, -3, -2}};
  const double psi[3] = {0.8, 2.0, -0.5};
  Eigen::Vector3d e_max = (z0 - zr).cwiseAbs();
  // Leader: ė = −ζ̇_r(0) = −(0, 1, 0.05); followers start at rest behind a leader at rest.
  const Eigen::Vector3d e_lead = z0 - zr;
  Eigen::Vector3d r_max(std::fabs(0.4 * std::tanh(e_lead[0])), std::fabs(-1.0 + 0.4 * std::tanh(e_lead[1])),
                        std::fabs(-0.05 + 0.4 * std::tanh(e_lead[2])));
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d centre = zr + offsets[i] + slot_offsets[i];
    const Eigen::Vector3d e = centre + Eigen::Vector3d(std::cos(psi[i]), std::sin(psi[i]), 0) - (z0 + offsets[i]);
    e_max = e_max.cwiseMax(e.cwiseAbs());
    for (int k = 0; k < 3; ++k) r_max[k] = std::max(r_max[k], std::fabs(0.4 * std::tanh(e[k])));
  }
  for (int k = 0; k < 3; ++k) {
    CHECK(g.e0_max[k] == Approx(e_max[k]).epsilon(1e-12));
    CHECK(g.r0_max[k] == Approx(r_max[k]).epsilon(1e-12));
  }
  CHECK(g.e0_max[1] == Approx(7 + std::sin(2.0)));
  // O7's d̄ is the followers' bound of the disturbance part of F (35.87 N; the leader's
  // is theory §3's 15.80 N): tests/verification/disturbance_bound_test.cpp.
  CHECK(g.f_dist_bound == Approx(35.87).epsilon(1e-3));
}

TEST_CASE("O1 lemmas are PROVED with the known margins", "[verification][o1]") {
  const std::vector<Obligation> o1 = RunO1General(BnbOptions{});
  for (const auto& o : o1) CHECK(o.verdict == Verdict::kProved);
  // True margin of the robust lemma: 0.2785 − max y(1 − tanh y), by golden section.
  long double a = 0.5L, b = 0.8L;
  auto f = [](long double y) { return y * (1 - std::tanh(y)); };
  for (int i = 0; i < 200; ++i) {
    const long double m1 = a + (b - a) * 0.382L, m2 = a + (b - a) * 0.618L;
    (f(m1) < f(m2) ? a : b) = f(m1) < f(m2) ? m1 : m2;
  }
  const double true_margin = static_cast<double>(0.2785L - f(a));
  CHECK(true_margin == Approx(3.5457e-5).epsilon(1e-3));
  const Obligation& robust = Find(o1, "O1.robust");
  CHECK(robust.margin <= true_margin);
  CHECK(robust.margin >= 0.5 * true_margin);  // slack tightness 0.5
  CHECK(Find(o1, "O1.lncosh").margin == 0.0);  // tight at x = 0
  // The degenerate points are closed by the handlers, not left undecided.
  CHECK(Find(o1, "O1.lncosh").parts[0].result.tangent > 0);
  CHECK(Find(o1, "O1.xtanhx").parts[0].result.tangent > 0);

  SectorBox box{15.8, 2.8, "test"};
  for (const auto& o : RunO1Sectors(box, "", BnbOptions{})) {
    CHECK(o.verdict == Verdict::kProved);
    CHECK(o.parts[0].result.tangent >= 3);  // at 0 and at both ends
  }
}

TEST_CASE("O2 transformation facts are PROVED", "[verification][o2]") {
  const auto& in = DefaultInputs();
  const std::vector<Obligation> o2 = RunO2(in, in.groups[0], BnbOptions{});
  REQUIRE(o2.size() == 3);
  for (const auto& o : o2) {
    INFO(o.id);
    CHECK(o.verdict == Verdict::kProved);
  }
  CHECK(o2[0].margin > 0.0);  // det J >= its certified lower bound > 0
  // The exact facts (docs/theory.md §6.2): no tolerance, no box, an algebraic reduction.
  CHECK(o2[1].id == "O2.orthonormal");
  CHECK(o2[1].arithmetic == "exact algebra");
  CHECK(o2[1].parts.empty());
  CHECK_FALSE(o2[1].inputs.contains("tolerance"));
  CHECK(o2[2].id == "O2.M_bounds");
  CHECK_FALSE(o2[2].inputs.contains("relative_tolerance"));
  // Default vehicle: Lambda_M = diag(m11, m66/L^2, m55/L^2); m1, m2 enclose its min and max.
  const auto& p = in.groups[0].params;
  const double L = in.groups[0].gains.L;
  const double lam[3] = {p.m11, p.m66 / (L * L), p.m55 / (L * L)};
  const double m1 = std::min({lam[0], lam[1], lam[2]}), m2 = std::max({lam[0], lam[1], lam[2]});
  const auto& c = o2[2].claims;
  CHECK(c.at("m1")[0].get<double>() <= m1);
  CHECK(m1 <= c.at("m1")[1].get<double>());
  CHECK(c.at("m2")[0].get<double>() <= m2);
  CHECK(m2 <= c.at("m2")[1].get<double>());
  CHECK(o2[2].margin == c.at("m1")[0].get<double>());
  CHECK(o2[2].margin > 0.0);
}

using PolyMat = Eigen::Matrix<TrigPoly, 3, 3>;
/// T1 with the sign of one sine flipped (R_y(-theta) in one entry): not orthonormal.
PolyMat WrongT1(const TrigPoly& theta, const TrigPoly& psi) {
  const TrigPoly ct = math::cos(theta), st = math::sin(theta), cp = math::cos(psi), sp = math::sin(psi);
  PolyMat r;
  r << cp * ct, -sp, st * cp,
       sp * ct, cp, st * sp,
       st, TrigPoly(0.0), ct;  // should be -st
  return r;
}

TEST_CASE("the O2 identities are proved symbolically and a wrong T1 fails", "[verification][o2]") {
  const IdentityCheck orth = CheckRotationOrthonormal();
  CHECK(orth.holds);
  CHECK(orth.entries == 18);
  CHECK(orth.failure.empty());
  CHECK(CheckRotationDeterminant().holds);
  const IdentityCheck wrong = CheckOrthonormal(WrongT1);
  CHECK_FALSE(wrong.holds);
  CHECK_THAT(wrong.failure, Catch::Matchers::Contains("(T1^T T1 - I)(0,2)"));
  // The reduction itself: s^2 + c^2 - 1 is zero, s^2 - c^2 is not.
  const TrigPoly c = TrigPoly::Variable(0), s = TrigPoly::Variable(1);
  CHECK((s * s + c * c - TrigPoly(1.0)).Reduced().IsZero());
  CHECK((s * s - c * c).Reduced().ToString() == "1 - 2*ct*ct");
}

TEST_CASE("O3 matches the closed-form sup at the defaults and is REFUTED", "[verification][o3]") {
  const auto& in = DefaultInputs();
  const std::vector<Obligation> o3 = RunO3(in, in.groups[0], BnbOptions{});
  // θ_max = 1.4 exceeds atan(1/√2), so sup |τ_u| = √3 T, sup |τ_q| = √3 L T, sup |τ_r| = √2 L T.
  const double T = 40 + 80 + 200 * std::sqrt(11.0) + 60;  // 843.3 N (theory §4)
  const double B = 40 + 80 + 60, N = 200 * std::sqrt(11.0);
  const double expect[6] = {std::sqrt(3.0) * T, std::sqrt(3.0) * T, std::sqrt(2.0) * T,
                            std::sqrt(3.0) * B + N, std::sqrt(3.0) * B + N, std::sqrt(2.0) * B + N};
  const double limit[6] = {300, 150, 150, 300, 150, 150};
  CHECK(T == Approx(843.3).epsilon(1e-4));
  REQUIRE(o3.size() == 6);
  for (int i = 0; i < 6; ++i) {
    const Obligation& o = o3[static_cast<std::size_t>(i)];
    INFO(o.id);
    const double sup = o.claims.at("certified_sup").get<double>();
    CHECK(o.details.at("sup_certified").get<bool>());
    CHECK(sup >= expect[i]);
    CHECK(sup <= expect[i] * (1 + 1e-5));
    CHECK(o.claims.at("attained").get<double>() == Approx(expect[i]).epsilon(1e-9));
    CHECK(o.claims.at("attained_lower").get<double>() <= expect[i]);
    CHECK(o.verdict == (expect[i] > limit[i] ? Verdict::kRefuted : Verdict::kProved));
    CHECK(o.margin == Approx(limit[i] - o.claims.at("attained_lower").get<double>()));
    CHECK(o.details.at("crude_closed_form").get<double>() >= expect[i] * (1 - 1e-12));
  }
}

TEST_CASE("O4 at the defaults: c = 304.526 >= 16, INCONCLUSIVE", "[verification][o4]") {
  const auto& g = DefaultInputs().groups[0];
  const Obligation o = RunO4(g, false);
  CHECK(o.verdict == Verdict::kInconclusive);
  const double c = 0.5 * 0.01 * 200 * 200 + 0.5 * 0.01 * 30 * 30 + 0.5 * 0.05 * 60 * 60 + 0.8355 * 60 * 0.2;
  CHECK(o.claims.at("c")[0].get<double>() <= c);
  CHECK(o.claims.at("c")[1].get<double>() >= c);
  CHECK(o.claims.at("threshold")[0].get<double>() <= 16.0);
  CHECK(o.claims.at("criterion_c_below_threshold") == "false");
  CHECK(o.margin == Approx(16.0 - c).epsilon(1e-9));
  CHECK(o.inputs.at("disturbance_part_bound").get<double>() > 35.0);  // for A_rho (hypotheses_test)
}

TEST_CASE("O4 with the NN off: W = V = 0 declared, c, alpha and V_bar0 without weight terms",
          "[verification][o4]") {
  const Scenario sc = LoadScenarioFile(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  const VehicleGroup& on = in.groups.at(0);
  VehicleGroup off = on;
  off.gains.nn_enabled = false;
  const Obligation o_on = RunO4(on, false), o_off = RunO4(off, false);
  const VehicleControlConfig& g = on.gains;
  const double c = 0.5 * g.kappa_rho * g.rho_max * g.rho_max + 0.8355 * g.rho_max * g.epsilon;
  CHECK(o_off.claims.at("c")[0].get<double>() <= c);
  CHECK(o_off.claims.at("c")[1].get<double>() >= c);
  CHECK(o_off.claims.at("c")[1].get<double>() < o_on.claims.at("c")[0].get<double>());
  CHECK(o_off.claims.at("v_bar0")[1].get<double>() <
        o_on.claims.at("v_bar0")[0].get<double>() - 0.5 * g.w_max * g.w_max / g.gamma_w);
  // The robust term carries A_rho; the NN may be off: PROVED before the hypotheses are applied.
  REQUIRE(o_on.verdict == Verdict::kProved);
  CHECK(o_off.verdict == Verdict::kProved);
  CHECK(o_off.details.at("note").get<std::string>().find("W = V = 0 declared") != std::string::npos);
  for (int k = 0; k < 3; ++k) {
    CHECK(o_off.claims.at("e_inf")[k][1].get<double>() < o_on.claims.at("e_inf")[k][0].get<double>());
  }
  CHECK(CrossCheckO4InArb(o_off.inputs, o_off.claims).empty());
  // The claims are those of the NN-off law: stored with the NN on, the checker rejects them.
  json forged = o_off.inputs;
  forged["nn_enabled"] = true;
  CHECK_FALSE(CrossCheckO4InArb(forged, o_off.claims).empty());
  SECTION("without the robust term it is not PROVED") {
    VehicleGroup bare = on;
    bare.gains.robust_enabled = false;
    const Obligation o = RunO4(bare, false);
    CHECK(o.verdict == Verdict::kInconclusive);
    CHECK(o.details.at("note").get<std::string>().find("needs the robust term") != std::string::npos);
  }
}

TEST_CASE("O4's e_bound_window is the envelope's error bound at the adversary window's start, re-checked in Arb",
          "[verification][o4]") {
  const Scenario sc = LoadScenarioFile(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  // Without a window no claim.
  CHECK_FALSE(RunO4(in.groups.at(0), false).claims.contains("e_bound_window"));
  SetWindowStart(&in, 74.0);
  const Obligation o = RunO4(in.groups.at(0), false);
  REQUIRE(o.claims.contains("e_bound_window"));
  // The same number in double: V_env(t0) = V_bar e^{-alpha t0} + c/alpha (1 - e^{-alpha t0}),
  // e = arccosh(exp(V_env / min k_p)).
  const double v_bar = o.claims.at("v_bar").get<double>();
  const double alpha = o.claims.at("alpha")[0].get<double>(), c = o.claims.at("c")[1].get<double>();
  const double v_env = v_bar * std::exp(-alpha * 74.0) + c / alpha * (1.0 - std::exp(-alpha * 74.0));
  const double kp = in.groups.at(0).gains.kp.minCoeff();
  const double expect = std::acosh(std::exp(v_env / kp));
  const double lo = o.claims.at("e_bound_window")[0].get<double>(), hi = o.claims.at("e_bound_window")[1].get<double>();
  CHECK(lo <= hi);
  CHECK(hi == Approx(expect).epsilon(1e-6));
  // A later window start gives a smaller bound (the envelope decreases), never below the
  // envelope's limit's.
  SetWindowStart(&in, 300.0);
  const Obligation later = RunO4(in.groups.at(0), false);
  CHECK(later.claims.at("e_bound_window")[1].get<double>() < hi);
  CHECK(later.claims.at("e_bound_window")[1].get<double>() >= o.claims.at("e_inf_at_v_bar")[0][0].get<double>() * 0.999);
  CHECK(CrossCheckO4InArb(o.inputs, o.claims).empty());
  json narrowed = o.claims;
  narrowed["e_bound_window"][1] = lo * 0.5;
  narrowed["e_bound_window"][0] = lo * 0.5;
  CHECK_FALSE(CrossCheckO4InArb(o.inputs, narrowed).empty());
}

TEST_CASE("O7 level agrees with a dense sampling of the dV/dt >= 0 set", "[verification][o7]") {
  const auto& g = DefaultInputs().groups[0];
  const std::vector<Obligation> o7 = RunO7(g, BnbOptions{});
  REQUIRE(o7.size() == 1);  // equal gains on all axes
  const Obligation& o = o7[0];
  REQUIRE(o.verdict == Verdict::kProved);
  const double level = o.claims.at("m2").at("level").get<double>();
  const double m = 215.0, kp = 40, kd = 80, lam = 0.4, d = o.inputs.at("d_bar").get<double>();
  double worst = 0.0;  // max V_core over sampled points with sup_d dV/dt >= 0
  for (double e = -1.0; e <= 1.0; e += 1e-3) {
    for (double r = -0.5; r <= 0.5; r += 5e-4) {
      const double vdot = -kp * lam * std::pow(std::tanh(e), 2) - kd * r * std::tanh(r) + std::fabs(r) * d;
      if (vdot >= 0) worst = std::max(worst, 0.5 * m * r * r + kp * std::log(std::cosh(e)));
    }
  }
  CHECK(worst <= level);         // the certificate is not contradicted by sampling
  CHECK(worst >= 0.98 * level);  // and the bisection got close to the best level
  CHECK(o.claims.at("m2").at("error_bound").get<double>() ==
        Approx(std::acosh(std::exp(level / kp))).epsilon(1e-12));
  CHECK(o.claims.at("m1").at("level").get<double>() < level);  // lighter V_core, smaller level
  // d̄ = 35.9 N is below k_p + k_d tanh λ = 70.4 N: no divergence witness.
  CHECK(o.witness.is_null());
}

TEST_CASE("O2 and O7 enclose the decimal a scenario number stands for, not only its double", "[verification][o2][o7]") {
  // One enclosure policy (docs/theory.md §9.2): m11 = 50.1 has no exact double; every
  // bound that uses it must hold for the decimal 50.1 and for the double the simulator uses.
  VehicleGroup group = DefaultInputs().groups[0];
  group.params.m11 = 50.1;
  group.gains.L = 1.0;  // m66/L^2 and m55/L^2 are then exact, and m1 = m11 = 50.1
  REQUIRE(group.params.m11 < group.params.m66);
  REQUIRE(group.params.m11 < group.params.m55);
  const Interval decimal = Interval::FromDecimal("50.1");
  REQUIRE_FALSE(decimal.is_point());
  const json m1 = RunO2(DefaultInputs(), group, BnbOptions{})[2].claims.at("m1");
  CHECK(m1[0].get<double>() <= decimal.lower());
  CHECK(decimal.upper() <= m1[1].get<double>());
  CHECK(m1[0].get<double>() <= 50.1);
  CHECK(50.1 <= m1[1].get<double>());
  // O7 carries the scenario numbers its masses come from, so the checker encloses them too.
  const std::vector<Obligation> o7 = DescribeO7(group);
  REQUIRE_FALSE(o7.empty());
  const json& in = o7[0].inputs;
  CHECK(in.at("m11").get<double>() == 50.1);
  CHECK(in.at("L").get<double>() == 1.0);
  CHECK(in.at("mass_m1").get<double>() == 50.1);
}

}  // namespace obligations_test_file
}  // namespace verification
}  // namespace auvform

namespace auvform {
namespace verification {
namespace obligations_test_file {

TEST_CASE("O7 is REFUTED by a replayable divergence when d_bar > k_p + k_d tanh(lambda)", "[verification][o7]") {
  VehicleGroup g = DefaultInputs().groups[0];
  // 20 + 20 tanh 0.4 = 27.6 N < d_bar = 35.9 N < k_p + k_d = 40 N (so r settles at r*)
  g.gains.kp.setConstant(20.0);
  g.gains.kd.setConstant(20.0);
  const std::vector<Obligation> o7 = RunO7(g, BnbOptions{});
  REQUIRE(o7.size() == 1);
  const Obligation& o = o7[0];
  CHECK(o.verdict == Verdict::kRefuted);
  REQUIRE(!o.witness.is_null());
  const auto& replay = o.witness.at("replay");
  CHECK(replay.at("e_final").get<double>() > o.inputs.at("e_box").get<double>());
  // Independent replay of the constant-disturbance loop with explicit Euler at a finer step:
  // e keeps growing at about r* − λ with r* = artanh((d̄ − k_p)/k_d).
  const double d = o.inputs.at("d_bar").get<double>(), m = 215.0, lam = 0.4;
  double e = replay.at("e0").get<double>(), r = 0.0;
  for (int i = 0; i < 400000; ++i) {
    const double de = r - lam * std::tanh(e), dr = (-20 * std::tanh(e) - 20 * std::tanh(r) + d) / m;
    e += 0.0025 * de;
    r += 0.0025 * dr;
  }
  const double r_star = std::atanh((d - 20.0) / 20.0);
  CHECK(r == Approx(r_star).epsilon(1e-3));
  CHECK(e > 2 * o.inputs.at("e_box").get<double>());
  CHECK(o.details.at("divergence_threshold_kp_plus_kd_tanh_lambda").get<double>() == Approx(20 + 20 * std::tanh(0.4)));
}

}  // namespace obligations_test_file
}  // namespace verification
}  // namespace auvform
