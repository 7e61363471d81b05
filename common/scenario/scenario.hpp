#pragma once
/// Scenario files: one YAML document describing a multi-robot navigation experiment (maps,
/// robots, desired trajectories, planner, metrics, simulation), loaded strictly through
/// core/config.hpp. Every key is documented in docs/scenarios.md.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/config.hpp"
#include "core/types.hpp"
#include "map/generators.hpp"
#include "planning/dsht/dsht_config.hpp"
#include "scenario/world_config.hpp"

namespace mrnav::scenario {

/// Where a map's obstacles come from.
enum class MapKind {
  kEmpty,    ///< no obstacles
  kForest,   ///< map::generateForest with `forest` and the run's seed
  kMaze,     ///< map::generateMaze with `maze` and the run's seed
  kOctomap,  ///< an OctoMap file (.bt or .ot)
  kBoxes,    ///< the explicit list `boxes`
  kSame,     ///< prior map only: the real obstacle map
};
[[nodiscard]] const char* toString(MapKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, MapKind& kind);

/// How robot start and goal positions are given.
enum class FormationKind {
  kCircle,  ///< `robots.circle`: evenly spaced on a horizontal circle, goals antipodal
  kList,    ///< `robots.list`: explicit start and goal per robot
};
[[nodiscard]] const char* toString(FormationKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, FormationKind& kind);

/// How the desired trajectory d(t) of each robot is computed (Sec. 4.6.3.3).
enum class DesiredKind {
  kStraight,      ///< the segment start -> goal
  kShortestPath,  ///< single-agent shortest path on the prior map (26-connected grid A*)
};
[[nodiscard]] const char* toString(DesiredKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, DesiredKind& kind);

/// One obstacle map: the real one (`obstacles`) or the prior one (`prior_map`).
struct MapSource {
  MapKind kind{MapKind::kEmpty};  ///< empty | forest | maze | octomap | boxes | same (prior only)
  /// Octree leaf size [m] > 0 for `empty` and `boxes` maps (generators carry their own).
  double resolution{0.5};
  /// Generated maps use the run seed plus this offset, so a prior map can differ from the real one.
  int seed_offset{0};
  /// Generator parameters for kind `forest`; workspace_min/max default to the scenario's
  /// `workspace` unless given explicitly.
  map::ForestConfig forest;
  /// Generator parameters for kind `maze`; workspace_min/max as for `forest`.
  map::MazeConfig maze;
  std::string file;            ///< kind `octomap`: .bt/.ot path, relative to the scenario file
  std::vector<BoxSpec> boxes;  ///< kind `boxes`: every obstacle box
  /// Occupancy probability written for explicit boxes, in (0.5, 1].
  double box_probability{1.0};
  /// Generated maps keep balls of this radius [m] >= 0 around every robot start and goal free
  /// (added to the generator's own keep_out list); 0 = none.
  double robot_clearance{0.0};

  template <class V>
  void visitFields(V& v) {
    v("kind", kind, "empty | forest | maze | octomap | boxes | same (prior_map only)");
    v("resolution", resolution, "octree leaf size for empty/boxes maps [m], > 0");
    v("seed_offset", seed_offset, "added to the run seed for generated maps");
    v("forest", forest, "forest generator parameters (kind forest)");
    v("maze", maze, "maze generator parameters (kind maze)");
    v("file", file, "OctoMap .bt/.ot file relative to the scenario file (kind octomap)");
    v("boxes", boxes, "obstacle boxes (kind boxes)");
    v("box_probability", box_probability, "occupancy probability of explicit boxes, (0.5, 1]");
    v("robot_clearance", robot_clearance,
      "keep-out radius around robot starts and goals [m], >= 0");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Horizontal circle formation: robot i at angle phase + 2 pi i / count, goal antipodal.
struct CircleFormation {
  int count{32};                            ///< number of robots, >= 1
  double radius{20.0};                      ///< circle radius [m], > 0
  double height{2.5};                       ///< z of the circle [m]
  std::vector<double> center_xy{0.0, 0.0};  ///< circle centre (x, y) [m]
  double phase_deg{0.0};                    ///< angle of robot 0 from the +x axis [deg]
  /// Each start moves by an offset drawn uniformly from [-j, j] on x and y with the run's seed
  /// (goals stay antipodal to the exact circle) [m], in [0, 0.05]; 0 = the exact circle. Breaks
  /// the perfect symmetry that deadlocks BVC-style planners (docs/results/rlss.md).
  double start_jitter{0.0};
  /// Robot 0's angle is phase_deg plus a uniform draw from [0, 360) deg with the run seed, the
  /// others keep their equal spacing (Sec. 6.4.1.4: "selected randomly around the forest").
  bool random_phase{false};

  template <class V>
  void visitFields(V& v) {
    v("count", count, "number of robots, >= 1");
    v("radius", radius, "circle radius [m], > 0");
    v("height", height, "z of the circle [m]");
    v("center_xy", center_xy, "circle centre [x, y] [m]");
    v("phase_deg", phase_deg, "angle of robot 0 from +x [deg]");
    v("start_jitter", start_jitter, "uniform start offset on x, y per robot [m], in [0, 0.05]");
    v("random_phase", random_phase, "add a uniform [0, 360) deg draw to robot 0's angle per run");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Explicit start and goal of one robot.
struct RobotEndpoints {
  Vector3 start{Vector3::Zero()};  ///< start position [m]
  Vector3 goal{Vector3::Zero()};   ///< goal position [m]

  template <class V>
  void visitFields(V& v) {
    v("start", start, "start position [m]");
    v("goal", goal, "goal position [m]");
  }
};

/// Axis-aligned box collision shape R0, centred at the robot position plus `offset`.
struct ShapeSpec {
  Vector3 size{Vector3::Constant(0.2)};  ///< edge lengths [m], > 0 (Sec. 4.6: 0.2 m cube)
  Vector3 offset{Vector3::Zero()};       ///< centre relative to the robot position [m]
  /// With every component > 0: each robot's edge lengths are drawn per axis uniformly in
  /// [size, size_max] with the run seed (Sec. 6.4.1.4: [0.2, 0.3] m) [m]; zero = every robot `size`.
  Vector3 size_max{Vector3::Zero()};

  template <class V>
  void visitFields(V& v) {
    v("size", size, "box edge lengths [m], > 0");
    v("offset", offset, "box centre relative to the robot position [m]");
    v("size_max", size_max, "per-robot edge lengths uniform in [size, size_max] [m]; 0 = fixed size");
  }
  /// Whether robot sizes are drawn per run (size_max given).
  [[nodiscard]] bool randomized() const { return (size_max.array() > 0.0).all(); }
  void validate(core::Violations& out, const std::string& path) const;
};

/// The team: placement, shapes, dynamic limits and continuity (shared by every robot).
struct RobotsConfig {
  FormationKind formation{FormationKind::kCircle};  ///< circle | list
  CircleFormation circle;                           ///< formation `circle`
  std::vector<RobotEndpoints> list;                 ///< formation `list`
  ShapeSpec shape;                                  ///< true collision shape of every robot
  /// gamma_k for k = 1..K [m/s^k]: max speed, max acceleration, ... (Sec. 4.6: 3.67, 4.88).
  std::vector<double> max_derivative{3.67, 4.88};
  /// Continuity degree c >= 0 of planned trajectories (1 = velocity, 2 = acceleration).
  int continuity{1};

  template <class V>
  void visitFields(V& v) {
    v("formation", formation, "circle | list");
    v("circle", circle, "circle formation (formation circle)");
    v("list", list, "explicit starts and goals (formation list)");
    v("shape", shape, "collision shape of every robot");
    v("max_derivative", max_derivative, "dynamic limits gamma_1..gamma_K [m/s^k], each > 0");
    v("continuity", continuity, "continuity degree c >= 0 (1 velocity, 2 acceleration)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Desired trajectories (the long-horizon input of every planner, Sec. 4.6.3.3).
struct DesiredConfig {
  DesiredKind kind{DesiredKind::kStraight};  ///< straight | shortest_path
  /// Nominal speed [m/s] >= 0: every piece lasts its length / speed; 0 = robots.max_derivative[0].
  double speed{0.0};
  /// Grid step of the shortest-path search [m] > 0 (RLSS discrete search step sigma, Sec. 4.6.3).
  double grid_step{0.77};
  /// Margin added to the robot shape during the shortest-path search [m] >= 0.
  double clearance{0.0};
  /// Greedily replace grid-path detours by collision-free straight shortcuts.
  bool shortcut{false};

  template <class V>
  void visitFields(V& v) {
    v("kind", kind, "straight | shortest_path");
    v("speed", speed, "nominal speed [m/s] >= 0, duration = length / speed; 0 = max speed");
    v("grid_step", grid_step, "shortest-path grid step [m], > 0");
    v("clearance", clearance, "shape margin during the shortest-path search [m], >= 0");
    v("shortcut", shortcut, "shortcut grid paths with collision-free straight segments");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// Planner choice and the per-planner parameter sections. The sections stay raw YAML here and
/// are loaded strictly into each planner's own config struct by its registry entry
/// (planning/registry.hpp, scenario/planner_setup.hpp).
struct PlannerChoice {
  std::string name{"rlss"};  ///< a registered planner (planning::plannerNames())
  /// Section `planner.<name>` as written, for every registered planner the file configures.
  std::map<std::string, YAML::Node> sections;

  template <class V>
  void visitFields(V& v) {
    v("name", name, "the planner every robot runs: a registered name (rlss | ebvc | ...)");
  }
  void validate(core::Violations& out, const std::string& path) const;
  /// The section of planner `planner` (a null node when the file has none).
  [[nodiscard]] YAML::Node params(const std::string& planner) const;
};

/// Metric thresholds (Sec. 4.6 and Sec. 6.4.1.3).
struct MetricsConfig {
  /// A robot closer than this to its goal has reached it [m] > 0 (Sec. 4.6: 0.25 m).
  double goal_reach_distance{0.25};
  /// Stall window [s] > 0: a robot not at its goal that moved at most `deadlock_distance` during
  /// the last `deadlock_window` is deadlocked in the sense of Sec. 4.6 (1 s).
  double deadlock_window{1.0};
  /// Stall distance [m] >= 0 (Sec. 4.6: 1 cm).
  double deadlock_distance{0.01};
  /// End a run as soon as every robot is at its goal or stalled (Sec. 4.6); otherwise only when
  /// every robot is at its goal or the duration elapses.
  bool stop_when_settled{true};

  template <class V>
  void visitFields(V& v) {
    v("goal_reach_distance", goal_reach_distance, "goal reached within this distance [m], > 0");
    v("deadlock_window", deadlock_window, "stall window [s], > 0");
    v("deadlock_distance", deadlock_distance, "max motion in the stall window [m], >= 0");
    v("stop_when_settled", stop_when_settled, "end the run when every robot is at goal or stalled");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// When each robot's planning iterations start in the lab (docs/lab.md "Asynchronous runs").
enum class PhaseKind {
  kRandom,  ///< robot i starts at a phase drawn uniformly from [0, period_i) with the run seed
  kZero,    ///< every robot starts at t = 0
};
[[nodiscard]] const char* toString(PhaseKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, PhaseKind& kind);

/// Asynchronous planning (Sec. 5.6.5): each robot plans with its own period and phase, and a
/// plan takes effect a planning duration after it started.
struct AsynchronyConfig {
  /// Off: every robot plans at k * replanning_period from one snapshot and its plan takes
  /// effect at once (the synchronized simulation of Sec. 4.6).
  bool enabled{false};
  /// Robot i's planning period is drawn uniformly from [period_min, period_max] with the run
  /// seed [s]; 0 = replanning_period. Both 0 or both > 0, min <= max.
  double period_min{0.0};
  double period_max{0.0};            ///< see period_min [s]
  PhaseKind phase{PhaseKind::kRandom};  ///< random | zero
  /// Nominal planning duration d [s], >= 0 and < the smallest period: a plan started at t is
  /// computed from the state the robot reaches at t + d (it keeps executing its current plan
  /// meanwhile) and takes effect then; sensing (and the DSHT active set) is that of t.
  double planning_duration{0.1};
  /// Use the measured wall time of plan() when it exceeds planning_duration: the plan then
  /// takes effect that late, at the matching point of the plan (non-deterministic).
  bool measure_planning_duration{false};

  template <class V>
  void visitFields(V& v) {
    v("enabled", enabled, "robots plan with their own periods and phases");
    v("period_min", period_min, "smallest planning period [s], >= 0 (0 = replanning_period)");
    v("period_max", period_max, "largest planning period [s], >= period_min (0 = replanning_period)");
    v("phase", phase, "random (uniform in [0, period)) | zero");
    v("planning_duration", planning_duration,
      "nominal planning duration [s], in [0, smallest period)");
    v("measure_planning_duration", measure_planning_duration,
      "a plan slower than planning_duration takes effect after its measured wall time");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// The best-effort medium that carries the DSHT success signals (Sec. 5.6.3; docs/links.md "The
/// model"): exponential delay with mean delta, Bernoulli drop with probability kappa.
struct CommunicationConfig {
  double mean_delay{0.0};        ///< delta [s], in [0, 3600]; 0 = no delay
  double drop_probability{0.0};  ///< kappa, in [0, 1]

  template <class V>
  void visitFields(V& v) {
    v("mean_delay", mean_delay, "mean of the exponential message delay [s], in [0, 3600]");
    v("drop_probability", drop_probability, "probability that a message is lost, in [0, 1]");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// The per-robot DSHT bookkeeping of the lab and of the planner service (dsht::DshtConfig
/// without the separator, which is the planner's: planning::PlannerEntry::dsht_separator).
struct DshtSimulationConfig {
  /// Detection rate of the shared frame clock [Hz], in (0, 1000] (Sec. 5.6.3: 30).
  double detection_rate{30.0};
  /// Stored hyperplane runs per teammate, in [2, 1000000] (docs/dsht.md "Capacity").
  int capacity_per_teammate{900};
  /// U, bound on the time between successful plans [s]; 0 = none (Sec. 5.6.5: infinity).
  double max_success_interval{0.0};
  /// Broadcast the newest own success signal again in every planning period that sends no new
  /// one (docs/dsht.md "Repeated signals"): on a best-effort medium the newest stamp then
  /// reaches every teammate eventually. Off: one broadcast per success, the medium of the
  /// text's Sec. 5.6.3 experiments (the Table 5.1 / 5.2 scenarios set it off).
  bool repeat_signals{true};

  template <class V>
  void visitFields(V& v) {
    v("detection_rate", detection_rate, "frame clock rate [Hz], in (0, 1000] (30)");
    v("repeat_signals", repeat_signals,
      "repeat the newest own success signal in every planning period without a new one");
    v("capacity_per_teammate", capacity_per_teammate,
      "stored hyperplane runs per teammate, in [2, 1000000] (900)");
    v("max_success_interval", max_success_interval,
      "U, bound on the time between successful plans [s], 0 = none");
  }
  void validate(core::Violations& out, const std::string& path) const;
  /// The DshtConfig of these values with the planner's separator.
  [[nodiscard]] planning::dsht::DshtConfig toDshtConfig(planning::dsht::SeparatorKind separator) const;
};

/// How robots move in a world: the lab's `simulation.dynamics` and the stack's
/// `stack.world.dynamics` (sim::Dynamics implementations, docs/physics.md).
enum class DynamicsKind {
  kKinematic,  ///< robots follow their active reference trajectory exactly
  kRigidBody,  ///< Bullet rigid bodies with the motor-speed plugin
};
[[nodiscard]] const char* toString(DynamicsKind kind);
[[nodiscard]] bool parseEnum(const std::string& text, DynamicsKind& kind);

/// Numerical settings of the synchronized simulation.
struct SimulationConfig {
  /// Collision checks sample every robot at least this densely along its path [m] > 0.
  double collision_sample_distance{0.02};
  /// Upper bound on collision samples per replanning period, >= 1 (guards against runaway speeds).
  int max_samples_per_period{2000};
  /// Period of the recorded executed trajectories [s] >= 0; 0 = the replanning period.
  double output_period{0.0};
  /// Wall-time budget of one plan() call [s] >= 0; 0 = unlimited (keeps runs deterministic).
  double planning_time_limit{0.0};
  AsynchronyConfig asynchrony;        ///< asynchronous planning (off: synchronized)
  CommunicationConfig communication;  ///< medium of the DSHT success signals
  DshtSimulationConfig dsht;          ///< DSHT bookkeeping for planners that use it
  /// How the lab's robots move: `kinematic` (exactly along their trajectories) or `rigid_body`
  /// (Bullet quadrotors flown by the Lee controller and the SBC filter, with the vehicle and
  /// controller parameters of the file's `stack:` section; docs/lab.md "Rigid-body dynamics").
  DynamicsKind dynamics{DynamicsKind::kKinematic};

  template <class V>
  void visitFields(V& v) {
    v("collision_sample_distance", collision_sample_distance,
      "max motion of any robot between collision samples [m], > 0");
    v("max_samples_per_period", max_samples_per_period,
      "cap on collision samples per period, >= 1");
    v("output_period", output_period,
      "executed-trajectory output period [s], >= 0 (0 = replanning period)");
    v("planning_time_limit", planning_time_limit,
      "wall-time budget per plan() [s], >= 0 (0 = none)");
    v("asynchrony", asynchrony, "asynchronous planning periods, phases and durations");
    v("communication", communication, "delay and loss of the DSHT success signals");
    v("dsht", dsht, "DSHT bookkeeping (planners with DSHT constraints)");
    v("dynamics", dynamics, "kinematic | rigid_body (Bullet quadrotors, Lee + SBC)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// A complete scenario. `base_dir` (not a YAML key) is the directory relative file names resolve
/// against.
struct Scenario {
  std::string name{"scenario"};   ///< label printed in tables and written to summary.json
  std::string description;        ///< free text
  std::uint64_t seed{0};          ///< base seed: run r uses seed + r for everything random
  double duration{60.0};          ///< simulated time limit of a run [s], > 0
  double replanning_period{0.1};  ///< delta t [s], > 0 (Sec. 4.6: 0.1 s)
  BoxSpec workspace{Vector3(-25, -25, 0), Vector3(25, 25, 5)};  ///< W (Sec. 4.6)
  MapSource obstacles;                                          ///< the real static obstacles
  MapSource prior_map;          ///< map the desired trajectories are planned on
  RobotsConfig robots;          ///< team
  DesiredConfig desired;        ///< desired trajectories
  PlannerChoice planner;        ///< planner and its parameters
  MetricsConfig metrics;        ///< metric thresholds
  SimulationConfig simulation;  ///< simulator numerics
  /// Dynamic obstacles of every run (Sec. 6.4.1.4); none by default.
  DynamicObstaclesConfig dynamic_obstacles;
  SensingConfig sensing;        ///< sensing imperfections (Sec. 6.4.1.1); perfect by default

  std::string base_dir{"."};
  /// Top-level sections owned by other tools (see loadScenario), kept verbatim by key.
  std::map<std::string, YAML::Node> extensions;

  Scenario() { prior_map.kind = MapKind::kSame; }

  template <class V>
  void visitFields(V& v) {
    v("name", name, "label for tables and summary.json");
    v("description", description, "free text");
    v("seed", seed, "base seed; run r uses seed + r");
    v("duration", duration, "simulated time limit of a run [s], > 0");
    v("replanning_period", replanning_period, "replanning period delta t [s], > 0");
    v("workspace", workspace, "workspace box W [m]");
    v("obstacles", obstacles, "real static obstacles");
    v("prior_map", prior_map, "map for the desired trajectories");
    v("robots", robots, "team");
    v("desired", desired, "desired trajectories");
    v("planner", planner, "planner choice and parameters");
    v("metrics", metrics, "metric thresholds");
    v("simulation", simulation, "simulation numerics");
    v("dynamic_obstacles", dynamic_obstacles, "dynamic obstacles of every run (Sec. 6.4.1.4)");
    v("sensing", sensing, "sensing noise and static-map imperfections (Sec. 6.4.1.1)");
  }
  void validate(core::Violations& out, const std::string& path) const;

  /// The start and goal of every robot, in robot id order.
  [[nodiscard]] std::vector<RobotEndpoints> endpoints() const;
  /// Robot shape R0 at the origin.
  [[nodiscard]] geometry::AlignedBox shapeAtOrigin() const;
  /// Number of robots.
  [[nodiscard]] std::size_t robotCount() const;
  /// Nominal speed of the desired trajectories [m/s].
  [[nodiscard]] double desiredSpeed() const;
};

/// Loads a scenario from YAML strictly; relative files resolve against `base_dir`. Throws
/// core::ConfigError listing every violation (unknown keys, wrong types, invalid values) with
/// its dotted key. Planner sections are checked to be maps here and loaded by the lab. The
/// top-level keys in `extension_sections` belong to the caller (e.g. a deployment tool): they
/// are not checked and are kept verbatim in Scenario::extensions.
[[nodiscard]] Scenario loadScenario(const YAML::Node& node, const std::string& base_dir = ".",
                                    const std::vector<std::string>& extension_sections = {});
/// Sets one value in a YAML document from "dotted.key=value" (value parsed as YAML, missing maps
/// created), e.g. "planner.rlss.braking_reserve=false". Throws core::ConfigError naming the
/// assignment when it has no '=', an empty key part, or walks through a non-map node.
void applyOverride(YAML::Node& root, const std::string& assignment);
/// Loads a scenario file; relative files resolve against the file's directory. `overrides`
/// (applyOverride() assignments) are applied in order before loading. Violations are prefixed
/// with the file name.
[[nodiscard]] Scenario loadScenarioFile(const std::string& file,
                                        const std::vector<std::string>& extension_sections = {},
                                        const std::vector<std::string>& overrides = {});
/// The effective scenario as YAML (planner sections as written).
[[nodiscard]] YAML::Node scenarioToYaml(const Scenario& scenario);
/// scenarioToYaml() as text.
[[nodiscard]] std::string describeScenario(const Scenario& scenario);
/// `file` resolved against `base_dir` unless it is absolute.
[[nodiscard]] std::string resolvePath(const std::string& base_dir, const std::string& file);

}  // namespace mrnav::scenario
