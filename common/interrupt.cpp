#include "common/interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

namespace auvform {
namespace {

static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free atomics");

constexpr char kFirstMessage[] =
    "\nauvform: interrupted: stopping and writing the partial results "
    "(press Ctrl-C again to quit at once)\n";
constexpr char kSecondMessage[] = "\nauvform: interrupted again: quitting at once\n";

void Write(const char* text, std::size_t size) {
  const ssize_t ignored = ::write(STDERR_FILENO, text, size);
  (void)ignored;
}

extern "C" void OnSignal(int signal_number) {
  const int count = interrupt_detail::g_count.fetch_add(1) + 1;
  if (count == 1) {
    interrupt_detail::g_signal.store(signal_number);
    Write(kFirstMessage, sizeof kFirstMessage - 1);
    return;
  }
  Write(kSecondMessage, sizeof kSecondMessage - 1);
  ::_exit(128 + interrupt_detail::g_signal.load());
}

}  // namespace

void ThrowInterrupted(double t) {
  char text[96];
  std::snprintf(text, sizeof text, "interrupted by %s at t = %.6g s", InterruptSignalName(), t);
  throw Interrupted(text);
}

void InstallInterruptHandlers() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

const char* InterruptSignalName() {
  return interrupt_detail::g_signal.load() == SIGTERM ? "SIGTERM" : "SIGINT";
}

int InterruptExitCode() {
  const int s = interrupt_detail::g_signal.load();
  return 128 + (s > 0 ? s : SIGINT);
}

void RequestInterrupt(int signal_number) {
  interrupt_detail::g_signal.store(signal_number);
  interrupt_detail::g_count.fetch_add(1);
}

void ResetInterrupt() {
  interrupt_detail::g_count.store(0);
  interrupt_detail::g_signal.store(0);
}

}  // namespace auvform
