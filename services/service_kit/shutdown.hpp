#pragma once
/// SIGINT/SIGTERM handling (conventions, "Services"): the handlers only set a flag; the service's
/// loop polls it and shuts down cleanly.

#include <chrono>

namespace mrnav::service_kit {

/// Installs SIGINT and SIGTERM handlers. They stay installed after destruction (the process is
/// then on its way out: a repeated signal during exit must not turn a clean exit code 0 into a
/// death by signal); a later instance re-arms them. One instance at a time; identity type.
class ShutdownSignal {
 public:
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// True once a signal arrived or request() was called.
  [[nodiscard]] bool requested() const;
  /// The signal number received, 0 when none (or requested programmatically).
  [[nodiscard]] int signalNumber() const;
  /// Asks for shutdown from inside the process.
  void request();
  /// Sleeps up to `timeout`, returning early (true) when shutdown is requested.
  bool waitFor(std::chrono::nanoseconds timeout) const;
};

}  // namespace mrnav::service_kit
