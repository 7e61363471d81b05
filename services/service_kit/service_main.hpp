#pragma once
/// The one main() of every MRNAV process (conventions, "Services"): parse arguments, load the
/// profiles and the scenario, install signal handlers, run the service, map the outcome to an
/// exit code. Exit codes: 0 success (also after SIGINT/SIGTERM), 2 bad arguments or
/// configuration (UsageError, core::ConfigError, dds::ProfileError), 1 any other failure.

#include "dds/clock.hpp"
#include "dds/participant.hpp"
#include "dds/validation.hpp"
#include "service_kit/options.hpp"
#include "service_kit/shutdown.hpp"
#include "service_kit/stack_config.hpp"
#include "service_kit/trace.hpp"

#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <string>

namespace mrnav::service_kit {

/// Exit codes of every MRNAV process.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadConfig = 2;

/// What a service body receives; everything is valid for the duration of the body.
struct ServiceContext {
  const ServiceSpec& spec;
  const ServiceOptions& options;
  const StackScenario& config;
  ShutdownSignal& shutdown;
  PublicationTrace& trace;

  /// --seed, or the scenario's seed.
  [[nodiscard]] std::uint64_t seed() const;
  /// Domain, participant name "<process>[/<robot>]" and link seed salt (robot id + 1, 0 for
  /// global processes, mixed with --seed when given so that every run seed draws its own link
  /// streams).
  [[nodiscard]] dds::ParticipantOptions participantOptions() const;
  /// The served robot; throws UsageError for a global process.
  [[nodiscard]] RobotId robot() const;
  /// Validation against the scenario's robots (ids 0 .. n-1).
  [[nodiscard]] dds::ValidationContext validation() const;
  /// The clock of --clock: the world's clock topic (dds::SimClock on `participant`) or wall time.
  [[nodiscard]] std::unique_ptr<dds::Clock> makeClock(const dds::Participant& participant) const;
};

/// Exit code for an exception that reached main().
[[nodiscard]] int exitCodeFor(const std::exception& e);

/// Runs `body` as process `spec` with argv; returns the exit code. The only place exceptions
/// are caught at the process boundary.
[[nodiscard]] int runService(int argc, char** argv, const ServiceSpec& spec,
                             const std::function<int(ServiceContext&)>& body);

}  // namespace mrnav::service_kit
