/// @file
/// O8 (docs/theory.md §6.10): the internal-dynamics field against the plant's own derivative,
/// the face check (a box with an outward face is not PROVED and names that face), a mild case
/// that is PROVED, the default scenario's O8 and A0, and the checker's view of forged claims.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "verification/inputs.hpp"

#include "model/auv_dynamics.hpp"
#include "verification/certificate.hpp"
#include "verification/hypotheses.hpp"
#include "verification/internal_dynamics.hpp"
#include "verification/obligations_o8.hpp"
#include "verification/results.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace o8_test_file {

using nlohmann::json;
using Catch::Matchers::Contains;

TEST_CASE("the internal field is the plant's derivative when u, q, r follow from g", "[verification][o8]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  AuvParams<double> p;
  p.d22q = 12.0;
  p.d33q = 7.0;
  const double L = 1.3;
  for (int trial = 0; trial < 200; ++trial) {
    PlantState<double> s;
    for (int k = 0; k < kPlantSize; ++k) s[k] = 2.0 * unit(rng);
    s[plant::kTheta] = 1.2 * unit(rng);
    s[plant::kPsi] = 3.0 * unit(rng);
    const double chi = 3.0 * unit(rng), chi_dot = 0.2 * unit(rng);
    DisturbanceVec<double> tau_w;
    for (int k = 0; k < 5; ++k) tau_w[k] = 10.0 * unit(rng);
    const Torque<double> tau(50.0 * unit(rng), 20.0 * unit(rng), 20.0 * unit(rng));
    const PlantState<double> ds = CalcPlantDerivative(p, s, tau, tau_w);
    // ζ̇ in the earth frame, then in the path frame of heading χ.
    const Vec3<double> zeta_dot = CalcOutputVelocity(CalcRotationT1(s[plant::kTheta], s[plant::kPsi]), s, L);
    const Vec3<double> path = CalcRotationT1(0.0, chi).transpose() * zeta_dot;
    const InternalState<double> x{s[plant::kTheta], s[plant::kPsi] - chi, s[plant::kV], s[plant::kW]};
    const InternalState<double> f =
        CalcInternalDerivative(p, L, x, InternalDrive<double>{path[0], path[1], path[2], chi_dot, tau_w[1], tau_w[2]});
    INFO("trial " << trial);
    CHECK(f[internal::kTheta] == Approx(ds[plant::kTheta]).margin(1e-9));
    CHECK(f[internal::kBeta] == Approx(ds[plant::kPsi] - chi_dot).margin(1e-9));
    CHECK(f[internal::kV] == Approx(ds[plant::kV]).margin(1e-9));
    CHECK(f[internal::kW] == Approx(ds[plant::kW]).margin(1e-9));
    // The interval field encloses the double one.
    const AuvParams<Interval> pi = p.Cast<Interval>();
    const InternalState<Interval> xi{Interval(x[0]), Interval(x[1]), Interval(x[2]), Interval(x[3])};
    const InternalState<Interval> fi = CalcInternalDerivative(
        pi, Interval(L), xi,
        InternalDrive<Interval>{Interval(path[0]), Interval(path[1]), Interval(path[2]), Interval(chi_dot),
                                Interval(tau_w[1]), Interval(tau_w[2])});
    for (std::size_t k = 0; k < 4; ++k) CHECK((fi[k].lower() <= f[k] && f[k] <= fi[k].upper()));
  }
}

Obligation O8Of(const O8Inputs& in) {
  Obligation o;
  o.id = recipe::kO8InvariantBox;
  o.recipe = recipe::kO8InvariantBox;
  o.inputs = in.ToJson();
  return o;
}

BnbOptions TestOptions() {
  BnbOptions opt;
  opt.max_boxes = 20'000;
  opt.threads = 1;
  return opt;
}

/// O8 of the mild case, searched once.
const Obligation& MildO8() {
  static const Obligation o = [] {
    Obligation out = O8Of(fixtures::MildO8Inputs());
    SearchO8(TestOptions(), &out);
    return out;
  }();
  return o;
}

TEST_CASE("O8 proves an invariant box on the mild case, and the checker accepts it", "[verification][o8]") {
  const Obligation& o = MildO8();
  INFO(o.details.dump());
  REQUIRE(o.verdict == Verdict::kProved);
  CHECK(o.margin > 0.0);
  const O8Claims c = O8Claims::FromJson(o.claims);
  CHECK(c.initial_inside);
  CHECK(c.theta_inside);
  CHECK_FALSE(c.blocking);
  CHECK(c.faces.size() == 8);
  VerifyResult result;
  result.obligations.push_back(o);
  json cert = MakeCertificate(result, {"mild", "0", "test", UtcTimestamp(), ""});
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK(report.Accepted());
  SECTION("a forged box is rejected") {
    cert["obligations"][0]["claims"]["box"][2][1] = 5.0;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged face is rejected") {
    cert["obligations"][0]["claims"]["faces"][3]["inward"] = false;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a box not holding the initial set is not PROVED") {
    cert["obligations"][0]["claims"]["initial_inside"] = false;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
}

/// The mild case's proved box with its v side cut to its lowest tenth: the disturbance and
/// the coupling push v above that new upper face somewhere on it, so the field points outward
/// there, while the other faces (theta's and w's do not see v; beta's see a narrower v range)
/// stay inward.
std::array<std::array<double, 2>, 4> BlockedBox() {
  std::array<std::array<double, 2>, 4> box = O8Claims::FromJson(MildO8().claims).box;
  box[2][1] = box[2][0] + 0.1 * (box[2][1] - box[2][0]);
  return box;
}

TEST_CASE("a box with an outward face is not PROVED and names that face", "[verification][o8]") {
  REQUIRE(MildO8().verdict == Verdict::kProved);
  const std::array<std::array<double, 2>, 4> box = BlockedBox();
  Obligation o = O8Of(fixtures::MildO8Inputs());
  CheckO8Box(box, TestOptions(), &o);
  o.details["candidates"] = json::array();  // the search's history, which verify adds
  CHECK(o.verdict != Verdict::kProved);
  const O8Claims c = O8Claims::FromJson(o.claims);
  REQUIRE(c.blocking);
  CHECK(c.blocking->face == "v_hi");
  CHECK(c.blocking->confirmed);
  CHECK(c.blocking->field > 0.0);  // outward on an upper face
  CHECK(c.blocking->point[2] == box[2][1]);
  CHECK(o.margin < 0.0);
  VerifyResult result;
  result.obligations.push_back(o);
  json cert = MakeCertificate(result, {"outward", "0", "test", UtcTimestamp(), ""});
  CHECK(CheckCertificate(cert).Accepted());
  SECTION("a forged PROVED is rejected") {
    cert["obligations"][0]["verdict"] = "PROVED";
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged blocking point is rejected") {
    cert["obligations"][0]["claims"]["blocking"]["point"][0] = box[0][1] + 1.0;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
}

TEST_CASE("followers linked to the reference inside their group are covered, with e_dot counted per link",
          "[verification][o8]") {
  // The default: one group, the leader on the reference and three followers of it with
  // earth-frame offsets.
  const VehicleGroup& g = fixtures::DefaultInputs().groups.at(0);
  CHECK(g.internal.followers == 0);
  CHECK(g.internal.follower_depth == 1);
  REQUIRE(g.internal.initial.size() == 4);
  // follower3 starts at psi = -0.5 rad, the reference heads along +y at t = 0.
  CHECK(g.internal.initial[3][1] == Approx(-0.5 - M_PI / 2));
  // With e_dot bounded, one link doubles its range in the drive.
  O8Inputs one = fixtures::MildO8Inputs(), two = fixtures::MildO8Inputs();
  two.follower_depth = 1;
  const Box d1 = O8FaceDomain(one, O8Claims::FromJson(MildO8().claims).box, 0);
  const Box d2 = O8FaceDomain(two, O8Claims::FromJson(MildO8().claims).box, 0);
  CHECK(d2[5].upper() == Approx(2.0 * d1[5].upper()));
  CHECK(d2[6].upper() == Approx(2.0 * d1[6].upper()));
  // A follower whose leader is in another group is not covered.
  VerificationInputs split;
  split.groups.push_back(g);
  split.groups[0].vehicles = {1, 2, 3};
  split.groups[0].internal.initial.clear();
  split.groups[0].internal.followers = 0;
  split.groups[0].internal.follower_depth = 0;
  FinishInternalInputs(&split);
  CHECK(split.groups[0].internal.followers == 3);
  CHECK(split.groups[0].internal.initial.empty());
}

TEST_CASE("the drive's e_dot range is the joint bound of the level set where smaller, and holds on it",
          "[verification][o8]") {
  // The mild case: e_bar = r_bar = 0.02, lambda = 0.4. Per axis |e_dot_k| <= r_bar + lambda
  // tanh e_bar (0.028 m/s), so (e_dot_x, e_dot_y) within sqrt(2) of that (0.0396 m/s); jointly
  // |e_dot| <= sqrt(r_bar^2 + 2 lambda^2 ln cosh e_bar) (0.0215 m/s), which bounds every part.
  const O8Inputs in = fixtures::MildO8Inputs();
  const double eb = *in.e_bar, rb = *in.r_bar, lam = in.lambda[0];
  const double per_axis = rb + lam * std::tanh(eb);
  const double joint = std::sqrt(rb * rb + 2.0 * lam * lam * std::log(std::cosh(eb)));
  REQUIRE(joint < per_axis);
  const Box d = O8FaceDomain(in, O8Claims::FromJson(MildO8().claims).box, 0);
  CHECK(d[4].lower() == Approx(1.0 - joint).epsilon(1e-12));  // along: V_h - rho
  CHECK(d[5].upper() == Approx(joint).epsilon(1e-12));        // across
  CHECK(d[6].upper() == Approx(joint).epsilon(1e-12));        // down: climb 0 + e_dot_z
  CHECK(d[5].upper() >= joint);
  // Points of the level set {V_e <= V_bar}, written with 2 V_bar / m1 = r_bar^2 and
  // V_bar / k_p = ln cosh e_bar: |r|^2 / r_bar^2 + sum ln cosh e_k / ln cosh e_bar <= 1. Their
  // e_dot = r - lambda tanh e stays in the ranges, and comes within 2 % of the joint bound
  // (so a bound 10 % smaller would be caught).
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double largest = 0.0;
  long outside = 0, inside_level_set = 0;
  for (int n = 0; n < 200000; ++n) {
    double r[3], e[3], used = 0.0;
    for (int k = 0; k < 3; ++k) {
      r[k] = rb * unit(rng);
      e[k] = eb * unit(rng);
      used += r[k] * r[k] / (rb * rb) + std::log(std::cosh(e[k])) / std::log(std::cosh(eb));
    }
    if (used > 1.0) continue;
    double ed[3];
    for (int k = 0; k < 3; ++k) ed[k] = r[k] - lam * std::tanh(e[k]);
    ++inside_level_set;
    outside += std::hypot(ed[0], ed[1]) > d[5].upper() || std::fabs(ed[2]) > d[6].upper();
    largest = std::max(largest, std::sqrt(ed[0] * ed[0] + ed[1] * ed[1] + ed[2] * ed[2]));
  }
  CHECK(inside_level_set > 1000);
  CHECK(outside == 0);
  CHECK(largest <= joint);
  CHECK(largest >= 0.98 * joint);
}

TEST_CASE("O8 on the default scenario is not PROVED, and O4's A0 says why", "[verification][o8]") {
  const json& cert = fixtures::DefaultCertificate();
  const json* o8 = nullptr;
  const json* o4 = nullptr;
  for (const json& ob : cert.at("obligations")) {
    if (ob.at("id") == recipe::kO8InvariantBox) o8 = &ob;
    if (ob.at("id") == recipe::kO4UltimateBound) o4 = &ob;
    if (ob.at("id") == recipe::kO4UltimateBound) CHECK(o8 != nullptr);  // O8 comes first
  }
  REQUIRE(o8 != nullptr);
  REQUIRE(o4 != nullptr);
  CHECK(o8->at("verdict") == "INCONCLUSIVE");
  const std::string reason = O8Reason(o8->at("inputs"), o8->at("claims"));
  CHECK_FALSE(reason.empty());
  for (const json& h : o4->at("hypotheses")) {
    if (h.at("name") != "A0") continue;
    CHECK(h.at("status") == "INCONCLUSIVE");
    CHECK_THAT(h.at("evidence").get<std::string>(), Contains("O8.invariant_box") && Contains(reason));
  }
}

TEST_CASE("O4's A0 is PROVED by a PROVED O8 of its group and carries an INCONCLUSIVE O8's reason",
          "[verification][o8]") {
  const json& cert = fixtures::DefaultCertificate();
  const json* o4 = nullptr;
  for (const json& ob : cert.at("obligations")) {
    if (ob.at("id") == recipe::kO4UltimateBound) o4 = &ob;
  }
  REQUIRE(o4 != nullptr);
  auto a0 = [&](const EarlierObligations& earlier) {
    for (const Hypothesis& h : DeriveHypotheses(o4->at("recipe"), o4->at("id"), o4->at("inputs"), o4->at("claims"),
                                                earlier)) {
      if (h.name == "A0") return h;
    }
    FAIL("no A0");
    return Hypothesis{};
  };
  const Obligation& mild = MildO8();
  EarlierObligations earlier;
  earlier[recipe::kO8InvariantBox] = {Verdict::kProved, mild.inputs, mild.claims};
  CHECK(a0(earlier).status == HypothesisStatus::kProved);
  CHECK(a0(earlier).evidence == "by O8.invariant_box");
  earlier[recipe::kO8InvariantBox] = {Verdict::kRefuted, mild.inputs, mild.claims};
  CHECK(a0(earlier).status == HypothesisStatus::kRefuted);
  Obligation blocked = O8Of(fixtures::MildO8Inputs());
  CheckO8Box(BlockedBox(), TestOptions(), &blocked);
  earlier[recipe::kO8InvariantBox] = {blocked.verdict, blocked.inputs, blocked.claims};
  CHECK(a0(earlier).status == HypothesisStatus::kInconclusive);
  CHECK_THAT(a0(earlier).evidence, Contains("blocking face v_hi"));
  CHECK(a0(EarlierObligations{}).status == HypothesisStatus::kInconclusive);
}

}  // namespace o8_test_file
}  // namespace verification
}  // namespace auvform
