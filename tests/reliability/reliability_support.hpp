#pragma once
// Helpers of the reliability tests: the CLI started in the background (to send
// it signals), waiting with a deadline, CSV checks and scenario texts derived from the
// shipped ones. Builds on tests/app/app_test_support.hpp (TempDir, RunAuvform, ReadText).

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tests/common/cli_support.hpp"

extern char** environ;

namespace auvform::test {

/// The latency allowed between a signal and the process's exit [s]: a command stops within
/// a second. Under AddressSanitizer every allocation and the partial writes are several
/// times slower, so that build allows 5 s; the Release tree checks the second.
#if defined(AUVFORM_SANITIZER_TREE)
inline constexpr double kStopLatency = 5.0;
#else
inline constexpr double kStopLatency = 1.0;
#endif

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// The built CLI running in the background, stdout/stderr going to files in `scratch`.
class BackgroundAuvform {
 public:
  BackgroundAuvform(const std::vector<std::string>& args, const TempDir& scratch)
      : out_(scratch / ".bg-stdout"), err_(scratch / ".bg-stderr") {
    std::vector<std::string> argv_text{AUVFORM_BINARY};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (auto& a : argv_text) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&actions, scratch.path().c_str());
    // Its own process group, as a terminal job: Signal() reaches the children too (gnuplot).
    posix_spawnattr_t attributes;
    posix_spawnattr_init(&attributes);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
    posix_spawnattr_setpgroup(&attributes, 0);
    const int rc = posix_spawn(&pid_, argv[0], &actions, &attributes, argv.data(), environ);
    posix_spawnattr_destroy(&attributes);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) throw std::runtime_error("posix_spawn failed");
  }
  ~BackgroundAuvform() {
    if (!status_) {  // a failed test must not leave the process running
      ::kill(-pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  BackgroundAuvform(const BackgroundAuvform&) = delete;
  BackgroundAuvform& operator=(const BackgroundAuvform&) = delete;

  /// Sends the signal to the process group, as Ctrl-C in a terminal does.
  void Signal(int signal_number) const { ::kill(-pid_, signal_number); }

  /// Waits until stderr contains `needle` or the process ended or `seconds` passed.
  bool WaitForStderr(const std::string& needle, double seconds) {
    const auto t0 = Clock::now();
    while (SecondsSince(t0) < seconds) {
      if (ReadText(err_).find(needle) != std::string::npos) return true;
      if (Poll()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
  }

  /// The exit code (or −signal) once the process ended within `seconds`, else nullopt.
  std::optional<int> WaitForExit(double seconds) {
    const auto t0 = Clock::now();
    while (!Poll() && SecondsSince(t0) < seconds) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    if (!status_) return std::nullopt;
    return WIFEXITED(*status_) ? WEXITSTATUS(*status_) : -WTERMSIG(*status_);
  }

  std::string out() const { return ReadText(out_); }
  std::string err() const { return ReadText(err_); }

 private:
  bool Poll() {
    if (status_) return true;
    int status = 0;
    if (::waitpid(pid_, &status, WNOHANG) == pid_) status_ = status;
    return status_.has_value();
  }

  std::string out_, err_;
  pid_t pid_{-1};
  std::optional<int> status_;
};

/// Every data row of a CSV text has as many fields as the header, each a finite number;
/// returns the first column (t) of every row.
inline std::vector<double> CheckCsvRows(const std::string& text) {
  const std::vector<std::string> lines = Lines(text);
  REQUIRE(!lines.empty());
  const auto fields = [](const std::string& line) {
    return static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
  };
  const std::size_t width = fields(lines[0]);
  std::vector<double> t;
  std::string problem;  // the first bad row, checked once below (millions of fields)
  for (std::size_t i = 1; i < lines.size() && problem.empty(); ++i) {
    if (fields(lines[i]) != width) problem = "row " + std::to_string(i) + " has another width";
    const char* p = lines[i].c_str();
    for (std::size_t k = 0; k < width && problem.empty(); ++k) {
      char* end = nullptr;
      const double v = std::strtod(p, &end);
      if (end == p || !std::isfinite(v)) problem = "row " + std::to_string(i) + ", field " + std::to_string(k);
      if (k == 0) t.push_back(v);
      p = *end == ',' ? end + 1 : end;
    }
  }
  INFO(problem);
  REQUIRE(problem.empty());
  return t;
}

/// scenarios/paper_default.yaml with `from` replaced by `to` (which must occur once).
inline std::string PaperDefaultWith(const std::string& from, const std::string& to) {
  return ReplaceFirst(ReadText(SourcePath("scenarios/paper_default.yaml")), from, to);
}

inline nlohmann::json ReadJsonFile(const std::string& path) {
  return nlohmann::json::parse(ReadText(path));
}

}  // namespace auvform::test
