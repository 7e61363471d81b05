#include "dds/conversions.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

namespace mrnav::dds {
namespace {

constexpr std::size_t kNoIndex = std::numeric_limits<std::size_t>::max();

/// Who a family's header robot id may name.
enum class RobotPolicy {
  kKnownRobot,     ///< a registered robot
  kGlobalOrKnown,  ///< NO_ROBOT or a registered robot
  kGlobalOnly,     ///< NO_ROBOT
};

std::string label(const char* what, std::size_t index) {
  if (index == kNoIndex) {
    return what;
  }
  return std::string(what) + "[" + std::to_string(index) + "]";
}

/// Accumulates the first violation of one inbound sample.
class Check {
 public:
  explicit Check(const ValidationContext& context) : context_(context) {}

  [[nodiscard]] bool ok() const { return !failed_; }
  [[nodiscard]] const ValidationLimits& limits() const { return context_.limits; }

  void fail(RejectReason reason, std::string detail) {
    if (!failed_) {
      failed_ = true;
      reason_ = reason;
      detail_ = std::move(detail);
    }
  }

  template <class T>
  [[nodiscard]] Decoded<T> reject() const {
    return Decoded<T>::reject(reason_, detail_);
  }

  /// Finite and |v| <= max_abs.
  void bounded(double v, double max_abs, const char* what, std::size_t index = kNoIndex) {
    if (!std::isfinite(v)) {
      fail(RejectReason::kNonFinite, label(what, index) + " is not finite");
    } else if (std::abs(v) > max_abs) {
      fail(RejectReason::kOutOfRange,
           label(what, index) + " = " + std::to_string(v) + " exceeds " + std::to_string(max_abs));
    }
  }

  /// Finite and in [lo, hi].
  void inRange(double v, double lo, double hi, const char* what, std::size_t index = kNoIndex) {
    if (!std::isfinite(v)) {
      fail(RejectReason::kNonFinite, label(what, index) + " is not finite");
    } else if (v < lo || v > hi) {
      fail(RejectReason::kOutOfRange, label(what, index) + " = " + std::to_string(v) + " not in [" +
                                          std::to_string(lo) + ", " + std::to_string(hi) + "]");
    }
  }

  void vector(const msgs::Vector3& v, double max_abs, const char* what,
              std::size_t index = kNoIndex) {
    bounded(v.x(), max_abs, what, index);
    bounded(v.y(), max_abs, what, index);
    bounded(v.z(), max_abs, what, index);
  }

  void position(const msgs::Vector3& v, const char* what, std::size_t index = kNoIndex) {
    vector(v, limits().max_abs_coordinate_m, what, index);
  }

  void box(const msgs::AlignedBox& b, const char* what, std::size_t index = kNoIndex) {
    position(b.min_corner(), what, index);
    position(b.max_corner(), what, index);
    if (ok() &&
        (b.min_corner().x() > b.max_corner().x() || b.min_corner().y() > b.max_corner().y() ||
         b.min_corner().z() > b.max_corner().z())) {
      fail(RejectReason::kInvalidGeometry, label(what, index) + " has min_corner > max_corner");
    }
  }

  void time(const msgs::Time& t, const char* what) {
    if (t.nanosec() >= 1000000000u) {
      fail(RejectReason::kBadTime, std::string(what) + ".nanosec >= 1e9");
    } else if (t.sec() < 0 || static_cast<double>(t.sec()) > limits().max_time_s) {
      fail(RejectReason::kBadTime,
           std::string(what) + ".sec = " + std::to_string(t.sec()) + " out of [0, max_time_s]");
    }
  }

  void count(std::size_t n, std::size_t max, const char* what) {
    if (n > max) {
      fail(RejectReason::kBadSize, std::string(what) + " has " + std::to_string(n) +
                                       " elements, more than " + std::to_string(max));
    }
  }

  void enumValue(std::uint32_t v, std::uint32_t last, const char* what,
                 std::size_t index = kNoIndex) {
    if (v > last) {
      fail(RejectReason::kOutOfRange,
           label(what, index) + " has unknown value " + std::to_string(v));
    }
  }

  void robot(std::uint32_t id, RobotPolicy policy, const char* what) {
    const bool global = id == kNoRobot.value;
    bool accepted = false;
    switch (policy) {
      case RobotPolicy::kKnownRobot:
        accepted = context_.robots.contains(RobotId{id});
        break;
      case RobotPolicy::kGlobalOrKnown:
        accepted = global || context_.robots.contains(RobotId{id});
        break;
      case RobotPolicy::kGlobalOnly:
        accepted = global;
        break;
    }
    if (!accepted) {
      fail(RejectReason::kUnknownRobot,
           std::string(what) + " = " + std::to_string(id) + " is not an accepted robot id");
    }
  }

  /// Header checks shared by every family; `key` is the top-level @key robot_id if any.
  void header(const msgs::Header& h, const char* frame, RobotPolicy policy,
              std::optional<std::uint32_t> key) {
    time(h.stamp(), "header.stamp");
    enumValue(static_cast<std::uint32_t>(h.time_source()), msgs::TIME_SOURCE_WALL,
              "header.time_source");
    if (h.frame_id() != frame) {
      fail(RejectReason::kBadFrame,
           "header.frame_id = '" + h.frame_id() + "', expected '" + frame + "'");
    }
    if (key.has_value() && *key != h.robot_id()) {
      fail(RejectReason::kKeyMismatch, "robot_id key " + std::to_string(*key) +
                                           " != header.robot_id " + std::to_string(h.robot_id()));
    }
    robot(h.robot_id(), policy, "header.robot_id");
  }

 private:
  const ValidationContext& context_;
  bool failed_{false};
  RejectReason reason_{RejectReason::kNonFinite};
  std::string detail_;
};

Vector3 fromMessage(const msgs::Vector3& v) { return {v.x(), v.y(), v.z()}; }

geometry::AlignedBox fromMessage(const msgs::AlignedBox& b) {
  return geometry::AlignedBox(fromMessage(b.min_corner()), fromMessage(b.max_corner()));
}

TimeSource fromMessage(msgs::TimeSource s) {
  return s == msgs::TIME_SOURCE_WALL ? TimeSource::kWall : TimeSource::kSim;
}

SampleHeader fromMessage(const msgs::Header& h) {
  SampleHeader out;
  out.stamp_s = toSeconds(h.stamp());
  out.time_source = fromMessage(h.time_source());
  out.robot_id = RobotId{h.robot_id()};
  out.frame_id = h.frame_id();
  out.seq = h.seq();
  return out;
}

/// Constructs the domain value; constructors that still throw (an invariant validation did not
/// anticipate) turn into a rejection instead of escaping into the reader.
template <class T, class F>
Decoded<T> build(Check& check, F&& make) {
  if (!check.ok()) {
    return check.reject<T>();
  }
  try {
    return Decoded<T>::accept(make());
  } catch (const std::exception& e) {
    check.fail(RejectReason::kInvalidGeometry, e.what());
    return check.reject<T>();
  }
}

void checkPieces(Check& check, const std::vector<msgs::BezierPiece>& pieces) {
  const ValidationLimits& lim = check.limits();
  if (pieces.empty()) {
    check.fail(RejectReason::kBadSize, "pieces is empty");
    return;
  }
  check.count(pieces.size(), lim.max_pieces, "pieces");
  for (std::size_t i = 0; i < pieces.size() && check.ok(); ++i) {
    const msgs::BezierPiece& p = pieces[i];
    if (static_cast<int>(p.degree()) > lim.max_degree) {
      check.fail(RejectReason::kBadSize, label("pieces", i) +
                                             ".degree = " + std::to_string(p.degree()) +
                                             " exceeds " + std::to_string(lim.max_degree));
    } else if (p.control_points().size() != static_cast<std::size_t>(p.degree()) + 1) {
      check.fail(RejectReason::kBadSize,
                 label("pieces", i) + " has " + std::to_string(p.control_points().size()) +
                     " control points for degree " + std::to_string(p.degree()));
    }
    if (!std::isfinite(p.duration())) {
      check.fail(RejectReason::kNonFinite, label("pieces", i) + ".duration is not finite");
    } else if (p.duration() <= 0.0 || p.duration() > lim.max_piece_duration_s) {
      check.fail(RejectReason::kBadDuration,
                 label("pieces", i) + ".duration = " + std::to_string(p.duration()) + " s");
    }
    for (std::size_t k = 0; k < p.control_points().size() && check.ok(); ++k) {
      check.position(p.control_points()[k], "control_points", k);
    }
  }
}

splines::PiecewiseBezier piecesFromMessage(const std::vector<msgs::BezierPiece>& pieces) {
  std::vector<splines::Bezier> out;
  out.reserve(pieces.size());
  for (const msgs::BezierPiece& p : pieces) {
    Points cps;
    cps.reserve(p.control_points().size());
    for (const msgs::Vector3& v : p.control_points()) {
      cps.push_back(fromMessage(v));
    }
    out.emplace_back(std::move(cps), p.duration());
  }
  return splines::PiecewiseBezier(std::move(out));
}

}  // namespace

msgs::Time toTime(double seconds) {
  msgs::Time t;
  double whole = std::floor(seconds);
  auto nanos = static_cast<std::int64_t>(std::llround((seconds - whole) * 1e9));
  if (nanos >= 1000000000) {
    whole += 1.0;
    nanos -= 1000000000;
  }
  t.sec(static_cast<std::int64_t>(whole));
  t.nanosec(static_cast<std::uint32_t>(nanos));
  return t;
}

double toSeconds(const msgs::Time& t) {
  return static_cast<double>(t.sec()) + static_cast<double>(t.nanosec()) * 1e-9;
}

msgs::Header toMessage(const SampleHeader& h) {
  msgs::Header m;
  m.stamp(toTime(h.stamp_s));
  m.time_source(h.time_source == TimeSource::kWall ? msgs::TIME_SOURCE_WALL
                                                   : msgs::TIME_SOURCE_SIM);
  m.robot_id(h.robot_id.value);
  m.frame_id(h.frame_id);
  m.seq(h.seq);
  return m;
}

msgs::Vector3 toMessage(const Vector3& v) {
  msgs::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

msgs::AlignedBox toMessage(const geometry::AlignedBox& b) {
  msgs::AlignedBox m;
  m.min_corner(toMessage(b.min()));
  m.max_corner(toMessage(b.max()));
  return m;
}

std::vector<msgs::BezierPiece> toMessage(const splines::PiecewiseBezier& t) {
  std::vector<msgs::BezierPiece> out;
  out.reserve(t.size());
  for (const splines::Bezier& b : t.pieces()) {
    msgs::BezierPiece p;
    p.degree(static_cast<std::uint16_t>(b.degree()));
    p.duration(b.duration());
    p.control_points().reserve(b.controlPoints().size());
    for (const Vector3& v : b.controlPoints()) {
      p.control_points().push_back(toMessage(v));
    }
    out.push_back(std::move(p));
  }
  return out;
}

msgs::Clock toMessage(const ClockSample& s) {
  msgs::Clock m;
  m.header(toMessage(s.header));
  m.wall_time(toTime(s.wall_time_s));
  m.real_time_factor(s.real_time_factor);
  return m;
}

msgs::Odometry toMessage(const OdometrySample& s) {
  msgs::Odometry m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.position(toMessage(s.position));
  m.velocity(toMessage(s.velocity));
  m.acceleration(toMessage(s.acceleration));
  msgs::Quaternion q;
  q.w(s.orientation.w());
  q.x(s.orientation.x());
  q.y(s.orientation.y());
  q.z(s.orientation.z());
  m.orientation(q);
  m.angular_velocity(toMessage(s.angular_velocity));
  return m;
}

msgs::MotorSpeeds toMessage(const MotorSpeedsSample& s) {
  msgs::MotorSpeeds m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.speeds(s.speeds_radps);
  return m;
}

msgs::TeammateShapeState toMessage(const TeammateShapeStateSample& s) {
  msgs::TeammateShapeState m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.shape(toMessage(s.shape));
  m.position(toMessage(s.position));
  m.velocity(toMessage(s.velocity));
  return m;
}

msgs::DynamicObstacleShapesStates toMessage(const DynamicObstaclesSample& s) {
  msgs::DynamicObstacleShapesStates m;
  m.header(toMessage(s.header));
  m.obstacles().reserve(s.obstacles.size());
  for (const ObstacleShapeState& o : s.obstacles) {
    msgs::ObstacleShapeState mo;
    mo.obstacle_id(o.obstacle_id);
    mo.shape(toMessage(o.shape));
    mo.position(toMessage(o.position));
    mo.velocity(toMessage(o.velocity));
    m.obstacles().push_back(std::move(mo));
  }
  return m;
}

msgs::StaticObstacles toMessage(const StaticObstaclesSample& s) {
  msgs::StaticObstacles m;
  m.header(toMessage(s.header));
  m.map_version(s.map_version);
  m.obstacles().reserve(s.obstacles.size());
  for (const StaticObstacle& o : s.obstacles) {
    msgs::StaticObstacle mo;
    mo.box(toMessage(o.box));
    mo.existence_probability(o.existence_probability);
    m.obstacles().push_back(std::move(mo));
  }
  return m;
}

msgs::BehaviorPredictions toMessage(const BehaviorPredictionsSample& s) {
  msgs::BehaviorPredictions m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.predictions().reserve(s.predictions.size());
  for (const ObstaclePrediction& p : s.predictions) {
    msgs::ObstaclePrediction mp;
    mp.obstacle_id(p.obstacle_id);
    for (const BehaviorModel& b : p.models) {
      msgs::BehaviorModel mb;
      switch (b.movement) {
        case MovementModelKind::kGoalAttractive:
          mb.movement(msgs::MOVEMENT_GOAL_ATTRACTIVE);
          break;
        case MovementModelKind::kConstantVelocity:
          mb.movement(msgs::MOVEMENT_CONSTANT_VELOCITY);
          break;
        case MovementModelKind::kRotating:
          mb.movement(msgs::MOVEMENT_ROTATING);
          break;
      }
      mb.goal(toMessage(b.goal));
      mb.velocity(toMessage(b.velocity));
      mb.rotation_center(toMessage(b.rotation_center));
      mb.desired_speed(b.desired_speed);
      mb.interaction(b.interaction == InteractionModelKind::kRepulsive ? msgs::INTERACTION_REPULSIVE
                                                                       : msgs::INTERACTION_NONE);
      mb.repulsion_strength(b.repulsion_strength);
      mb.probability(b.probability);
      mp.models().push_back(std::move(mb));
    }
    m.predictions().push_back(std::move(mp));
  }
  return m;
}

msgs::SeparatingHyperplanes toMessage(const SeparatingHyperplanesSample& s) {
  msgs::SeparatingHyperplanes m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.hyperplanes().reserve(s.hyperplanes.size());
  for (const SeparatingHyperplane& h : s.hyperplanes) {
    msgs::SeparatingHyperplane mh;
    mh.other_robot_id(h.other.value);
    mh.normal(toMessage(h.plane.normal()));
    mh.offset(h.plane.offset());
    m.hyperplanes().push_back(std::move(mh));
  }
  return m;
}

msgs::PlanningSignal toMessage(const PlanningSignalSample& s) {
  msgs::PlanningSignal m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.planning_start(toTime(s.planning_start_s));
  m.iteration(s.iteration);
  return m;
}

msgs::Trajectory toMessage(const TrajectorySample& s) {
  msgs::Trajectory m;
  m.robot_id(s.header.robot_id.value);
  m.header(toMessage(s.header));
  m.activation_time(toTime(s.activation_time_s));
  m.plan_id(s.plan_id);
  m.pieces(toMessage(s.trajectory));
  return m;
}

msgs::CollisionEvent toMessage(const CollisionEventSample& s) {
  msgs::CollisionEvent m;
  m.header(toMessage(s.header));
  switch (s.kind) {
    case CollisionKind::kStaticObstacle:
      m.kind(msgs::COLLISION_STATIC_OBSTACLE);
      break;
    case CollisionKind::kDynamicObstacle:
      m.kind(msgs::COLLISION_DYNAMIC_OBSTACLE);
      break;
    case CollisionKind::kTeammate:
      m.kind(msgs::COLLISION_TEAMMATE);
      break;
    case CollisionKind::kWorkspace:
      m.kind(msgs::COLLISION_WORKSPACE);
      break;
  }
  m.other_id(s.other_id);
  m.position(toMessage(s.position));
  m.penetration_depth(s.penetration_depth);
  m.ended(s.ended);
  return m;
}

msgs::GoalReachedEvent toMessage(const GoalReachedEventSample& s) {
  msgs::GoalReachedEvent m;
  m.header(toMessage(s.header));
  m.goal(toMessage(s.goal));
  m.goal_index(s.goal_index);
  return m;
}

msgs::LifecycleEvent toMessage(const LifecycleEventSample& s) {
  msgs::LifecycleEvent m;
  m.header(toMessage(s.header));
  m.process_name(s.process_name);
  m.state(static_cast<msgs::LifecycleState>(static_cast<std::uint32_t>(s.state)));
  m.detail(s.detail);
  return m;
}

Decoded<ClockSample> fromMessage(const msgs::Clock& m, const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kNone, RobotPolicy::kGlobalOnly, std::nullopt);
  if (check.ok() && m.header().time_source() != msgs::TIME_SOURCE_SIM) {
    check.fail(RejectReason::kBadTime, "clock header.time_source must be TIME_SOURCE_SIM");
  }
  check.time(m.wall_time(), "wall_time");
  if (!std::isfinite(m.real_time_factor())) {
    check.fail(RejectReason::kNonFinite, "real_time_factor is not finite");
  } else if (m.real_time_factor() <= 0.0 || m.real_time_factor() > 1e6) {
    check.fail(RejectReason::kOutOfRange, "real_time_factor not in (0, 1e6]");
  }
  return build<ClockSample>(check, [&] {
    ClockSample s;
    s.header = fromMessage(m.header());
    s.wall_time_s = toSeconds(m.wall_time());
    s.real_time_factor = m.real_time_factor();
    return s;
  });
}

Decoded<OdometrySample> fromMessage(const msgs::Odometry& m, const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, m.robot_id());
  check.position(m.position(), "position");
  check.vector(m.velocity(), c.limits.max_speed_mps, "velocity");
  check.vector(m.acceleration(), c.limits.max_acceleration_mps2, "acceleration");
  check.vector(m.angular_velocity(), c.limits.max_angular_speed_radps, "angular_velocity");
  const msgs::Quaternion& q = m.orientation();
  check.bounded(q.w(), 2.0, "orientation");
  check.bounded(q.x(), 2.0, "orientation");
  check.bounded(q.y(), 2.0, "orientation");
  check.bounded(q.z(), 2.0, "orientation");
  const double norm = std::sqrt(q.w() * q.w() + q.x() * q.x() + q.y() * q.y() + q.z() * q.z());
  if (check.ok() && std::abs(norm - 1.0) > c.limits.unit_norm_tolerance) {
    check.fail(RejectReason::kInvalidGeometry, "orientation |q| = " + std::to_string(norm));
  }
  return build<OdometrySample>(check, [&] {
    OdometrySample s;
    s.header = fromMessage(m.header());
    s.position = fromMessage(m.position());
    s.velocity = fromMessage(m.velocity());
    s.acceleration = fromMessage(m.acceleration());
    s.orientation = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).normalized();
    s.angular_velocity = fromMessage(m.angular_velocity());
    return s;
  });
}

Decoded<MotorSpeedsSample> fromMessage(const msgs::MotorSpeeds& m, const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kBody, RobotPolicy::kKnownRobot, m.robot_id());
  for (std::size_t i = 0; i < m.speeds().size(); ++i) {
    check.inRange(m.speeds()[i], 0.0, c.limits.max_motor_speed_radps, "speeds", i);
  }
  return build<MotorSpeedsSample>(check, [&] {
    MotorSpeedsSample s;
    s.header = fromMessage(m.header());
    s.speeds_radps = m.speeds();
    return s;
  });
}

Decoded<TeammateShapeStateSample> fromMessage(const msgs::TeammateShapeState& m,
                                              const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, m.robot_id());
  check.box(m.shape(), "shape");
  check.position(m.position(), "position");
  check.vector(m.velocity(), c.limits.max_speed_mps, "velocity");
  return build<TeammateShapeStateSample>(check, [&] {
    TeammateShapeStateSample s;
    s.header = fromMessage(m.header());
    s.shape = fromMessage(m.shape());
    s.position = fromMessage(m.position());
    s.velocity = fromMessage(m.velocity());
    return s;
  });
}

Decoded<DynamicObstaclesSample> fromMessage(const msgs::DynamicObstacleShapesStates& m,
                                            const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kGlobalOrKnown, std::nullopt);
  check.count(m.obstacles().size(), c.limits.max_elements, "obstacles");
  std::set<std::uint32_t> ids;
  for (std::size_t i = 0; i < m.obstacles().size() && check.ok(); ++i) {
    const msgs::ObstacleShapeState& o = m.obstacles()[i];
    check.box(o.shape(), "obstacles.shape", i);
    check.position(o.position(), "obstacles.position", i);
    check.vector(o.velocity(), c.limits.max_speed_mps, "obstacles.velocity", i);
    if (!ids.insert(o.obstacle_id()).second) {
      check.fail(RejectReason::kBadSize,
                 "obstacle id " + std::to_string(o.obstacle_id()) + " appears twice");
    }
  }
  return build<DynamicObstaclesSample>(check, [&] {
    DynamicObstaclesSample s;
    s.header = fromMessage(m.header());
    s.obstacles.reserve(m.obstacles().size());
    for (const msgs::ObstacleShapeState& o : m.obstacles()) {
      s.obstacles.push_back(ObstacleShapeState{o.obstacle_id(), fromMessage(o.shape()),
                                               fromMessage(o.position()),
                                               fromMessage(o.velocity())});
    }
    return s;
  });
}

Decoded<StaticObstaclesSample> fromMessage(const msgs::StaticObstacles& m,
                                           const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kGlobalOrKnown, std::nullopt);
  check.count(m.obstacles().size(), c.limits.max_elements, "obstacles");
  for (std::size_t i = 0; i < m.obstacles().size() && check.ok(); ++i) {
    check.box(m.obstacles()[i].box(), "obstacles.box", i);
    check.inRange(m.obstacles()[i].existence_probability(), 0.0, 1.0,
                  "obstacles.existence_probability", i);
  }
  return build<StaticObstaclesSample>(check, [&] {
    StaticObstaclesSample s;
    s.header = fromMessage(m.header());
    s.map_version = m.map_version();
    s.obstacles.reserve(m.obstacles().size());
    for (const msgs::StaticObstacle& o : m.obstacles()) {
      s.obstacles.push_back(StaticObstacle{fromMessage(o.box()), o.existence_probability()});
    }
    return s;
  });
}

Decoded<BehaviorPredictionsSample> fromMessage(const msgs::BehaviorPredictions& m,
                                               const ValidationContext& c) {
  Check check(c);
  const ValidationLimits& lim = c.limits;
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, m.robot_id());
  check.count(m.predictions().size(), lim.max_elements, "predictions");
  for (std::size_t i = 0; i < m.predictions().size() && check.ok(); ++i) {
    const msgs::ObstaclePrediction& p = m.predictions()[i];
    check.count(p.models().size(), lim.max_models_per_obstacle, "predictions.models");
    double sum = 0.0;
    for (std::size_t k = 0; k < p.models().size() && check.ok(); ++k) {
      const msgs::BehaviorModel& b = p.models()[k];
      check.enumValue(static_cast<std::uint32_t>(b.movement()), msgs::MOVEMENT_ROTATING,
                      "models.movement", k);
      check.enumValue(static_cast<std::uint32_t>(b.interaction()), msgs::INTERACTION_REPULSIVE,
                      "models.interaction", k);
      check.position(b.goal(), "models.goal", k);
      check.vector(b.velocity(), lim.max_speed_mps, "models.velocity", k);
      check.position(b.rotation_center(), "models.rotation_center", k);
      check.inRange(b.desired_speed(), 0.0, lim.max_speed_mps, "models.desired_speed", k);
      check.inRange(b.repulsion_strength(), -1e9, 1e9, "models.repulsion_strength", k);
      check.inRange(b.probability(), 0.0, 1.0, "models.probability", k);
      sum += b.probability();
    }
    if (check.ok() && sum > 1.0 + lim.probability_tolerance) {
      check.fail(RejectReason::kOutOfRange,
                 label("predictions", i) + " probabilities sum to " + std::to_string(sum));
    }
  }
  return build<BehaviorPredictionsSample>(check, [&] {
    BehaviorPredictionsSample s;
    s.header = fromMessage(m.header());
    s.predictions.reserve(m.predictions().size());
    for (const msgs::ObstaclePrediction& p : m.predictions()) {
      ObstaclePrediction op;
      op.obstacle_id = p.obstacle_id();
      for (const msgs::BehaviorModel& b : p.models()) {
        BehaviorModel bm;
        switch (b.movement()) {
          case msgs::MOVEMENT_GOAL_ATTRACTIVE:
            bm.movement = MovementModelKind::kGoalAttractive;
            break;
          case msgs::MOVEMENT_CONSTANT_VELOCITY:
            bm.movement = MovementModelKind::kConstantVelocity;
            break;
          case msgs::MOVEMENT_ROTATING:
            bm.movement = MovementModelKind::kRotating;
            break;
        }
        bm.goal = fromMessage(b.goal());
        bm.velocity = fromMessage(b.velocity());
        bm.rotation_center = fromMessage(b.rotation_center());
        bm.desired_speed = b.desired_speed();
        bm.interaction = b.interaction() == msgs::INTERACTION_REPULSIVE
                             ? InteractionModelKind::kRepulsive
                             : InteractionModelKind::kNone;
        bm.repulsion_strength = b.repulsion_strength();
        bm.probability = b.probability();
        op.models.push_back(bm);
      }
      s.predictions.push_back(std::move(op));
    }
    return s;
  });
}

Decoded<SeparatingHyperplanesSample> fromMessage(const msgs::SeparatingHyperplanes& m,
                                                 const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, m.robot_id());
  check.count(m.hyperplanes().size(), c.limits.max_elements, "hyperplanes");
  std::set<std::uint32_t> others;
  for (std::size_t i = 0; i < m.hyperplanes().size() && check.ok(); ++i) {
    const msgs::SeparatingHyperplane& h = m.hyperplanes()[i];
    check.robot(h.other_robot_id(), RobotPolicy::kKnownRobot, "hyperplanes.other_robot_id");
    if (check.ok() && h.other_robot_id() == m.robot_id()) {
      check.fail(RejectReason::kUnknownRobot, label("hyperplanes", i) +
                                                  " separates the robot "
                                                  "from itself");
    }
    if (check.ok() && !others.insert(h.other_robot_id()).second) {
      check.fail(RejectReason::kBadSize,
                 "two hyperplanes against robot " + std::to_string(h.other_robot_id()));
    }
    check.vector(h.normal(), 2.0, "hyperplanes.normal", i);
    check.bounded(h.offset(), 2.0 * c.limits.max_abs_coordinate_m, "hyperplanes.offset", i);
    const double n = std::sqrt(h.normal().x() * h.normal().x() + h.normal().y() * h.normal().y() +
                               h.normal().z() * h.normal().z());
    if (check.ok() && std::abs(n - 1.0) > c.limits.unit_norm_tolerance) {
      check.fail(RejectReason::kInvalidGeometry,
                 label("hyperplanes", i) + ".normal has length " + std::to_string(n));
    }
  }
  return build<SeparatingHyperplanesSample>(check, [&] {
    SeparatingHyperplanesSample s;
    s.header = fromMessage(m.header());
    s.hyperplanes.reserve(m.hyperplanes().size());
    for (const msgs::SeparatingHyperplane& h : m.hyperplanes()) {
      s.hyperplanes.push_back(SeparatingHyperplane{
          RobotId{h.other_robot_id()}, geometry::Hyperplane(fromMessage(h.normal()), h.offset())});
    }
    return s;
  });
}

Decoded<PlanningSignalSample> fromMessage(const msgs::PlanningSignal& m,
                                          const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kNone, RobotPolicy::kKnownRobot, m.robot_id());
  check.time(m.planning_start(), "planning_start");
  return build<PlanningSignalSample>(check, [&] {
    PlanningSignalSample s;
    s.header = fromMessage(m.header());
    s.planning_start_s = toSeconds(m.planning_start());
    s.iteration = m.iteration();
    return s;
  });
}

Decoded<TrajectorySample> fromMessage(const msgs::Trajectory& m, const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, m.robot_id());
  check.time(m.activation_time(), "activation_time");
  if (check.ok()) {
    checkPieces(check, m.pieces());
  }
  return build<TrajectorySample>(check, [&] {
    TrajectorySample s;
    s.header = fromMessage(m.header());
    s.activation_time_s = toSeconds(m.activation_time());
    s.plan_id = m.plan_id();
    s.trajectory = piecesFromMessage(m.pieces());
    return s;
  });
}

Decoded<CollisionEventSample> fromMessage(const msgs::CollisionEvent& m,
                                          const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, std::nullopt);
  check.enumValue(static_cast<std::uint32_t>(m.kind()), msgs::COLLISION_WORKSPACE, "kind");
  check.position(m.position(), "position");
  check.inRange(m.penetration_depth(), 0.0, c.limits.max_abs_coordinate_m, "penetration_depth");
  return build<CollisionEventSample>(check, [&] {
    CollisionEventSample s;
    s.header = fromMessage(m.header());
    switch (m.kind()) {
      case msgs::COLLISION_STATIC_OBSTACLE:
        s.kind = CollisionKind::kStaticObstacle;
        break;
      case msgs::COLLISION_DYNAMIC_OBSTACLE:
        s.kind = CollisionKind::kDynamicObstacle;
        break;
      case msgs::COLLISION_TEAMMATE:
        s.kind = CollisionKind::kTeammate;
        break;
      case msgs::COLLISION_WORKSPACE:
        s.kind = CollisionKind::kWorkspace;
        break;
    }
    s.other_id = m.other_id();
    s.position = fromMessage(m.position());
    s.penetration_depth = m.penetration_depth();
    s.ended = m.ended();
    return s;
  });
}

Decoded<GoalReachedEventSample> fromMessage(const msgs::GoalReachedEvent& m,
                                            const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kWorld, RobotPolicy::kKnownRobot, std::nullopt);
  check.position(m.goal(), "goal");
  return build<GoalReachedEventSample>(check, [&] {
    GoalReachedEventSample s;
    s.header = fromMessage(m.header());
    s.goal = fromMessage(m.goal());
    s.goal_index = m.goal_index();
    return s;
  });
}

Decoded<LifecycleEventSample> fromMessage(const msgs::LifecycleEvent& m,
                                          const ValidationContext& c) {
  Check check(c);
  check.header(m.header(), frames::kNone, RobotPolicy::kGlobalOrKnown, std::nullopt);
  check.enumValue(static_cast<std::uint32_t>(m.state()), msgs::LIFECYCLE_FAILED, "state");
  if (check.ok() && m.process_name().empty()) {
    check.fail(RejectReason::kBadSize, "process_name is empty");
  }
  return build<LifecycleEventSample>(check, [&] {
    LifecycleEventSample s;
    s.header = fromMessage(m.header());
    s.process_name = m.process_name();
    s.state = static_cast<LifecycleState>(static_cast<std::uint32_t>(m.state()));
    s.detail = m.detail();
    return s;
  });
}

}  // namespace mrnav::dds
