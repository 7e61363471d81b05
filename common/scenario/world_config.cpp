#include "scenario/world_config.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

namespace mrnav::scenario {
namespace {

constexpr const char* kMovementNames[] = {"goal_attractive", "constant_velocity", "rotating"};

}  // namespace

void DynamicObstaclesConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(count >= 0, core::joinPath(path, "count"), ">= 0", count);
  for (int a = 0; a < 3; ++a) {
    out.require(size_min[a] > 0.0, core::joinPath(path, "size_min"), "> 0 per axis", size_min[a]);
    out.require(size_max[a] >= size_min[a], core::joinPath(path, "size_max"), ">= size_min per axis", size_max[a]);
  }
  out.require(!movements.empty(), core::joinPath(path, "movements"), "non-empty", movements.size());
  for (const std::string& m : movements) {
    const bool known = std::find(std::begin(kMovementNames), std::end(kMovementNames), m) != std::end(kMovementNames);
    out.require(known, core::joinPath(path, "movements"), "goal_attractive | constant_velocity | rotating", m);
  }
  out.require(desired_speed >= 0.0, core::joinPath(path, "desired_speed"), ">= 0", desired_speed);
  out.require(std::isfinite(desired_speed_max) && desired_speed_max >= 0.0,
              core::joinPath(path, "desired_speed_max"), "finite and >= 0", desired_speed_max);
  out.require(std::isfinite(repulsion_strength), core::joinPath(path, "repulsion_strength"), "finite",
              repulsion_strength);
  out.require(std::isfinite(repulsion_strength_max), core::joinPath(path, "repulsion_strength_max"), "finite",
              repulsion_strength_max);
  out.require(decision_period_min > 0.0, core::joinPath(path, "decision_period_min"), "> 0", decision_period_min);
  out.require(decision_period_max >= decision_period_min, core::joinPath(path, "decision_period_max"),
              ">= decision_period_min", decision_period_max);
  out.require(max_speed > 0.0, core::joinPath(path, "max_speed"), "> 0", max_speed);
}

const char* toString(MapOperationKind kind) {
  switch (kind) {
    case MapOperationKind::kIncreaseUncertainty:
      return "increase_uncertainty";
    case MapOperationKind::kLeak:
      return "leak";
    case MapOperationKind::kDelete:
      return "delete";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, MapOperationKind& kind) {
  return core::parseEnumByName(
      text, kind,
      {MapOperationKind::kIncreaseUncertainty, MapOperationKind::kLeak, MapOperationKind::kDelete});
}

void MapOperation::validate(core::Violations& out, const std::string& path) const {
  out.require(probability >= 0.0 && probability <= 1.0, core::joinPath(path, "probability"),
              "in [0, 1]", probability);
  out.require(repeat >= 1 && repeat <= 100, core::joinPath(path, "repeat"), "in [1, 100]", repeat);
}

void SensingConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(noise_covariance.size() == 6, core::joinPath(path, "noise_covariance"),
              "6 numbers (position x, y, z, velocity x, y, z)",
              std::to_string(noise_covariance.size()) + " numbers");
  for (const double c : noise_covariance) {
    out.require(std::isfinite(c) && c >= 0.0, core::joinPath(path, "noise_covariance"),
                "finite and >= 0 each", c);
  }
  out.require(std::isfinite(shape_noise_std) && shape_noise_std >= 0.0,
              core::joinPath(path, "shape_noise_std"), "finite and >= 0", shape_noise_std);
  out.require(std::isfinite(obstacle_inflation) && obstacle_inflation >= 0.0,
              core::joinPath(path, "obstacle_inflation"), "finite and >= 0", obstacle_inflation);
  out.require(rate > 0.0 && rate <= 1000.0, core::joinPath(path, "rate"), "in (0, 1000]", rate);
}

bool SensingConfig::perfect() const {
  return static_map.empty() && shape_noise_std == 0.0 &&
         std::all_of(noise_covariance.begin(), noise_covariance.end(), [](double c) { return c == 0.0; });
}

}  // namespace mrnav::scenario
