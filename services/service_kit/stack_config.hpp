#pragma once
/// The stack's own section of a scenario file (`stack:`): what only the multi-process stack needs
/// (world pacing, planner asynchrony margins). The rest of the file is an ordinary scenario
/// (common/scenario) shared with the batch lab. Keys are documented in docs/deploy.md.

#include "control/lee_controller.hpp"
#include "control/sbc.hpp"
#include "core/config.hpp"
#include "dynamics/make_dynamics.hpp"
#include "prediction/behavior_predictor.hpp"
#include "scenario/scenario.hpp"

#include <string>
#include <vector>

namespace mrnav::service_kit {

/// World process (services/world).
struct WorldStackConfig {
  /// Dynamics the world runs: `kinematic` (robots follow their trajectories exactly) or
  /// `rigid_body` (Bullet quadrotors driven by motor speed commands), docs/physics.md.
  sim::DynamicsKind dynamics{sim::DynamicsKind::kKinematic};
  double step_s{0.01};               ///< world loop step (clock and metrics) [s], > 0
  /// Requested sim-time rate / wall-time rate, >= 0; 0 = as fast as the processes allow (only
  /// with lock_step).
  double real_time_factor{1.0};
  /// rigid_body only: after every odometry publication wait until every robot not in its safe
  /// descent has sent a motor command stamped at or after it (lock-step on the clock).
  bool lock_step{false};
  /// Longest wall time one lock-step wait lasts [s], > 0; robots still silent are not waited for
  /// in that step (their command timeout then applies in sim time).
  double lock_step_timeout_s{1.0};
  double odometry_period_s{0.02};    ///< odometry and teammate publication period [s], >= step
  double start_timeout_s{60.0};      ///< wall time to wait for the robots' and recorders' endpoints to match (service_kit::StartCheck) [s], > 0
  /// Topic whose trajectories the robots follow: `reference` (medium_horizon_planner output,
  /// until the commander exists) or `active` (commander output).
  std::string trajectory_topic{"reference"};
  double end_linger_s{1.0};          ///< wall time the world keeps running after the end [s], >= 0
  /// Sim time between two checkpoints of a world run with --checkpoint (a restartable world,
  /// docs/faults.md) [s], >= odometry_period_s; a checkpoint is written with an odometry
  /// publication, so a restarted world repeats at most this much sim time.
  double checkpoint_period_s{0.1};
  sim::RigidBodyConfig rigid_body;   ///< rigid_body dynamics parameters and vehicles
  sim::DynamicObstaclesConfig dynamic_obstacles;  ///< simulated dynamic obstacles (both dynamics)

  template <class V>
  void visitFields(V& v) {
    v("dynamics", dynamics, "kinematic | rigid_body");
    v("step_s", step_s, "world loop step [s], > 0");
    v("real_time_factor", real_time_factor, "sim-time rate / wall-time rate, >= 0 (0 = as fast as possible)");
    v("lock_step", lock_step, "rigid_body: wait for every robot's motor command each odometry period");
    v("lock_step_timeout_s", lock_step_timeout_s, "longest lock-step wait [s], > 0");
    v("odometry_period_s", odometry_period_s, "odometry publication period [s], >= step_s");
    v("start_timeout_s", start_timeout_s, "wall time to wait for every planner [s], > 0");
    v("trajectory_topic", trajectory_topic, "reference | active");
    v("end_linger_s", end_linger_s, "wall time to keep publishing after the end [s], >= 0");
    v("checkpoint_period_s", checkpoint_period_s, "sim time between world checkpoints [s], >= odometry_period_s");
    v("rigid_body", rigid_body, "rigid-body dynamics (dynamics rigid_body)");
    v("dynamic_obstacles", dynamic_obstacles, "simulated dynamic obstacles");
  }
  void validate(core::Violations& out, const std::string& path) const;
  /// The dynamics selection as sim::makeDynamics takes it.
  [[nodiscard]] sim::DynamicsSetup dynamicsSetup() const;
};

/// Medium-horizon planner process (services/medium_horizon_planner).
struct PlannerStackConfig {
  /// Planning lag L [s], >= 0: a plan started at t is activated at t + L (environment projection,
  /// App. C.5.1), and teammate shapes are inflated by the distance a teammate can travel in
  /// max(L, age of its state) so that RLSS, which assumes synchronous planning (Sec. 4.4), stays
  /// safe under asynchrony.
  double planning_lag_s{0.1};
  /// Odometry within this distance of the own published plan means the world follows it
  /// (open-loop projection, App. C.5.1) [m], > 0.
  double projection_tolerance_m{0.05};
  /// Teammate states older than this are silent [s], > 0: the teammate keeps its last position
  /// and is grown by half the gap to the robot, never dropped (docs/faults.md, "Silent teammates").
  double teammate_timeout_s{2.0};
  /// Behaviour predictions (BehaviorPredictions of the own behavior_predictor) older than this at
  /// a planning start are dropped and counted [s], > 0: the planner then gets the dynamic
  /// obstacles without hypotheses (docs/dream.md, "In the stack"). Default 0.5 s: five of the
  /// predictor's 0.1 s publication periods.
  double prediction_timeout_s{0.5};

  template <class V>
  void visitFields(V& v) {
    v("planning_lag_s", planning_lag_s, "activation delay and inflation horizon [s], >= 0");
    v("projection_tolerance_m", projection_tolerance_m, "open-loop projection tolerance [m], > 0");
    v("teammate_timeout_s", teammate_timeout_s, "teammate states older than this are silent (grown by half the gap) [s], > 0");
    v("prediction_timeout_s", prediction_timeout_s, "behaviour predictions older than this are dropped [s], > 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Safe controller process (services/safe_controller): Lee controller + SBC (App. C.6).
struct ControllerStackConfig {
  /// Safety barrier filter on the desired acceleration (Fig. 7.3); false flies the Lee controller
  /// alone (the short-horizon ablation of Table 7.1).
  bool sbc{true};
  /// Trajectory the controller tracks: `reference` (medium_horizon_planner output, activated at
  /// its activation time by the controller while no commander exists), `active` (commander
  /// output) or `desired` (the scenario's desired trajectory, planner bypassed).
  std::string reference{"reference"};
  control::ControllerConfig lee;  ///< controller gains and rate
  control::SbcConfig safety;      ///< barrier parameters
  /// Teammate and dynamic obstacle states older than this are not avoided [s], > 0.
  double neighbour_timeout_s{0.5};

  template <class V>
  void visitFields(V& v) {
    v("sbc", sbc, "safety barrier filter on (false = Lee controller alone)");
    v("reference", reference, "reference | active | desired");
    v("lee", lee, "Lee controller gains and rate");
    v("safety", safety, "safety barrier certificate parameters");
    v("neighbour_timeout_s", neighbour_timeout_s, "teammate/obstacle states older than this are ignored [s], > 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Behaviour predictor processes (services/behavior_predictor, docs/prediction.md).
struct PredictorStackConfig {
  /// Sensing period [s], in [0.001, 10]: the process takes one obstacle sample per period into the
  /// histories and publishes once per period; samples arriving sooner are skipped. With the
  /// default history_length of 20 the histories span 2 s.
  double sensing_period_s{0.1};
  prediction::PredictorConfig fit;  ///< the predictors (Sec. 6.4.1.2)

  template <class V>
  void visitFields(V& v) {
    v("sensing_period_s", sensing_period_s, "history sample and publication period [s], in [0.001, 10]");
    v("fit", fit, "behaviour predictor parameters");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// How the launcher (deploy/launch.sh, which reads it from --describe-config) restarts one kind of process that ends during a
/// run (docs/faults.md, "Restart policy").
struct RestartPolicy {
  /// `never`: an ended process stops the whole run (exit 1, end_reason process_died);
  /// `on_failure`: restarted when it ended with a non-zero exit code or a signal; `always`:
  /// restarted whatever its exit code.
  std::string policy{"never"};
  /// Restarts of one robot's process over the run, >= 0; one more end stops the run.
  int max_restarts{3};
  /// Wall time between a process's end and its restart [s], >= 0; doubled after every restart of
  /// the same process (exponential backoff).
  double backoff_s{0.5};

  template <class V>
  void visitFields(V& v) {
    v("policy", policy, "never | on_failure | always");
    v("max_restarts", max_restarts, "restarts per robot process over the run, >= 0");
    v("backoff_s", backoff_s, "wall time before the first restart [s], >= 0; doubles per restart");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Restart policies per process kind. A restarted world resumes from its last checkpoint
/// (either dynamics), a restarted recorder appends to the recording (docs/faults.md).
struct RestartStackConfig {
  RestartPolicy planner;     ///< medium_horizon_planner processes
  RestartPolicy controller;  ///< safe_controller processes
  RestartPolicy world;       ///< the world process (resumes from stack.world's checkpoint)
  RestartPolicy recorder;    ///< the recorder (appends to recording.jsonl)

  template <class V>
  void visitFields(V& v) {
    v("planner", planner, "medium_horizon_planner restart policy");
    v("controller", controller, "safe_controller restart policy");
    v("world", world, "world restart policy (resumes from its checkpoint)");
    v("recorder", recorder, "recorder restart policy");
  }
};

/// The `stack:` section.
struct StackConfig {
  WorldStackConfig world;
  PlannerStackConfig planner;
  ControllerStackConfig controller;
  RestartStackConfig restart;  ///< launcher supervision (docs/faults.md)
  PredictorStackConfig predictor;  ///< behavior_predictor processes (Sec. 6.4.1.2)

  template <class V>
  void visitFields(V& v) {
    v("world", world, "world process");
    v("planner", planner, "medium-horizon planner processes");
    v("controller", controller, "safe controller processes (rigid-body world)");
    v("restart", restart, "restart policy per process kind (deploy/launch.sh)");
    v("predictor", predictor, "behaviour predictor processes (dynamic obstacles)");
  }
};

/// A scenario file as the stack reads it.
struct StackScenario {
  std::string file;              ///< as given
  scenario::Scenario scenario;   ///< everything but `stack:`
  StackConfig stack;             ///< `stack:` (defaults when absent)
};

/// The processes deploy/robot.sh starts for every robot of `config`, in start order:
/// behavior_predictor when the world simulates dynamic obstacles, medium_horizon_planner unless
/// the controller tracks the desired trajectory, and safe_controller when the world takes motor
/// commands.
[[nodiscard]] std::vector<std::string> robotModules(const StackScenario& config);

/// Loads `file` strictly: everything but `stack:` through scenario::loadScenarioFile (which keeps
/// `stack:` as an extension section; relative paths resolve against the file's directory), then
/// `stack:` into StackConfig, then checks the parts against each other (one entry of
/// stack.world.rigid_body.vehicles per robot when given). Throws one core::ConfigError listing
/// every violation.
[[nodiscard]] StackScenario loadStackScenario(const std::string& file);

}  // namespace mrnav::service_kit
