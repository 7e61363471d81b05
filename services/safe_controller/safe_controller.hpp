#pragma once
/// The safe_controller process (App. C.6, Fig. 7.3): on every odometry sample of its robot it
/// samples the tracked trajectory at the odometry stamp, computes the Lee controller's desired
/// acceleration, makes it safe with the safety barrier filter against teammates
/// (teammate_shapes_and_states), dynamic obstacles (dynamic_obstacle_shapes_and_states, constant
/// velocity) and the scenario's static obstacles (in-process until the map_server exists; each box
/// covered by control::coveringSpheres), all as bounding spheres, and publishes the resulting motor speeds stamped with the odometry stamp.
/// The tracked trajectory is the reference or active trajectory topic (activated at its
/// activation time, late ones discarded, App. C.5.2) or the scenario's desired trajectory.

#include "control/lee_controller.hpp"
#include "control/sbc.hpp"
#include "dds/clock.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "dds/writer.hpp"
#include "scenario/run_setup.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/logging.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"
#include "service_kit/teammates.hpp"
#include "dynamics/robot_motion.hpp"
#include "service_kit/trace.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrnav::safe_controller {

/// Counters of one process, published in its final lifecycle event.
struct ControllerStatistics {
  std::uint64_t steps{0};              ///< motor commands published
  std::uint64_t unmodified{0};         ///< SBC left the desired acceleration alone
  std::uint64_t modified{0};           ///< SBC changed it
  std::uint64_t braking{0};            ///< SBC infeasible: braking action
  std::uint64_t solver_failures{0};    ///< braking because the solver failed
  std::uint64_t inside_safety{0};      ///< steps with a neighbour inside D_s
  std::uint64_t trajectories{0};       ///< trajectories received
  std::uint64_t late_trajectories{0};  ///< received after their activation time (discarded)
  double max_step_us{0.0};             ///< slowest controller + SBC step [us], wall time
  double sum_step_us{0.0};
  /// Tracking error |p - p_ref| at every control step [m]: what the planner's projection
  /// tolerance (stack.planner.projection_tolerance_m) has to absorb.
  double max_tracking_error_m{0.0};
  double sum_sq_tracking_error_m2{0.0};
};

/// The service. Identity type; the constructor creates every DDS entity (throws
/// dds::ProfileError / dds::DdsError, core::ConfigError for bad controller parameters).
class SafeController {
 public:
  explicit SafeController(service_kit::ServiceContext& context);
  ~SafeController();
  SafeController(const SafeController&) = delete;
  SafeController& operator=(const SafeController&) = delete;

  /// Controls on every odometry sample until SIGINT/SIGTERM; returns the exit code.
  [[nodiscard]] int run();

 private:
  void receive();
  void step(const dds::OdometrySample& odometry);
  [[nodiscard]] control::ReferenceSample referenceAt(double t) const;
  [[nodiscard]] std::vector<control::SbcNeighbour> neighbours(const Vector3& ego, double t) const;
  [[nodiscard]] std::string statisticsDetail() const;

  service_kit::ServiceContext& context_;
  const scenario::Scenario& scenario_;
  const service_kit::ControllerStackConfig& config_;
  RobotId robot_;
  scenario::RunSetup world_;
  const scenario::RobotSetup& setup_;
  control::LeeController lee_;
  control::SafetyBarrierFilter sbc_;
  geometry::AlignedBox shape_;     ///< own collision shape at the origin
  double radius_{0.0};             ///< its bounding-sphere radius [m]
  std::vector<control::SbcNeighbour> static_spheres_;
  dds::Participant participant_;
  service_kit::Lifecycle lifecycle_;
  std::unique_ptr<dds::Clock> clock_;
  dds::Reader<msgs::Odometry> odometry_reader_;
  dds::Reader<msgs::TeammateShapeState> teammate_reader_;
  dds::Reader<msgs::DynamicObstacleShapesStates> obstacle_reader_;
  std::unique_ptr<dds::Reader<msgs::Trajectory>> trajectory_reader_;
  service_kit::TracedWriter<msgs::MotorSpeeds> motor_writer_;
  service_kit::EndpointMonitor monitor_;
  service_kit::RateLimiter late_log_;
  service_kit::RateLimiter braking_log_;
  sim::RobotMotion motion_;  ///< tracked trajectory: queued, activated, played back
  std::vector<dds::OdometrySample> pending_odometry_;
  double last_command_stamp_{-1e300};
  service_kit::TeammateStates teammates_;
  std::optional<dds::DynamicObstaclesSample> obstacles_;
  ControllerStatistics stats_;
};

}  // namespace mrnav::safe_controller
