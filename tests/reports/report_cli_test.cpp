// `auvform report` failing cleanly: an unwritable target or a full disk gives one clear
// error line and leaves no half-written report (the previous one stays as it was).
#include "report_test_support.hpp"

namespace auvform::report_test {
namespace report_cli_test_file {

std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// The lines of stderr that are not progress ("auvform report: ...").
std::vector<std::string> ErrorLines(const std::string& err) {
  std::vector<std::string> out;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("auvform report:", 0) != 0 && !line.empty()) out.push_back(line);
  }
  return out;
}

const std::string kScenario = SourcePath("tests/reports/refuted_core.yaml");

TEST_CASE("an unwritable report directory is one clear error before any stage runs") {
  TempDir root;
  WriteText(root / "file", "not a directory");
  const CommandResult r = RunShell("'" + Binary() + "' report '" + kScenario + "' --quick --out '" + root / "file/report" + "'");
  CHECK(r.exit_code == 1);
  const auto lines = ErrorLines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("auvform: error: ", 0) == 0);
  CHECK(lines[0].find(root / "file") != std::string::npos);
  CHECK(r.err.find("[1/4]") == std::string::npos);  // failed before the simulation
  CHECK(Entries(root.path()) == std::vector<std::string>{"file"});
}

TEST_CASE("a read-only parent folder is one clear error before any stage runs, also for root") {
  TempDir root;
  fs::create_directories(root / "ro");
  fs::permissions(root / "ro", fs::perms::owner_read | fs::perms::owner_exec);
  // Root would write into it anyway: the run gives up the capabilities that allow that.
  const CommandResult r = RunShellWithoutFileOverride("'" + Binary() + "' report '" + kScenario +
                                                      "' --quick --out '" + root / "ro/report" + "'");
  INFO(r.err);
  CHECK(r.exit_code == 1);
  const auto lines = ErrorLines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("auvform: error: ", 0) == 0);
  CHECK(lines[0].find(root / "ro") != std::string::npos);
  CHECK(lines[0].find("Permission denied") != std::string::npos);
  CHECK(r.err.find("[1/4]") == std::string::npos);  // failed before the simulation
  CHECK(Entries(root / "ro").empty());
}

TEST_CASE("a full disk is one clear error and leaves the previous report as it was") {
  TempDir root;
  const std::string dest = root / "report";
  fs::create_directories(dest);
  WriteText(dest + "/index.html", "previous report");
  // A file-size limit makes large writes fail with EFBIG as a full disk does (ENOSPC);
  // SIGXFSZ is ignored so the write fails instead of killing the process.
  const CommandResult r = RunShell("bash -c \"trap '' XFSZ; ulimit -f 256; exec '" + Binary() + "' report '" +
                                   kScenario + "' --quick --out '" + dest + "'\"");
  INFO(r.err);
  CHECK(r.exit_code == 1);
  const auto lines = ErrorLines(r.err);
  REQUIRE(lines.size() == 1);
  CHECK(lines[0].rfind("auvform: error: ", 0) == 0);
  CHECK(lines[0].find("File too large") != std::string::npos);
  CHECK(ReadText(dest + "/index.html") == "previous report");
  CHECK(Entries(root.path()) == std::vector<std::string>{"report"});
  CHECK(Entries(dest) == std::vector<std::string>{"index.html"});
}

TEST_CASE("report needs a formation scenario and says so") {
  TempDir root;
  const CommandResult r = RunShell("'" + Binary() + "' report '" + SourcePath("scenarios/open_loop_step.yaml") +
                                   "' --out '" + root / "report" + "'");
  CHECK(r.exit_code == 2);
  CHECK(r.err.find("formation scenario") != std::string::npos);
  CHECK(Entries(root.path()).empty());
}

}  // namespace report_cli_test_file
}  // namespace auvform::report_test
