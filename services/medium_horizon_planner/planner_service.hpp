#pragma once
/// The medium_horizon_planner process (App. C.5) running the scenario's planner (RLSS, eBVC,
/// DREAM, ...) on what it receives over DDS: its own odometry, teammates' shapes and states, the
/// dynamic obstacles' shapes and states with its own behavior_predictor's predictions (handed to
/// the planner as its registry entry's DynamicObstacleInput asks, planning::addSensedObstacles,
/// as in the batch lab), and the static obstacles of the scenario's real map, loaded in-process
/// until the map_server exists. It plans
/// at its own period on the clock, starts each plan at the projected state one planning lag
/// ahead (App. C.5.1) and publishes it on the reference trajectory topic with that activation
/// time; plans that finish after their activation time are dropped (App. C.5.2).

#include "dds/clock.hpp"
#include "dds/participant.hpp"
#include "dds/reader.hpp"
#include "planning/dsht/detection_frames.hpp"
#include "planning/dsht/hyperplane_trajectories.hpp"
#include "planning/plan_history.hpp"
#include "planning/planner.hpp"
#include "planning/registry.hpp"
#include "scenario/run_setup.hpp"
#include "service_kit/lifecycle.hpp"
#include "service_kit/logging.hpp"
#include "service_kit/monitor.hpp"
#include "service_kit/service_main.hpp"
#include "service_kit/teammates.hpp"
#include "service_kit/trace.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace mrnav::mhp {

/// Planning counters of one process, published in its final lifecycle event.
struct PlanningStatistics {
  std::uint64_t iterations{0};  ///< plan() calls
  std::uint64_t failures{0};    ///< calls without a usable plan (status != success, or late)
  std::uint64_t late{0};        ///< successful plans that finished after their activation time
  std::uint64_t fallbacks{0};   ///< plans that are the planner's safe fallback (PlanResult::fallback)
  double planning_s{0.0};       ///< summed wall time of plan() [s]
  std::vector<double> call_ms;  ///< wall time of every plan() call [ms]
  std::map<std::string, std::uint64_t> statuses;                  ///< by toString(PlanStatus)
  std::map<std::string, std::pair<std::uint64_t, double>> stages;  ///< calls, seconds per stage
  std::map<std::string, std::uint64_t> projections;               ///< by toString(planning::Projection)
  std::uint64_t dsht_holds{0};     ///< iterations skipped because the DSHT active set said hold
  std::uint64_t exceptions{0};     ///< plan() calls that threw (a bug; counted as failures)
  std::uint64_t signals_sent{0};   ///< own planning-success signals published
  /// Newest own signal published again in a planning period without a new one
  /// (simulation.dsht.repeat_signals, docs/dsht.md "Repeated signals").
  std::uint64_t signals_repeated{0};
  std::uint64_t signals_received{0};  ///< teammates' signals applied or found stale
  /// Own plans that took effect more than U after the previous one's stamp (the bound U of
  /// docs/dsht.md "Upper bound U" broken by this robot; always 0 without U).
  std::uint64_t bound_violations{0};
  /// Planning iterations whose newest own BehaviorPredictions was older than
  /// PlannerStackConfig::prediction_timeout_s (dropped: obstacles planned without hypotheses).
  std::uint64_t stale_predictions{0};
  /// Iterations with dynamic obstacles but no own BehaviorPredictions received yet.
  std::uint64_t missing_predictions{0};
  /// Obstacle predictions whose hypotheses the model classes refused (dds::toHypotheses threw).
  std::uint64_t rejected_predictions{0};
  double max_obstacle_age_s{0.0};    ///< oldest dynamic obstacle sample planned with [s]
  double max_prediction_age_s{0.0};  ///< oldest prediction planned with [s]
};

/// A successful plan whose success signal goes out when the plan takes effect (Sec. 5.5.3: a
/// teammate may discard the hyperplanes older than the stamp only once this robot executes the
/// plan made with them).
struct PendingSignal {
  double stamp_s{0.0};       ///< information time of the plan's active set [s]
  double activation_s{0.0};  ///< when the plan takes effect [s]
  std::uint64_t iteration{0};
};

/// The planner service. Identity type; the constructor creates every DDS entity and the planner
/// (throws core::ConfigError for bad planner parameters, dds::ProfileError / dds::DdsError).
class PlannerService {
 public:
  explicit PlannerService(service_kit::ServiceContext& context);
  ~PlannerService();
  PlannerService(const PlannerService&) = delete;
  PlannerService& operator=(const PlannerService&) = delete;

  /// Plans every replanning period until SIGINT/SIGTERM; returns the exit code.
  [[nodiscard]] int run();

 private:
  void receive();
  /// Publishes the success signals of plans that have taken effect by `now_s`.
  void releaseSignals(double now_s);
  void planOnce(double start_s);
  /// Teammates as RLSS sees them at `at_s`, inflated for asynchrony; `ego` is the own position.
  [[nodiscard]] std::vector<planning::SensedRobot> sensedTeammates(double at_s, const Vector3& ego) const;
  /// Appends the newest dynamic obstacle sample (and, for kPredicted, the fresh predictions) to
  /// `snapshot` for a plan started at `start_s`.
  void addDynamicObstacles(double start_s, planning::Snapshot& snapshot);
  [[nodiscard]] std::string statisticsDetail() const;
  /// At a planning start: publishes the newest own success signal again unless a new one went out
  /// since the previous start (docs/dsht.md "Repeated signals").
  void repeatSignal(double now_s);
  /// Writes the success signal (robot_, planning_start_s, iteration) stamped `now_s`; false when
  /// the writer refused it.
  bool writeSignal(double now_s, double planning_start_s, std::uint64_t iteration);
  /// Link counters of the participant that carries the planning signals.
  [[nodiscard]] nlohmann::json radioStatistics() const;

  service_kit::ServiceContext& context_;
  const scenario::Scenario& scenario_;
  const service_kit::PlannerStackConfig& config_;
  RobotId robot_;
  scenario::RunSetup world_;
  const scenario::RobotSetup& setup_;
  dds::Participant participant_;
  /// The inter-robot radio (planning signals) when it is not the on-board link; null otherwise.
  std::unique_ptr<dds::Participant> radio_;
  service_kit::Lifecycle lifecycle_;
  std::unique_ptr<dds::Clock> clock_;
  dds::Reader<msgs::Odometry> odometry_reader_;
  dds::Reader<msgs::TeammateShapeState> teammate_reader_;
  service_kit::TracedWriter<msgs::Trajectory> trajectory_writer_;
  dds::Writer<msgs::PlanningSignal> signal_writer_;
  dds::Reader<msgs::PlanningSignal> signal_reader_;
  /// How the planner senses dynamic obstacles (its registry entry).
  planning::DynamicObstacleInput obstacle_input_;
  /// Dynamic obstacle states (when the scenario has dynamic obstacles).
  std::optional<dds::Reader<msgs::DynamicObstacleShapesStates>> obstacle_reader_;
  /// The own behavior_predictor's output (with obstacle_reader_, for kPredicted planners).
  std::optional<dds::Reader<msgs::BehaviorPredictions>> prediction_reader_;
  std::optional<dds::DynamicObstaclesSample> obstacles_;
  std::optional<dds::BehaviorPredictionsSample> predictions_;
  service_kit::EndpointMonitor monitor_;
  service_kit::RateLimiter failure_log_;
  service_kit::RateLimiter stale_log_;  ///< stale or refused predictions
  std::unique_ptr<planning::Planner> planner_;
  std::optional<dds::OdometrySample> odometry_;
  service_kit::TeammateStates teammates_;
  planning::PlanHistory history_;
  PlanningStatistics stats_;
  /// DSHT bookkeeping (Sec. 5.5) for planners registered with a separator; empty otherwise.
  std::optional<planning::dsht::HyperplaneTrajectories> dsht_;
  /// Detection frames from the world's teammate-shape publications (with dsht_).
  std::optional<planning::dsht::DetectionFrames> frames_;
  std::vector<PendingSignal> pending_signals_;
  /// A new own signal was published since the previous planning start.
  bool signalled_{false};
  /// Iteration of the newest own signal published (what a repeat carries).
  std::uint64_t signalled_iteration_{0};
};

}  // namespace mrnav::mhp
