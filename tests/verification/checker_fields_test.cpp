/// @file
/// Every stored field of an accepted certificate is the one verify writes (docs/theory.md
/// §6.8), on the default scenario's real certificate:
/// - an extra or edited claim, detail or witness key, leaf slack, part verdict, count,
///   evaluation count, undecided volume, blocking entry, depth, and the top-level format
///   version, note, widening and rounding mode are each rejected with a line naming them;
/// - an undecided (U) leaf is re-evaluated in both arithmetics: a proved leaf turned U is
///   accepted only as a leaf verify left unevaluated, with the weaker verdict it leads to,
///   and a U leaf where the claim certainly fails (a hidden refutation) is rejected;
/// - O4's v_e0_upper from a log1p 1e-3 too small in Boost.Interval is rejected by Arb.

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/obligations.hpp"
#include "verification/recipes.hpp"
#include "verification/split_tree.hpp"
#include "tests/verification/libm_fault.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace checker_fields_test_file {

using nlohmann::json;

using fixtures::Entry;

/// A certificate holding only O1.robust, as verify writes it (checked unbound; cheaper
/// than the whole default certificate).
json RobustOnly() {
  VerifyResult result;
  for (Obligation& o : RunO1General(BnbOptions{})) {
    if (o.id == "O1.robust") result.obligations.push_back(std::move(o));
  }
  REQUIRE(result.obligations.size() == 1);
  return MakeCertificate(result, {"paper_default", "hash", "test", UtcTimestamp(), ""});
}

bool Names(const CheckReport& report, const std::string& text) {
  for (const auto& p : report.problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  return false;
}

/// The index in `tree` of the letter of leaf `leaf` (leaves are the letters, in order).
std::size_t LetterOf(const std::string& tree, std::size_t leaf) {
  std::size_t seen = 0;
  for (std::size_t i = 0; i < tree.size(); ++i) {
    if (std::string("THFU").find(tree[i]) == std::string::npos) continue;
    if (seen++ == leaf) return i;
  }
  throw std::runtime_error("no such leaf");
}

/// Marks leaf `leaf` of `part` undecided in its tree and box list.
void MakeUndecided(json& part, std::size_t leaf) {
  std::string tree = part.at("tree");
  tree[LetterOf(tree, leaf)] = 'U';
  part["tree"] = tree;
  part["boxes"][leaf]["kind"] = "U";
}


TEST_CASE("an extra or edited field anywhere in a real certificate is named", "[verification][certificate][fields]") {
  // One edit per obligation (or at the top level), all in one copy, checked bound to the
  // scenario once: each must give its own line.
  const std::vector<std::pair<std::function<void(json&)>, std::string>> edits = {
      {[](json& c) { Entry(c, "O2.detJ")["claims"]["det_J_lower_bound"] = 1000; },
       "O2.detJ: its claims.det_J_lower_bound is 1000 where the re-check derives absent"},
      {[](json& c) { Entry(c, "O2.M_bounds")["claims"]["m3"] = json::array({1.0, 2.0}); },
       "O2.M_bounds: its claims.m3 is [1.0,2.0]"},
      {[](json& c) { Entry(c, "O3.tau_r")["claims"]["sup"] = 1.0; }, "O3.tau_r: its claims.sup is 1.0"},
      {[](json& c) { Entry(c, "O7.core")["claims"]["m2"]["proof"] = 1; }, "O7.core: its claims.m2.proof is 1"},
      {[](json& c) { Entry(c, "O4.ultimate_bound")["details"]["proof"] = "trust me"; },
       "O4.ultimate_bound: its details.proof is \"trust me\""},
      {[](json& c) { Entry(c, "O3.tau_q")["details"]["tightness"] = 0.5; }, "O3.tau_q: its details.tightness is 0.5"},
      {[](json& c) { Entry(c, "O1.xtanhx")["details"]["note"] = "margin 1"; }, "O1.xtanhx: its details.note"},
      {[](json& c) { Entry(c, "O1.frobenius")["details"]["x"] = 1; }, "O1.frobenius: its details.x is 1"},
      {[](json& c) { Entry(c, "O3.tau_u")["witness"]["note"] = "hello"; }, "O3.tau_u: its witness.note"},
      {[](json& c) { Entry(c, "O2.orthonormal")["witness"] = {{"point", {0.0}}}; }, "O2.orthonormal: its witness is"},
      {[](json& c) {
         auto& b = Entry(c, "O1.robust")["parts"][0]["boxes"][3];
         b["slack"] = b.at("slack").get<double>() + 1.0;
       },
       "O1.robust: part 'core': leaf 3 (T): slack "},
      {[](json& c) { Entry(c, "O1.lncosh")["parts"][0]["verdict"] = "INCONCLUSIVE"; },
       "O1.lncosh: part 'core': part verdict INCONCLUSIVE but its leaves give PROVED"},
      {[](json& c) { Entry(c, "O1.sector_e")["parts"][0]["counts"]["proved"] = 7; },
       "O1.sector_e: part 'sector': counts.proved is 7 but the leaves give 6"},
      {[](json& c) { Entry(c, "O1.sector_r")["parts"][0]["counts"]["evaluations"] = 1000; },
       "O1.sector_r: part 'sector': counts.evaluations is 1000 but the tree needs 23"},
      {[](json& c) { Entry(c, "O3.joint_r")["parts"][0]["undecided_volume"] = 0.5; },
       "O3.joint_r: part 'attitude': undecided_volume is 0.5 but the undecided leaves give 0.0"},
      {[](json& c) { Entry(c, "O3.joint_q")["parts"][0]["blocking"] = {{"term", "x"}, {"box", {{0, 1}}}}; },
       "O3.joint_q: part 'attitude': a blocking entry, but no leaf is undecided"},
      {[](json& c) { Entry(c, "O3.joint_u")["counts"]["depth"] = 99; }, "O3.joint_u: counts.depth is 99"},
      {[](json& c) { c["format_version"] = 2; }, "top level: its format_version is 2 where the re-check derives 1"},
      {[](json& c) { c["note"] = "all proved"; }, "top level: its note is \"all proved\""},
      {[](json& c) { c["arithmetic"]["transcendental_widening_ulps"] = 0; },
       "top level: its arithmetic.transcendental_widening_ulps is 0 where the re-check derives 4"},
      {[](json& c) { Entry(c, "O7.core")["details"]["d_bar_source"] = "docs/theory.md §3 bound of |F_dist,k|"; },
       "O7.core: details.d_bar_source is"},
  };
  json cert = fixtures::DefaultCertificate();
  for (const auto& edit : edits) edit.first(cert);
  const CheckReport report = CheckCertificate(cert, &fixtures::DefaultInputs());
  INFO("problems: " << json(report.problems).dump(1));
  CHECK_FALSE(report.Accepted());
  for (const auto& edit : edits) {
    INFO("expected: " << edit.second);
    CHECK(Names(report, edit.second));
  }
  // Not vouched for: only timings, provenance, the search's choices and O7's bisection
  // history (the untouched certificate is accepted: certificate_test.cpp).
  const std::set<std::string> not_vouched = {
      "O7.core: details.bisection (a record of verify's search)",
      "O8.invariant_box: details.candidates (a record of verify's search)",
      "provenance: auvform_version, created and libraries (which build wrote the file)",
      "search choices: each split tree, O3's certified_sup and O7's levels are checked as proofs, not as the ones "
      "verify's search picks (the checker runs no branch and bound)",
      "timings: total_seconds and every obligation's and part's seconds"};
  CHECK(report.not_vouched == not_vouched);
  // The rounding mode (one difference per field is named: a copy of its own).
  json mode = RobustOnly();
  mode["arithmetic"]["rounding_mode_outside_interval_ops"] = "upward";
  CHECK(Names(CheckCertificate(mode), "top level: its arithmetic.rounding_mode_outside_interval_ops is \"upward\" "
                                      "where the re-check derives \"to nearest\""));
}

TEST_CASE("a proved leaf stored undecided is accepted only as verify's unevaluated leaf, with the weaker verdict",
          "[verification][certificate][fields][undecided]") {
  json cert = RobustOnly();
  json& o = cert["obligations"][0];
  json& part = o["parts"][0];
  REQUIRE(o.at("verdict") == "PROVED");
  MakeUndecided(part, 0);
  const CheckReport flipped = CheckCertificate(cert);
  INFO("flipped: " << json(flipped.problems).dump(1));
  CHECK(Names(flipped, "O1.robust: part 'core': leaf 0 (U) is proved in Boost.Interval, so verify left it "
                       "unevaluated, but its slack is "));
  const long evaluations = part.at("counts").at("evaluations").get<long>();
  CHECK(Names(flipped, "O1.robust: part 'core': counts.evaluations is " + std::to_string(evaluations) +
                           " but the tree needs " + std::to_string(evaluations - 1)));
  // The whole record of a leaf the budget left pending, and the weaker verdict: accepted.
  const Box box = BoxFrom(part.at("boxes")[0].at("box"));
  part["boxes"][0]["slack"] = 0.0;
  part["counts"]["proved"] = part.at("counts").at("proved").get<long>() - 1;
  part["counts"]["undecided"] = 1;
  part["counts"]["evaluations"] = part.at("counts").at("evaluations").get<long>() - 1;
  part["undecided_volume"] = Volume(box);
  part["blocking"] = {{"term", "not evaluated (budget)"}, {"box", BoxJson(box)}};
  part["verdict"] = "INCONCLUSIVE";
  double part_margin = std::numeric_limits<double>::infinity();
  for (const json& b : part.at("boxes")) {
    if (b.at("kind") == "T" || b.at("kind") == "H") part_margin = std::min(part_margin, b.at("slack").get<double>());
  }
  part["margin"] = part_margin;
  double margin = part_margin;
  for (const json& p : o.at("parts")) margin = std::min(margin, NumberFrom(p.at("margin")));
  o["margin"] = margin;
  o["verdict"] = "INCONCLUSIVE";
  o["verdict_text"] = "INCONCLUSIVE";
  cert["summary"] = {{"PROVED", 0}, {"REFUTED", 0}, {"INCONCLUSIVE", 1}};
  const CheckReport weaker = CheckCertificate(cert);
  INFO("weaker: " << json(weaker.problems).dump(1));
  CHECK(weaker.Accepted());
  CHECK(weaker.undecided_leaves == 1);
  // Kept PROVED, the same file is rejected.
  o["verdict"] = "PROVED";
  o["verdict_text"] = "PROVED";
  CHECK(Names(CheckCertificate(cert), "O1.robust: verdict PROVED but the re-check gives INCONCLUSIVE"));
}

TEST_CASE("an undecided leaf where the claim certainly fails hides a refutation and is rejected",
          "[verification][certificate][fields][undecided]") {
  // O1.robust with its constant 0.2785 lowered to 0.2: the leaves near |y| = 1.2 now fail in
  // Boost.Interval; stored undecided, they would hide that.
  json cert = RobustOnly();
  json& o = cert["obligations"][0];
  o["inputs"]["constant"] = "0.2";
  const std::vector<PartSpec> specs = FindRecipe(o.at("recipe"))->parts(o.at("inputs"), o.at("claims"));
  json& part = o["parts"][0];
  const std::vector<Leaf> leaves = ReplayTree(specs[0].domain, part.at("tree"));
  long hidden = 0;
  for (std::size_t i = 0; i < leaves.size(); ++i) {
    if (specs[0].predicate.evaluate(leaves[i].box).value == Tribool::kFalse) {
      MakeUndecided(part, i);
      ++hidden;
    }
  }
  REQUIRE(hidden > 0);
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump(1));
  CHECK_FALSE(report.Accepted());
  CHECK(Names(report, ") is certainly violated in Boost.Interval ("));
  CHECK(Names(report, "an undecided leaf may not hide a refutation"));
}

TEST_CASE("O4's v_e0_upper from a log1p 1e-3 too small is rejected by Arb", "[verification][certificate][arb]") {
  const Scenario sc = LoadBuiltinScenario();
  const double theta_max = sc.integrator.theta_max;
  const VerificationInputs honest = MakeVerificationInputs(sc.fleet, sc.formation, theta_max);
  CHECK(honest.groups.at(0).v_e0_max >= honest.groups.at(0).v_e0_max_arb);
  // The derived inputs are checked before the obligations: a certificate without any will do.
  const json cert = {{"format", "auvform-certificate"}, {"obligations", json::array()}};
  CHECK_FALSE(Names(CheckCertificate(cert, &honest), "v_e0_upper"));
  test::ScopedLibmFault fault("log1p", std::nullopt, 1 - 1e-3);
  const VerificationInputs faulty = MakeVerificationInputs(sc.fleet, sc.formation, theta_max);
  REQUIRE(faulty.groups.at(0).v_e0_max < honest.groups.at(0).v_e0_max);
  const CheckReport report = CheckCertificate(cert, &faulty);
  INFO(json(report.problems).dump(1));
  CHECK(Names(report, "scenario: O4's v_e0_upper "));
  CHECK(Names(report, "(V_e(0) in Boost.Interval) is below Arb's upper end"));
}

}  // namespace checker_fields_test_file
}  // namespace verification
}  // namespace auvform
