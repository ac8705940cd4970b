/// @file
/// certificate.json round trip (verify → check accepts) and rejection of every kind of
/// tampering: an edited box bound, a removed box, a removed leaf of a compact tree, a
/// changed verdict, an edited margin, an edited certified number, edited inputs.

#include <catch2/catch.hpp>

#include <functional>

#include "scenario/scenario.hpp"
#include "verification/certificate.hpp"
#include "verification/obligations.hpp"

namespace auvform {
namespace verification {
namespace certificate_test_file {

using nlohmann::json;

const json& DefaultCertificate() {
  static const json cert = [] {
    const Scenario sc = LoadBuiltinScenario();
    const VerificationInputs in = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max);
    const VerifyResult result = RunAllObligations(in, VerifyOptions{});
    return MakeCertificate(result, {sc.name, sc.hash, "test", UtcTimestamp()});
  }();
  return cert;
}

json& Entry(json& cert, const std::string& id) {
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == id) return o;
  }
  throw std::runtime_error("no obligation " + id);
}

/// The report of a tampered copy; `reason` must appear in one of its problems.
void ExpectRejected(const std::function<void(json&)>& tamper, const std::string& reason) {
  json cert = DefaultCertificate();
  tamper(cert);
  const CheckReport report = CheckCertificate(cert);
  CHECK_FALSE(report.Accepted());
  bool found = false;
  for (const auto& p : report.problems) found = found || p.find(reason) != std::string::npos;
  INFO("problems: " << json(report.problems).dump());
  CHECK(found);
}

TEST_CASE("a fresh certificate is accepted, also after a text round trip", "[verification][certificate]") {
  const json& cert = DefaultCertificate();
  CHECK(cert.at("format") == "auvform-certificate");
  CHECK(cert.at("scenario").at("name") == "paper_default");
  CHECK(cert.at("scenario").at("sha256").get<std::string>().size() == 64);
  CHECK(cert.at("arithmetic").at("rounding_mode_outside_interval_ops") == "to nearest");
  CHECK(cert.at("libraries").contains("boost"));
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK(report.Accepted());
  CHECK(report.accepted.size() == cert.at("obligations").size());
  const CheckReport again = CheckCertificate(json::parse(cert.dump()));
  CHECK(again.Accepted());
}

TEST_CASE("every kind of tampering is rejected", "[verification][certificate]") {
  SECTION("an edited box bound is rejected") {
    ExpectRejected([](json& c) {
      auto& box = Entry(c, "O1.robust").at("parts")[0].at("boxes")[3].at("box")[0];
      box[1] = box[1].get<double>() + 1e-3;
    }, "differs from leaf");
  }
  SECTION("a removed box is rejected") {
    ExpectRejected([](json& c) { Entry(c, "O2.detJ").at("parts")[0].at("boxes").erase(5); },
                   "a box was removed");
  }
  SECTION("a removed leaf of a compact tree is rejected") {
    ExpectRejected([](json& c) {
      auto& part = Entry(c, "O2.orthonormal").at("parts")[0];
      REQUIRE(part.contains("boxes_omitted"));
      std::string tree = part.at("tree");
      tree.erase(tree.rfind('T'), 1);
      part["tree"] = tree;
    }, "split tree");
  }
  SECTION("a changed verdict is rejected") {
    ExpectRejected([](json& c) { Entry(c, "O4.ultimate_bound")["verdict"] = "PROVED"; },
                   "but the re-check gives INCONCLUSIVE");
    ExpectRejected([](json& c) { Entry(c, "O3.tau_u")["verdict"] = "PROVED"; },
                   "but the re-check gives REFUTED");
    ExpectRejected([](json& c) { Entry(c, "O1.robust")["verdict"] = "INCONCLUSIVE"; },
                   "but the re-check gives PROVED");
  }
  SECTION("an edited margin is rejected") {
    ExpectRejected([](json& c) {
      auto& o = Entry(c, "O1.robust");
      o["margin"] = 2 * o.at("margin").get<double>();
    }, "margin");
  }
  SECTION("an edited certified number is rejected") {
    ExpectRejected([](json& c) { Entry(c, "O3.tau_r")["claims"]["certified_sup"] = 1000.0; },
                   "does not re-evaluate as claimed");
    ExpectRejected([](json& c) { Entry(c, "O4.ultimate_bound")["claims"]["c"][1] = 10.0; },
                   "claim 'c' does not match");
    ExpectRejected([](json& c) { Entry(c, "O7.core")["claims"]["m2"]["level"] = 1.0; },
                   "part 'm2'");
    ExpectRejected([](json& c) { Entry(c, "O7.core")["claims"]["m2"]["error_bound"] = 0.1; },
                   "error_bound mismatch");
  }
  SECTION("edited inputs are rejected") {
    ExpectRejected([](json& c) { Entry(c, "O2.detJ")["inputs"]["theta_max"] = 1.0; },
                   "domain does not match");
    ExpectRejected([](json& c) { Entry(c, "O3.tau_u")["inputs"]["tau_limit"] = 5000.0; },
                   "but the re-check gives PROVED");
  }
  SECTION("something that is not a certificate is malformed") {
    CHECK(CheckCertificate(json::object()).malformed);
    CHECK(CheckCertificate(json::parse(R"({"format": "auvform-certificate"})")).malformed);
    json cert = DefaultCertificate();
    Entry(cert, "O1.xtanhx").erase("parts");
    CHECK(CheckCertificate(cert).malformed);
  }
}

TEST_CASE("a REFUTED O7 with its divergence replay is accepted, a forged replay is not", "[verification][certificate]") {
  const Scenario sc = LoadBuiltinScenario();
  VehicleGroup g = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups[0];
  g.gains.kp.setConstant(10.0);
  g.gains.kd.setConstant(10.0);
  VerifyResult result;
  result.obligations = RunO7(g, BnbOptions{});
  REQUIRE(result.obligations[0].verdict == Verdict::kRefuted);
  json cert = MakeCertificate(result, {"refuted", "0", "test", UtcTimestamp()});
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK(report.Accepted());
  Entry(cert, "O7.core")["witness"]["replay"]["e_final"] = 1e6;
  CHECK_FALSE(CheckCertificate(cert).Accepted());
}


}  // namespace certificate_test_file
}  // namespace verification
}  // namespace auvform
