/// @file
/// The checker's second arithmetic on the real predicates (docs/theory.md §9.7).
/// - On random sub-boxes of every part of every obligation of the default certificate,
///   Arb and Boost.Interval never contradict each other (one kTrue, the other kFalse).
///   Where Boost proves a box, Arb proves it too: its enclosures are inside Boost's.
/// - A Boost path with a deliberately mis-widened tanh (test-only) "proves" leaves that
///   the Arb path rejects.
/// - Every leaf of the default certificate is evaluated in Arb.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <string>

#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/obligations.hpp"
#include "verification/predicate_util.hpp"
#include "verification/recipes.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace arb_checker_test_file {

using nlohmann::json;

const json& Certificate() { return fixtures::DefaultCertificate(); }

/// A random box the search could produce: `depth` random halvings of the domain (finite
/// dimensions only; an infinite one, a tail, is kept whole).
Box RandomSubBox(const Box& domain, int depth, std::mt19937_64* rng) {
  Box b = domain;
  for (int i = 0; i < depth; ++i) {
    const int d = static_cast<int>((*rng)() % b.size());
    if (!std::isfinite(b[d].lower()) || !std::isfinite(b[d].upper())) continue;
    const double m = SplitPoint(b[d].lower(), b[d].upper());
    b[d] = (*rng)() % 2 == 0 ? Interval(b[d].lower(), m) : Interval(m, b[d].upper());
  }
  return b;
}

/// Mis-widened on purpose: libm's tanh at the ends, then moved up by 1e-6 relative, so
/// the "enclosure" misses the true value (test-only; never in production code).
Interval MisWidenedTanh(const Interval& x) {
  return Interval(std::tanh(x.lower()) * (1 + 1e-6), std::tanh(x.upper()) * (1 + 1e-6));
}

}  // namespace arb_checker_test_file

using namespace arb_checker_test_file;  // NOLINT(build/namespaces)

TEST_CASE("Arb and Boost agree on random boxes of every predicate", "[verification][arb]") {
  std::mt19937_64 rng(20261218);
  long boxes = 0, boost_true = 0;
  int predicates = 0;
  for (const json& ob : Certificate().at("obligations")) {
    const Recipe* recipe = FindRecipe(ob.at("recipe").get<std::string>());
    REQUIRE(recipe != nullptr);
    for (const PartSpec& spec : recipe->parts(ob.at("inputs"), ob.at("claims"))) {
      INFO(ob.at("id").get<std::string>() << " part " << spec.name);
      REQUIRE(spec.predicate.evaluate_arb);
      REQUIRE(static_cast<bool>(spec.predicate.tangent) == static_cast<bool>(spec.predicate.tangent_arb));
      ++predicates;
      for (int i = 0; i < 300; ++i) {
        const Box b = RandomSubBox(spec.domain, static_cast<int>(rng() % 24), &rng);
        const BoxVerdict boost = spec.predicate.evaluate(b);
        const BoxVerdict arb = spec.predicate.evaluate_arb(ToArb(b));
        ++boxes;
        INFO("box [" << b[0].lower() << ", " << b[0].upper() << "] ...; Boost " << boost.blocking
                     << ", Arb " << arb.blocking);
        CHECK_FALSE((boost.value == Tribool::kTrue && arb.value == Tribool::kFalse));
        CHECK_FALSE((boost.value == Tribool::kFalse && arb.value == Tribool::kTrue));
        if (boost.value == Tribool::kTrue) {
          ++boost_true;
          CHECK(arb.value == Tribool::kTrue);
          CHECK(arb.slack >= boost.slack);  // a tighter enclosure, a larger certified slack
        }
        if (spec.predicate.tangent) {
          const auto bt = spec.predicate.tangent(b);
          const auto at = spec.predicate.tangent_arb(ToArb(b));
          if (bt && bt->value == Tribool::kTrue) CHECK((at && at->value == Tribool::kTrue));
        }
      }
    }
  }
  CHECK(predicates >= 20);  // O1 (core and tails), O2.detJ, six O3, two O7 parts
  CHECK(boost_true > boxes / 10);
}

TEST_CASE("a mis-widened Boost tanh is caught by the Arb path", "[verification][arb]") {
  // O1.sector_r: r tanh r >= kappa r^2 on |r| <= r_bar, with equality at +-r_bar.
  const json in = {{"r_bar", 2.0}};
  const Recipe* recipe = FindRecipe("O1.sector_r");
  REQUIRE(recipe != nullptr);
  std::vector<PartSpec> specs = recipe->parts(in, json::object());
  REQUIRE(specs.size() == 1);
  Predicate faulty = specs[0].predicate;
  const Interval kappa = tanh(Interval(2.0)) / Interval(2.0);
  faulty.evaluate = [kappa](const Box& b) {  // the recipe's formula, tanh mis-widened
    const Interval u = abs(b[0]);
    const Interval s = u * MisWidenedTanh(u) - kappa * square(u);
    if (s.lower() >= 0.0) return BoxVerdict{Tribool::kTrue, s.lower(), {}};
    return BoxVerdict{s.upper() < 0.0 ? Tribool::kFalse : Tribool::kUnknown, s.lower(), "faulty"};
  };
  // The tangent argument stays for the box at 0; at +-r_bar the faulty evaluation must
  // decide the boxes itself.
  const auto tangent = specs[0].predicate.tangent;
  faulty.tangent = [tangent](const Box& b) -> std::optional<BoxVerdict> {
    if (!ContainsZero(b[0])) return std::nullopt;
    return tangent(b);
  };
  BnbOptions options;
  options.max_depth = 60;
  const BnbResult run = RunBranchAndBound(specs[0].domain, faulty, options);
  REQUIRE(run.verdict == Verdict::kProved);  // the faulty arithmetic "proves" every box
  for (const Leaf& leaf : run.leaves) {
    if (leaf.box[0].contains(2.0) || leaf.box[0].contains(-2.0)) CHECK(leaf.kind == LeafKind::kProved);
  }
  long rejected = 0, accepted = 0, rejected_at_ends = 0;
  for (const Leaf& leaf : run.leaves) {
    const LeafCheck c = CheckLeaf(faulty, leaf);
    REQUIRE(c.has_arb);
    CHECK(c.boost_ok);
    (c.arb_ok ? accepted : rejected) += 1;
    if (!c.arb_ok) {
      // Rejected leaves lie where the claim is tight, next to +-r_bar: there an honest
      // enclosure of a box that wide still reaches below 0.
      CHECK(std::fabs(std::fabs(leaf.box[0].mid()) - 2.0) < 1e-3);
      rejected_at_ends += leaf.box[0].contains(2.0) || leaf.box[0].contains(-2.0);
    }
  }
  CHECK(rejected_at_ends == 2);  // the leaves holding -r_bar and +r_bar
  CHECK(accepted > 0);   // the rest is true, and Arb says so
  // Without the fault the same boxes need the tangent argument at +-r_bar, in both.
  const BnbResult honest = RunBranchAndBound(specs[0].domain, specs[0].predicate, options);
  REQUIRE(honest.verdict == Verdict::kProved);
  CHECK(honest.tangent >= 2);
  for (const Leaf& leaf : honest.leaves) CHECK(CheckLeaf(specs[0].predicate, leaf).arb_ok);
}

TEST_CASE("check-certificate evaluates every leaf in both arithmetics", "[verification][arb]") {
  const CheckReport report = CheckCertificate(Certificate());
  REQUIRE(report.Accepted());
  long leaves = 0;
  for (const json& ob : Certificate().at("obligations")) {
    for (const json& p : ob.at("parts")) {
      const std::string tree = p.at("tree");
      for (char c : tree) leaves += c == 'T' || c == 'H' || c == 'F' || c == 'U';  // U leaves too
    }
  }
  CHECK(leaves > 10000);
  CHECK(report.boost_leaves == leaves);
  CHECK(report.arb_leaves == leaves);
}

TEST_CASE("O4's certified numbers are re-evaluated in Arb at the stored levels", "[verification][arb][o4]") {
  const Scenario sc = LoadScenarioFile(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  const Obligation o4 = RunO4(in.groups.at(0), false);
  REQUIRE(o4.claims.value("level_certified", false));
  CHECK(CrossCheckO4InArb(o4.inputs, o4.claims).empty());
  auto problems_with = [&](const std::function<void(json&)>& edit) {
    json claims = o4.claims;
    edit(claims);
    const std::vector<std::string> p = CrossCheckO4InArb(o4.inputs, claims);
    return p.empty() ? std::string() : p.front();
  };
  // A claim narrower than Arb's enclosure (what a mis-rounded Boost path would store).
  CHECK_THAT(problems_with([](json& c) { c["alpha_star"][0] = c["alpha_star"][1]; }),
             Catch::Matchers::Contains("claim 'alpha_star'") && Catch::Matchers::Contains("Arb's enclosure"));
  CHECK_THAT(problems_with([](json& c) { c["e_inf"][1][1] = c["e_inf"][1][0]; }),
             Catch::Matchers::Contains("claim 'e_inf[1]'"));
  CHECK_THAT(problems_with([](json& c) { c["c"][1] = c["c"][0]; }), Catch::Matchers::Contains("claim 'c'"));
  // A level at which c <= alpha(V) V does not hold (the root is about 273 J).
  CHECK_THAT(problems_with([](json& c) { c["v_bar_star"] = 100.0; }),
             Catch::Matchers::Contains("Arb does not confirm"));
  // The default's criterion fails (c = 304.5 > 16): a claim that it holds is refused.
  const Obligation def = RunO4(fixtures::DefaultInputs().groups.at(0), false);
  json forged = def.claims;
  forged["criterion_c_below_threshold"] = "true";
  const std::vector<std::string> p = CrossCheckO4InArb(def.inputs, forged);
  REQUIRE_FALSE(p.empty());
  CHECK_THAT(p.front(), Catch::Matchers::Contains("criterion"));
}

}  // namespace verification
}  // namespace auvform
