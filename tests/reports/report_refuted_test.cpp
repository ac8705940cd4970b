// A report with REFUTED verdicts (fixture report_refuted: gains too weak for the
// disturbance bound) shows each witness and the command that replays it; the missing
// adversary section names its command; given --campaign DIR, the page has the campaign's
// section and histograms, and the campaign directory its own page.
#include "report_test_support.hpp"

namespace auvform::report_test {
namespace report_refuted_test_file {

const std::string kDir = RefutedReport();

TEST_CASE("O7 is REFUTED and the page shows its witness and the replay command") {
  const nlohmann::json cert = ReadJson(kDir + "/certificate.json");
  const nlohmann::json* o7 = nullptr;
  for (const auto& o : cert.at("obligations")) {
    if (o.at("recipe") == "O7.core") o7 = &o;
  }
  REQUIRE(o7 != nullptr);
  REQUIRE(o7->at("verdict") == "REFUTED");
  const std::string html = ReadText(kDir + "/index.html");
  const std::string id = o7->at("id");
  const std::size_t box = html.find("<div class=\"witness\" id=\"witness-" + id + "\">");
  REQUIRE(box != std::string::npos);
  const std::string witness = html.substr(box, html.find("</div>", box) - box);
  // The witness is the certificate's: the start of the diverging run and where it ends.
  const auto& replay = o7->at("witness").at("replay");
  for (const char* key : {"e0", "d", "e_final"}) {
    INFO(key);
    CHECK(witness.find("&quot;" + std::string(key) + "&quot;:" + replay.at(key).dump()) != std::string::npos);
  }
  CHECK(witness.find("./auvform check-certificate " + kDir + "/certificate.json") != std::string::npos);
  CHECK(html.find("href=\"#witness-" + id + "\"") != std::string::npos);  // linked from the table row
}

TEST_CASE("the printed replay command re-checks the witness and accepts it") {
  const CommandResult r = RunShell("'" + Binary() + "' check-certificate '" + kDir + "/certificate.json'");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("every REFUTED row of the report has a witness and a replay command") {
  const nlohmann::json report = ReadJson(kDir + "/report.json");
  int refuted = 0;
  for (const auto& o : report.at("obligations")) {
    if (o.at("verdict") != "REFUTED") continue;
    ++refuted;
    INFO(o.at("id").get<std::string>());
    CHECK_FALSE(o.at("witness").is_null());
    CHECK(o.at("replay").get<std::string>().rfind("./auvform ", 0) == 0);
  }
  CHECK(refuted >= 2);  // O3 and O7
  const std::string md = ReadText(kDir + "/summary.md");
  CHECK(md.find("REFUTED** — ") != std::string::npos);
  CHECK(md.find("Replay: `./auvform check-certificate") != std::string::npos);
}

TEST_CASE("the adversary section that could not run says why and which command produces it") {
  const std::string html = ReadText(kDir + "/index.html");
  CHECK_FALSE(fs::exists(kDir + "/adversary.json"));
  const std::size_t fig = html.find("<div class=\"absent\" id=\"fig-disturbance\">");
  REQUIRE(fig != std::string::npos);
  const std::string note = html.substr(fig, html.find("</div>", fig) - fig);
  CHECK(note.find("adversary") != std::string::npos);
  CHECK(note.find("<code>auvform adversary</code>") != std::string::npos);
  const nlohmann::json report = ReadJson(kDir + "/report.json");
  for (const auto& o : report.at("obligations")) {
    if (o.at("id") == "O6") CHECK(o.at("verdict") == "NOT RUN");
  }
}

TEST_CASE("report --campaign DIR shows the campaign tables and histograms, and the campaign has its own page") {
  const std::string campaign_dir = AUVFORM_TEST_CAMPAIGN_DIR;
  const nlohmann::json c = ReadJson(campaign_dir + "/campaign.json");
  REQUIRE(c.at("counts").at("samples") == 6);
  CHECK(c.at("torque_limits").at("tau_u") == 300.0);
  const std::string html = ReadText(kDir + "/index.html");
  const std::size_t at = html.find("<h2 id=\"campaign\">Campaign</h2>");
  REQUIRE(at != std::string::npos);
  const std::string section = html.substr(at, html.find("<h2", at + 10) - at);
  CHECK(section.find(campaign_dir + "/campaign.json") != std::string::npos);
  // The worst sample is listed with the command that re-runs it alone.
  const nlohmann::json& worst = c.at("worst_late_error").at(0);
  CHECK(section.find(worst.at("rerun").get<std::string>()) != std::string::npos);
  CHECK(section.find("lyapunov.A_NN") != std::string::npos);
  for (const char* id : {"campaign-late-error", "campaign-peak-torque", "campaign-saturated-time"}) {
    INFO(id);
    CHECK(html.find("<img src=\"figures/" + std::string(id) + ".svg\"") != std::string::npos);
    CHECK(!ReadText(kDir + "/figures/" + id + ".svg").empty());
    CHECK(!ReadText(campaign_dir + "/figures/" + id + ".svg").empty());
  }
  // The limit is drawn in the torque histogram.
  CHECK(ReadText(kDir + "/figures/campaign-peak-torque.gp").find("limit 300 N") != std::string::npos);
  const std::string page = ReadText(campaign_dir + "/index.html");
  CHECK(page.find("<h1>Campaign: report_test</h1>") != std::string::npos);
  CHECK(page.find("Throughput") != std::string::npos);
  CHECK(page.find(worst.at("rerun").get<std::string>()) != std::string::npos);
  // The reproduce command names the campaign.
  CHECK(html.find("--campaign " + campaign_dir) != std::string::npos);
}

}  // namespace report_refuted_test_file
}  // namespace auvform::report_test
