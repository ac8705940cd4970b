// verify with the nominal-model compensation and the plant as its model (docs/theory.md §4.10):
// O4.nn_budget decides A_NN with A_rho by the identity F_free - F_hat = 0 (no search), O3.comp
// adds J^T F_hat to O3's bound over Omega and alone decides H_sat, and the checker re-derives
// both, bound to the compensated scenario and not to the paper's. On the built-in default with
// the compensation on every vehicle O4 certifies no level box, so Omega is not available and
// O3.comp is INCONCLUSIVE with that reason.
#include <catch2/catch.hpp>

#include <string>

#include "scenario/scenario.hpp"
#include "tests/verification/verification_fixtures.hpp"
#include "verification/certificate.hpp"
#include "verification/results.hpp"

namespace auvform {
namespace verification {
namespace compensation_certificate_test_file {

using nlohmann::json;
using Catch::Matchers::Contains;

const Scenario& Compensated() {
  static const Scenario sc = [] {
    Scenario s = LoadBuiltinScenario();
    for (auto& v : s.formation.vehicles) v.compensation = true;
    return s;
  }();
  return sc;
}

const VerificationInputs& CompensatedInputs() {
  static const VerificationInputs in =
      MakeVerificationInputs(Compensated().fleet, Compensated().formation, Compensated().integrator.theta_max);
  return in;
}

const VerifyResult& CompensatedResult() {
  static const VerifyResult r = RunAllObligations(CompensatedInputs(), VerifyOptions{});
  return r;
}

const json& CompensatedCertificate() {
  static const json cert =
      MakeCertificate(CompensatedResult(), {Compensated().name, Compensated().hash, "test", UtcTimestamp(), ""});
  return cert;
}

bool HasProblem(const CheckReport& r, const std::string& text) {
  for (const std::string& p : r.problems) {
    if (p.find(text) != std::string::npos) return true;
  }
  INFO("problems: " << json(r.problems).dump());
  return false;
}

TEST_CASE("verify covers the compensated law: A_NN by identity, H_sat by O3.comp", "[verification][compensation]") {
  const json& cert = CompensatedCertificate();
  int budgets = 0, comps = 0;
  for (const json& o : cert.at("obligations")) {
    const std::string id = o.at("id");
    if (id.rfind("O4.nn_budget", 0) == 0) {
      ++budgets;
      CHECK(o.at("parts").empty());  // no search: the identity decides
      CHECK(o.at("claims").at("residual") == "identically 0");
      const double budget_lower = NumberFrom(o.at("claims").at("budget").at(0));
      CHECK((o.at("verdict") == "PROVED") == (budget_lower >= 0.0));
      if (budget_lower >= 0.0) CHECK_THAT(o.at("details").at("reason").get<std::string>(), Contains("W = 0 declared"));
    }
    if (id.rfind("O3.comp_", 0) == 0) {
      ++comps;
      CHECK(o.at("verdict") == "INCONCLUSIVE");
      // At the paper's gains O3 proves no channel and O4 certifies no level box: both reasons.
      CHECK_THAT(o.at("details").at("reason").get<std::string>(),
                 Contains("Omega, which is not available") && Contains("level box") && Contains("is PROVED"));
    }
    if (id.rfind("O4.ultimate_bound", 0) == 0) {
      const std::string h = o.at("hypothesis").get<std::string>();
      CHECK_THAT(h, Contains("O3.comp"));
    }
  }
  CHECK(budgets == static_cast<int>(CompensatedInputs().groups.size()));
  CHECK(comps == 3 * budgets);
  // The paper's law on the same scenario has neither O3.comp nor the identity.
  for (const json& o : fixtures::DefaultCertificate().at("obligations")) {
    CHECK(o.at("id").get<std::string>().rfind("O3.comp_", 0) != 0);
    if (o.at("id").get<std::string>().rfind("O4.nn_budget", 0) == 0) CHECK_FALSE(o.at("claims").contains("residual"));
  }
}

TEST_CASE("the checker accepts the compensated certificate only for the compensated scenario",
          "[verification][compensation]") {
  json cert = CompensatedCertificate();
  {
    const CheckReport report = CheckCertificate(cert, &CompensatedInputs());
    INFO(json(report.problems).dump());
    CHECK(report.Accepted());
  }
  CHECK(HasProblem(CheckCertificate(cert, &fixtures::DefaultInputs()), "scenario"));
  json& base = fixtures::Entry(cert, "O3.comp_u");
  base["inputs"]["base_sup"] = 1.0;  // a forged base: the scenario's O3 proves none
  CHECK(HasProblem(CheckCertificate(cert, &CompensatedInputs()), "base_sup"));
}

TEST_CASE("the checker re-derives the identity's verdict and O3.comp's", "[verification][compensation]") {
  // The compensated obligations alone, unbound: each is re-derived from its inputs.
  VerifyResult result;
  for (const Obligation& o : CompensatedResult().obligations) {
    if (o.id.rfind("O4.nn_budget", 0) == 0 || o.id.rfind("O3.comp_", 0) == 0) result.obligations.push_back(o);
  }
  json cert = MakeCertificate(result, {"compensated", "0", "test", UtcTimestamp(), ""});
  {
    const CheckReport report = CheckCertificate(cert);
    INFO(json(report.problems).dump());
    CHECK(report.Accepted());
  }
  SECTION("a forged identity") {
    fixtures::Entry(cert, "O4.nn_budget")["inputs"]["model_exact"] = false;
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged verdict") {
    fixtures::Entry(cert, "O3.comp_q")["verdict"] = "PROVED";
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
  SECTION("a forged budget") {
    fixtures::Entry(cert, "O4.nn_budget")["claims"]["budget"] = json::array({1e6, 1e6});
    CHECK_FALSE(CheckCertificate(cert).Accepted());
  }
}

}  // namespace compensation_certificate_test_file
}  // namespace verification
}  // namespace auvform
