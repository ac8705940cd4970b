#pragma once
/// @file
/// Shared helpers of the libFuzzer targets in fuzz/: a finding is reported with
/// Fail (message on stderr, then abort, which libFuzzer records as a crash and saves the
/// input), path-based readers get their input through a per-process scratch folder, and
/// each target can write its own seed corpus (AUVFORM_FUZZ_WRITE_SEEDS=DIR) because the
/// valid inputs depend on the built-in scenario (its hash, its adversary grid).

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace auvform::fuzz {

/// Reports a violated contract and aborts (libFuzzer saves the input as crash-*).
[[noreturn]] inline void Fail(const std::string& what) {
  std::fprintf(stderr, "auvform fuzz: FINDING: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

/// A scratch folder private to this process ("/tmp/auvform-fuzz-PID"), created once.
inline const std::string& ScratchDir() {
  static const std::string dir = [] {
    const char* base = std::getenv("TMPDIR");
    std::string d = std::string(base && *base ? base : "/tmp") + "/auvform-fuzz-" +
                    std::to_string(::getpid());
    std::error_code ec;
    std::filesystem::create_directories(d, ec);
    if (ec) Fail("cannot create " + d + ": " + ec.message());
    return d;
  }();
  return dir;
}

/// Writes `bytes` to `path` (truncating); aborts when that is impossible.
inline void WriteBytes(const std::string& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Fail("cannot write " + path);
}

/// The folder named by AUVFORM_FUZZ_WRITE_SEEDS, or "" when seeds are not wanted.
inline std::string SeedRequest() {
  const char* dir = std::getenv("AUVFORM_FUZZ_WRITE_SEEDS");
  return dir ? std::string(dir) : std::string();
}

}  // namespace auvform::fuzz
