#pragma once
/// The world process (architecture.md, "Processes and topics"): a thin adapter over the world
/// dynamics (sim/dynamics, docs/physics.md). It owns time and I/O: it steps the dynamics chosen
/// by `stack.world.dynamics`, hands it the robots' commands - trajectories on the reference or
/// active topic (kinematic: followed exactly, late ones discarded, App. C.5.2) or motor speeds
/// (rigid_body) - publishes the sim clock at the configured real-time factor (or as fast as the
/// controllers allow, in lock-step), odometry and teammate shapes+states per robot, the dynamic
/// obstacles, and collision and goal events computed with the batch lab's definitions
/// (metrics::MetricsRecorder, docs/lab.md). The run ends as a lab run does (all at goal,
/// settled, or the scenario duration).

#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "dynamics/dynamics.hpp"
#include "metrics/metrics.hpp"
#include "scenario/run_setup.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/logging.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"
#include "service_kit/start_check.hpp"
#include "service_kit/trace.hpp"

#include <nlohmann/json.hpp>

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
  /// Checkpoint file written every stack.world.checkpoint_period_s (empty: none).
  std::string checkpoint;
  /// A checkpoint (sim::readCheckpointFile) to resume the run from, null for a fresh run.
  nlohmann::json resume;
  /// The file `resume` was read from, for messages.
  std::string resume_file;
};

/// The world service. Identity type. The constructor creates every DDS entity (throws
/// dds::ProfileError / dds::DdsError), draws the run (scenario::drawRun) and builds its dynamics
/// (sim::makeDynamics); with options.resume it restores the dynamics and the event bookkeeping
/// from that checkpoint (throws UsageError when it does not belong to this scenario, seed and
/// dynamics), so that the run continues at the checkpoint's time (docs/faults.md).
class WorldService {
 public:
  WorldService(service_kit::ServiceContext& context, const WorldOptions& options);
  ~WorldService();
  WorldService(const WorldService&) = delete;
  WorldService& operator=(const WorldService&) = delete;

  /// Waits for the robots' processes (and recorders), runs until the end of the run or a signal,
  /// and returns the exit code (0; 1 when the robots' processes never matched).
  [[nodiscard]] int run();

 private:
  bool waitForPeers();
  /// The start handshake's endpoints and their matched counts now (docs/deploy.md, "Start-up").
  [[nodiscard]] std::vector<service_kit::StartCheck> startChecks() const;
  void receiveCommands(double t);
  void waitForLockStep(double t);
  void advance(double t_prev, double t);
  void reportNotices();
  void recordMetrics(double t);
  void publishClock(double t);
  void publishStates(double t);
  [[nodiscard]] std::optional<std::string> endReason(double t) const;
  void linger(double t);
  [[nodiscard]] std::string summaryDetail(const std::string& end_reason, double t) const;
  [[nodiscard]] nlohmann::json checkpointContent(std::int64_t step, double t) const;
  void restore(const nlohmann::json& checkpoint);
  void writeCheckpoint(std::int64_t step, double t);

  service_kit::ServiceContext& context_;
  WorldOptions options_;
  const scenario::Scenario& scenario_;
  const service_kit::WorldStackConfig& config_;
  scenario::RunSetup run_;
  std::unique_ptr<sim::Dynamics> dynamics_;
  dds::Participant participant_;
  service_kit::Lifecycle lifecycle_;
  service_kit::TracedWriter<msgs::Clock> clock_writer_;
  service_kit::TracedWriter<msgs::Odometry> odometry_writer_;
  service_kit::TracedWriter<msgs::TeammateShapeState> teammate_writer_;
  std::optional<dds::Writer<msgs::DynamicObstacleShapesStates>> obstacle_writer_;
  dds::Writer<msgs::CollisionEvent> collision_writer_;
  dds::Writer<msgs::GoalReachedEvent> goal_writer_;
  std::optional<dds::Reader<msgs::Trajectory>> trajectory_reader_;
  std::optional<dds::Reader<msgs::MotorSpeeds>> motor_reader_;
  service_kit::EndpointMonitor monitor_;
  service_kit::RateLimiter late_log_;
  service_kit::RateLimiter rejected_log_;
  metrics::MetricsRecorder metrics_;
  std::vector<metrics::CollisionState> last_collisions_;
  std::vector<bool> last_at_goal_;
  std::vector<std::uint32_t> goals_reached_;
  std::vector<double> last_command_stamp_;  ///< per robot: stamp of its newest motor command [s]
  std::uint64_t plans_received_{0};
  std::uint64_t commands_received_{0};
  std::uint64_t commands_rejected_{0};
  std::uint64_t lock_step_misses_{0};
  std::uint64_t collision_events_{0};
  std::uint64_t goal_events_{0};
  double measured_rtf_{0.0};
  std::int64_t resume_step_{0};   ///< loop step the run starts from (a restored checkpoint's)
  double last_checkpoint_s_{-1.0};
  std::uint64_t checkpoints_written_{0};
  std::uint64_t checkpoint_failures_{0};
};

}  // namespace mrnav::world
