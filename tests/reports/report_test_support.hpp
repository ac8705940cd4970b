#pragma once
// Helpers of the report tests (tests/reports/): running programs, reading the report's
// files, the text of an SVG, and rendering a page in headless Chromium.

#include <stdlib.h>
#include <sys/wait.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace auvform::report_test {

namespace fs = std::filesystem;

/// A fresh directory under /tmp, removed with its content at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "auvform-report-XXXXXX").string();
    if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::permissions(path_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

inline std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

struct CommandResult {
  int exit_code{-1};
  std::string out, err;
};

/// Runs a shell command line, capturing stdout and stderr.
inline CommandResult RunShell(const std::string& command) {
  TempDir scratch;
  const std::string out = scratch / "stdout", err = scratch / "stderr";
  const int status = std::system((command + " >'" + out + "' 2>'" + err + "'").c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadText(out);
  r.err = ReadText(err);
  return r;
}

/// Lowers, for the calling thread until scope exit, the capabilities by which root writes
/// where a folder's mode forbids it (CAP_DAC_OVERRIDE, CAP_DAC_READ_SEARCH, CAP_FOWNER): a
/// read-only folder is then read-only also when the tests run as root, as CI does. Another
/// user holds none of them and is unchanged. Throws if they cannot be lowered.
class WithoutFileOverride {
 public:
  WithoutFileOverride();
  ~WithoutFileOverride();
  WithoutFileOverride(const WithoutFileOverride&) = delete;
  WithoutFileOverride& operator=(const WithoutFileOverride&) = delete;

 private:
  std::uint32_t saved_effective_[2]{};
};

/// RunShell in a child that gives up those capabilities for good (its bounding set too, so
/// the programs it starts as root do not regain them). Throws if the child cannot.
CommandResult RunShellWithoutFileOverride(const std::string& command);

inline std::string Binary() { return AUVFORM_BINARY; }
inline std::string SourcePath(const std::string& relative) { return std::string(AUVFORM_SOURCE_DIR) + "/" + relative; }

/// The report made by the ctest fixture (tests/reports/CMakeLists.txt).
inline std::string QuickReport() { return AUVFORM_TEST_REPORT_DIR; }
inline std::string RefutedReport() { return AUVFORM_TEST_REFUTED_REPORT_DIR; }
inline std::string ArtifactDir() { return AUVFORM_TEST_ARTIFACT_DIR; }

inline nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadText(path)); }

/// The text of every <text> element of an SVG (tspans joined, entities decoded,
/// whitespace collapsed).
std::vector<std::string> SvgTexts(const std::string& svg);

/// Whitespace collapsed to single spaces, trimmed.
std::string Collapse(const std::string& text);

/// The values of attribute `name` of every `tag` element of an HTML page.
std::vector<std::string> Attributes(const std::string& html, const std::string& tag, const std::string& name);

/// The result of loading a page in headless Chromium.
struct PageLoad {
  bool ran{false};              ///< Chromium started and dumped a DOM
  bool load_check_done{false};  ///< the page's inline load check ran (data-load-check)
  int images{-1};               ///< number of <img> elements
  std::string broken_images;    ///< src of images that failed to load, space separated
  std::string page_errors;      ///< errors the page recorded (failed loads, script errors)
  std::vector<std::string> console;  ///< console messages Chromium logged
  int height{0};                ///< page height [CSS px]
  std::string log;              ///< Chromium's stderr, for failure messages
};

/// Loads `html` (a file) in headless Chromium and reads what the page's load check
/// recorded; with `screenshot` non-empty also writes a full-page PNG there.
PageLoad LoadPage(const std::string& html, const std::string& screenshot);

}  // namespace auvform::report_test
