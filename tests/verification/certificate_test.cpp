/// @file
/// certificate.json round trip (verify → check accepts) and rejection of every kind of
/// tampering: an edited box bound, a removed box, a removed leaf of a compact tree, a
/// changed verdict, an edited margin, an edited certified number, edited inputs.

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <regex>

#include "scenario/scenario.hpp"
#include "tests/common/rc_support.hpp"
#include "verification/certificate.hpp"
#include "verification/hypotheses.hpp"
#include "verification/obligations.hpp"
#include "tests/verification/verification_fixtures.hpp"

namespace auvform {
namespace verification {
namespace certificate_test_file {

using nlohmann::json;

using fixtures::DefaultCertificate;
using fixtures::DefaultInputs;

json& Entry(json& cert, const std::string& id) {
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == id) return o;
  }
  throw std::runtime_error("no obligation " + id);
}

/// The report of a tampered copy (checked alone, or bound to `scenario`); `reason` must
/// appear in one of its problems.
void ExpectRejected(const std::function<void(json&)>& tamper, const std::string& reason,
                    const VerificationInputs* scenario = nullptr) {
  json cert = DefaultCertificate();
  tamper(cert);
  const CheckReport report = CheckCertificate(cert, scenario);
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
      auto& part = Entry(c, "O3.joint_u").at("parts")[0];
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
  SECTION("an edited hypothesis or verdict text is rejected") {
    ExpectRejected([](json& c) {
      for (auto& h : Entry(c, "O4.ultimate_bound")["hypotheses"]) {
        if (h.at("name") == "A0") h["status"] = "PROVED";
      }
    }, "hypotheses differ from their re-derivation");
    ExpectRejected([](json& c) { Entry(c, "O4.ultimate_bound")["hypotheses"] = json::array(); },
                   "hypotheses differ from their re-derivation");
    ExpectRejected([](json& c) { Entry(c, "O4.ultimate_bound").erase("hypotheses"); }, "no hypotheses list");
    ExpectRejected([](json& c) { Entry(c, "O4.ultimate_bound")["verdict_text"] = "PROVED"; },
                   "verdict_text differs");
  }
  SECTION("a lemma O4 rests on, reported worse, changes O4's hypotheses") {
    // O1.robust re-checks as PROVED, so a REFUTED there is caught first, and O4's
    // stored hypotheses (O1.robust PROVED) no longer match the one the checker derives.
    ExpectRejected([](json& c) { Entry(c, "O1.robust")["verdict"] = "REFUTED"; },
                   "O4.ultimate_bound: hypotheses differ");
  }
  SECTION("something that is not a certificate is malformed") {
    CHECK(CheckCertificate(json::object()).malformed);
    CHECK(CheckCertificate(json::parse(R"({"format": "auvform-certificate"})")).malformed);
    json cert = DefaultCertificate();
    Entry(cert, "O1.xtanhx").erase("parts");
    CHECK(CheckCertificate(cert).malformed);
  }
}

/// Every field of a report, so two reports compare whole.
json ReportJson(const CheckReport& r) {
  return {{"malformed", r.malformed}, {"problems", r.problems}, {"accepted", r.accepted},
          {"leaves", {r.boost_leaves, r.arb_leaves, r.undecided_leaves}},
          {"witnesses", {r.boost_witnesses, r.arb_witnesses}}, {"derived", {r.boost_derived, r.arb_derived}},
          {"not_vouched", r.not_vouched}, {"partial", r.partial}, {"groups", r.groups_not_rechecked}};
}

TEST_CASE("the re-check on several threads gives the one-thread report", "[verification][certificate]") {
  // Problems in a tree (replayed in parallel), in a verdict O4's hypotheses rest on (checked
  // in order afterwards), and a malformed entry in between.
  json cert = DefaultCertificate();
  Entry(cert, "O2.detJ").at("parts")[0].at("boxes").erase(5);
  Entry(cert, "O1.robust")["verdict"] = "REFUTED";
  Entry(cert, "O3.tau_r")["claims"]["certified_sup"] = 1000.0;
  const CheckReport tampered = CheckCertificate(cert, &DefaultInputs(), 1);
  INFO(json(tampered.problems).dump());
  REQUIRE(tampered.problems.size() >= 4);
  REQUIRE(tampered.accepted.size() + 4 <= cert.at("obligations").size());
  CHECK(ReportJson(CheckCertificate(cert, &DefaultInputs(), 3)) == ReportJson(tampered));
  Entry(cert, "O1.xtanhx").erase("parts");
  const CheckReport malformed = CheckCertificate(cert, nullptr, 1);
  REQUIRE(malformed.malformed);
  CHECK(ReportJson(CheckCertificate(cert, nullptr, 4)) == ReportJson(malformed));
}

TEST_CASE("bound to its scenario, a certificate must hold exactly what verify gives it", "[verification][certificate]") {
  SECTION("the untouched certificate is accepted") {
    const CheckReport report = CheckCertificate(DefaultCertificate(), &DefaultInputs());
    INFO(json(report.problems).dump());
    CHECK(report.Accepted());
    CHECK(DefaultCertificate().at("scenario").contains("text") == false);  // meta without text here
  }
  SECTION("an edited input is caught against the scenario") {
    // Made self-consistent (verdict, margin, witness re-derived), the recipe alone would
    // accept tau_limit 150 -> 1500; the scenario does not.
    ExpectRejected([](json& c) { Entry(c, "O3.tau_q")["inputs"]["tau_limit"] = 1500.0; },
                        "O3.tau_q: input 'tau_limit' differs from the scenario's (stored 1500.0, scenario 150.0)", &DefaultInputs());
  }
  SECTION("the self-consistent edit that the unbound check accepts is caught") {
    // O3.tau_q with tau_limit 150 -> 1500, verdict PROVED, margin and text re-derived: every
    // number agrees with the stored inputs, so only the scenario can tell.
    json cert = DefaultCertificate();
    json& o = Entry(cert, "O3.tau_q");
    REQUIRE(o.at("verdict") == "REFUTED");
    o["inputs"]["tau_limit"] = 1500.0;
    o["verdict"] = "PROVED";
    o["verdict_text"] = "PROVED";
    o["witness"] = nullptr;
    o["margin"] = EncloseDecimalAndBinary(1500.0).mid() - o.at("claims").at("certified_sup").get<double>();
    o["details"]["tau_limit"] = 1500.0;  // the details repeat the input (and are checked)
    // ... and O4's hypotheses, whose H_sat evidence names the O3 verdicts, re-derived too.
    EarlierObligations earlier;
    for (json& entry : cert.at("obligations")) {
      const auto hyps = DeriveHypotheses(entry.at("recipe"), entry.at("id"), entry.at("inputs"),
                                         entry.at("claims"), earlier);
      if (!hyps.empty()) {
        entry["hypotheses"] = HypothesesJson(hyps);
        entry["hypothesis"] = HypothesisSummary(hyps);
        entry["verdict_text"] = VerdictText(ParseVerdict(entry.at("verdict")), hyps);
      }
      earlier[entry.at("id")] = {ParseVerdict(entry.at("verdict")), entry.at("inputs"), entry.at("claims"),
                                 NumberFrom(entry.at("margin"))};
    }
    const CheckReport unbound = CheckCertificate(cert);
    INFO("unbound: " << json(unbound.problems).dump());
    CHECK(unbound.Accepted());  // without its scenario, a self-consistent edit passes
    const CheckReport bound = CheckCertificate(cert, &DefaultInputs());
    INFO("bound: " << json(bound.problems).dump());
    CHECK_FALSE(bound.Accepted());
    bool named = false;
    for (const auto& p : bound.problems) named = named || p.find("O3.tau_q: input 'tau_limit'") != std::string::npos;
    CHECK(named);
  }
  SECTION("a removed obligation is named") {
    ExpectRejected([](json& c) {
      auto& list = c.at("obligations");
      for (std::size_t i = 0; i < list.size(); ++i) {
        if (list[i].at("id") == "O3.tau_u") {
          list.erase(i);
          break;
        }
      }
    }, "is 'O3.tau_q' where verify produces 'O3.tau_u' ('O3.tau_u' is missing", &DefaultInputs());
  }
  SECTION("a duplicated obligation is caught") {
    ExpectRejected([](json& c) {
      auto& list = c.at("obligations");
      list.insert(list.begin() + 1, list[1]);
    }, "where verify produces", &DefaultInputs());
  }
  SECTION("an obligation appended at the end is caught") {
    ExpectRejected([](json& c) { c.at("obligations").push_back(c.at("obligations")[0]); },
                        "is not one verify produces for this scenario", &DefaultInputs());
  }
  SECTION("an edited statement is caught") {
    ExpectRejected([](json& c) { Entry(c, "O7.core")["statement"] = "the full closed loop is stable"; },
                        "O7.core: its statement is not the one verify gives it", &DefaultInputs());
  }
  SECTION("an edited summary is caught") {
    ExpectRejected([](json& c) { c["summary"]["PROVED"] = c["summary"]["PROVED"].get<int>() + 1; },
                        "summary:", &DefaultInputs());
  }
  SECTION("an obligation of another scenario spliced in is caught") {
    VehicleGroup g = DefaultInputs().groups[0];
    g.gains.kp.setConstant(25.0);
    g.gains.kd.setConstant(25.0);
    const Obligation foreign = RunO4(g, true);
    ExpectRejected([&](json& c) {
      json entry = ToJson(foreign, 0);
      entry["hypotheses"] = Entry(c, "O4.ultimate_bound").at("hypotheses");
      Entry(c, "O4.ultimate_bound") = entry;
    }, "O4.ultimate_bound: input 'kd' differs from the scenario's", &DefaultInputs());
  }
}

/// Whether a flattened certificate path is one a verdict depends on: an obligation's
/// inputs, claims, margin or witness, a part's domain, margin or box bounds.
bool VerdictRelevant(const std::string& path) {
  static const std::regex relevant(
      R"(^/obligations/\d+/(inputs/.*|claims/.*|margin|witness/.*|parts/\d+/(margin|domain/.*|boxes/\d+/box/.*))$)");
  return std::regex_match(path, relevant);
}

TEST_CASE("any changed number a verdict depends on is rejected (random mutations)", "[verification][certificate]") {
  const json flat = DefaultCertificate().flatten();
  std::vector<std::string> paths;
  for (const auto& item : flat.items()) {
    if (item.value().is_number() && VerdictRelevant(item.key())) paths.push_back(item.key());
  }
  REQUIRE(paths.size() > 1000);  // boxes, inputs, claims, margins, witnesses
  test::FixedProp("a mutated verdict-relevant number is rejected by the bound check", [&] {
    const std::size_t i = *rc::gen::inRange<std::size_t>(0, paths.size());
    const int exponent = *rc::gen::inRange(-30, -1);
    const bool up = *rc::gen::arbitrary<bool>();
    json mutated = DefaultCertificate();
    const json::json_pointer where(paths[i]);
    const double old_value = mutated[where].get<double>();
    const double step = std::ldexp(1.0, exponent) * std::max(1.0, std::fabs(old_value));
    mutated[where] = old_value + (up ? step : -step);
    RC_LOG() << paths[i] << ": " << old_value << " -> " << mutated[where].dump() << "\n";
    const CheckReport report = CheckCertificate(mutated, &DefaultInputs());
    RC_ASSERT_FALSE(report.Accepted());
  }, 12);
  // The control: the same certificate unmutated is accepted.
  CHECK(CheckCertificate(DefaultCertificate(), &DefaultInputs()).Accepted());
}

TEST_CASE("a REFUTED O7 with its divergence replay is accepted, a forged replay is not", "[verification][certificate]") {
  const Scenario sc = LoadBuiltinScenario();
  VehicleGroup g = MakeVerificationInputs(sc.fleet, sc.formation, sc.integrator.theta_max).groups[0];
  g.gains.kp.setConstant(10.0);
  g.gains.kd.setConstant(10.0);
  VerifyResult result;
  result.obligations = RunO7(g, BnbOptions{});
  REQUIRE(result.obligations[0].verdict == Verdict::kRefuted);
  json cert = MakeCertificate(result, {"refuted", "0", "test", UtcTimestamp(), ""});
  const CheckReport report = CheckCertificate(cert);
  INFO(json(report.problems).dump());
  CHECK(report.Accepted());
  Entry(cert, "O7.core")["witness"]["replay"]["e_final"] = 1e6;
  CHECK_FALSE(CheckCertificate(cert).Accepted());
}


}  // namespace certificate_test_file
}  // namespace verification
}  // namespace auvform
