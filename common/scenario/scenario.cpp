#include "scenario/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <sstream>

#include "geometry/aligned_box.hpp"
#include "planning/dsht/dsht_config.hpp"
#include "planning/registry.hpp"

namespace mrnav::scenario {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string formatPoint(const Vector3& p) {
  std::ostringstream s;
  s << std::setprecision(6) << "(" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  return s.str();
}

/// node[key] for a map node, an undefined node otherwise (never a throwing zombie node).
YAML::Node child(const YAML::Node& node, const std::string& key) {
  if (!node.IsDefined() || !node.IsMap()) {
    return YAML::Node(YAML::NodeType::Undefined);
  }
  const YAML::Node value = node[key];
  return value.IsDefined() ? value : YAML::Node(YAML::NodeType::Undefined);
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

const char* toString(MapKind kind) {
  switch (kind) {
    case MapKind::kEmpty:
      return "empty";
    case MapKind::kForest:
      return "forest";
    case MapKind::kMaze:
      return "maze";
    case MapKind::kOctomap:
      return "octomap";
    case MapKind::kBoxes:
      return "boxes";
    case MapKind::kSame:
      return "same";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, MapKind& kind) {
  return core::parseEnumByName(text, kind,
                               {MapKind::kEmpty, MapKind::kForest, MapKind::kMaze,
                                MapKind::kOctomap, MapKind::kBoxes, MapKind::kSame});
}

const char* toString(FormationKind kind) {
  switch (kind) {
    case FormationKind::kCircle:
      return "circle";
    case FormationKind::kList:
      return "list";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, FormationKind& kind) {
  return core::parseEnumByName(text, kind, {FormationKind::kCircle, FormationKind::kList});
}

const char* toString(DesiredKind kind) {
  switch (kind) {
    case DesiredKind::kStraight:
      return "straight";
    case DesiredKind::kShortestPath:
      return "shortest_path";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, DesiredKind& kind) {
  return core::parseEnumByName(text, kind, {DesiredKind::kStraight, DesiredKind::kShortestPath});
}

const char* toString(PhaseKind kind) {
  switch (kind) {
    case PhaseKind::kRandom:
      return "random";
    case PhaseKind::kZero:
      return "zero";
  }
  return "unknown";
}

bool parseEnum(const std::string& text, PhaseKind& kind) {
  return core::parseEnumByName(text, kind, {PhaseKind::kRandom, PhaseKind::kZero});
}

void AsynchronyConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(std::isfinite(period_min) && period_min >= 0.0, core::joinPath(path, "period_min"),
              "finite and >= 0", period_min);
  out.require(std::isfinite(period_max) && period_max >= period_min,
              core::joinPath(path, "period_max"), "finite and >= period_min", period_max);
  if ((period_min == 0.0) != (period_max == 0.0)) {
    out.add(core::joinPath(path, "period_max"),
            "period_min and period_max must both be 0 (replanning_period) or both > 0");
  }
  out.require(std::isfinite(planning_duration) && planning_duration >= 0.0,
              core::joinPath(path, "planning_duration"), "finite and >= 0", planning_duration);
}

void CommunicationConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(std::isfinite(mean_delay) && mean_delay >= 0.0 && mean_delay <= 3600.0,
              core::joinPath(path, "mean_delay"), "in [0, 3600]", mean_delay);
  out.require(drop_probability >= 0.0 && drop_probability <= 1.0,
              core::joinPath(path, "drop_probability"), "in [0, 1]", drop_probability);
}

planning::dsht::DshtConfig DshtSimulationConfig::toDshtConfig(planning::dsht::SeparatorKind separator) const {
  planning::dsht::DshtConfig config;
  config.detection_rate = detection_rate;
  config.capacity_per_teammate = capacity_per_teammate;
  config.max_success_interval = max_success_interval;
  config.separator = separator;
  return config;
}

void DshtSimulationConfig::validate(core::Violations& out, const std::string& path) const {
  toDshtConfig(planning::dsht::SeparatorKind::kSvm).validate(out, path);
}

void BoxSpec::validate(core::Violations& out, const std::string& path) const {
  if ((min.array() > max.array()).any()) {
    out.add(core::joinPath(path, "max"),
            "must be >= min per axis, got min " + formatPoint(min) + " max " + formatPoint(max));
  }
}

void MapSource::validate(core::Violations& out, const std::string& path) const {
  out.require(resolution > 0.0, core::joinPath(path, "resolution"), "> 0", resolution);
  out.require(box_probability > 0.5 && box_probability <= 1.0,
              core::joinPath(path, "box_probability"), "in (0.5, 1]", box_probability);
  out.require(robot_clearance >= 0.0, core::joinPath(path, "robot_clearance"), ">= 0",
              robot_clearance);
  if (kind == MapKind::kOctomap) {
    if (file.empty()) {
      out.add(core::joinPath(path, "file"), "must name a .bt or .ot file for kind octomap");
    } else if (!endsWith(file, ".bt") && !endsWith(file, ".ot")) {
      out.add(core::joinPath(path, "file"), "must end in .bt or .ot, got '" + file + "'");
    }
  }
}

void CircleFormation::validate(core::Violations& out, const std::string& path) const {
  out.require(count >= 1, core::joinPath(path, "count"), ">= 1", count);
  out.require(radius > 0.0, core::joinPath(path, "radius"), "> 0", radius);
  out.require(center_xy.size() == 2, core::joinPath(path, "center_xy"), "2 numbers [x, y]",
              std::to_string(center_xy.size()) + " numbers");
  out.require(std::isfinite(start_jitter) && start_jitter >= 0.0 && start_jitter <= 0.05,
              core::joinPath(path, "start_jitter"), "in [0, 0.05]", start_jitter);
}

void ShapeSpec::validate(core::Violations& out, const std::string& path) const {
  if (!(size.array() > 0.0).all()) {
    out.add(core::joinPath(path, "size"), "must be > 0 per axis, got " + formatPoint(size));
  }
  const bool all_zero = (size_max.array() == 0.0).all();
  if (!all_zero && !(size_max.array() >= size.array()).all()) {
    out.add(core::joinPath(path, "size_max"),
            "must be 0 or >= size per axis, got " + formatPoint(size_max));
  }
}

void RobotsConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(continuity >= 0, core::joinPath(path, "continuity"), ">= 0", continuity);
  if (max_derivative.empty()) {
    out.add(core::joinPath(path, "max_derivative"), "must hold at least the maximum speed");
  }
  for (std::size_t k = 0; k < max_derivative.size(); ++k) {
    out.require(max_derivative[k] > 0.0,
                core::joinPath(path, "max_derivative") + "[" + std::to_string(k) + "]", "> 0",
                max_derivative[k]);
  }
  if (formation == FormationKind::kList && list.empty()) {
    out.add(core::joinPath(path, "list"), "must hold at least one robot for formation list");
  }
}

void DesiredConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(speed >= 0.0, core::joinPath(path, "speed"), ">= 0", speed);
  out.require(grid_step > 0.0, core::joinPath(path, "grid_step"), "> 0", grid_step);
  out.require(clearance >= 0.0, core::joinPath(path, "clearance"), ">= 0", clearance);
}

void PlannerChoice::validate(core::Violations& out, const std::string& path) const {
  if (planning::findPlanner(name) == nullptr) {
    out.add(core::joinPath(path, "name"), "unknown planner '" + name + "' (expected one of: " +
                                              planning::plannerNameList() + ")");
  }
}

YAML::Node PlannerChoice::params(const std::string& planner) const {
  const auto it = sections.find(planner);
  return it == sections.end() ? YAML::Node() : it->second;
}

void MetricsConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(goal_reach_distance > 0.0, core::joinPath(path, "goal_reach_distance"), "> 0",
              goal_reach_distance);
  out.require(deadlock_window > 0.0, core::joinPath(path, "deadlock_window"), "> 0",
              deadlock_window);
  out.require(deadlock_distance >= 0.0, core::joinPath(path, "deadlock_distance"), ">= 0",
              deadlock_distance);
}

void SimulationConfig::validate(core::Violations& out, const std::string& path) const {
  out.require(collision_sample_distance > 0.0, core::joinPath(path, "collision_sample_distance"),
              "> 0", collision_sample_distance);
  out.require(max_samples_per_period >= 1, core::joinPath(path, "max_samples_per_period"), ">= 1",
              max_samples_per_period);
  out.require(output_period >= 0.0, core::joinPath(path, "output_period"), ">= 0", output_period);
  out.require(planning_time_limit >= 0.0, core::joinPath(path, "planning_time_limit"), ">= 0",
              planning_time_limit);
}

void Scenario::validate(core::Violations& out, const std::string& path) const {
  out.require(duration > 0.0, core::joinPath(path, "duration"), "> 0", duration);
  out.require(replanning_period > 0.0, core::joinPath(path, "replanning_period"), "> 0",
              replanning_period);
  if (replanning_period > 0.0 && duration > 0.0 && replanning_period > duration) {
    out.add(core::joinPath(path, "replanning_period"),
            "must be <= duration (" + std::to_string(duration) + ")");
  }
  if (simulation.asynchrony.enabled) {
    const double smallest = simulation.asynchrony.period_min > 0.0
                                ? simulation.asynchrony.period_min
                                : replanning_period;
    if (!(simulation.asynchrony.planning_duration < smallest)) {
      out.add(core::joinPath(path, "simulation.asynchrony.planning_duration"),
              "must be < the smallest planning period (" + std::to_string(smallest) + " s)");
    }
  }
  if (obstacles.kind == MapKind::kSame) {
    out.add(core::joinPath(path, "obstacles.kind"), "'same' is only valid for prior_map");
  }

  // Geometry of the team against the workspace and itself; only when its inputs are valid.
  const bool shape_ok = (robots.shape.size.array() > 0.0).all();
  const bool workspace_ok = (workspace.min.array() <= workspace.max.array()).all();
  const bool circle_ok = robots.formation != FormationKind::kCircle ||
                         (robots.circle.count >= 1 && robots.circle.radius > 0.0 &&
                          robots.circle.center_xy.size() == 2);
  if (!shape_ok || !workspace_ok || !circle_ok) {
    return;
  }
  const geometry::AlignedBox ws(workspace.min, workspace.max);
  const geometry::AlignedBox shape = shapeAtOrigin();
  const std::vector<RobotEndpoints> ends = endpoints();
  auto where = [&](std::size_t i, const char* which) {
    if (robots.formation == FormationKind::kList) {
      return core::joinPath(path, "robots.list") + "[" + std::to_string(i) + "]." + which;
    }
    return core::joinPath(path, "robots.circle") + " (robot " + std::to_string(i) + " " + which +
           ")";
  };
  for (std::size_t i = 0; i < ends.size(); ++i) {
    for (const char* which : {"start", "goal"}) {
      const Vector3& p = std::string(which) == "start" ? ends[i].start : ends[i].goal;
      if (!ws.contains(shape.translated(p))) {
        out.add(where(i, which), "robot shape at " + formatPoint(p) + " leaves the workspace");
      }
    }
  }
  for (std::size_t i = 0; i < ends.size(); ++i) {
    for (std::size_t j = i + 1; j < ends.size(); ++j) {
      const geometry::AlignedBox a = shape.translated(ends[i].start);
      const geometry::AlignedBox b = shape.translated(ends[j].start);
      if ((a.min().array() < b.max().array()).all() && (b.min().array() < a.max().array()).all()) {
        out.add(where(j, "start"), "overlaps the start of robot " + std::to_string(i));
      }
      const geometry::AlignedBox c = shape.translated(ends[i].goal);
      const geometry::AlignedBox d = shape.translated(ends[j].goal);
      if ((c.min().array() < d.max().array()).all() && (d.min().array() < c.max().array()).all()) {
        out.add(where(j, "goal"), "overlaps the goal of robot " + std::to_string(i));
      }
    }
  }
}

std::vector<RobotEndpoints> Scenario::endpoints() const {
  if (robots.formation == FormationKind::kList) {
    return robots.list;
  }
  const CircleFormation& c = robots.circle;
  std::vector<RobotEndpoints> ends;
  if (c.count < 1 || c.center_xy.size() != 2) {
    return ends;
  }
  ends.reserve(static_cast<std::size_t>(c.count));
  const Vector3 center(c.center_xy[0], c.center_xy[1], c.height);
  for (int i = 0; i < c.count; ++i) {
    const double angle = c.phase_deg * kPi / 180.0 + 2.0 * kPi * i / c.count;
    const Vector3 offset(c.radius * std::cos(angle), c.radius * std::sin(angle), 0.0);
    ends.push_back(RobotEndpoints{center + offset, center - offset});
  }
  return ends;
}

geometry::AlignedBox Scenario::shapeAtOrigin() const {
  return geometry::AlignedBox::fromCenterSize(robots.shape.offset, robots.shape.size);
}

std::size_t Scenario::robotCount() const {
  return robots.formation == FormationKind::kList
             ? robots.list.size()
             : static_cast<std::size_t>(std::max(0, robots.circle.count));
}

double Scenario::desiredSpeed() const {
  if (desired.speed > 0.0 || robots.max_derivative.empty()) {
    return desired.speed;
  }
  return robots.max_derivative.front();
}

Scenario loadScenario(const YAML::Node& node, const std::string& base_dir,
                      const std::vector<std::string>& extension_sections) {
  std::vector<std::string> problems;
  YAML::Node doc = YAML::Clone(node);
  std::map<std::string, YAML::Node> extensions;
  for (const std::string& key : extension_sections) {
    const YAML::Node section = child(doc, key);
    if (section.IsDefined()) {
      extensions[key] = YAML::Clone(section);
      doc.remove(key);
    }
  }
  std::vector<std::pair<std::string, YAML::Node>> sections;
  if (child(doc, "planner").IsMap()) {
    YAML::Node planner = doc["planner"];
    for (const std::string& key : planning::plannerNames()) {
      const YAML::Node section = child(planner, key);
      if (!section.IsDefined()) {
        continue;
      }
      if (!section.IsMap() && !section.IsNull()) {
        problems.push_back("planner." + key + ": must be a map, got " +
                           core::detail::describeNode(section));
      } else {
        sections.emplace_back(key, section.IsNull() ? YAML::Node() : YAML::Clone(section));
      }
      planner.remove(key);
    }
  }
  // Generator workspaces follow the scenario's workspace unless the file sets them.
  std::vector<std::string> explicit_workspace_keys;
  for (const char* map_key : {"obstacles", "prior_map"}) {
    for (const char* generator : {"forest", "maze"}) {
      for (const char* corner : {"workspace_min", "workspace_max"}) {
        if (child(child(child(doc, map_key), generator), corner).IsDefined()) {
          explicit_workspace_keys.push_back(std::string(map_key) + "." + generator + "." + corner);
        }
      }
    }
  }
  auto isExplicit = [&](const std::string& key) {
    return std::find(explicit_workspace_keys.begin(), explicit_workspace_keys.end(), key) !=
           explicit_workspace_keys.end();
  };
  auto followWorkspace = [&](Scenario& s, const char* map_key, MapSource& source) {
    // Only the generator in use follows, so an unused section keeps its valid defaults.
    const std::string prefix = std::string(map_key) + ".";
    if (source.kind == MapKind::kForest) {
      if (!isExplicit(prefix + "forest.workspace_min")) {
        source.forest.workspace_min = s.workspace.min;
      }
      if (!isExplicit(prefix + "forest.workspace_max")) {
        source.forest.workspace_max = s.workspace.max;
      }
    }
    if (source.kind == MapKind::kMaze) {
      if (!isExplicit(prefix + "maze.workspace_min")) {
        source.maze.workspace_min = s.workspace.min;
      }
      if (!isExplicit(prefix + "maze.workspace_max")) {
        source.maze.workspace_max = s.workspace.max;
      }
    }
  };

  Scenario scenario;
  try {
    scenario = core::loadConfig<Scenario>(doc);
    followWorkspace(scenario, "obstacles", scenario.obstacles);
    followWorkspace(scenario, "prior_map", scenario.prior_map);
    core::validateConfig(scenario);
  } catch (const core::ConfigError& e) {
    problems.insert(problems.end(), e.violations().begin(), e.violations().end());
  }
  const std::string dir = base_dir.empty() ? std::string(".") : base_dir;
  if (problems.empty()) {
    for (const auto& [key, source] :
         {std::pair<const char*, const MapSource*>{"obstacles", &scenario.obstacles},
          std::pair<const char*, const MapSource*>{"prior_map", &scenario.prior_map}}) {
      if (source->kind == MapKind::kOctomap &&
          !std::filesystem::is_regular_file(resolvePath(dir, source->file))) {
        problems.push_back(std::string(key) + ".file: no such file '" +
                           resolvePath(dir, source->file) + "'");
      }
    }
  }
  if (!problems.empty()) {
    throw core::ConfigError(problems);
  }
  for (auto& [key, section] : sections) {
    scenario.planner.sections[key] = section;
  }
  scenario.extensions = std::move(extensions);
  scenario.base_dir = dir;
  return scenario;
}

void applyOverride(YAML::Node& root, const std::string& assignment) {
  const auto fail = [&assignment](const std::string& why) {
    throw core::ConfigError({"override '" + assignment + "': " + why});
  };
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos) {
    fail("expected KEY=VALUE");
  }
  const std::string key = assignment.substr(0, eq);
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = key.find('.', begin);
    parts.push_back(key.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin));
    if (parts.back().empty()) {
      fail("empty key part");
    }
    if (dot == std::string::npos) {
      break;
    }
    begin = dot + 1;
  }
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    fail(std::string("value is not YAML: ") + e.what());
  }
  if (!root.IsDefined() || root.IsNull()) {
    root = YAML::Node(YAML::NodeType::Map);
  }
  // yaml-cpp nodes are handles: walk with fresh handles so `root` itself is never reassigned.
  std::vector<YAML::Node> chain{root};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node parent = chain.back();
    if (!parent.IsMap()) {
      fail("'" + parts[i] + "' is inside a value that is not a map");
    }
    YAML::Node child = parent[parts[i]];
    if (!child.IsDefined() || child.IsNull()) {
      parent[parts[i]] = YAML::Node(YAML::NodeType::Map);
      child = parent[parts[i]];
    }
    chain.push_back(child);
  }
  if (!chain.back().IsMap()) {
    fail("the parent of '" + parts.back() + "' is not a map");
  }
  chain.back()[parts.back()] = value;
}

Scenario loadScenarioFile(const std::string& file,
                          const std::vector<std::string>& extension_sections,
                          const std::vector<std::string>& overrides) {
  YAML::Node node = core::loadYamlFile(file);
  for (const std::string& assignment : overrides) {
    applyOverride(node, assignment);
  }
  std::string dir = std::filesystem::path(file).parent_path().string();
  try {
    return loadScenario(node, dir.empty() ? std::string(".") : dir, extension_sections);
  } catch (const core::ConfigError& e) {
    std::vector<std::string> prefixed;
    for (const auto& v : e.violations()) {
      prefixed.push_back(file + ": " + v);
    }
    throw core::ConfigError(prefixed);
  }
}

YAML::Node scenarioToYaml(const Scenario& scenario) {
  YAML::Node root = YAML::Load(core::describeConfig(scenario));
  for (const auto& [key, section] : scenario.planner.sections) {
    if (section.IsDefined() && !section.IsNull()) {
      root["planner"][key] = YAML::Clone(section);
    }
  }
  for (const auto& [key, section] : scenario.extensions) {
    root[key] = YAML::Clone(section);
  }
  return root;
}

std::string describeScenario(const Scenario& scenario) {
  YAML::Emitter e;
  e << scenarioToYaml(scenario);
  return e.c_str();
}

std::string resolvePath(const std::string& base_dir, const std::string& file) {
  const std::filesystem::path p(file);
  if (p.is_absolute() || base_dir.empty()) {
    return file;
  }
  return (std::filesystem::path(base_dir) / p).lexically_normal().string();
}

}  // namespace mrnav::scenario
