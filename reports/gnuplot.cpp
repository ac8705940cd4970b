#include "reports/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace auvform {
namespace report {
namespace {

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string FirstLines(const std::string& text, int n) {
  std::istringstream in(text);
  std::string out, line;
  for (int i = 0; i < n && std::getline(in, line); ++i) {
    if (!out.empty()) out += " | ";
    out += line;
  }
  return out;
}

struct Outcome {
  int status{0};
  std::string err;
};

/// Runs `program args...` in `dir`, stdout discarded, stderr captured.
Outcome Spawn(const std::vector<std::string>& argv, const std::string& dir, bool keep_stdout,
              std::string* out) {
  char err_name[] = "/tmp/auvform-gnuplot-XXXXXX";
  char out_name[] = "/tmp/auvform-gnuplot-out-XXXXXX";
  const int err_fd = ::mkstemp(err_name);
  const int out_fd = keep_stdout ? ::mkstemp(out_name) : -1;
  if (err_fd < 0 || (keep_stdout && out_fd < 0)) {
    throw GnuplotError(std::string("cannot create a temporary file for gnuplot: ") +
                       std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  if (keep_stdout) {
    posix_spawn_file_actions_adddup2(&actions, out_fd, 1);
  } else {
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  }
  posix_spawn_file_actions_adddup2(&actions, err_fd, 2);
  if (!dir.empty()) posix_spawn_file_actions_addchdir_np(&actions, dir.c_str());
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  Outcome outcome;
  if (rc == 0) {
    while (::waitpid(pid, &outcome.status, 0) < 0 && errno == EINTR) {
    }
  }
  ::close(err_fd);
  if (out_fd >= 0) ::close(out_fd);
  outcome.err = ReadAll(err_name);
  ::unlink(err_name);
  if (keep_stdout) {
    *out = ReadAll(out_name);
    ::unlink(out_name);
  }
  if (rc != 0) {
    throw GnuplotError("cannot run '" + argv[0] + "' (" + std::strerror(rc) +
                       "): the report draws its figures with gnuplot; install the Debian "
                       "package gnuplot-nox (listed in scripts/packages.txt)");
  }
  return outcome;
}

}  // namespace

std::string GnuplotProgram() {
  const char* env = std::getenv("AUVFORM_GNUPLOT");
  return env != nullptr && *env != '\0' ? env : "gnuplot";
}

std::string GnuplotVersion() {
  std::string out;
  const Outcome o = Spawn({GnuplotProgram(), "--version"}, "", true, &out);
  if (!WIFEXITED(o.status) || WEXITSTATUS(o.status) != 0) {
    throw GnuplotError("'" + GnuplotProgram() + " --version' failed: " + FirstLines(o.err, 2));
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

void RunGnuplot(const std::string& dir, const std::string& script) {
  std::string unused;
  const Outcome o = Spawn({GnuplotProgram(), script}, dir, false, &unused);
  const std::string where = "gnuplot " + script + " (in " + dir + ")";
  if (WIFSIGNALED(o.status)) {
    throw GnuplotError(where + " was killed by signal " + std::to_string(WTERMSIG(o.status)));
  }
  if (WEXITSTATUS(o.status) != 0) {
    throw GnuplotError(where + " failed with exit status " +
                       std::to_string(WEXITSTATUS(o.status)) + ": " + FirstLines(o.err, 4));
  }
  if (!o.err.empty()) throw GnuplotError(where + " reported: " + FirstLines(o.err, 4));
}

std::string EnhancedLiteral(const std::string& plain) {
  std::string out;
  for (const char c : plain) {
    if (c == '\'') {
      out += "''";
      continue;
    }
    if (std::strchr("_^{}@&~\\", c) != nullptr) out += '\\';
    out += c;
  }
  return out;
}

std::string PlainText(const std::string& enhanced) {
  std::string out;
  for (std::size_t i = 0; i < enhanced.size(); ++i) {
    const char c = enhanced[i];
    if (c == '\\' && i + 1 < enhanced.size()) {
      out += enhanced[++i];
    } else if (c != '_' && c != '^' && c != '{' && c != '}') {
      out += c;
    }
  }
  return out;
}

}  // namespace report
}  // namespace auvform
