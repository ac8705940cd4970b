#pragma once
/// @file
/// The auvform command line: one Register* per subcommand (app/cmd_*.cpp) and the
/// common entry point that maps errors to exit codes (README.md "Exit codes"):
///   0 success · 1 other error (I/O, internal) · 2 bad input (scenario file or usage)
///   3 the simulation failed (partial outputs written, status "failed").
///   130 interrupted by SIGINT (143: SIGTERM); partial outputs marked "interrupted".

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>

#include "scenario/scenario.hpp"

namespace auvform::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitSimulationFailed = 3;
/// 128 + SIGINT: stopped by Ctrl-C, partial results written and marked (common/interrupt.hpp).
inline constexpr int kExitInterrupted = 130;

/// Bad command-line use that CLI11 cannot detect (exit 2, "auvform: error: ...").
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Ends a command with `code` after it printed its own messages.
[[noreturn]] void Exit(int code);

/// Under `mpirun -np N` (N > 1), a command that does not distribute its work and writes files
/// (every rank would run it in full and write the same files): rank 0 says so and every rank
/// ends with exit 2. Returns at once without mpirun or with one rank.
void RefuseSeveralRanks(const std::string& command);
/// The same for a command that writes nothing: it runs on rank 0 alone, which says so; false
/// on the other ranks, which end with exit 0 and print nothing.
bool OnRankZeroOnly(const std::string& command);

/// The scenario named on the command line, or the built-in default when `path` is empty.
Scenario LoadScenarioArgument(const std::string& path, std::optional<std::uint64_t> seed);

void RegisterSimulate(CLI::App& app);
void RegisterValidate(CLI::App& app);
void RegisterLyapunov(CLI::App& app);
void RegisterVerify(CLI::App& app);
void RegisterCheckCertificate(CLI::App& app);
void RegisterReport(CLI::App& app);
void RegisterAdversary(CLI::App& app);  // app/cmd_adversary.cpp (theory §7)
void RegisterReplay(CLI::App& app);     // app/cmd_replay.cpp
void RegisterTune(CLI::App& app);       // app/cmd_tune.cpp (docs/theory.md §8.8)
void RegisterCampaign(CLI::App& app);   // app/cmd_campaign.cpp (docs/theory.md §8.10)

/// Parses argv, runs the chosen subcommand and returns the exit code. Never throws.
int Run(CLI::App& app, int argc, char** argv);

}  // namespace auvform::cli
