#pragma once
/// The kinematic world process (architecture.md, "Processes and topics", KINEMATIC mode): every
/// robot follows its active trajectory exactly (a trajectory becomes active at its activation
/// time; one arriving after it is discarded, App. C.5.2). It publishes the sim clock at a
/// configurable real-time factor, odometry and teammate shapes+states per robot, and collision
/// and goal events computed with the batch lab's definitions (metrics::MetricsRecorder, docs/lab.md).
/// The run ends as a lab run does (all at goal, settled, or the scenario duration).

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "metrics/metrics.hpp"
#include "scenario/run_setup.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/logging.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"
#include "planning/timed_trajectory.hpp"
#include "service_kit/trace.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrnav::world {

/// World-specific command-line options.
struct WorldOptions {
  /// Readers of the event topics (recorders) to wait for before the clock starts, >= 0.
  int expect_readers{0};
};

using planning::TimedTrajectory;

/// What one robot executes: the active trajectory (its end is held) or, before the first one,
/// its start position at rest; trajectories waiting for their activation time.
class RobotMotion {
 public:
  /// A robot at rest at `start`.
  explicit RobotMotion(const Vector3& start) : hold_(start) {}
  /// Queues a trajectory; drops queued ones it supersedes (activation at or after its own).
  void enqueue(TimedTrajectory trajectory);
  /// Activates the newest queued trajectory whose activation time is <= t; true when one was.
  bool activate(double t);
  /// Derivative k of the executed position at time t.
  [[nodiscard]] Vector3 derivative(double t, int k) const;
  /// Speed bound of the active trajectory [m/s] (0 at rest).
  [[nodiscard]] double speedBound() const { return active_ ? active_->speed_bound : 0.0; }
  /// The active trajectory; empty before the first activation.
  [[nodiscard]] const std::optional<TimedTrajectory>& active() const { return active_; }

 private:
  Vector3 hold_;
  std::optional<TimedTrajectory> active_;
  std::vector<TimedTrajectory> pending_;
};

/// The world service. Identity type. The constructor creates every DDS entity (throws
/// dds::ProfileError / dds::DdsError) and draws the run (scenario::drawRun).
class KinematicWorld {
 public:
  KinematicWorld(service_kit::ServiceContext& context, const WorldOptions& options);
  ~KinematicWorld();
  KinematicWorld(const KinematicWorld&) = delete;
  KinematicWorld& operator=(const KinematicWorld&) = delete;

  /// Waits for the planners (and recorders), runs until the end of the run or a signal, and
  /// returns the exit code (0; 1 when the planners never matched).
  [[nodiscard]] int run();

 private:
  bool waitForPeers();
  void receiveTrajectories(double t);
  void publishClock(double t);
  void publishStates(double t);
  void recordMetrics(double t_prev, double t);
  [[nodiscard]] std::optional<std::string> endReason(double t) const;
  void linger(double t);
  [[nodiscard]] std::string summaryDetail(const std::string& end_reason, double t) const;

  service_kit::ServiceContext& context_;
  WorldOptions options_;
  const scenario::Scenario& scenario_;
  const service_kit::WorldStackConfig& config_;
  scenario::RunSetup world_;
  dds::Participant participant_;
  service_kit::Lifecycle lifecycle_;
  service_kit::TracedWriter<msgs::Clock> clock_writer_;
  service_kit::TracedWriter<msgs::Odometry> odometry_writer_;
  service_kit::TracedWriter<msgs::TeammateShapeState> teammate_writer_;
  dds::Writer<msgs::CollisionEvent> collision_writer_;
  dds::Writer<msgs::GoalReachedEvent> goal_writer_;
  dds::Reader<msgs::Trajectory> trajectory_reader_;
  service_kit::EndpointMonitor monitor_;
  service_kit::RateLimiter late_log_;
  std::vector<RobotMotion> motions_;
  metrics::MetricsRecorder metrics_;
  std::vector<metrics::CollisionState> last_collisions_;
  std::vector<bool> last_at_goal_;
  std::vector<std::uint32_t> goals_reached_;
  std::uint64_t plans_received_{0};
  std::uint64_t plans_late_{0};
  std::uint64_t plans_activated_{0};
  std::uint64_t collision_events_{0};
  std::uint64_t goal_events_{0};
  double measured_rtf_{0.0};
};

}  // namespace mrnav::world
