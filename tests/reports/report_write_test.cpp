// Writing a report in-process (reports/report_writer.hpp) from a short run whose other
// stages did not run: every missing part says which command produces it, and a full disk
// leaves no half-written report.
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>

#include "run/ablation.hpp"
#include "report_test_support.hpp"
#include "reports/gnuplot.hpp"
#include "reports/report_stages.hpp"
#include "reports/report_writer.hpp"
#include "reports/staging_dir.hpp"

namespace auvform::report {
namespace report_write_test_file {

using report_test::ReadText;
using report_test::TempDir;
namespace fs = std::filesystem;

/// A 10 s run of the short scenario and its ablation; verification, the monitor and the
/// adversary are marked as not run.
ReportData ShortData(const std::string& out_dir) {
  Scenario sc = LoadScenarioFile(report_test::SourcePath("tests/reports/short_formation.yaml"));
  ReportData d;
  d.original_t_final = sc.integrator.t_final;
  sc.integrator.t_final = 10.0;
  d.scenario = sc;
  d.options = MakeReportOptions("tests/reports/short_formation.yaml", out_dir, true);
  d.reproduce_command = "./auvform report tests/reports/short_formation.yaml --out " + out_dir + " --quick";
  d.gnuplot_version = GnuplotVersion();
  d.runs = RunAblation(sc, false);
  d.monitor_absence = {"auvform lyapunov", "this test runs no monitor"};
  d.certificate_absence = {"auvform verify", "this test runs no verification"};
  d.adversary_absence = {"auvform adversary", "this test runs no search"};
  return d;
}

std::vector<std::string> Siblings(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST_CASE("a report without verification, monitor or adversary says which command makes each part") {
  TempDir root;
  const WrittenReport written = WriteReport(ShortData(root / "report"));
  const std::string html = ReadText(root / "report/index.html");
  for (const char* command : {"auvform verify", "auvform lyapunov", "auvform adversary"}) {
    CHECK(html.find(std::string("produced by <code>") + command + "</code>") != std::string::npos);
  }
  // The figures that need those stages are replaced by a note, never left blank.
  for (const char* id : {"lyapunov", "disturbance", "o7_boxes"}) {
    const std::size_t at = html.find(std::string("<div class=\"absent\" id=\"fig-") + id + "\">");
    REQUIRE(at != std::string::npos);
    CHECK(html.find("Not drawn:", at) < html.find("</div>", at));
    CHECK_FALSE(fs::exists(root / (std::string("report/figures/") + id + ".svg")));
  }
  CHECK(html.find("NOT RUN") != std::string::npos);
  CHECK(written.index_path == root / "report/index.html");
  CHECK(written.terminal_summary.find("O5") != std::string::npos);
  // Every NOT RUN (and INCONCLUSIVE) row of the terminal table says why on the line under it.
  std::vector<std::string> lines;
  for (std::size_t at = 0, end; at < written.terminal_summary.size(); at = end + 1) {
    end = std::min(written.terminal_summary.find('\n', at), written.terminal_summary.size());
    lines.push_back(written.terminal_summary.substr(at, end - at));
  }
  int not_run = 0;
  for (std::size_t i = 1; i + 1 < lines.size(); ++i) {
    const std::string verdict = lines[i].size() > 26 ? lines[i].substr(26, 12) : "";
    if (verdict.rfind("NOT RUN", 0) != 0 && verdict.rfind("INCONCLUSIVE", 0) != 0) continue;
    INFO(lines[i]);
    ++not_run;
    CHECK(lines[i + 1].rfind(std::string(26, ' ') + "why: not in this report: ", 0) == 0);
  }
  CHECK(not_run >= 7);  // O1-O4 and O6-O8 have no stage here, nor O5
  CHECK(written.terminal_summary.find("report: " + root / "report/index.html") != std::string::npos);
  // The figures that need only the run are drawn (the O3 map is computed from the gains).
  for (const char* id : {"trajectories", "formation_error", "ablation", "torques-0", "adaptation", "o3_heatmap"}) {
    CHECK(fs::exists(root / (std::string("report/figures/") + id + ".svg")));
  }
  CHECK(Siblings(root.path()) == std::vector<std::string>{"report"});
}

TEST_CASE("a full disk fails the report with a clear error and leaves the previous one intact") {
  TempDir root;
  const std::string dest = root / "report";
  fs::create_directories(dest);
  report_test::WriteText(dest + "/index.html", "previous report");
  const ReportData data = ShortData(dest);
  const std::string message_file = root / "message.txt";
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {  // a file-size limit makes every large write fail with EFBIG, as a full disk does
    ::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{200 * 1024, 200 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &limit);
    int code = 1;
    std::string message = "no error";
    try {
      WriteReport(data);
    } catch (const std::exception& e) {
      message = e.what();
      code = 0;
    }
    std::FILE* f = std::fopen(message_file.c_str(), "w");
    std::fputs(message.c_str(), f);
    std::fclose(f);
    ::_exit(code);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  REQUIRE(WIFEXITED(status));
  const std::string message = ReadText(message_file);
  INFO(message);
  CHECK(WEXITSTATUS(status) == 0);
  CHECK(message.find("File too large") != std::string::npos);
  CHECK(message.find('\n') == std::string::npos);
  CHECK(ReadText(dest + "/index.html") == "previous report");
  CHECK(Siblings(root.path()) == std::vector<std::string>{"message.txt", "report"});
}

}  // namespace report_write_test_file
}  // namespace auvform::report
