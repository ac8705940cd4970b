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
  // The table's reason column: the default's O4 is INCONCLUSIVE and says why on its row.
  CHECK(verify.out.find("  reason (why not PROVED: the hypotheses a PROVED derivation rests on that are not decided, or the obligation's own)") != std::string::npos);
  const std::size_t o4 = verify.out.find("\nO4.ultimate_bound ");
  REQUIRE(o4 != std::string::npos);
  const std::string o4_row = verify.out.substr(o4 + 1, verify.out.find('\n', o4 + 1) - o4 - 1);
  CHECK(o4_row.find("INCONCLUSIVE") != std::string::npos);
  CHECK(o4_row.find("criterion fails: c = 304.526 is not below min lambda * min k_p = 16") != std::string::npos);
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
  // --threads re-checks obligations at once: the same report.
  for (const char* threads : {"1", "3"}) {
    const auto t = RunAuvform("check-certificate --threads " + std::string(threads) + " '" + dir / "tampered.json" + "'", dir);
    CHECK(t.exit_code == 1);
    CHECK(t.out == tampered.out);
  }

  // An id holding a newline is printed escaped: one line per obligation.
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

TEST_CASE("check-certificate is bound to the scenario the certificate embeds or names", "[verification][cli]") {
  TempDir dir;
  const std::string scenario = test::SourcePath("scenarios/o3_proved.yaml");
  const auto verify = RunAuvform("verify '" + scenario + "' --out '" + dir.path() + "/v' --budget 30", dir);
  INFO(verify.err);
  REQUIRE(verify.exit_code == 0);
  const std::string cert_path = dir / "v/certificate.json";
  const nlohmann::json cert = nlohmann::json::parse(test::ReadText(cert_path));
  REQUIRE(cert.at("scenario").at("text") == test::ReadText(scenario));  // the scenario travels along
  CHECK(RunAuvform("check-certificate '" + cert_path + "'", dir).exit_code == 0);
  const auto with_path = RunAuvform("check-certificate '" + cert_path + "' --scenario '" + scenario + "'", dir);
  INFO(with_path.out);
  CHECK(with_path.exit_code == 0);

  // Another scenario's file: its hash is not the one the certificate names.
  const auto other = RunAuvform("check-certificate '" + cert_path + "' --scenario '" +
                                    test::SourcePath("scenarios/semi_global.yaml") + "'", dir);
  CHECK(other.exit_code == 1);
  CHECK(other.out.find("REJECTED  scenario: ") != std::string::npos);
  CHECK(other.out.find("the certificate names " + cert.at("scenario").at("sha256").get<std::string>()) !=
        std::string::npos);

  // An edited scenario text (a gain changed) no longer matches the recorded hash.
  nlohmann::json edited = cert;
  std::string text = edited["scenario"]["text"];
  const std::size_t at = text.find("rho_max");
  REQUIRE(at != std::string::npos);
  text.insert(at, "# edited\n    ");
  edited["scenario"]["text"] = text;
  test::WriteText(dir / "text.json", edited.dump());
  const auto text_edit = RunAuvform("check-certificate '" + dir / "text.json" + "'", dir);
  CHECK(text_edit.exit_code == 1);
  CHECK(text_edit.out.find("the embedded scenario text has SHA-256") != std::string::npos);

  // No text and a hash that is not the built-in default's: the scenario must be named.
  nlohmann::json bare = cert;
  bare["scenario"].erase("text");
  test::WriteText(dir / "bare.json", bare.dump());
  const auto no_text = RunAuvform("check-certificate '" + dir / "bare.json" + "'", dir);
  CHECK(no_text.exit_code == 1);
  CHECK(no_text.out.find("pass --scenario PATH") != std::string::npos);
  CHECK(RunAuvform("check-certificate '" + dir / "bare.json" + "' --scenario '" + scenario + "'", dir).exit_code == 0);

  // A deleted obligation is named in one line.
  nlohmann::json removed = cert;
  auto& list = removed["obligations"];
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (list[i].at("id").get<std::string>().rfind("O3.tau_u", 0) == 0) {
      list.erase(i);
      break;
    }
  }
  test::WriteText(dir / "removed.json", removed.dump());
  const auto gone = RunAuvform("check-certificate '" + dir / "removed.json" + "'", dir);
  CHECK(gone.exit_code == 1);
  CHECK(gone.out.find("is missing") != std::string::npos);
}

TEST_CASE("verify refuses an open-loop scenario", "[verification][cli]") {
  TempDir dir;
  const auto r = RunAuvform("verify '" + test::SourcePath("scenarios/open_loop_step.yaml") + "' --out '" +
                                dir.path() + "'", dir);
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("formation scenario") != std::string::npos);
}

TEST_CASE("verify certifies the compensation, tune refuses it, both refuse a class up front", "[verification][cli]") {
  TempDir dir;
  const std::string base = test::ReadText(test::SourcePath("scenarios/paper_default.yaml"));
  std::string comp = base, cls = base;
  comp.replace(comp.find("  control:\n"), 11, "  control:\n    compensation: nominal\n");
  cls.replace(cls.find("defaults:\n"), 10, "defaults:\n  uncertainty: {d11: 0.1}\n");
  test::WriteText(dir / "comp.yaml", comp);
  test::WriteText(dir / "class.yaml", cls);
  const auto v = RunAuvform("verify '" + dir / "comp.yaml" + "' --out '" + dir / "v" + "'", dir);
  INFO(v.err);
  CHECK(v.exit_code == 0);
  CHECK(v.out.find("O3.comp_u") != std::string::npos);
  const auto t = RunAuvform("tune '" + dir / "comp.yaml" + "' --out '" + dir / "o1" + "'", dir);
  CHECK(t.exit_code == 2);
  CHECK(t.err.find("tune: vehicle leader uses 'compensation: nominal'") != std::string::npos);
  CHECK((t.out + t.err).find("[1/") == std::string::npos);  // refused before any stage ran
  for (const std::string cmd : {"verify", "tune"}) {
    const auto k = RunAuvform(cmd + " '" + dir / "class.yaml" + "' --out '" + dir / "o2" + "'", dir);
    INFO(cmd << ": " << k.err);
    CHECK(k.exit_code == 2);
    CHECK(k.err.find("declares a model-uncertainty class") != std::string::npos);
  }
}

}  // namespace verify_cli_test_file
}  // namespace auvform
