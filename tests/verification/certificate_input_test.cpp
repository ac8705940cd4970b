/// @file
/// Strict input of check-certificate (verification/certificate_input.hpp), each case built
/// from the default scenario's real certificate: a partial certificate posing as whole, a
/// repeated key, nesting 100,000 deep, thousands of wrong leaves (the report stays short),
/// an oversized file or string, and an unknown key; the untouched certificate is accepted.

#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include "tests/common/cli_support.hpp"
#include "tests/verification/verification_fixtures.hpp"
#include "verification/certificate_input.hpp"
#include "verification/run.hpp"

namespace auvform {
namespace verification {
namespace certificate_input_test_file {

using fixtures::DefaultCertificate;
using fixtures::DefaultInputs;
using nlohmann::json;

/// Whether one of the report's problems contains `reason`.
bool Names(const CheckReport& report, const std::string& reason) {
  INFO("problems: " << json(report.problems).dump());
  return std::any_of(report.problems.begin(), report.problems.end(),
                     [&](const std::string& p) { return p.find(reason) != std::string::npos; });
}

/// The message ParseCertificateText refuses `text` with ("" when it accepts it).
std::string RefusalOf(const std::string& text, const CertificateInputLimits& limits = kCertificateLimits) {
  try {
    ParseCertificateText(text, limits);
  } catch (const CertificateInputError& e) {
    return e.what();
  }
  return "";
}

/// Every T leaf of every part claimed F (each one then fails its re-check).
long FlipProvedLeaves(json* cert) {
  long flipped = 0;
  for (json& o : cert->at("obligations")) {
    for (json& p : o.at("parts")) {
      std::string tree = p.at("tree");
      flipped += std::count(tree.begin(), tree.end(), 'T');
      std::replace(tree.begin(), tree.end(), 'T', 'F');
      p["tree"] = tree;
      p.erase("boxes");
      p["boxes_omitted"] = "rebuild them from 'tree' (split_tree.hpp)";
    }
  }
  return flipped;
}

/// The default certificate without its vehicle group's obligations (only O1's general
/// lemmas), naming the group in groups_not_evaluated, with `partial` as given.
json WithoutGroups(bool partial) {
  json cert = DefaultCertificate();
  json kept = json::array();
  json summary = {{"PROVED", 0}, {"REFUTED", 0}, {"INCONCLUSIVE", 0}};
  for (const json& o : cert.at("obligations")) {
    if (o.at("id").get<std::string>().find("/") != std::string::npos) continue;
    if (o.at("recipe") == "O1.sector_e" || o.at("recipe") == "O1.sector_r") continue;
    if (o.at("id").get<std::string>().rfind("O1.", 0) != 0) continue;
    kept.push_back(o);
    summary[o.at("verdict").get<std::string>()] = summary[o.at("verdict").get<std::string>()].get<int>() + 1;
  }
  REQUIRE(kept.size() == 4);
  cert["obligations"] = kept;
  cert["summary"] = summary;
  cert["groups_not_evaluated"] = {GroupName(DefaultInputs().groups.at(0))};
  cert["groups_not_evaluated_reason"] = kGroupsNotEvaluatedReason;
  cert["partial"] = partial;
  cert["interrupted"] = partial;
  return cert;
}

TEST_CASE("the untouched certificate passes the strict reader and is whole",
          "[verification][certificate][strict]") {
  // (That it is accepted, bound to its scenario, is certificate_test.cpp's first check.)
  const std::string text = DefaultCertificate().dump(1);
  REQUIRE(RefusalOf(text).empty());
  const json parsed = ParseCertificateText(text);
  CHECK(parsed == DefaultCertificate());
  CHECK_FALSE(TooDeepCertificate(parsed).has_value());
  CHECK_FALSE(UnknownCertificateKey(parsed).has_value());
  CheckReport report;
  CheckPartialClaims(parsed, &DefaultInputs(), &report);
  CHECK(report.problems.empty());
  CHECK_FALSE(report.partial);
  CHECK(report.groups_not_rechecked.empty());
}

TEST_CASE("a partial certificate cannot pose as whole", "[verification][certificate][strict]") {
  const CheckReport posing = CheckCertificate(WithoutGroups(false), &DefaultInputs());
  CHECK_FALSE(posing.Accepted());
  CHECK(Names(posing, "\"partial\" is false but groups_not_evaluated names 1 vehicle groups whose obligations"));
  // Said partial, it is accepted as what it is, and the group it lacks is named.
  const CheckReport partial = CheckCertificate(WithoutGroups(true), &DefaultInputs());
  INFO("problems: " << json(partial.problems).dump());
  CHECK(partial.Accepted());
  CHECK(partial.partial);
  CHECK(partial.groups_not_rechecked == std::vector<std::string>{GroupName(DefaultInputs().groups.at(0))});
  json other = WithoutGroups(true);
  other["groups_not_evaluated"] = {"auv7,auv8"};
  CHECK(Names(CheckCertificate(other, &DefaultInputs()), "names 'auv7,auv8', not a vehicle group"));
  json split = WithoutGroups(true);
  split["interrupted"] = false;
  CHECK(Names(CheckCertificate(split, &DefaultInputs()), "\"partial\" is true but \"interrupted\" is false"));
  split.erase("partial");
  CHECK(Names(CheckCertificate(split, &DefaultInputs()), "\"partial\" is missing"));
}

TEST_CASE("a key repeated in one object is refused", "[verification][certificate][strict]") {
  // The first obligation's verdict twice: a reader keeping the first sees REFUTED.
  const std::string text = DefaultCertificate().dump();
  const std::string verdict = "\"verdict\":\"" + DefaultCertificate().at("obligations")[0].at("verdict").get<std::string>() + "\"";
  const std::string twice = test::ReplaceFirst(text, verdict, "\"verdict\":\"REFUTED\"," + verdict);
  CHECK(RefusalOf(twice).find("the key \"verdict\" appears twice in obligations[0]") == 0);
}

TEST_CASE("nesting 100,000 deep is refused without a crash", "[verification][certificate][strict]") {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  json cert = DefaultCertificate();
  cert["summary"] = "@summary@";
  const std::string text = test::ReplaceFirst(cert.dump(), "\"@summary@\"", deep);
  std::string where = "summary";
  for (int i = 0; i < 15; ++i) where += "[0]";
  CHECK(RefusalOf(text) == "nesting deeper than 16 levels at " + where + " (verify writes at most 9)");
  // An O4 input built in code, never parsed: the checker refuses it too, without recursion.
  json nested = json::array();
  for (int i = 0; i < 100000; ++i) {  // moved, never copied (a copy of it recurses 100,000 deep)
    json outer = json::array();
    outer.push_back(std::move(nested));
    nested = std::move(outer);
  }
  for (json& o : cert.at("obligations")) {
    if (o.at("recipe") == "O4.ultimate_bound") o.at("inputs")["c"] = std::move(nested);
  }
  const CheckReport report = CheckCertificate(cert, &DefaultInputs());
  CHECK(report.malformed);
  CHECK(Names(report, "nesting deeper than 16 levels"));
}

TEST_CASE("oversized strings and unknown keys are refused", "[verification][certificate][strict]") {
  json cert = DefaultCertificate();
  for (json& o : cert.at("obligations")) {
    if (o.at("recipe") == "O4.ultimate_bound") o.at("details")["note"] = std::string(200000, 'x');
  }
  // The mechanism with a limit above the longest string verify wrote, a split tree of
  // about 90,000 characters (the real limit is 16 MiB).
  const CertificateInputLimits small{kCertificateLimits.max_bytes, kCertificateLimits.max_depth, 150000};
  const std::string refusal = RefusalOf(cert.dump(), small);
  INFO(refusal);
  CHECK(refusal.find("a string of 200000 bytes at obligations[") == 0);
  CHECK(refusal.find("].details.note, longer than the limit of 150000 bytes") != std::string::npos);

  json extra = DefaultCertificate();
  extra["obligations"][1]["parts"][0]["boxes"][2]["unchecked"] = 1;
  const CheckReport report = CheckCertificate(extra, &DefaultInputs());
  CHECK(report.malformed);
  REQUIRE(report.problems.size() == 1);
  CHECK(report.problems[0] == "unknown key \"unchecked\" in obligations[1] '" +
                                  extra["obligations"][1]["id"].get<std::string>() +
                                  "' parts[0] boxes[2]: verify does not write it there");
  json top = DefaultCertificate();
  top["verified_by"] = "someone";
  CHECK(Names(CheckCertificate(top, &DefaultInputs()), "unknown key \"verified_by\" in the top level"));
}

TEST_CASE("a file of wrong leaves gives a short report", "[verification][certificate][strict]") {
  json cert = WithoutGroups(true);
  const long wrong = FlipProvedLeaves(&cert);
  const CheckReport report = CheckCertificate(cert, &DefaultInputs());
  CHECK_FALSE(report.Accepted());
  REQUIRE(wrong > 100);
  const auto listed = std::count_if(report.problems.begin(), report.problems.end(),
                                    [](const std::string& p) { return p.find(": leaf ") != std::string::npos; });
  const auto counted = std::count_if(report.problems.begin(), report.problems.end(),
                                     [](const std::string& p) { return p.find(" more leaves (of ") != std::string::npos; });
  CHECK(counted >= 1);  // a part with more than 20 listed
  CHECK(listed + counted < wrong);
  std::size_t parts = 0;
  for (const json& o : cert.at("obligations")) parts += o.at("parts").size();
  CHECK(listed <= kLeafProblemsListed * static_cast<long>(parts));
}

TEST_CASE("check-certificate: one line for strict-input refusals, partial said so, REJECTED lines capped",
          "[verification][certificate][strict][cli]") {
  test::TempDir dir;
  auto check = [&](const std::string& name, const std::string& text) {
    test::WriteText(dir / name, text);
    return test::RunAuvform("check-certificate '" + dir / name + "'", dir);
  };
  const auto posing = check("posing.json", WithoutGroups(false).dump());
  CHECK(posing.exit_code == 1);
  CHECK(posing.out.find("REJECTED  \"partial\" is false but groups_not_evaluated names 1 vehicle groups") !=
        std::string::npos);
  const auto partial = check("partial.json", WithoutGroups(true).dump());
  INFO(partial.out << partial.err);
  CHECK(partial.exit_code == 0);
  CHECK(partial.out.find("certificate accepted as PARTIAL (verify was interrupted") != std::string::npos);
  CHECK(partial.out.find("not re-checked: the obligations of 1 vehicle groups verify did not reach "
                         "(groups_not_evaluated): " + GroupName(DefaultInputs().groups.at(0))) != std::string::npos);

  const std::string text = WithoutGroups(true).dump();
  for (const auto& [name, bad, reason] : std::vector<std::tuple<std::string, std::string, std::string>>{
           {"twice.json", test::ReplaceFirst(text, "{", "{\"partial\":false,"), "the key \"partial\" appears twice"},
           {"deep.json", test::ReplaceFirst(text, "{", "{\"summary0\":" + std::string(100000, '[') +
                                                         std::string(100000, ']') + ","),
            "nesting deeper than 16 levels at summary0[0]"},
           {"unknown.json", test::ReplaceFirst(text, "{", "{\"signed_by\":\"x\","),
            "is malformed: unknown key \"signed_by\" in the top level"}}) {
    const auto r = check(name, bad);
    INFO(name << ": " << r.err);
    CHECK(r.exit_code == 2);
    CHECK(r.out.empty());
    CHECK(test::Lines(r.err).size() == 1);
    CHECK(r.err.find(reason) != std::string::npos);
  }
  // Larger than the limit: refused from its size, before it is read (a sparse file).
  test::WriteText(dir / "huge.json", text);
  std::filesystem::resize_file(dir / "huge.json", kCertificateLimits.max_bytes + 1);
  const auto huge = test::RunAuvform("check-certificate '" + dir / "huge.json" + "'", dir);
  CHECK(huge.exit_code == 2);
  CHECK(huge.err == "auvform: error: " + dir / "huge.json" + ": the file has 128.0 MiB (134217729 bytes), more "
                    "than the limit of 128.0 MiB (134217728 bytes) (verify writes far less for every shipped "
                    "scenario)\n");

  // verify's --out folder instead of the file in it: one line that names the file.
  std::filesystem::create_directory(dir / "out");
  const auto empty_dir = test::RunAuvform("check-certificate '" + dir / "out" + "'", dir);
  CHECK(empty_dir.exit_code == 2);
  CHECK(empty_dir.err == "auvform: error: " + dir / "out" + ": is a directory, not a certificate file\n");
  test::WriteText(dir / "out/certificate.json", text);
  const auto out_dir = test::RunAuvform("check-certificate '" + dir / "out" + "'", dir);
  CHECK(out_dir.exit_code == 2);
  CHECK(out_dir.err == "auvform: error: " + dir / "out" + ": is a directory, not a certificate file (verify --out "
                       "wrote " + dir / "out/certificate.json" + ": pass that)\n");

  json wrong = WithoutGroups(true);
  FlipProvedLeaves(&wrong);
  const auto capped = check("wrong.json", wrong.dump());
  CHECK(capped.exit_code == 1);
  INFO(capped.out);
  const std::vector<std::string> lines = test::Lines(capped.out);
  const auto rejected = std::count_if(lines.begin(), lines.end(), [](const std::string& l) {
    return l.rfind("REJECTED  ", 0) == 0;
  });
  CHECK(rejected == 51);  // the first 50 and the count of the rest
  CHECK(lines.at(lines.size() - 2).rfind("REJECTED  ... and ", 0) == 0);
  CHECK(lines.back().rfind("certificate REJECTED (", 0) == 0);
}

}  // namespace certificate_input_test_file
}  // namespace verification
}  // namespace auvform
