// Determinism. The simulator is single-threaded: the same scenario and seed give
// bit-identical trajectory.csv across runs of the CLI (and a different seed a different
// one, so the seed is really used). Threads are used by the branch-and-bound of `verify`
// (BnbOptions::threads, 2 by default): every part of every obligation of the default
// scenario, rebuilt from its certificate entry as check-certificate does, is searched with
// 1 and with 2 threads under a box budget (not a wall-time one, which would make the
// amount of work depend on the machine) and must give the same tree, verdict, margin and
// witness bit for bit.
#include <catch2/catch.hpp>

#include <cmath>

#include "scenario/scenario.hpp"
#include "common/version.hpp"
#include "tests/reliability/reliability_support.hpp"
#include "verification/certificate.hpp"
#include "verification/recipes.hpp"

namespace auvform {
namespace determinism_test_file {

using test::RunAuvform;
using test::TempDir;

/// summary.json without the wall-clock time.
nlohmann::json SummaryWithoutTiming(const std::string& path) {
  nlohmann::json s = test::ReadJsonFile(path);
  s.erase("wall_time");
  return s;
}

TEST_CASE("same scenario and seed: bit-identical trajectory.csv across runs", "[reliability][determinism]") {
  TempDir dir;
  for (const char* out : {"a", "b", "c"}) {
    const std::string seed = std::string(out) == "c" ? " --seed 2" : "";
    const auto r = RunAuvform("simulate --out '" + (dir / out) + "'" + seed, dir);
    INFO(r.err);
    REQUIRE(r.exit_code == 0);
  }
  const std::string a = test::ReadText(dir / "a/trajectory.csv");
  REQUIRE(a.size() > 100000);
  CHECK(a == test::ReadText(dir / "b/trajectory.csv"));
  CHECK(SummaryWithoutTiming(dir / "a/summary.json") == SummaryWithoutTiming(dir / "b/summary.json"));
  CHECK(a != test::ReadText(dir / "c/trajectory.csv"));  // V̂(0) is drawn from the seed
}

/// The default scenario's certificate from a short verification (its inputs and claims
/// are what the parts are rebuilt from; the budget only shortens this run).
nlohmann::json DefaultCertificate() {
  const Scenario sc = LoadBuiltinScenario();
  const auto inputs = verification::MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  verification::VerifyOptions options;
  options.budget_seconds = 6.0;
  const verification::VerifyResult result = verification::RunAllObligations(inputs, options);
  return verification::MakeCertificate(result, {sc.name, sc.hash, AuvformVersion(), verification::UtcTimestamp()});
}

bool Bounded(const verification::Box& box) {
  for (const Interval& side : box) {
    if (!std::isfinite(side.lower()) || !std::isfinite(side.upper())) return false;
  }
  return true;
}

TEST_CASE("branch-and-bound of every obligation: 1 and 2 threads agree bit for bit",
          "[reliability][determinism]") {
  const nlohmann::json certificate = DefaultCertificate();
  verification::BnbOptions one, two;
  one.time_budget = two.time_budget = 1e9;  // only the box budget stops a search
  one.max_boxes = two.max_boxes = 6000;
  one.slack_tightness = two.slack_tightness = 0.5;
  one.progress_after = two.progress_after = 1e9;
  one.threads = 1;
  two.threads = 2;
  int searched = 0;
  for (const auto& obligation : certificate.at("obligations")) {
    const verification::Recipe* recipe = verification::FindRecipe(obligation.at("recipe").get<std::string>());
    REQUIRE(recipe != nullptr);
    for (const verification::PartSpec& spec : recipe->parts(obligation.at("inputs"), obligation.at("claims"))) {
      if (!Bounded(spec.domain)) continue;  // a tail: one evaluation, nothing to schedule
      INFO(obligation.at("id").get<std::string>() << " part " << spec.name);
      const verification::BnbResult a = verification::RunBranchAndBound(spec.domain, spec.predicate, one);
      const verification::BnbResult b = verification::RunBranchAndBound(spec.domain, spec.predicate, two);
      CHECK(a.tree == b.tree);
      CHECK(a.verdict == b.verdict);
      CHECK((a.margin == b.margin || (std::isnan(a.margin) && std::isnan(b.margin))));
      CHECK(a.witness.has_value() == b.witness.has_value());
      if (a.witness && b.witness) CHECK(a.witness->point == b.witness->point);
      CHECK(a.undecided_volume == b.undecided_volume);
      CHECK(a.evaluations == b.evaluations);
      searched += a.evaluations > 16 ? 1 : 0;  // levels of 16+ boxes run on the 2 threads
    }
  }
  CHECK(searched >= 10);
}

}  // namespace determinism_test_file
}  // namespace auvform
