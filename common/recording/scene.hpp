#pragma once
/// Scenes of a run for people to look at: Foxglove SceneUpdate messages (the public
/// @foxglove/schemas definitions, JSON encoding with a JSON schema) for MCAP recordings, and the
/// scene.json read by the replay page (tools/viewer, docs/viewer.md lists both formats). The lab
/// (sim/lab/scene_recording.hpp) and the stack recorder (tools/record) fill the same frames.

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"
#include "recording/mcap_writer.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::recording {

/// How a robot is drawn at a frame; the colour in both the MCAP scene and the page.
enum class RobotDisplayState : std::uint8_t {
  kWaiting = 0,     ///< no trajectory yet (holding its start)
  kMoving = 1,      ///< following a trajectory
  kAtGoal = 2,      ///< within goal_reach_distance of its goal
  kPlanFailed = 3,  ///< its last plan() call failed (kept the previous trajectory or fell back)
  kColliding = 4,   ///< overlapped a teammate or an obstacle since the previous frame
};
/// "waiting", "moving", "at_goal", "plan_failed", "colliding".
[[nodiscard]] const char* toString(RobotDisplayState state);

/// One robot of the scene.
struct SceneRobotSetup {
  std::uint32_t id{0};
  geometry::AlignedBox shape;       ///< true shape at the origin
  Vector3 start{Vector3::Zero()};   ///< [m]
  Vector3 goal{Vector3::Zero()};    ///< [m]
};

/// What does not change during a run.
struct SceneSetup {
  std::string source;  ///< "lab" or "stack"
  std::string name;    ///< scenario name
  std::uint64_t run{0};
  std::uint64_t seed{0};
  double period_s{0.1};  ///< replanning period (frame spacing of the lab) [s]
  geometry::AlignedBox workspace;
  std::vector<geometry::AlignedBox> obstacles;  ///< real static map
  std::vector<SceneRobotSetup> robots;          ///< by id (= index)
};

/// A plan sampled in absolute time: points[k] at t0 + k * dt.
struct TimedPolyline {
  double t0{0.0};  ///< [s]
  double dt{0.0};  ///< [s], > 0 unless there is one point
  Points points;
  /// The part from time t on (the point at t first); empty when the plan ended before t.
  [[nodiscard]] Points from(double t) const;
};

/// `trajectory` (local time 0 at `start_time`) sampled every `spacing` seconds, the end point
/// included, with at most `max_points` points (the spacing grows to fit). Empty trajectory ->
/// empty polyline. Throws std::invalid_argument for spacing <= 0 or max_points < 2.
[[nodiscard]] TimedPolyline samplePlan(const splines::PiecewiseBezier& trajectory,
                                       double start_time, double spacing = 0.2,
                                       std::size_t max_points = 32);

/// A teammate hyperplane of a robot: the robot keeps to {x | n.x + a <= 0}.
struct ScenePlane {
  std::uint32_t robot{0};
  std::uint32_t other{0};
  geometry::Hyperplane plane;
};

/// The scene at one instant.
struct SceneFrame {
  double t{0.0};                           ///< [s]
  Points positions;          ///< by robot id
  std::vector<RobotDisplayState> states;   ///< by robot id
  std::vector<Points> plans; ///< active plan from t on, by robot id (may be empty)
  std::vector<ScenePlane> planes;          ///< teammate hyperplanes, when the source has them
  bool has_planes{false};                  ///< the source publishes planes (entities are sent)
};

/// JSON schema of foxglove.SceneUpdate (fields and types of @foxglove/schemas).
[[nodiscard]] const std::string& sceneUpdateJsonSchema();
/// SceneUpdate with the static part: obstacles, goals, the workspace outline.
[[nodiscard]] nlohmann::json staticSceneUpdate(const SceneSetup& setup, double t);
/// SceneUpdate of one frame: robots (boxes coloured by state, labels), active plans (line strips),
/// collision markers and, when present, teammate hyperplanes (square patches at the robots).
/// Throws std::invalid_argument when the frame's vectors do not match the setup's robots.
[[nodiscard]] nlohmann::json frameSceneUpdate(const SceneSetup& setup, const SceneFrame& frame);

/// Topics of the scene channels.
inline constexpr const char* kSceneStaticTopic = "/mrnav/scene/static";
inline constexpr const char* kSceneTopic = "/mrnav/scene";

/// Writes a run's scene to an MCAP file (when given) as frames arrive, and keeps what the replay
/// page needs for scene.json. Identity type.
class SceneRecording {
 public:
  /// `mcap` may be null (scene.json only); it must outlive the recording. The static scene is
  /// written at time `setup_time_s`.
  SceneRecording(SceneSetup setup, McapWriter* mcap, double setup_time_s = 0.0);
  /// Starts writing to `mcap` (the recording was built without one, e.g. replayed from the part
  /// of an MCAP file a restarted recorder continues): the static scene at `setup_time_s` unless
  /// `write_static` is false (the file has it), then every later frame. Throws
  /// std::invalid_argument when it already writes one or `mcap` is null.
  void attach(McapWriter* mcap, double setup_time_s, bool write_static = true);
  SceneRecording(const SceneRecording&) = delete;
  SceneRecording& operator=(const SceneRecording&) = delete;

  /// Frames must come in increasing time; throws std::invalid_argument otherwise.
  void addFrame(const SceneFrame& frame);
  /// A successful plan of `robot` (shown on the page when the robot is clicked).
  void addPlan(std::uint32_t robot, TimedPolyline plan);
  /// A failed plan() call.
  void addFailure(std::uint32_t robot, double t, const std::string& status,
                  const std::string& message);

  [[nodiscard]] const SceneSetup& setup() const { return setup_; }
  [[nodiscard]] std::size_t frames() const { return times_.size(); }
  /// scene.json (docs/viewer.md, "scene.json").
  [[nodiscard]] nlohmann::json viewerJson() const;
  /// Writes viewerJson() to `path`; throws std::runtime_error naming it on failure.
  void writeViewerJson(const std::string& path) const;

 private:
  struct Failure {
    std::uint32_t robot;
    double t;
    std::string status;
    std::string message;
  };
  SceneSetup setup_;
  McapWriter* mcap_{nullptr};
  std::uint16_t static_channel_{0};
  std::uint16_t frame_channel_{0};
  std::vector<double> times_;
  std::vector<std::vector<double>> positions_;
  std::vector<std::vector<int>> states_;
  std::vector<std::vector<TimedPolyline>> plans_;
  std::vector<Failure> failures_;
};

}  // namespace mrnav::recording
