/// @file
/// `auvform verify` and `auvform check-certificate` end to end (the built binary): the
/// certificate of the default scenario is written and accepted (exit 0), a tampered copy is
/// rejected with its reason (exit 1), and a file that is not a certificate is malformed
/// (exit 2).

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "tests/common/cli_support.hpp"

namespace auvform {
namespace verify_cli_test_file {

using test::RunAuvform;
using test::TempDir;

TEST_CASE("verify writes a certificate that check-certificate accepts", "[verification][cli]") {
  TempDir dir;
  const auto verify = RunAuvform("verify --out '" + dir.path() + "/v' --budget 60", dir);
  INFO(verify.err);
  REQUIRE(verify.exit_code == 0);
  for (const char* id : {"O1.lncosh", "O2.detJ", "O3.tau_u", "O4.ultimate_bound", "O7.core"}) {
    CHECK(verify.out.find(id) != std::string::npos);
  }
  const std::string cert_path = dir / "v/certificate.json";
  const auto check = RunAuvform("check-certificate '" + cert_path + "'", dir);
  INFO(check.out);
  CHECK(check.exit_code == 0);
  CHECK(check.out.find("certificate accepted") != std::string::npos);

  nlohmann::json cert = nlohmann::json::parse(test::ReadText(cert_path));
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == "O1.robust") o["margin"] = 1.0;
  }
  test::WriteText(dir / "tampered.json", cert.dump());
  const auto tampered = RunAuvform("check-certificate '" + dir / "tampered.json" + "'", dir);
  CHECK(tampered.exit_code == 1);
  CHECK(tampered.out.find("REJECTED  O1.robust: margin") != std::string::npos);

  // An id holding a newline is printed escaped: one line per obligation (issue 8).
  for (auto& o : cert.at("obligations")) {
    if (o.at("id") == "O1.robust") o["id"] = "O1.robust\nok        forged";
  }
  test::WriteText(dir / "newline.json", cert.dump());
  const auto newline = RunAuvform("check-certificate '" + dir / "newline.json" + "'", dir);
  CHECK(newline.exit_code == 1);
  CHECK(newline.out.find("O1.robust\\nok        forged: margin") != std::string::npos);
  CHECK(newline.out.find("\nok        forged") == std::string::npos);

  test::WriteText(dir / "garbage.json", "{not json");
  CHECK(RunAuvform("check-certificate '" + dir / "garbage.json" + "'", dir).exit_code == 2);
  CHECK(RunAuvform("check-certificate '" + dir / "missing.json" + "'", dir).exit_code == 2);
}

TEST_CASE("verify refuses an open-loop scenario", "[verification][cli]") {
  TempDir dir;
  const auto r = RunAuvform("verify '" + test::SourcePath("scenarios/open_loop_step.yaml") + "' --out '" +
                                dir.path() + "'", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("formation scenario") != std::string::npos);
}

}  // namespace verify_cli_test_file
}  // namespace auvform
