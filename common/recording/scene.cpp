#include "recording/scene.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include <Eigen/Geometry>
#include <stdexcept>

namespace mrnav::recording {
namespace {

using nlohmann::json;

constexpr double kTimeEpsilon = 1e-9;

/// RGBA per RobotDisplayState, in enum order.
constexpr std::array<std::array<double, 4>, 5> kStateColors{{
    {0.60, 0.60, 0.60, 1.0},  // waiting
    {0.20, 0.45, 0.90, 1.0},  // moving
    {0.20, 0.75, 0.30, 1.0},  // at goal
    {1.00, 0.60, 0.10, 1.0},  // plan failed
    {0.90, 0.10, 0.10, 1.0},  // colliding
}};

json color(double r, double g, double b, double a) {
  return json{{"r", r}, {"g", g}, {"b", b}, {"a", a}};
}
json color(const std::array<double, 4>& c) { return color(c[0], c[1], c[2], c[3]); }
/// Coordinates in scene messages are rounded to 0.1 mm (shorter JSON, far below any size drawn).
double round4(double v) { return std::round(v * 1e4) / 1e4; }
json xyz(const Vector3& v) {
  return json{{"x", round4(v.x())}, {"y", round4(v.y())}, {"z", round4(v.z())}};
}
json pose(const Vector3& p) {
  return json{{"position", xyz(p)}, {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}};
}
json stamp(double t) {
  const McapTime ns = toMcapTime(t);
  return json{{"sec", ns / 1000000000U}, {"nsec", ns % 1000000000U}};
}

/// A SceneEntity with every primitive list present (empty), living until replaced.
json entity(const std::string& id, double t) {
  return json{{"timestamp", stamp(t)},
              {"frame_id", "world"},
              {"id", id},
              {"lifetime", {{"sec", 0}, {"nsec", 0}}},
              {"frame_locked", false},
              {"metadata", json::array()},
              {"arrows", json::array()},
              {"cubes", json::array()},
              {"spheres", json::array()},
              {"cylinders", json::array()},
              {"lines", json::array()},
              {"triangles", json::array()},
              {"texts", json::array()},
              {"models", json::array()}};
}

json cube(const geometry::AlignedBox& box, const json& rgba) {
  return json{{"pose", pose(box.center())}, {"size", xyz(box.size())}, {"color", rgba}};
}

json lineStrip(const Points& points, double thickness, const json& rgba) {
  json pts = json::array();
  for (const Vector3& p : points) {
    pts.push_back(xyz(p));
  }
  return json{{"type", 0},  // LINE_STRIP
              {"pose", pose(Vector3::Zero())},
              {"thickness", thickness},
              {"scale_invariant", false},
              {"points", pts},
              {"color", rgba},
              {"colors", json::array()},
              {"indices", json::array()}};
}

/// Distinct hue per robot (golden-angle steps), as RGB.
std::array<double, 3> robotHue(std::uint32_t id) {
  const double h = std::fmod(static_cast<double>(id) * 0.618033988749895, 1.0) * 6.0;
  const double x = 1.0 - std::fabs(std::fmod(h, 2.0) - 1.0);
  std::array<double, 3> rgb{};
  switch (static_cast<int>(h)) {
    case 0: rgb = {1, x, 0}; break;
    case 1: rgb = {x, 1, 0}; break;
    case 2: rgb = {0, 1, x}; break;
    case 3: rgb = {0, x, 1}; break;
    case 4: rgb = {x, 0, 1}; break;
    default: rgb = {1, 0, x}; break;
  }
  for (double& c : rgb) {
    c = 0.25 + 0.65 * c;
  }
  return rgb;
}

double round3(double v) { return std::round(v * 1000.0) / 1000.0; }

json schemaObject(json properties) {
  return json{{"type", "object"}, {"properties", std::move(properties)}};
}
json schemaArray(json items) { return json{{"type", "array"}, {"items", std::move(items)}}; }
json schemaNumber() { return json{{"type", "number"}}; }
json schemaInteger() { return json{{"type", "integer"}}; }

json buildSceneUpdateSchema() {
  const json time = schemaObject({{"sec", {{"type", "integer"}, {"minimum", 0}}},
                                  {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
  const json duration = schemaObject({{"sec", schemaInteger()},
                                      {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}});
  const json vector3 = schemaObject({{"x", schemaNumber()}, {"y", schemaNumber()}, {"z", schemaNumber()}});
  const json quaternion = schemaObject(
      {{"x", schemaNumber()}, {"y", schemaNumber()}, {"z", schemaNumber()}, {"w", schemaNumber()}});
  const json pose_s = schemaObject({{"position", vector3}, {"orientation", quaternion}});
  const json color_s = schemaObject(
      {{"r", schemaNumber()}, {"g", schemaNumber()}, {"b", schemaNumber()}, {"a", schemaNumber()}});
  const json boolean = {{"type", "boolean"}};
  const json string = {{"type", "string"}};
  const json arrow = schemaObject({{"pose", pose_s},
                                   {"shaft_length", schemaNumber()},
                                   {"shaft_diameter", schemaNumber()},
                                   {"head_length", schemaNumber()},
                                   {"head_diameter", schemaNumber()},
                                   {"color", color_s}});
  const json cube_s = schemaObject({{"pose", pose_s}, {"size", vector3}, {"color", color_s}});
  const json cylinder = schemaObject({{"pose", pose_s},
                                      {"size", vector3},
                                      {"bottom_scale", schemaNumber()},
                                      {"top_scale", schemaNumber()},
                                      {"color", color_s}});
  const json line = schemaObject(
      {{"type", {{"type", "integer"}, {"enum", {0, 1, 2}}, {"description", "0 LINE_STRIP, 1 LINE_LOOP, 2 LINE_LIST"}}},
       {"pose", pose_s},
       {"thickness", schemaNumber()},
       {"scale_invariant", boolean},
       {"points", schemaArray(vector3)},
       {"color", color_s},
       {"colors", schemaArray(color_s)},
       {"indices", schemaArray({{"type", "integer"}, {"minimum", 0}})}});
  const json triangles = schemaObject({{"pose", pose_s},
                                       {"points", schemaArray(vector3)},
                                       {"color", color_s},
                                       {"colors", schemaArray(color_s)},
                                       {"indices", schemaArray({{"type", "integer"}, {"minimum", 0}})}});
  const json text = schemaObject({{"pose", pose_s},
                                  {"billboard", boolean},
                                  {"font_size", schemaNumber()},
                                  {"scale_invariant", boolean},
                                  {"color", color_s},
                                  {"text", string}});
  const json model = schemaObject({{"pose", pose_s},
                                   {"scale", vector3},
                                   {"color", color_s},
                                   {"override_color", boolean},
                                   {"url", string},
                                   {"media_type", string},
                                   {"data", {{"type", "string"}, {"contentEncoding", "base64"}}}});
  const json key_value = schemaObject({{"key", string}, {"value", string}});
  const json scene_entity = schemaObject({{"timestamp", time},
                                          {"frame_id", string},
                                          {"id", string},
                                          {"lifetime", duration},
                                          {"frame_locked", boolean},
                                          {"metadata", schemaArray(key_value)},
                                          {"arrows", schemaArray(arrow)},
                                          {"cubes", schemaArray(cube_s)},
                                          {"spheres", schemaArray(cube_s)},
                                          {"cylinders", schemaArray(cylinder)},
                                          {"lines", schemaArray(line)},
                                          {"triangles", schemaArray(triangles)},
                                          {"texts", schemaArray(text)},
                                          {"models", schemaArray(model)}});
  const json deletion = schemaObject(
      {{"timestamp", time},
       {"type", {{"type", "integer"}, {"enum", {0, 1}}, {"description", "0 MATCHING_ID, 1 ALL"}}},
       {"id", string}});
  json schema = schemaObject({{"deletions", schemaArray(deletion)}, {"entities", schemaArray(scene_entity)}});
  schema["title"] = "foxglove.SceneUpdate";
  schema["description"] = "An update to the entities displayed in a 3D scene";
  return schema;
}

}  // namespace

const char* toString(RobotDisplayState state) {
  switch (state) {
    case RobotDisplayState::kWaiting:
      return "waiting";
    case RobotDisplayState::kMoving:
      return "moving";
    case RobotDisplayState::kAtGoal:
      return "at_goal";
    case RobotDisplayState::kPlanFailed:
      return "plan_failed";
    case RobotDisplayState::kColliding:
      return "colliding";
  }
  return "?";
}

Points TimedPolyline::from(double t) const {
  Points out;
  if (points.empty()) {
    return out;
  }
  if (points.size() == 1 || !(dt > 0.0)) {
    out.push_back(points.back());
    return out;
  }
  const double end = t0 + dt * static_cast<double>(points.size() - 1);
  if (t > end + kTimeEpsilon) {
    return out;
  }
  const double u = std::max(0.0, (t - t0) / dt);
  const auto k = std::min(static_cast<std::size_t>(std::floor(u)), points.size() - 2);
  const double s = std::min(1.0, u - static_cast<double>(k));
  out.push_back(points[k] + s * (points[k + 1] - points[k]));
  out.insert(out.end(), points.begin() + static_cast<std::ptrdiff_t>(k + 1), points.end());
  return out;
}

TimedPolyline samplePlan(const splines::PiecewiseBezier& trajectory, double start_time,
                         double spacing, std::size_t max_points) {
  if (!(spacing > 0.0) || max_points < 2) {
    throw std::invalid_argument("samplePlan: spacing must be > 0 and max_points >= 2");
  }
  TimedPolyline out;
  out.t0 = start_time;
  if (trajectory.empty()) {
    return out;
  }
  const double duration = trajectory.duration();
  std::size_t intervals = static_cast<std::size_t>(std::ceil(duration / spacing - kTimeEpsilon));
  intervals = std::clamp<std::size_t>(intervals, 1, max_points - 1);
  out.dt = duration / static_cast<double>(intervals);
  for (std::size_t k = 0; k <= intervals; ++k) {
    out.points.push_back(trajectory.eval(k == intervals ? duration : out.dt * static_cast<double>(k)));
  }
  return out;
}

const std::string& sceneUpdateJsonSchema() {
  static const std::string schema = buildSceneUpdateSchema().dump();
  return schema;
}

json staticSceneUpdate(const SceneSetup& setup, double t) {
  json obstacles = entity("obstacles", t);
  for (const geometry::AlignedBox& b : setup.obstacles) {
    obstacles["cubes"].push_back(cube(b, color(0.55, 0.55, 0.58, 0.85)));
  }
  json goals = entity("goals", t);
  for (const SceneRobotSetup& r : setup.robots) {
    const auto hue = robotHue(r.id);
    goals["spheres"].push_back(json{{"pose", pose(r.goal)},
                                    {"size", xyz(Vector3::Constant(0.12))},
                                    {"color", color(hue[0], hue[1], hue[2], 0.6)}});
  }
  // Workspace outline: the 12 edges of the box as a line list.
  json workspace = entity("workspace", t);
  const Vector3 lo = setup.workspace.min();
  const Vector3 hi = setup.workspace.max();
  Points corners;
  for (int c = 0; c < 8; ++c) {
    corners.emplace_back((c & 1) != 0 ? hi.x() : lo.x(), (c & 2) != 0 ? hi.y() : lo.y(),
                         (c & 4) != 0 ? hi.z() : lo.z());
  }
  Points edges;
  for (int a = 0; a < 8; ++a) {
    for (int bit = 1; bit < 8; bit <<= 1) {
      if ((a & bit) == 0) {
        edges.push_back(corners[static_cast<std::size_t>(a)]);
        edges.push_back(corners[static_cast<std::size_t>(a | bit)]);
      }
    }
  }
  json outline = lineStrip(edges, 0.02, color(0.4, 0.4, 0.4, 0.6));
  outline["type"] = 2;  // LINE_LIST
  workspace["lines"].push_back(outline);
  return json{{"deletions", json::array()}, {"entities", {obstacles, goals, workspace}}};
}

json frameSceneUpdate(const SceneSetup& setup, const SceneFrame& frame) {
  const std::size_t n = setup.robots.size();
  if (frame.positions.size() != n || frame.states.size() != n ||
      (!frame.plans.empty() && frame.plans.size() != n)) {
    throw std::invalid_argument("frameSceneUpdate: frame does not match the setup's " +
                                std::to_string(n) + " robots");
  }
  json entities = json::array();
  json collisions = entity("collisions", frame.t);
  for (std::size_t i = 0; i < n; ++i) {
    const SceneRobotSetup& r = setup.robots[i];
    const auto state = frame.states[i];
    json robot = entity("robot/" + std::to_string(r.id), frame.t);
    robot["metadata"].push_back(json{{"key", "state"}, {"value", toString(state)}});
    robot["cubes"].push_back(cube(r.shape.translated(frame.positions[i]),
                                  color(kStateColors[static_cast<std::size_t>(state)])));
    robot["texts"].push_back(json{{"pose", pose(frame.positions[i] + Vector3(0, 0, 0.25))},
                                  {"billboard", true},
                                  {"font_size", 14.0},
                                  {"scale_invariant", true},
                                  {"color", color(1, 1, 1, 1)},
                                  {"text", std::to_string(r.id)}});
    entities.push_back(std::move(robot));
    json plan = entity("plan/" + std::to_string(r.id), frame.t);
    if (!frame.plans.empty() && frame.plans[i].size() >= 2) {
      const auto hue = robotHue(r.id);
      plan["lines"].push_back(lineStrip(frame.plans[i], 0.03, color(hue[0], hue[1], hue[2], 0.9)));
    }
    entities.push_back(std::move(plan));
    if (state == RobotDisplayState::kColliding) {
      const double d = 2.0 * r.shape.size().maxCoeff();
      collisions["spheres"].push_back(json{{"pose", pose(frame.positions[i])},
                                           {"size", xyz(Vector3::Constant(d))},
                                           {"color", color(1.0, 0.0, 0.0, 0.35)}});
    }
  }
  entities.push_back(std::move(collisions));
  if (frame.has_planes) {
    std::vector<json> planes;
    for (const SceneRobotSetup& r : setup.robots) {
      planes.push_back(entity("planes/" + std::to_string(r.id), frame.t));
    }
    for (const ScenePlane& p : frame.planes) {
      if (p.robot >= n) {
        continue;
      }
      const Vector3& nrm = p.plane.normal();
      const Vector3& x = frame.positions[p.robot];
      const Vector3 q = x - p.plane.signedDistance(x) * nrm;
      Vector3 u = nrm.cross(Vector3::UnitZ());
      if (u.norm() < 1e-6) {
        u = nrm.cross(Vector3::UnitX());
      }
      u = 0.4 * u.normalized();
      const Vector3 v = 0.4 * nrm.cross(u).normalized();
      const std::array<Vector3, 6> tri{q - u - v, q + u - v, q + u + v, q - u - v, q + u + v, q - u + v};
      json pts = json::array();
      for (const Vector3& c : tri) {
        pts.push_back(xyz(c));
      }
      planes[p.robot]["triangles"].push_back(json{{"pose", pose(Vector3::Zero())},
                                                  {"points", pts},
                                                  {"color", color(1.0, 0.85, 0.2, 0.3)},
                                                  {"colors", json::array()},
                                                  {"indices", json::array()}});
    }
    for (json& e : planes) {
      entities.push_back(std::move(e));
    }
  }
  return json{{"deletions", json::array()}, {"entities", std::move(entities)}};
}

SceneRecording::SceneRecording(SceneSetup setup, McapWriter* mcap, double setup_time_s)
    : setup_(std::move(setup)), plans_(setup_.robots.size()) {
  if (mcap != nullptr) {
    attach(mcap, setup_time_s);
  }
}

void SceneRecording::attach(McapWriter* mcap, double setup_time_s, bool write_static) {
  if (mcap_ != nullptr || mcap == nullptr) {
    throw std::invalid_argument("SceneRecording::attach: already writing an MCAP file, or none given");
  }
  mcap_ = mcap;
  const std::uint16_t schema = mcap_->addSchema("foxglove.SceneUpdate", "jsonschema", sceneUpdateJsonSchema());
  static_channel_ = mcap_->addChannel(schema, kSceneStaticTopic, "json");
  frame_channel_ = mcap_->addChannel(schema, kSceneTopic, "json");
  if (write_static) {
    const McapTime t = toMcapTime(setup_time_s);
    mcap_->write(static_channel_, t, t, staticSceneUpdate(setup_, setup_time_s).dump());
  }
}

void SceneRecording::addFrame(const SceneFrame& frame) {
  if (!times_.empty() && !(frame.t > times_.back())) {
    throw std::invalid_argument("SceneRecording::addFrame: frame times must increase");
  }
  const json update = frameSceneUpdate(setup_, frame);  // validates the sizes
  if (mcap_ != nullptr) {
    const McapTime t = toMcapTime(frame.t);
    mcap_->write(frame_channel_, t, t, update.dump());
  }
  times_.push_back(frame.t);
  std::vector<double> flat;
  flat.reserve(3 * frame.positions.size());
  for (const Vector3& p : frame.positions) {
    flat.insert(flat.end(), {round3(p.x()), round3(p.y()), round3(p.z())});
  }
  positions_.push_back(std::move(flat));
  std::vector<int> codes;
  codes.reserve(frame.states.size());
  for (const RobotDisplayState s : frame.states) {
    codes.push_back(static_cast<int>(s));
  }
  states_.push_back(std::move(codes));
}

void SceneRecording::addPlan(std::uint32_t robot, TimedPolyline plan) {
  if (robot >= plans_.size()) {
    throw std::invalid_argument("SceneRecording::addPlan: unknown robot " + std::to_string(robot));
  }
  plans_[robot].push_back(std::move(plan));
}

void SceneRecording::addFailure(std::uint32_t robot, double t, const std::string& status,
                                const std::string& message) {
  failures_.push_back(Failure{robot, t, status, message});
}

json SceneRecording::viewerJson() const {
  json robots = json::array();
  for (const SceneRobotSetup& r : setup_.robots) {
    const auto hue = robotHue(r.id);
    robots.push_back(json{{"id", r.id},
                          {"min", {r.shape.min().x(), r.shape.min().y(), r.shape.min().z()}},
                          {"max", {r.shape.max().x(), r.shape.max().y(), r.shape.max().z()}},
                          {"start", {r.start.x(), r.start.y(), r.start.z()}},
                          {"goal", {r.goal.x(), r.goal.y(), r.goal.z()}},
                          {"color", {hue[0], hue[1], hue[2]}}});
  }
  json obstacles = json::array();
  for (const geometry::AlignedBox& b : setup_.obstacles) {
    obstacles.push_back({b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()});
  }
  json plans = json::array();
  for (const auto& list : plans_) {
    json per_robot = json::array();
    for (const TimedPolyline& p : list) {
      json pts = json::array();
      for (const Vector3& v : p.points) {
        pts.insert(pts.end(), {round3(v.x()), round3(v.y()), round3(v.z())});
      }
      per_robot.push_back(json{{"t0", p.t0}, {"dt", p.dt}, {"points", pts}});
    }
    plans.push_back(std::move(per_robot));
  }
  json failures = json::array();
  for (const Failure& f : failures_) {
    failures.push_back(json{{"robot", f.robot}, {"t", f.t}, {"status", f.status}, {"message", f.message}});
  }
  json states = json::array();
  for (int s = 0; s <= static_cast<int>(RobotDisplayState::kColliding); ++s) {
    const auto& c = kStateColors[static_cast<std::size_t>(s)];
    states.push_back(json{{"name", toString(static_cast<RobotDisplayState>(s))}, {"color", {c[0], c[1], c[2]}}});
  }
  const geometry::AlignedBox& w = setup_.workspace;
  return json{{"format", "mrnav-scene"},
              {"version", 1},
              {"source", setup_.source},
              {"scenario", setup_.name},
              {"run", setup_.run},
              {"seed", setup_.seed},
              {"period_s", setup_.period_s},
              {"workspace", {{"min", {w.min().x(), w.min().y(), w.min().z()}},
                             {"max", {w.max().x(), w.max().y(), w.max().z()}}}},
              {"states", states},
              {"obstacles", obstacles},
              {"robots", robots},
              {"frames", {{"t", times_}, {"positions", positions_}, {"states", states_}}},
              {"plans", plans},
              {"failures", failures}};
}

void SceneRecording::writeViewerJson(const std::string& path) const {
  std::ofstream out(path);
  if (!out) {
    throw std::runtime_error(path + ": cannot open for writing");
  }
  out << viewerJson().dump() << '\n';
  out.flush();
  if (!out) {
    throw std::runtime_error(path + ": write failed");
  }
}

}  // namespace mrnav::recording
