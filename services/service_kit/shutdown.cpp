#include "service_kit/shutdown.hpp"

#include <atomic>
#include <csignal>
#include <stdexcept>
#include <thread>

namespace mrnav::service_kit {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};
std::atomic<bool> g_installed{false};
static_assert(std::atomic<int>::is_always_lock_free, "signal handler needs a lock-free flag");

extern "C" void onSignal(int signal_number) {
  g_signal.store(signal_number);
  g_requested.store(true);
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (g_installed.exchange(true)) {
    throw std::logic_error("ShutdownSignal: only one instance per process");
  }
  g_signal.store(0);
  g_requested.store(false);
  struct sigaction action {};
  action.sa_handler = &onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

ShutdownSignal::~ShutdownSignal() { g_installed.store(false); }

bool ShutdownSignal::requested() const { return g_requested.load(); }

int ShutdownSignal::signalNumber() const { return g_signal.load(); }

void ShutdownSignal::request() { g_requested.store(true); }

bool ShutdownSignal::waitFor(std::chrono::nanoseconds timeout) const {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  constexpr auto kPoll = std::chrono::milliseconds(5);
  while (!requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) {
      return false;
    }
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(kPoll, deadline - now));
  }
  return true;
}

}  // namespace mrnav::service_kit
