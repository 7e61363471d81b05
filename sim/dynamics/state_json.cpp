#include "dynamics/state_json.hpp"

#include <cmath>

#include "recording/trajectory_json.hpp"

namespace mrnav::sim::state_json {

using nlohmann::json;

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

bool flag(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_boolean()) {
    throw CheckpointError(where + "." + key + ": expected true or false, got " + v.dump());
  }
  return v.get<bool>();
}

const json& array(const json& j, const std::string& key, const std::string& where) {
  const json& v = field(j, key, where);
  if (!v.is_array()) {
    throw CheckpointError(where + "." + key + ": expected an array");
  }
  return v;
}

std::vector<double> numbers(const json& j, const std::string& key, std::size_t size,
                            const std::string& where) {
  const json& v = array(j, key, where);
  if (v.size() != size) {
    throw CheckpointError(where + "." + key + ": expected " + std::to_string(size) +
                          " numbers, got " + std::to_string(v.size()));
  }
  std::vector<double> out;
  for (const json& x : v) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      throw CheckpointError(where + "." + key + ": expected finite numbers, got " + v.dump());
    }
    out.push_back(x.get<double>());
  }
  return out;
}

json vec(const Vector3& v) { return recording::vectorToJson(v); }

Vector3 vec(const json& j, const std::string& key, const std::string& where) {
  try {
    return recording::vectorFromJson(field(j, key, where), where + "." + key);
  } catch (const recording::JsonFormatError& e) {
    throw CheckpointError(e.what());
  }
}

json trajectoryToJson(const planning::TimedTrajectory& t) {
  return json{{"activation_s", t.activation_s},
              {"plan_id", t.plan_id},
              {"speed_bound", t.speed_bound},
              {"pieces", recording::trajectoryToJson(t.trajectory)}};
}

planning::TimedTrajectory trajectoryFromJson(const json& j, const std::string& where) {
  planning::TimedTrajectory t;
  t.activation_s = number(j, "activation_s", where);
  t.plan_id = count(j, "plan_id", where);
  t.speed_bound = number(j, "speed_bound", where);
  try {
    t.trajectory = recording::trajectoryFromJson(field(j, "pieces", where), where + ".pieces");
  } catch (const std::invalid_argument& e) {  // JsonFormatError, or a Bezier the spline rejects
    throw CheckpointError(e.what());
  }
  return t;
}

}  // namespace mrnav::sim::state_json
