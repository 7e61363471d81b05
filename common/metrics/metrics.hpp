#pragma once
/// Per-robot and per-run metrics shared by the batch lab and the world processes, with the definitions of Sec. 4.6 /
/// Sec. 4.6.3.3 (Table 4.3) and Sec. 6.4.1.3 (see docs/lab.md for the exact rules).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "scenario/scenario.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::map {
class ObstacleMap;
}

namespace mrnav::metrics {

inline constexpr double kNotAvailable = std::numeric_limits<double>::quiet_NaN();

/// What a robot touches at one sample (true shapes, open sets: touching is not a collision).
struct CollisionState {
  bool static_obstacle{false};   ///< overlaps an obstacle box of the real map
  bool dynamic_obstacle{false};  ///< overlaps a dynamic obstacle given to record()
  bool teammate{false};          ///< overlaps another robot
  [[nodiscard]] bool any() const { return static_obstacle || dynamic_obstacle || teammate; }
};

/// What a collision is with.
enum class CollisionKind { kStaticObstacle, kDynamicObstacle, kTeammate };
[[nodiscard]] const char* toString(CollisionKind kind);

/// One uninterrupted stretch of samples in which a robot overlaps something of one kind: from
/// the first sample in collision to the first sample free again (end NaN while it lasts).
struct CollisionEpisode {
  std::size_t robot{0};
  CollisionKind kind{CollisionKind::kStaticObstacle};
  double start_s{kNotAvailable};  ///< [s]
  double end_s{kNotAvailable};    ///< [s], NaN while ongoing
  [[nodiscard]] bool ongoing() const { return std::isnan(end_s); }
};

/// One contact between a robot pair (kTeammate), a robot and the static map (kStaticObstacle) or
/// a robot and one dynamic obstacle (kDynamicObstacle, `other` = the obstacle's index):
/// a maximal run of consecutive samples in contact, with the times of its first and last sample
/// (start_s == end_s for one sample). Unlike CollisionEpisode it names both robots of a pair;
/// summary.json's `collision_events` and the replay page list these.
struct CollisionEvent {
  CollisionKind kind{CollisionKind::kTeammate};
  std::uint32_t robot{0};  ///< the robot (the lower id of a teammate pair)
  /// The teammate (the higher id), the dynamic obstacle's index; unused for kStaticObstacle.
  std::uint32_t other{0};
  double start_s{0.0};     ///< first sample in contact [s]
  double end_s{0.0};       ///< last sample in contact [s]
};

/// A robot as the metrics see it: its true shape at the origin and its goal.
struct RobotBody {
  geometry::AlignedBox shape;     ///< true shape R0 at the origin
  Vector3 goal{Vector3::Zero()};  ///< goal position [m]
};

/// Outcome of one robot in one run.
struct RobotOutcome {
  RobotId id{};                             ///< robot id (= index in the run)
  Vector3 start{Vector3::Zero()};           ///< position at t = 0 [m]
  Vector3 goal{Vector3::Zero()};            ///< goal position [m]
  Vector3 final_position{Vector3::Zero()};  ///< position at the end of the run [m]
  /// Within goal_reach_distance of the goal at the end of the run.
  bool reached_goal{false};
  /// Time of the last entry into the goal region [s] (reached robots; NaN otherwise).
  double navigation_duration_s{kNotAvailable};
  /// Did not reach its goal by the end of the run (Sec. 6.4.1.3).
  bool deadlocked{false};
  /// Deadlocked and stationary at the end: moved at most deadlock_distance during the last
  /// deadlock_window (Sec. 4.6); the other deadlocked robots were still moving (livelock).
  bool stalled{false};
  /// Deadlocked in a synchronization-induced deadlock (Sec. 5.6.4): every plan() call from
  /// some instant to the end of the run failed because the current state violated the
  /// planner's robot-robot constraints (planning::PlanResult::start_infeasible).
  bool sync_deadlocked{false};
  bool collided{false};                       ///< collided with anything at least once
  bool static_collision{false};               ///< with a static obstacle at least once
  bool dynamic_collision{false};              ///< with a dynamic obstacle at least once
  bool teammate_collision{false};             ///< with a teammate at least once
  double collision_duration_s{0.0};           ///< time spent colliding with anything [s]
  double static_collision_duration_s{0.0};    ///< time spent overlapping static obstacles [s]
  double dynamic_collision_duration_s{0.0};   ///< time spent overlapping dynamic obstacles [s]
  double teammate_collision_duration_s{0.0};  ///< time spent overlapping teammates [s]
  /// Reached its goal and never collided (Sec. 6.4.1.3).
  bool success{false};
  double path_length_m{0.0};           ///< length of the sampled executed path [m]
  std::size_t planning_iterations{0};  ///< plan() calls of this robot
  std::size_t planning_failures{0};    ///< calls whose nominal plan failed (fallbacks included)
  std::size_t planning_fallbacks{0};   ///< failed calls that returned a safe fallback plan
  double planning_seconds{0.0};        ///< summed wall time of this robot's plan() calls [s]
  /// Planning instants skipped because the DSHT active set said hold (docs/dsht.md "Holding").
  std::size_t planning_holds{0};
  bool desired_fallback{false};        ///< see scenario::DesiredPath::fallback
};

/// Accumulates samples of every robot's position (all robots at the same instants) and derives
/// collisions, goal arrival and stalls. Collision durations: a sample at t_j that is in collision
/// adds t_j - t_{j-1}, so durations are exact to the sample spacing.
class MetricsRecorder {
 public:
  /// `obstacles` may be null (no static obstacles); it must outlive the recorder.
  MetricsRecorder(std::vector<RobotBody> robots, const map::ObstacleMap* obstacles,
                  scenario::MetricsConfig config);

  /// Adds the sample at time `t` (strictly increasing; the first call is the initial state).
  /// `dynamic_obstacles` are the regions the dynamic obstacles occupy at t (world frame).
  /// Throws std::invalid_argument when `positions` has the wrong size or t does not increase.
  void record(double t, const Points& positions,
              const std::vector<geometry::AlignedBox>& dynamic_obstacles = {});

  [[nodiscard]] std::size_t size() const { return robots_.size(); }
  [[nodiscard]] double time() const { return time_; }
  /// Whether robot i is within goal_reach_distance of its goal at the last sample.
  [[nodiscard]] bool atGoal(std::size_t i) const;
  /// Whether robot i is away from its goal and moved at most deadlock_distance during the last
  /// deadlock_window (and the run has lasted that long), Sec. 4.6.
  [[nodiscard]] bool stalled(std::size_t i) const;
  [[nodiscard]] bool allAtGoal() const;
  /// Every robot is at its goal or stalled (the end-of-run rule of Sec. 4.6).
  [[nodiscard]] bool settled() const;
  /// Collisions of robot i at the last sample.
  [[nodiscard]] const CollisionState& collisions(std::size_t i) const;
  /// Every contact so far, in order of start (then robot, other); open contacts end at the last
  /// sample.
  [[nodiscard]] const std::vector<CollisionEvent>& collisionEvents() const { return events_; }
  /// Every collision episode so far, in the order they started (robots in index order within
  /// one sample; static, dynamic, teammate within one robot).
  [[nodiscard]] const std::vector<CollisionEpisode>& episodes() const { return episodes_; }
  /// The outcomes at the last sample (planning counters left zero).
  [[nodiscard]] std::vector<RobotOutcome> outcomes() const;

 private:
  struct Track {
    Vector3 position{Vector3::Zero()};
    Vector3 start{Vector3::Zero()};
    bool at_goal{false};
    double entry_time{kNotAvailable};
    CollisionState now;
    CollisionState ever;
    double collision_s{0.0};
    double static_s{0.0};
    double dynamic_s{0.0};
    double teammate_s{0.0};
    double path_length{0.0};
    std::deque<std::pair<double, Vector3>> window;
  };
  void detectCollisions(const Points& positions, const std::vector<geometry::AlignedBox>& dynamic_obstacles);
  void updateEvents(double t);
  void updateEpisodes(std::size_t robot, const CollisionState& before, double t);

  std::vector<RobotBody> robots_;
  const map::ObstacleMap* obstacles_;
  scenario::MetricsConfig config_;
  std::vector<Track> tracks_;
  std::vector<CollisionEpisode> episodes_;
  /// Per robot and kind: index into episodes_ of the ongoing episode, or npos.
  std::vector<std::array<std::size_t, 3>> open_episodes_;
  double time_{0.0};
  bool started_{false};
  std::vector<std::pair<std::size_t, std::size_t>> contacts_;  // teammate pairs now, i < j
  std::vector<std::pair<std::size_t, std::size_t>> dynamic_contacts_;  // (robot, obstacle index) now
  std::vector<CollisionEvent> events_;
  /// contact -> event; j = n: static map, j = n + 1 + k: dynamic obstacle k.
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> open_;
};

/// Evaluates hand-made executed trajectories: robot i follows `executed[i]` (absolute time from
/// 0, holding its end point afterwards); every robot is sampled at t = 0, sample_period, ...,
/// end_time (the last sample exactly at end_time). Throws std::invalid_argument on size mismatch
/// or non-positive sample_period / end_time.
[[nodiscard]] std::vector<RobotOutcome> evaluateTrajectories(
    const std::vector<splines::PiecewiseBezier>& executed, const std::vector<RobotBody>& robots,
    const map::ObstacleMap* obstacles, const scenario::MetricsConfig& config, double sample_period,
    double end_time);

/// Per-run aggregates of the outcomes (counts over robots, averages over the robots they are
/// defined on; NaN where no robot qualifies).
struct RunMetrics {
  std::size_t robots{0};
  std::size_t reached{0};                   ///< reached their goal (= not deadlocked)
  std::size_t successes{0};                 ///< reached and never collided
  std::size_t deadlocked{0};                ///< did not reach the goal (Sec. 6.4.1.3)
  std::size_t stalled{0};                   ///< deadlocked and stationary (Sec. 4.6)
  std::size_t sync_deadlocked{0};           ///< synchronization-induced deadlocks (Sec. 5.6.4)
  std::size_t colliding{0};                 ///< collided at least once
  std::size_t colliding_not_deadlocked{0};  ///< Table 4.3 "# Coll. Robots": among non-deadlocked
  std::size_t static_colliding{0};          ///< collided with a static obstacle
  std::size_t dynamic_colliding{0};         ///< collided with a dynamic obstacle
  std::size_t teammate_colliding{0};        ///< collided with a teammate
  /// Mean collision duration over colliding robots [s].
  double avg_collision_duration_s{kNotAvailable};
  /// Mean collision duration over colliding non-deadlocked robots [s] (Table 4.3).
  double avg_collision_duration_not_deadlocked_s{kNotAvailable};
  /// Mean navigation duration over successful robots [s] (Sec. 6.4.1.3).
  double avg_navigation_duration_s{kNotAvailable};
  /// Mean navigation duration over non-deadlocked robots [s] (Table 4.3).
  double avg_navigation_duration_reached_s{kNotAvailable};
  /// Largest navigation duration among robots that reached their goal [s].
  double makespan_s{kNotAvailable};
  std::size_t planning_iterations{0};  ///< plan() calls of all robots
  std::size_t planning_failures{0};    ///< calls that did not succeed
  std::size_t planning_fallbacks{0};   ///< of which recovered by a fallback plan
  double planning_seconds{0.0};        ///< summed wall time of the calls [s]
};

[[nodiscard]] RunMetrics computeRunMetrics(const std::vector<RobotOutcome>& outcomes);

}  // namespace mrnav::metrics
