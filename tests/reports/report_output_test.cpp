// The files of a complete quick report (fixture report_quick: every stage ran): figures,
// page, summary, certificate, traces, and the reproduction commands it prints.
#include <algorithm>
#include <map>
#include <set>

#include "report_test_support.hpp"

namespace auvform::report_test {
namespace report_output_test_file {

const std::string kDir = QuickReport();

std::set<std::string> ManifestIds() {
  std::set<std::string> ids;
  for (const auto& f : ReadJson(kDir + "/figures/manifest.json")) ids.insert(f.at("id").get<std::string>());
  return ids;
}

bool Contains(const std::vector<std::string>& texts, const std::string& wanted) {
  return std::find(texts.begin(), texts.end(), Collapse(wanted)) != texts.end();
}

/// Replaces the leading "./auvform" of a printed command by the built binary.
std::string Runnable(const std::string& command) {
  std::string c = command.substr(0, command.find("   #"));
  REQUIRE(c.rfind("./auvform ", 0) == 0);
  return "cd '" + std::string(AUVFORM_SOURCE_DIR) + "' && '" + Binary() + "'" + c.substr(9);
}

TEST_CASE("every figure exists, is well-formed SVG, and has a title and axes labelled with units") {
  REQUIRE(RunShell("command -v xmllint").exit_code == 0);  // Debian libxml2-utils (scripts/packages-test.txt)
  const nlohmann::json manifest = ReadJson(kDir + "/figures/manifest.json");
  REQUIRE(manifest.size() >= 10);
  for (const auto& f : manifest) {
    const std::string file = kDir + "/figures/" + f.at("file").get<std::string>();
    INFO(file);
    REQUIRE(fs::exists(file));
    const CommandResult lint = RunShell("xmllint --noout '" + file + "'");
    INFO(lint.err);
    CHECK(lint.exit_code == 0);
    const std::string svg = ReadText(file);
    const std::vector<std::string> texts = SvgTexts(svg);
    const std::string title = f.at("title");
    CHECK(title.size() > 10);
    CHECK(Contains(texts, title));
    CHECK(svg.find("<title>" + title + "</title>") != std::string::npos);
    REQUIRE(f.at("axes").size() >= 2);
    for (const auto& axis : f.at("axes")) {
      const std::string label = axis;
      INFO(label);
      CHECK(std::regex_search(label, std::regex("\\[[^\\]]+\\]")));  // a unit in brackets
      CHECK(Contains(texts, label));
    }
  }
}

TEST_CASE("the page shows every figure of the manifest, and every drawn figure is in it") {
  const std::string html = ReadText(kDir + "/index.html");
  std::set<std::string> shown, files;
  for (const std::string& src : Attributes(html, "img", "src")) {
    REQUIRE(src.rfind("figures/", 0) == 0);
    shown.insert(fs::path(src).stem().string());
  }
  for (const auto& e : fs::directory_iterator(kDir + "/figures")) {
    if (e.path().extension() == ".svg") files.insert(e.path().stem().string());
  }
  CHECK(shown == ManifestIds());
  CHECK(files == ManifestIds());
  for (const char* id : {"trajectories", "formation_error", "ablation", "torques-0", "torques-1", "lyapunov",
                         "adaptation", "disturbance", "o3_heatmap", "o7_boxes"}) {
    CHECK(ManifestIds().count(id) == 1);
  }
}

TEST_CASE("index.html is self-contained: nothing is fetched from the network") {
  const std::string html = ReadText(kDir + "/index.html");
  CHECK(html.find("Content-Security-Policy") != std::string::npos);
  CHECK(html.find("<link") == std::string::npos);
  for (const char* tag : {"img", "script", "a", "iframe"}) {
    for (const char* attr : {"src", "href"}) {
      for (const std::string& v : Attributes(html, tag, attr)) {
        INFO(v);
        CHECK(v.find("://") == std::string::npos);
        if (v[0] != '#') CHECK(fs::exists(kDir + "/" + v));
      }
    }
  }
}

TEST_CASE("the page's provenance matches the scenario file and the binary") {
  const std::string html = ReadText(kDir + "/index.html");
  const CommandResult sha = RunShell("sha256sum '" + SourcePath("tests/reports/short_formation.yaml") + "'");
  REQUIRE(sha.exit_code == 0);
  CHECK(html.find(sha.out.substr(0, 64)) != std::string::npos);
  const CommandResult version = RunShell("'" + Binary() + "' --version");
  CHECK(html.find(Collapse(version.out)) != std::string::npos);
  CHECK(html.find("docs/theory.md §§2–8 are a reconstruction of the paper (only its eqs. 1–6 survive)") != std::string::npos);
  for (const char* section : {"provenance", "verdicts", "key-figures", "figures", "bounds", "assumptions", "reproduce"}) {
    CHECK(html.find(std::string("<h2 id=\"") + section + "\"") != std::string::npos);
  }
  // The ablation table's heading names its three runs.
  CHECK(html.find("<h3>Ablation: full controller, NN off, NN and robust term off</h3>") != std::string::npos);
}

TEST_CASE("the verdict table carries every obligation with its verdict, in colour and text") {
  const std::string html = ReadText(kDir + "/index.html");
  const nlohmann::json cert = ReadJson(kDir + "/certificate.json");
  const nlohmann::json report = ReadJson(kDir + "/report.json");
  std::map<std::string, std::string> verdicts;
  for (const auto& o : report.at("obligations")) verdicts[o.at("id")] = o.at("verdict");
  for (const auto& o : cert.at("obligations")) {
    const std::string id = o.at("id");
    INFO(id);
    CHECK(verdicts[id] == o.at("verdict").get<std::string>());  // the page shows the certificate's verdict
    const std::size_t row = html.find("<tr id=\"row-" + id + "\">");
    REQUIRE(row != std::string::npos);
    CHECK(html.find(o.at("verdict").get<std::string>() + "</span>", row) < html.find("</tr>", row));
  }
  const nlohmann::json lyap = ReadJson(kDir + "/lyapunov.json");
  CHECK(verdicts["O5.F_identity"] == lyap.at("vehicles").at(0).at("F_check").at("verdict").get<std::string>());
  CHECK(verdicts["O6"] == ReadJson(kDir + "/adversary.json").at("O6").at("verdict").get<std::string>());
  // The full run's budget test next to O4.nn_budget: what the run's lyapunov.json gives.
  bool refuted = false;
  for (const auto& v : lyap.at("vehicles")) refuted = refuted || v.at("assumptions").at("budget_test").at("verdict") == "REFUTED";
  CHECK(verdicts["O4.nn_budget.run"] == (refuted ? "REFUTED" : "NOT REFUTED"));
  CHECK(html.find("<tr id=\"row-O4.nn_budget.run\">") != std::string::npos);
  for (const char* g : {"O1", "O2", "O3", "O4", "O5", "O6", "O7", "O8"}) {
    CHECK(html.find(std::string("<td><strong>") + g + "</strong></td>") != std::string::npos);
  }
  // A badge's colour class always matches its text: INCONCLUSIVE never looks like a pass
  // (the assumptions' badges carry "(sampled)", and are never PROVED).
  const std::regex badge(
      "<span class=\"badge (v-[a-z]+)\">[^< ]* (PROVED|NOT REFUTED|REFUTED|INCONCLUSIVE|NOT RUN)( \\(sampled\\))?</span>");
  const std::map<std::string, std::string> cls = {{"PROVED", "v-proved"}, {"REFUTED", "v-refuted"},
                                                  {"INCONCLUSIVE", "v-inconclusive"}, {"NOT RUN", "v-notrun"},
                                                  {"NOT REFUTED", "v-notrefuted"}};
  int badges = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), badge); it != std::sregex_iterator(); ++it, ++badges) {
    CHECK((*it)[1].str() == cls.at((*it)[2].str()));
    if ((*it)[3].matched) CHECK((*it)[2].str() != "PROVED");
  }
  CHECK(html.find("(sampled)</span>") != std::string::npos);  // the assumptions measured on the run
  CHECK(html.find("✔ held") == std::string::npos);
  CHECK(badges > static_cast<int>(cert.at("obligations").size()));
}

TEST_CASE("every INCONCLUSIVE and NOT RUN row says why, in report.json and summary.md") {
  const std::string md = ReadText(kDir + "/summary.md");
  const nlohmann::json report = ReadJson(kDir + "/report.json");
  int undecided = 0;
  for (const auto& o : report.at("obligations")) {
    const std::string verdict = o.at("verdict"), id = o.at("id"), reason = o.at("reason");
    if (verdict != "INCONCLUSIVE" && verdict != "NOT RUN") continue;
    INFO(id << " " << verdict);
    ++undecided;
    CHECK(reason.size() > 10);
    std::string cell;  // the reason as the Markdown cell writes it
    for (const char c : reason) cell += c == '|' ? std::string("\\|") : std::string(1, c);
    const std::size_t row = md.find("| `" + id + "` | **" + verdict);
    REQUIRE(row != std::string::npos);
    CHECK(md.substr(row, md.find('\n', row) - row).find("| " + cell + " |") != std::string::npos);
  }
  CHECK(undecided >= 1);
}

TEST_CASE("summary.md carries the verdict table and the key figures") {
  const std::string md = ReadText(kDir + "/summary.md");
  for (const char* g : {"| O1 |", "| O2 |", "| O3 |", "| O4 |", "| O5 |", "| O6 |", "| O7 |"}) CHECK(md.find(g) != std::string::npos);
  CHECK(md.find("## Key figures") != std::string::npos);
  CHECK(md.find("late formation error") != std::string::npos);
  CHECK(md.find("reconstruction of the paper") != std::string::npos);
  // Whether the search converged, as adversary.json's starts say (the 8-variable search of
  // this fixture converges; the default's 820 do not within their iterations).
  const nlohmann::json adversary = ReadJson(kDir + "/adversary.json");
  bool all_converged = true;
  for (const auto& s : adversary.at("ipopt_starts")) all_converged = all_converged && s.at("success").get<bool>();
  const std::string row = "| worst-case search (Ipopt, §7.4) | ";
  REQUIRE(md.find(row) != std::string::npos);
  const std::string text = md.substr(md.find(row) + row.size());
  CHECK(text.rfind(all_converged ? "converged in " : "not converged in ", 0) == 0);
  if (!all_converged) CHECK(text.find("a lower bound on the worst case") != std::string::npos);
}

TEST_CASE("the quick report's search is budgeted in Ipopt iterations, the wall time only capped") {
  // --quick caps the scenario's max_iter (60 by default here) at 15 per start and lowers the
  // wall-time safety cap to 20 s, not below the scenario's own 2 s: a busy machine runs the
  // same iterations as an idle one unless that cap stops it, which the start's status says.
  const nlohmann::json adversary = ReadJson(kDir + "/adversary.json");
  const nlohmann::json& config = adversary.at("config");
  CHECK(config.at("max_iter") == 15);
  CHECK(config.at("budget_seconds") == 2.0);
  REQUIRE_FALSE(adversary.at("ipopt_starts").empty());
  for (const auto& s : adversary.at("ipopt_starts")) {
    INFO(s.dump());
    CHECK(s.at("iterations").get<int>() <= 15);
    const std::string status = s.at("status");
    if (s.at("iterations").get<int>() == 15 && !s.at("success").get<bool>()) CHECK(status == "Maximum_Iterations_Exceeded");
  }
}

TEST_CASE("the report's certificate passes the independent re-check") {
  const CommandResult r = RunShell("'" + Binary() + "' check-certificate '" + kDir + "/certificate.json'");
  INFO(r.out << r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("every figure redraws from the kept data with the command the page prints") {
  const std::string html = ReadText(kDir + "/index.html");
  TempDir copy;
  fs::copy(kDir + "/figures", copy / "figures", fs::copy_options::recursive);
  for (const std::string& id : ManifestIds()) {
    INFO(id);
    CHECK(html.find("&amp;&amp; gnuplot " + id + ".gp</code>") != std::string::npos);
    fs::remove(copy / ("figures/" + id + ".svg"));
    const CommandResult r = RunShell("cd '" + copy / "figures" + "' && gnuplot " + id + ".gp");
    CHECK(r.exit_code == 0);
    CHECK(r.err.empty());
    CHECK(fs::file_size(copy / ("figures/" + id + ".svg")) > 1000);
  }
}

TEST_CASE("the worst case of the report replays with the printed command") {
  const std::string html = ReadText(kDir + "/index.html");
  const std::size_t at = html.find("./auvform replay ");
  REQUIRE(at != std::string::npos);
  std::string line = html.substr(at, html.find('\n', at) - at);
  line = std::regex_replace(line, std::regex("&#39;"), "'");
  const CommandResult r = RunShell(Runnable(line));
  INFO(line << "\n" << r.out << r.err);
  CHECK(r.exit_code == 0);
}

TEST_CASE("the CSV traces have a header with units and full rows") {
  for (const char* name : {"trajectory.csv", "trajectory-nn_off.csv", "lyapunov.csv", "worst_disturbance.csv"}) {
    INFO(name);
    std::istringstream in(ReadText(kDir + "/" + name));
    std::string header, row;
    REQUIRE(std::getline(in, header));
    CHECK(header.rfind("t[s]", 0) == 0);
    const auto columns = std::count(header.begin(), header.end(), ',');
    int rows = 0;
    while (std::getline(in, row)) {
      CHECK(std::count(row.begin(), row.end(), ',') == columns);
      ++rows;
    }
    CHECK(rows > 1);
  }
}

TEST_CASE("the O3 heat map, drawn from the transformation, agrees with O3's certified sup") {
  const nlohmann::json cert = ReadJson(kDir + "/certificate.json");
  for (const auto& o : cert.at("obligations")) {
    if (o.at("recipe") != "O3.box") continue;
    const int k = o.at("inputs").at("channel");
    std::istringstream in(ReadText(kDir + "/figures/o3_heatmap-" + std::string(1, "uqr"[k]) + ".dat"));
    double grid_max = 0.0, theta, psi, value;
    std::string line;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream(line) >> theta >> psi >> value;
      grid_max = std::max(grid_max, value);
    }
    const double sup = o.at("details").at("certified_sup");
    INFO(o.at("id").get<std::string>() << ": grid max " << grid_max << ", certified sup " << sup);
    CHECK(grid_max <= sup);           // the certified sup bounds every attitude
    CHECK(grid_max >= 0.98 * sup);    // and the grid comes close to it
  }
}

TEST_CASE("the report carries docs/theory.md and links each obligation group to its section") {
  const std::string theory = ReadText(kDir + "/theory.md");
  const std::string source = ReadText(std::string(AUVFORM_SOURCE_DIR) + "/docs/theory.md");
  CHECK(theory == source);
  const std::string html = ReadText(kDir + "/index.html");
  CHECK(html.find("<a href=\"theory.md\">theory.md</a> (a copy of the project's docs/theory.md") !=
        std::string::npos);
  CHECK(html.find("Verdicts O1–O8</h2>") != std::string::npos);
  for (int k = 1; k <= 8; ++k) {
    const std::string group = "O" + std::to_string(k);
    INFO(group);
    // The group's row links a section of theory.md, and that section is the group's own.
    const std::size_t row = html.find("<tr><td><strong>" + group + "</strong></td>");
    REQUIRE(row != std::string::npos);
    const std::string link = "<a href=\"theory.md\">theory.md</a> §";
    const std::size_t at = html.find(link, row);
    REQUIRE(at != std::string::npos);
    const std::size_t from = at + link.size();
    const std::string section = html.substr(from, html.find("</small>", from) - from);
    INFO("links §" << section);
    CHECK(theory.find("\n### " + section + " " + group + " ") != std::string::npos);
  }
}

}  // namespace report_output_test_file
}  // namespace auvform::report_test
