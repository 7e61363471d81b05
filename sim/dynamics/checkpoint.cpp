#include "dynamics/checkpoint.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <locale>
#include <sstream>
#include <utility>

#include "dynamics/dynamic_obstacles.hpp"
#include "dynamics/kinematic_dynamics.hpp"

namespace mrnav::sim {
namespace {

using nlohmann::json;

const char* const kFormat = "mrnav-world-checkpoint";

const json& field(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) {
    throw CheckpointError(where + "." + key + ": missing");
  }
  return j.at(key);
}

double number(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number() || !std::isfinite(v.get<double>())) {
    throw CheckpointError(where + "." + key + ": expected a finite number, got " + v.dump());
  }
  return v.get<double>();
}

std::uint64_t count(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_number_unsigned()) {
    throw CheckpointError(where + "." + key + ": expected an unsigned integer, got " + v.dump());
  }
  return v.get<std::uint64_t>();
}

const json& array(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_array()) {
    throw CheckpointError(where + "." + key + ": expected an array");
  }
  return v;
}

json vec(const Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

Vector3 vec(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_array() || v.size() != 3) {
    throw CheckpointError(where + "." + key + ": expected [x, y, z]");
  }
  Vector3 out;
  for (int a = 0; a < 3; ++a) {
    if (!v[a].is_number() || !std::isfinite(v[a].get<double>())) {
      throw CheckpointError(where + "." + key + ": expected finite coordinates, got " + v.dump());
    }
    out[a] = v[a].get<double>();
  }
  return out;
}

planning::TimedTrajectory trajectory(const json& j, const std::string& where) {
  planning::TimedTrajectory t;
  t.activation_s = number(j, "activation_s", where);
  t.plan_id = count(j, "plan_id", where);
  t.speed_bound = number(j, "speed_bound", where);
  const json& pieces = array(j, "pieces", where);
  if (pieces.empty()) {
    throw CheckpointError(where + ".pieces: empty trajectory");
  }
  std::vector<splines::Bezier> out;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string at = where + ".pieces[" + std::to_string(i) + "]";
    const double duration = number(pieces[i], "duration", at);
    const json& points = array(pieces[i], "control_points", at);
    Points cps;
    for (std::size_t k = 0; k < points.size(); ++k) {
      cps.push_back(vec(json{{"p", points[k]}}, "p", at + ".control_points[" + std::to_string(k) + "]"));
    }
    if (cps.empty() || !(duration > 0.0)) {
      throw CheckpointError(at + ": a piece needs control points and a duration > 0");
    }
    try {
      out.emplace_back(std::move(cps), duration);
    } catch (const std::exception& e) {
      throw CheckpointError(at + ": " + e.what());
    }
  }
  t.trajectory = splines::PiecewiseBezier(std::move(out));
  return t;
}

}  // namespace

json trajectoryToJson(const planning::TimedTrajectory& t) {
  json pieces = json::array();
  for (const splines::Bezier& piece : t.trajectory.pieces()) {
    json points = json::array();
    for (const Vector3& p : piece.controlPoints()) {
      points.push_back(vec(p));
    }
    pieces.push_back(json{{"duration", piece.duration()}, {"control_points", points}});
  }
  return json{{"activation_s", t.activation_s}, {"plan_id", t.plan_id}, {"speed_bound", t.speed_bound},
              {"pieces", pieces}};
}

planning::TimedTrajectory trajectoryFromJson(const json& j) { return trajectory(j, "trajectory"); }

json ObstacleSwarm::saveState() const {
  std::ostringstream rng;
  rng.imbue(std::locale::classic());
  rng << rng_;
  json obstacles = json::array();
  for (std::size_t i = 0; i < states_.size(); ++i) {
    obstacles.push_back(json{{"id", states_[i].id},
                             {"position", vec(states_[i].position)},
                             {"velocity", vec(states_[i].velocity)},
                             {"next_decision_s", agents_[i].next_decision}});
  }
  return json{{"time_s", time_}, {"rng", rng.str()}, {"obstacles", obstacles}};
}

void ObstacleSwarm::restoreState(const json& state) {
  const std::string where = "dynamics.obstacles";
  const double t = number(state, "time_s", where);
  const json& list = array(state, "obstacles", where);
  if (list.size() != states_.size()) {
    throw CheckpointError(where + ": " + std::to_string(list.size()) + " obstacles, the scenario draws " +
                          std::to_string(states_.size()));
  }
  const json& rng_text = field(state, "rng", where);
  if (!rng_text.is_string()) {
    throw CheckpointError(where + ".rng: expected the random engine state as a string");
  }
  std::mt19937_64 rng;
  std::istringstream in(rng_text.get<std::string>());
  in.imbue(std::locale::classic());
  in >> rng;
  if (in.fail()) {
    throw CheckpointError(where + ".rng: not a std::mt19937_64 state");
  }
  std::vector<ObstacleState> states = states_;
  std::vector<double> decisions(states.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (count(list[i], "id", at) != states[i].id) {
      throw CheckpointError(at + ".id: " + list[i].at("id").dump() + ", the scenario's obstacle " +
                            std::to_string(i) + " has id " + std::to_string(states[i].id));
    }
    states[i].position = vec(list[i], "position", at);
    states[i].velocity = vec(list[i], "velocity", at);
    decisions[i] = number(list[i], "next_decision_s", at);
  }
  states_ = std::move(states);
  for (std::size_t i = 0; i < agents_.size(); ++i) {
    agents_[i].next_decision = decisions[i];
  }
  rng_ = rng;
  time_ = t;
}

json KinematicDynamics::saveState() const {
  json robots = json::array();
  for (const RobotMotion& m : motions_) {
    json pending = json::array();
    for (const planning::TimedTrajectory& p : m.pending()) {
      pending.push_back(trajectoryToJson(p));
    }
    robots.push_back(json{{"hold", vec(m.hold())},
                          {"active", m.active() ? trajectoryToJson(*m.active()) : json()},
                          {"pending", pending}});
  }
  const DynamicsCounters& c = counters_;
  return json{{"kind", toString(kind())},
              {"time_s", time_},
              {"counters", {{"accepted", c.accepted}, {"late", c.late}, {"wrong_kind", c.wrong_kind},
                            {"invalid", c.invalid}, {"activated", c.activated}}},
              {"robots", robots},
              {"obstacles", obstacles_.saveState()}};
}

void KinematicDynamics::restoreState(const json& state) {
  const std::string where = "dynamics";
  const json& kind_name = field(state, "kind", where);
  if (!kind_name.is_string() || kind_name.get<std::string>() != toString(kind())) {
    throw CheckpointError(where + ".kind: " + kind_name.dump() + ", this world runs " + toString(kind()) +
                          " dynamics");
  }
  const double t = number(state, "time_s", where);
  if (t < 0.0) {
    throw CheckpointError(where + ".time_s: " + std::to_string(t) + " < 0");
  }
  const json& robots = array(state, "robots", where);
  if (robots.size() != motions_.size()) {
    throw CheckpointError(where + ".robots: " + std::to_string(robots.size()) + " robots, the scenario has " +
                          std::to_string(motions_.size()));
  }
  std::vector<RobotMotion> motions;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const std::string at = where + ".robots[" + std::to_string(i) + "]";
    std::optional<planning::TimedTrajectory> active;
    const json& a = field(robots[i], "active", at);
    if (!a.is_null()) {
      active = trajectory(a, at + ".active");
    }
    std::vector<planning::TimedTrajectory> pending;
    const json& queue = array(robots[i], "pending", at);
    for (std::size_t k = 0; k < queue.size(); ++k) {
      pending.push_back(trajectory(queue[k], at + ".pending[" + std::to_string(k) + "]"));
    }
    motions.emplace_back(vec(robots[i], "hold", at), std::move(active), std::move(pending));
  }
  const json& c = field(state, "counters", where);
  DynamicsCounters counters;
  counters.accepted = count(c, "accepted", where + ".counters");
  counters.late = count(c, "late", where + ".counters");
  counters.wrong_kind = count(c, "wrong_kind", where + ".counters");
  counters.invalid = count(c, "invalid", where + ".counters");
  counters.activated = count(c, "activated", where + ".counters");
  ObstacleSwarm obstacles = obstacles_;
  obstacles.restoreState(field(state, "obstacles", where));
  // (A swarm without obstacles is not advanced: its time stays 0.)
  if (obstacles.size() > 0 && std::abs(obstacles.time() - t) > 1e-9) {
    throw CheckpointError(where + ".obstacles.time_s: " + std::to_string(obstacles.time()) +
                          " differs from the dynamics' time " + std::to_string(t));
  }
  motions_ = std::move(motions);
  obstacles_ = std::move(obstacles);
  counters_ = counters;
  time_ = t;
}

bool checkpointable(const Dynamics& dynamics) { return dynamic_cast<const KinematicDynamics*>(&dynamics) != nullptr; }

json saveDynamics(const Dynamics& dynamics) {
  const auto* k = dynamic_cast<const KinematicDynamics*>(&dynamics);
  if (k == nullptr) {
    throw CheckpointError(std::string("the ") + toString(dynamics.kind()) + " dynamics cannot be checkpointed");
  }
  return k->saveState();
}

void restoreDynamics(Dynamics& dynamics, const json& state) {
  auto* k = dynamic_cast<KinematicDynamics*>(&dynamics);
  if (k == nullptr) {
    throw CheckpointError(std::string("the ") + toString(dynamics.kind()) + " dynamics cannot be restored from a checkpoint");
  }
  k->restoreState(state);
}

void writeCheckpointFile(const std::string& path, const json& content) {
  json out = content;
  out["format"] = kFormat;
  out["version"] = kCheckpointVersion;
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::out | std::ios::trunc);
    if (!file) {
      throw std::runtime_error(tmp + ": cannot open the checkpoint for writing");
    }
    file << out.dump() << '\n';
    file.flush();
    if (!file) {
      throw std::runtime_error(tmp + ": checkpoint write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    throw std::runtime_error(tmp + ": cannot rename the checkpoint to " + path);
  }
}

json readCheckpointFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    throw CheckpointError(path + ": cannot open the checkpoint");
  }
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw CheckpointError(path + ": not a JSON object (truncated or corrupt checkpoint)");
  }
  if (j.value("format", std::string()) != kFormat) {
    throw CheckpointError(path + ": not a world checkpoint (\"format\" is not \"" + std::string(kFormat) + "\")");
  }
  if (!j.contains("version") || !j.at("version").is_number_integer() ||
      j.at("version").get<int>() != kCheckpointVersion) {
    throw CheckpointError(path + ": checkpoint version " + (j.contains("version") ? j.at("version").dump() : "missing") +
                          ", this world reads version " + std::to_string(kCheckpointVersion));
  }
  return j;
}

}  // namespace mrnav::sim
