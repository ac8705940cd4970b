#pragma once
/// @file
/// Ctrl-C handling: the CLI installs a SIGINT/SIGTERM handler that only sets a
/// flag; long loops poll it and stop, and the command writes what it has, marked
/// "partial": true, "interrupted": true, then exits with 128 + signal (130 for SIGINT).
/// A second signal ends the process at once (same exit code); files already written stay
/// whole because every output is written atomically (common/atomic_file.hpp).
///
/// Who polls: the simulator's state check after every step (model/simulator-inl.hpp, so
/// the adversary's double and AutoDiff runs too) throws Interrupted; the branch-and-bound
/// treats the request like an exhausted time budget (the boxes left stay undecided).

#include <atomic>
#include <stdexcept>
#include <string>

namespace auvform {

/// A run stopped because the user asked (SIGINT/SIGTERM); what() says where.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace interrupt_detail {
/// Signals received so far (async-signal-safe: lock-free atomics only).
inline std::atomic<int> g_count{0};
/// The first signal's number.
inline std::atomic<int> g_signal{0};
}  // namespace interrupt_detail

/// True once SIGINT/SIGTERM arrived (or RequestInterrupt was called). Cheap: one relaxed
/// atomic load, meant to be polled in inner loops.
inline bool InterruptRequested() {
  return interrupt_detail::g_count.load(std::memory_order_relaxed) > 0;
}

/// Throws Interrupted "interrupted by SIGINT at t = T s".
[[noreturn]] void ThrowInterrupted(double t);

/// Polled by the simulator after every step: throws Interrupted when requested.
inline void ThrowIfInterrupted(double t) {
  if (InterruptRequested()) ThrowInterrupted(t);
}

/// Installs the handler for SIGINT and SIGTERM (the CLI does, once, before a command). The
/// first signal sets the flag and prints one line on stderr; the second calls _exit.
void InstallInterruptHandlers();

/// "SIGINT", "SIGTERM" (the first signal received), or "SIGINT" when none arrived.
const char* InterruptSignalName();

/// 128 + the first signal's number: 130 for SIGINT, 143 for SIGTERM.
int InterruptExitCode();

/// Sets the flag as if `signal_number` had arrived (tests; no message, no exit).
void RequestInterrupt(int signal_number);

/// Clears the flag (tests).
void ResetInterrupt();

}  // namespace auvform
