/// @file
/// A REFUTED is re-checked like a PROVED (docs/theory.md §6.8), on real certificates:
/// - a witness outside its part's domain refutes nothing and is rejected;
/// - a witness that a wrong libm tanh "confirms" in Boost.Interval is rejected by Arb;
/// - O3's attained attitude must be the maximum verify's search finds (semi_global: a
///   lower attitude from a smaller envelope would hide the REFUTED O3.tau_u);
/// - O7's error bound computed with a log1p 1e-9 too small, in verify and the checker
///   alike, is rejected by Arb;
/// - a derived input (d_F, with a rotating offset) from a cos 1e-3 too large is rejected
///   by Arb.

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "lyapunov/constants.hpp"
#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/obligations.hpp"
#include "verification/recipes.hpp"
#include "verification/results.hpp"
#include "tests/verification/libm_fault.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace refutation_test_file {

using nlohmann::json;

json& Entry(json& cert, const std::string& id) {
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == id) return o;
  }
  throw std::runtime_error("no obligation " + id);
}

/// The default certificate's O1.sector_e alone, REFUTED by `witness` (checked unbound:
/// the other obligations do not depend on it but O4, through its hypotheses).
json WithSectorWitness(const json& witness) {
  json o = Entry(const_cast<json&>(fixtures::DefaultCertificate()), "O1.sector_e");
  REQUIRE(o.at("verdict") == "PROVED");
  o["witness"] = witness;
  o["verdict"] = "REFUTED";
  o["verdict_text"] = "REFUTED";
  json cert = fixtures::DefaultCertificate();
  cert["obligations"] = json::array({o});
  return cert;
}

PartSpec SectorPart(const json& cert) {
  const json& o = Entry(const_cast<json&>(cert), "O1.sector_e");
  const std::vector<PartSpec> specs = FindRecipe(o.at("recipe"))->parts(o.at("inputs"), o.at("claims"));
  REQUIRE(specs.size() == 1);
  return specs[0];
}

/// The first problem holding `text`, or "" (the test prints them all on failure).
std::string ProblemWith(const CheckReport& report, const std::string& text) {
  for (const auto& p : report.problems) {
    if (p.find(text) != std::string::npos) return p;
  }
  return "";
}

}  // namespace refutation_test_file

using namespace refutation_test_file;  // NOLINT(build/namespaces)

TEST_CASE("a witness outside its part's domain refutes nothing", "[verification][refutation]") {
  const PartSpec spec = SectorPart(fixtures::DefaultCertificate());
  const double e_bar = spec.domain[0].upper();
  // At 2 e_bar the sector inequality really fails, in both arithmetics: only the domain
  // tells that this is not a counterexample of the claim on |e| <= e_bar.
  const WitnessCheck c = CheckWitness(spec.predicate, {2 * e_bar});
  REQUIRE(c.boost);
  REQUIRE(c.arb_false);
  const json cert = WithSectorWitness(WitnessJson(spec.name, *c.boost));
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK_FALSE(report.Accepted());
  CHECK_FALSE(ProblemWith(report, "O1.sector_e: witness of part 'sector' at [" + json(2 * e_bar).dump() +
                                      "] lies outside the part's domain").empty());
  CHECK_FALSE(ProblemWith(report, "O1.sector_e: verdict REFUTED but the re-check gives PROVED").empty());
}

TEST_CASE("a witness a wrong libm tanh confirms in Boost.Interval is rejected by Arb", "[verification][refutation][arb]") {
  const PartSpec spec = SectorPart(fixtures::DefaultCertificate());
  // Inside the domain, where the claim holds, and no end of a leaf box (those are dyadic
  // points of the domain), so the fault changes nothing but the witness.
  const double x0 = spec.domain[0].upper() * 0.3;
  CHECK_FALSE(CheckWitness(spec.predicate, {x0}).boost);
  json witness;
  const long hits_before = test::ScopedLibmFault::Hits();
  {
    test::ScopedLibmFault fault("tanh", x0, 0.5);  // tanh(x0) halved: tanh^2 - beta ln cosh < 0
    const WitnessCheck c = CheckWitness(spec.predicate, {x0});
    REQUIRE(c.boost);            // Boost.Interval, calling libm, "confirms" it
    REQUIRE_FALSE(c.arb_false);  // Arb does not call libm
    witness = WitnessJson(spec.name, *c.boost);
    const CheckReport report = CheckCertificate(WithSectorWitness(witness));
    INFO(json(report.problems).dump());
    CHECK_FALSE(report.Accepted());
    CHECK_FALSE(ProblemWith(report, "O1.sector_e: witness of part 'sector' at [" + json(x0).dump() +
                                        "] is confirmed in Boost.Interval but not in Arb").empty());
    CHECK_FALSE(ProblemWith(report, "which the part proves").empty());
  }
  CHECK(test::ScopedLibmFault::Hits() > hits_before);
  // With libm's true tanh, the same point is no witness in Boost.Interval either.
  const CheckReport report = CheckCertificate(WithSectorWitness(witness));
  CHECK_FALSE(ProblemWith(report, "is not confirmed: the claim holds there (Boost.Interval)").empty());
}

TEST_CASE("semi_global: O3's attained attitude must be the maximum verify's search finds", "[verification][refutation][o3]") {
  const Scenario sc = LoadScenarioFile(std::string(AUVFORM_SOURCE_DIR) + "/scenarios/semi_global.yaml");
  const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
  VerifyResult result;  // O3.tau_u alone (its Arb re-check is the costly part)
  result.obligations = {RunO3(in, in.groups.at(0), BnbOptions{}).at(0)};
  json cert = MakeCertificate(result, {sc.name, sc.hash, "test", UtcTimestamp(), ""});
  {
    const CheckReport report = CheckCertificate(cert);
    INFO(json(report.problems).dump());
    REQUIRE(report.Accepted());
    CHECK(report.boost_witnesses == 1);  // the attained attitude, in both arithmetics
    CHECK(report.arb_witnesses == 1);
    CHECK(report.arb_derived == 2);      // attained value and limit
  }
  json& o = Entry(cert, "O3.tau_u");
  REQUIRE(o.at("verdict") == "REFUTED");
  // The attitude a run over a smaller envelope attains: in the envelope, but not the
  // maximum. (A small box budget: its sup is not needed, only its attitude search.)
  VerificationInputs small = in;
  small.theta_max = in.theta_max / 8;
  BnbOptions cheap;
  cheap.max_boxes = 500;
  const Obligation smaller = RunO3(small, small.groups.at(0), cheap).at(0);
  const O3Claims hidden = O3Claims::FromJson(smaller.claims);
  O3Claims claims = O3Claims::FromJson(o.at("claims"));
  const Interval limit = EncloseDecimalAndBinary(o.at("inputs").at("tau_limit").get<double>());
  REQUIRE(hidden.attained_lower <= limit.upper());  // below the limit: REFUTED would vanish
  claims.attained_attitude = hidden.attained_attitude;
  claims.attained = hidden.attained;
  claims.attained_lower = hidden.attained_lower;
  o["claims"] = claims.ToJson();
  o["verdict"] = "INCONCLUSIVE";
  o["verdict_text"] = "INCONCLUSIVE";
  o["witness"] = nullptr;
  o["margin"] = limit.mid() - claims.certified_sup;
  o["details"]["attained"] = claims.attained;  // the details repeat it (and are checked)
  o["details"]["tightness"] = claims.attained / claims.certified_sup;
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK_FALSE(report.Accepted());
  REQUIRE(report.problems.size() == 1);  // self-consistent but for the maximum
  CHECK_THAT(report.problems[0], Catch::Matchers::StartsWith("O3.tau_u: attained ") &&
                                     Catch::Matchers::Contains("not the attained maximum"));
}

TEST_CASE("O7's error bound from a log1p 1e-9 too small is rejected by Arb", "[verification][refutation][arb]") {
  json cert = fixtures::DefaultCertificate();
  json only = Entry(cert, "O7.core");
  REQUIRE(only.at("verdict") == "PROVED");
  cert["obligations"] = json::array({only});
  const O7Inputs in = O7Inputs::FromJson(only.at("inputs"));
  const Interval kp = EncloseDecimalAndBinary(in.kp);
  test::ScopedLibmFault fault("log1p", std::nullopt, 1 - 1e-9);
  // What verify would store with that log1p: the checker's Boost path agrees with it.
  for (const char* part : {"m2", "m1"}) {
    json& level = cert["obligations"][0]["claims"][part];
    const double bound = lyapunov::ArccoshExp(Interval(level.at("level").get<double>()) / kp).upper();
    REQUIRE(bound < level.at("error_bound").get<double>());
    level["error_bound"] = bound;
  }
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK(ProblemWith(report, "error_bound mismatch").empty());
  CHECK_FALSE(ProblemWith(report, "O7.core: m2: error_bound ").empty());
  CHECK_FALSE(ProblemWith(report, "is below Arb's upper end").empty());
}

TEST_CASE("a derived d_F from a cos 1e-3 too large is rejected by Arb", "[verification][refutation][arb]") {
  Scenario sc = LoadBuiltinScenario();
  sc.formation.vehicles.at(1).rotating_offset = true;  // d_F then needs cos(theta_max)
  const double theta_max = sc.integrator.theta_max;
  const VerificationInputs honest = MakeVerificationInputs(sc.fleet, sc.formation, theta_max);
  REQUIRE(honest.groups.size() == 1);
  CHECK(honest.groups[0].f_dist_bound >= honest.groups[0].f_dist_bound_arb);
  // The derived inputs are checked before the obligations: a certificate without any will do.
  const json cert = {{"format", "auvform-certificate"}, {"obligations", json::array()}};
  CHECK(ProblemWith(CheckCertificate(cert, &honest), "d_F").empty());
  test::ScopedLibmFault fault("cos", theta_max, 1 + 1e-3);
  const VerificationInputs faulty = MakeVerificationInputs(sc.fleet, sc.formation, theta_max);
  REQUIRE(faulty.groups[0].f_dist_bound < honest.groups[0].f_dist_bound);
  const CheckReport report = CheckCertificate(cert, &faulty);
  INFO(json(report.problems).dump());
  CHECK_FALSE(ProblemWith(report, "scenario: the disturbance bound d_F ").empty());
  CHECK_FALSE(ProblemWith(report, "is below Arb's upper end").empty());
}

}  // namespace verification
}  // namespace auvform
