#pragma once
/// Reading and writing the JSON of dynamics checkpoint states (Dynamics::saveState and
/// restoreState, docs/faults.md): every reader checks the field's presence, type and finiteness
/// and throws CheckpointError naming `where`.`key`. Used by the dynamics implementations only.

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "dynamics/dynamics.hpp"
#include "planning/timed_trajectory.hpp"

namespace mrnav::sim::state_json {

[[nodiscard]] const nlohmann::json& field(const nlohmann::json& j, const std::string& key,
                                          const std::string& where);
/// A finite number.
[[nodiscard]] double number(const nlohmann::json& j, const std::string& key,
                            const std::string& where);
/// An unsigned integer.
[[nodiscard]] std::uint64_t count(const nlohmann::json& j, const std::string& key,
                                  const std::string& where);
[[nodiscard]] bool flag(const nlohmann::json& j, const std::string& key, const std::string& where);
[[nodiscard]] const nlohmann::json& array(const nlohmann::json& j, const std::string& key,
                                          const std::string& where);
/// An array of exactly `size` finite numbers.
[[nodiscard]] std::vector<double> numbers(const nlohmann::json& j, const std::string& key,
                                          std::size_t size, const std::string& where);
template <std::size_t N>
[[nodiscard]] std::array<double, N> fixedNumbers(const nlohmann::json& j, const std::string& key,
                                                 const std::string& where) {
  const std::vector<double> v = numbers(j, key, N, where);
  std::array<double, N> out{};
  for (std::size_t i = 0; i < N; ++i) {
    out[i] = v[i];
  }
  return out;
}

[[nodiscard]] nlohmann::json vec(const Vector3& v);
/// [x, y, z] of finite numbers.
[[nodiscard]] Vector3 vec(const nlohmann::json& j, const std::string& key,
                          const std::string& where);

/// A timed trajectory: activation_s, plan_id, speed_bound and its pieces
/// (recording::trajectoryToJson).
[[nodiscard]] nlohmann::json trajectoryToJson(const planning::TimedTrajectory& trajectory);
/// Inverse of trajectoryToJson (an empty or malformed trajectory is a CheckpointError).
[[nodiscard]] planning::TimedTrajectory trajectoryFromJson(const nlohmann::json& j,
                                                           const std::string& where);

}  // namespace mrnav::sim::state_json
