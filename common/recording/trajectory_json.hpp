#pragma once
/// JSON form of vectors and piecewise Bezier trajectories, shared by the recordings
/// (tools/record, docs/deploy.md "Recordings") and the world checkpoints
/// (sim/dynamics/checkpoint.hpp, docs/faults.md): a vector is [x, y, z]; a trajectory is the
/// array of its pieces, each {"degree", "duration" [s], "control_points": [[x, y, z], ...]}.
/// Numbers are written by nlohmann::json with round-trip precision, so a parsed trajectory
/// equals the written one exactly.

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "core/types.hpp"
#include "splines/piecewise_bezier.hpp"

namespace mrnav::recording {

/// A JSON value that is not the form it should be; the message names the field (`where`).
class JsonFormatError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// [x, y, z].
[[nodiscard]] nlohmann::json vectorToJson(const Vector3& v);
/// Parses [x, y, z] of finite numbers; throws JsonFormatError naming `where` otherwise.
[[nodiscard]] Vector3 vectorFromJson(const nlohmann::json& j, const std::string& where = "vector");

/// The pieces of `trajectory` (an empty array for an empty trajectory).
[[nodiscard]] nlohmann::json trajectoryToJson(const splines::PiecewiseBezier& trajectory);
/// Parses trajectoryToJson's form. Throws JsonFormatError naming `where` and the piece for a
/// non-array, an empty trajectory, a piece without control points, with non-finite coordinates,
/// a duration that is not a finite number > 0, or a "degree" that does not match the control
/// points ("degree" may be absent).
[[nodiscard]] splines::PiecewiseBezier trajectoryFromJson(const nlohmann::json& j,
                                                          const std::string& where = "trajectory");

}  // namespace mrnav::recording
