#include "scenario/run_setup.hpp"

#include <random>

#include <Eigen/Geometry>
#include <stdexcept>

#include "map/generators.hpp"
#include "comm/link_impairment.hpp"
#include "scenario/desired.hpp"

namespace mrnav::scenario {

namespace {

template <class GeneratorConfig>
GeneratorConfig withKeepOut(GeneratorConfig config, const Points& keep_free, double radius) {
  if (radius > 0.0) {
    for (const Vector3& p : keep_free) {
      config.keep_out.push_back(map::KeepOutRegion{p, radius});
    }
  }
  return config;
}

}  // namespace

map::ObstacleMap buildMap(const MapSource& source, std::uint64_t seed, const std::string& base_dir,
                          const Points& keep_free) {
  const std::uint64_t map_seed =
      seed + static_cast<std::uint64_t>(static_cast<std::int64_t>(source.seed_offset));
  switch (source.kind) {
    case MapKind::kEmpty:
      return map::ObstacleMap(source.resolution);
    case MapKind::kForest:
      return map::generateForest(withKeepOut(source.forest, keep_free, source.robot_clearance),
                                 map_seed);
    case MapKind::kMaze:
      return map::generateMaze(withKeepOut(source.maze, keep_free, source.robot_clearance),
                               map_seed);
    case MapKind::kOctomap:
      return map::ObstacleMap::load(resolvePath(base_dir, source.file));
    case MapKind::kBoxes: {
      map::ObstacleMap result(source.resolution);
      std::vector<map::ObstacleBox> boxes;
      boxes.reserve(source.boxes.size());
      for (const BoxSpec& b : source.boxes) {
        boxes.push_back(
            map::ObstacleBox{geometry::AlignedBox(b.min, b.max), source.box_probability});
      }
      result.addBoxes(boxes);
      return result;
    }
    case MapKind::kSame:
      break;
  }
  throw std::invalid_argument("buildMap: map kind 'same' has no obstacles of its own");
}

RunSetup drawRun(const Scenario& scenario, std::uint64_t seed) {
  std::vector<RobotEndpoints> ends = scenario.endpoints();
  if (scenario.robots.formation == FormationKind::kCircle && scenario.robots.circle.random_phase) {
    // Rotate the whole formation about the circle's vertical axis (Sec. 6.4.1.4).
    std::mt19937_64 rng(seed ^ 0xbb67ae8584caa73bULL);
    const double angle = 2.0 * 3.14159265358979323846 * static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const CircleFormation& c = scenario.robots.circle;
    const Vector3 center(c.center_xy[0], c.center_xy[1], c.height);
    const Eigen::AngleAxisd rotation(angle, Vector3::UnitZ());
    for (RobotEndpoints& e : ends) {
      e.start = center + rotation * (e.start - center);
      e.goal = center + rotation * (e.goal - center);
    }
  }
  if (scenario.robots.formation == FormationKind::kCircle &&
      scenario.robots.circle.start_jitter > 0.0) {
    // Own uniform mapping of the 64-bit engine so the offsets are the same on every platform.
    std::mt19937_64 rng(seed ^ 0x6a09e667f3bcc909ULL);
    const double j = scenario.robots.circle.start_jitter;
    const auto uniform = [&rng, j]() {
      return j * (2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0);
    };
    for (RobotEndpoints& e : ends) {
      const double dx = uniform();
      e.start.x() += dx;
      e.start.y() += uniform();
    }
  }
  Points keep_free;
  for (const RobotEndpoints& e : ends) {
    keep_free.push_back(e.start);
    keep_free.push_back(e.goal);
  }
  RunSetup world;
  world.seed = seed;
  world.obstacles = std::make_shared<const map::ObstacleMap>(
      buildMap(scenario.obstacles, seed, scenario.base_dir, keep_free));
  world.prior_is_obstacles = scenario.prior_map.kind == MapKind::kSame;
  world.prior = world.prior_is_obstacles
                    ? world.obstacles
                    : std::make_shared<const map::ObstacleMap>(
                          buildMap(scenario.prior_map, seed, scenario.base_dir, keep_free));

  const geometry::AlignedBox workspace(scenario.workspace.min, scenario.workspace.max);
  const geometry::AlignedBox base_shape = scenario.shapeAtOrigin();
  const double speed = scenario.desiredSpeed();
  std::mt19937_64 shape_rng(seed ^ 0x3c6ef372fe94f82bULL);
  world.robots.reserve(ends.size());
  for (std::size_t i = 0; i < ends.size(); ++i) {
    geometry::AlignedBox shape = base_shape;
    if (scenario.robots.shape.randomized()) {
      // Sec. 6.4.1.4: every edge uniform in [size, size_max], one draw per robot and axis.
      Vector3 size;
      for (int a = 0; a < 3; ++a) {
        const double u = static_cast<double>(shape_rng() >> 11) * 0x1.0p-53;
        size[a] = scenario.robots.shape.size[a] +
                  u * (scenario.robots.shape.size_max[a] - scenario.robots.shape.size[a]);
      }
      shape = geometry::AlignedBox::fromCenterSize(scenario.robots.shape.offset, size);
    }
    const DesiredPath desired = desiredPath(*world.prior, ends[i].start, ends[i].goal, shape,
                                            workspace, scenario.desired, speed);
    RobotSetup robot;
    robot.task.id = RobotId{static_cast<std::uint32_t>(i)};
    robot.task.shape = shape;
    robot.task.workspace = workspace;
    robot.task.desired = desired.trajectory;
    robot.task.continuity = scenario.robots.continuity;
    robot.task.max_derivative = scenario.robots.max_derivative;
    robot.start = ends[i].start;
    robot.goal = ends[i].goal;
    robot.desired_waypoints = desired.waypoints;
    robot.desired_fallback = desired.fallback;
    world.robots.push_back(std::move(robot));
  }
  return world;
}

PlanningSchedule drawPlanningSchedule(const Scenario& scenario, std::uint64_t seed) {
  // Salt of the run seed for the schedule stream, so that it never disturbs drawRun's draws.
  constexpr std::uint64_t kScheduleSalt = 0x5D5A11;
  const auto uniform = [](std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  const std::size_t n = scenario.robotCount();
  PlanningSchedule schedule;
  schedule.period.assign(n, scenario.replanning_period);
  schedule.phase.assign(n, 0.0);
  const AsynchronyConfig& async = scenario.simulation.asynchrony;
  if (!async.enabled) {
    return schedule;
  }
  std::mt19937_64 rng(comm::mixSeed(seed, kScheduleSalt));
  const double lo = async.period_min > 0.0 ? async.period_min : scenario.replanning_period;
  const double hi = async.period_max > 0.0 ? async.period_max : scenario.replanning_period;
  for (std::size_t i = 0; i < n; ++i) {
    schedule.period[i] = lo + uniform(rng) * (hi - lo);
    schedule.phase[i] = async.phase == PhaseKind::kRandom ? uniform(rng) * schedule.period[i] : 0.0;
  }
  return schedule;
}

}  // namespace mrnav::scenario
