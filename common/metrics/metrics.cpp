#include "metrics/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "map/obstacle_map.hpp"

namespace mrnav::metrics {
namespace {

/// Shapes are shrunk by this much before the closed-set map query, so that a robot exactly
/// touching an obstacle face is not a collision [m].
constexpr double kTouchTolerance = 1e-9;
constexpr double kTimeEpsilon = 1e-9;

bool overlapOpen(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  return (a.min().array() < b.max().array()).all() && (b.min().array() < a.max().array()).all();
}

constexpr std::size_t kNoEpisode = static_cast<std::size_t>(-1);

}  // namespace

const char* toString(CollisionKind kind) {
  switch (kind) {
    case CollisionKind::kStaticObstacle:
      return "static_obstacle";
    case CollisionKind::kDynamicObstacle:
      return "dynamic_obstacle";
    case CollisionKind::kTeammate:
      return "teammate";
  }
  return "?";
}

MetricsRecorder::MetricsRecorder(std::vector<RobotBody> robots, const map::ObstacleMap* obstacles,
                                 scenario::MetricsConfig config)
    : robots_(std::move(robots)),
      obstacles_(obstacles),
      config_(config),
      tracks_(robots_.size()),
      open_episodes_(robots_.size(), {kNoEpisode, kNoEpisode, kNoEpisode}) {
  core::validateConfig(config_, "metrics");
}

void MetricsRecorder::updateEpisodes(std::size_t robot, const CollisionState& before, double t) {
  const CollisionState& now = tracks_[robot].now;
  const std::array<std::pair<bool, bool>, 3> flags{{{before.static_obstacle, now.static_obstacle},
                                                     {before.dynamic_obstacle, now.dynamic_obstacle},
                                                     {before.teammate, now.teammate}}};
  for (std::size_t k = 0; k < flags.size(); ++k) {
    const auto [was, is] = flags[k];
    std::size_t& open = open_episodes_[robot][k];
    if (is && !was) {
      open = episodes_.size();
      episodes_.push_back(CollisionEpisode{robot, static_cast<CollisionKind>(k), t, kNotAvailable});
    } else if (was && !is && open != kNoEpisode) {
      episodes_[open].end_s = t;
      open = kNoEpisode;
    }
  }
}

void MetricsRecorder::record(double t, const Points& positions,
                             const std::vector<geometry::AlignedBox>& dynamic_obstacles) {
  if (positions.size() != robots_.size()) {
    throw std::invalid_argument("MetricsRecorder::record: expected " +
                                std::to_string(robots_.size()) + " positions, got " +
                                std::to_string(positions.size()));
  }
  if (started_ && !(t > time_)) {
    throw std::invalid_argument("MetricsRecorder::record: time must increase");
  }
  const double dt = started_ ? t - time_ : 0.0;
  for (std::size_t i = 0; i < robots_.size(); ++i) {
    Track& track = tracks_[i];
    const Vector3& p = positions[i];
    if (!started_) {
      track.start = p;
    } else {
      track.path_length += (p - track.position).norm();
    }
    track.position = p;
    const bool at_goal = (p - robots_[i].goal).norm() <= config_.goal_reach_distance;
    if (at_goal && (!track.at_goal || !started_)) {
      track.entry_time = t;
    }
    if (!at_goal) {
      track.entry_time = kNotAvailable;
    }
    track.at_goal = at_goal;
    track.window.emplace_back(t, p);
    while (track.window.size() >= 2 &&
           track.window[1].first <= t - config_.deadlock_window + kTimeEpsilon) {
      track.window.pop_front();
    }
  }
  std::vector<CollisionState> before;
  before.reserve(tracks_.size());
  for (const Track& track : tracks_) {
    before.push_back(track.now);
  }
  detectCollisions(positions, dynamic_obstacles);
  updateEvents(t);
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    updateEpisodes(i, before[i], t);
  }
  for (Track& track : tracks_) {
    const CollisionState& now = track.now;
    track.ever.static_obstacle = track.ever.static_obstacle || now.static_obstacle;
    track.ever.dynamic_obstacle = track.ever.dynamic_obstacle || now.dynamic_obstacle;
    track.ever.teammate = track.ever.teammate || now.teammate;
    if (now.any()) {
      track.collision_s += dt;
    }
    if (now.static_obstacle) {
      track.static_s += dt;
    }
    if (now.dynamic_obstacle) {
      track.dynamic_s += dt;
    }
    if (now.teammate) {
      track.teammate_s += dt;
    }
  }
  time_ = t;
  started_ = true;
}

void MetricsRecorder::detectCollisions(const Points& positions,
                                       const std::vector<geometry::AlignedBox>& dynamic_obstacles) {
  const std::size_t n = robots_.size();
  std::vector<geometry::AlignedBox> boxes;
  boxes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    boxes.push_back(robots_[i].shape.translated(positions[i]));
    tracks_[i].now = CollisionState{};
  }
  contacts_.clear();
  dynamic_contacts_.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (overlapOpen(boxes[i], boxes[j])) {
        tracks_[i].now.teammate = true;
        tracks_[j].now.teammate = true;
        contacts_.emplace_back(i, j);
      }
    }
    if (obstacles_ != nullptr && obstacles_->anyIntersecting(boxes[i].inflated(-kTouchTolerance))) {
      tracks_[i].now.static_obstacle = true;
    }
    for (std::size_t k = 0; k < dynamic_obstacles.size(); ++k) {
      if (overlapOpen(boxes[i], dynamic_obstacles[k])) {
        tracks_[i].now.dynamic_obstacle = true;
        dynamic_contacts_.emplace_back(i, k);
      }
    }
  }
}

void MetricsRecorder::updateEvents(double t) {
  const std::size_t n = robots_.size();
  std::map<std::pair<std::size_t, std::size_t>, std::size_t> still_open;
  auto touch = [&](std::size_t i, std::size_t j, CollisionKind kind) {
    const auto key = std::make_pair(i, j);
    const auto it = open_.find(key);
    if (it != open_.end()) {
      events_[it->second].end_s = t;
      still_open.emplace(key, it->second);
      return;
    }
    still_open.emplace(key, events_.size());
    std::uint32_t other = static_cast<std::uint32_t>(j == n ? i : j);
    if (kind == CollisionKind::kDynamicObstacle) {
      other = static_cast<std::uint32_t>(j - n - 1);
    }
    events_.push_back(CollisionEvent{kind, static_cast<std::uint32_t>(i), other, t, t});
  };
  // Pairs come in (i, j) order and static contacts after robot i's pairs: events that start at
  // the same sample are ordered by robot, then other.
  std::size_t c = 0;
  std::size_t d = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (; c < contacts_.size() && contacts_[c].first == i; ++c) {
      touch(i, contacts_[c].second, CollisionKind::kTeammate);
    }
    if (tracks_[i].now.static_obstacle) {
      touch(i, n, CollisionKind::kStaticObstacle);
    }
    for (; d < dynamic_contacts_.size() && dynamic_contacts_[d].first == i; ++d) {
      touch(i, n + 1 + dynamic_contacts_[d].second, CollisionKind::kDynamicObstacle);
    }
  }
  open_ = std::move(still_open);
}

bool MetricsRecorder::atGoal(std::size_t i) const { return tracks_.at(i).at_goal; }

bool MetricsRecorder::stalled(std::size_t i) const {
  const Track& track = tracks_.at(i);
  if (track.at_goal || !started_ || time_ + kTimeEpsilon < config_.deadlock_window) {
    return false;
  }
  return std::all_of(track.window.begin(), track.window.end(), [&](const auto& sample) {
    return (sample.second - track.position).norm() <= config_.deadlock_distance;
  });
}

bool MetricsRecorder::allAtGoal() const {
  return std::all_of(tracks_.begin(), tracks_.end(), [](const Track& t) { return t.at_goal; });
}

bool MetricsRecorder::settled() const {
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    if (!tracks_[i].at_goal && !stalled(i)) {
      return false;
    }
  }
  return true;
}

const CollisionState& MetricsRecorder::collisions(std::size_t i) const { return tracks_.at(i).now; }

std::vector<RobotOutcome> MetricsRecorder::outcomes() const {
  std::vector<RobotOutcome> result;
  result.reserve(tracks_.size());
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& track = tracks_[i];
    RobotOutcome o;
    o.id = RobotId{static_cast<std::uint32_t>(i)};
    o.start = track.start;
    o.goal = robots_[i].goal;
    o.final_position = track.position;
    o.reached_goal = track.at_goal;
    o.navigation_duration_s = track.at_goal ? track.entry_time : kNotAvailable;
    o.deadlocked = !track.at_goal;
    o.stalled = stalled(i);
    o.static_collision = track.ever.static_obstacle;
    o.dynamic_collision = track.ever.dynamic_obstacle;
    o.teammate_collision = track.ever.teammate;
    o.collided = track.ever.any();
    o.collision_duration_s = track.collision_s;
    o.static_collision_duration_s = track.static_s;
    o.dynamic_collision_duration_s = track.dynamic_s;
    o.teammate_collision_duration_s = track.teammate_s;
    o.success = o.reached_goal && !o.collided;
    o.path_length_m = track.path_length;
    result.push_back(o);
  }
  return result;
}

std::vector<RobotOutcome> evaluateTrajectories(
    const std::vector<splines::PiecewiseBezier>& executed, const std::vector<RobotBody>& robots,
    const map::ObstacleMap* obstacles, const scenario::MetricsConfig& config, double sample_period,
    double end_time) {
  if (executed.size() != robots.size()) {
    throw std::invalid_argument("evaluateTrajectories: one trajectory per robot required");
  }
  if (!(sample_period > 0.0) || !(end_time > 0.0)) {
    throw std::invalid_argument("evaluateTrajectories: sample_period and end_time must be > 0");
  }
  MetricsRecorder recorder(robots, obstacles, config);
  const auto samples = static_cast<std::size_t>(std::ceil(end_time / sample_period - kTimeEpsilon));
  Points positions(robots.size());
  for (std::size_t j = 0; j <= samples; ++j) {
    const double t = j == samples ? end_time : static_cast<double>(j) * sample_period;
    for (std::size_t i = 0; i < robots.size(); ++i) {
      positions[i] = executed[i].eval(t);
    }
    recorder.record(t, positions);
  }
  return recorder.outcomes();
}

RunMetrics computeRunMetrics(const std::vector<RobotOutcome>& outcomes) {
  RunMetrics m;
  m.robots = outcomes.size();
  double collision_sum = 0.0;
  double collision_nd_sum = 0.0;
  double nav_success_sum = 0.0;
  double nav_reached_sum = 0.0;
  double makespan = -1.0;
  for (const RobotOutcome& o : outcomes) {
    m.reached += o.reached_goal ? 1 : 0;
    m.successes += o.success ? 1 : 0;
    m.deadlocked += o.deadlocked ? 1 : 0;
    m.stalled += o.stalled ? 1 : 0;
    m.sync_deadlocked += o.sync_deadlocked ? 1 : 0;
    m.static_colliding += o.static_collision ? 1 : 0;
    m.dynamic_colliding += o.dynamic_collision ? 1 : 0;
    m.teammate_colliding += o.teammate_collision ? 1 : 0;
    if (o.collided) {
      ++m.colliding;
      collision_sum += o.collision_duration_s;
      if (!o.deadlocked) {
        ++m.colliding_not_deadlocked;
        collision_nd_sum += o.collision_duration_s;
      }
    }
    if (o.success) {
      nav_success_sum += o.navigation_duration_s;
    }
    if (o.reached_goal) {
      nav_reached_sum += o.navigation_duration_s;
      makespan = std::max(makespan, o.navigation_duration_s);
    }
    m.planning_iterations += o.planning_iterations;
    m.planning_failures += o.planning_failures;
    m.planning_fallbacks += o.planning_fallbacks;
    m.planning_seconds += o.planning_seconds;
  }
  auto mean = [](double sum, std::size_t n) {
    return n == 0 ? kNotAvailable : sum / static_cast<double>(n);
  };
  m.avg_collision_duration_s = mean(collision_sum, m.colliding);
  m.avg_collision_duration_not_deadlocked_s = mean(collision_nd_sum, m.colliding_not_deadlocked);
  m.avg_navigation_duration_s = mean(nav_success_sum, m.successes);
  m.avg_navigation_duration_reached_s = mean(nav_reached_sum, m.reached);
  m.makespan_s = m.reached == 0 ? kNotAvailable : makespan;
  return m;
}

}  // namespace mrnav::metrics
