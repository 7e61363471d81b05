#include "recording/trajectory_json.hpp"

#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace mrnav::recording {

using nlohmann::json;

json vectorToJson(const Vector3& v) { return json::array({v.x(), v.y(), v.z()}); }

Vector3 vectorFromJson(const json& j, const std::string& where) {
  if (!j.is_array() || j.size() != 3) {
    throw JsonFormatError(where + ": expected [x, y, z], got " + j.dump());
  }
  Vector3 out;
  for (int a = 0; a < 3; ++a) {
    if (!j[a].is_number() || !std::isfinite(j[a].get<double>())) {
      throw JsonFormatError(where + ": expected finite coordinates, got " + j.dump());
    }
    out[a] = j[a].get<double>();
  }
  return out;
}

json trajectoryToJson(const splines::PiecewiseBezier& trajectory) {
  json pieces = json::array();
  for (const splines::Bezier& piece : trajectory.pieces()) {
    json points = json::array();
    for (const Vector3& p : piece.controlPoints()) {
      points.push_back(vectorToJson(p));
    }
    pieces.push_back(json{
        {"degree", piece.degree()}, {"duration", piece.duration()}, {"control_points", points}});
  }
  return pieces;
}

splines::PiecewiseBezier trajectoryFromJson(const json& j, const std::string& where) {
  if (!j.is_array()) {
    throw JsonFormatError(where + ": expected an array of pieces");
  }
  if (j.empty()) {
    throw JsonFormatError(where + ": empty trajectory");
  }
  std::vector<splines::Bezier> pieces;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const json& piece = j[i];
    if (!piece.is_object() || !piece.contains("duration") || !piece.contains("control_points")) {
      throw JsonFormatError(at + ": expected {\"duration\", \"control_points\"}");
    }
    const json& duration = piece.at("duration");
    if (!duration.is_number() || !std::isfinite(duration.get<double>()) ||
        !(duration.get<double>() > 0.0)) {
      throw JsonFormatError(at + ".duration: expected a finite number > 0, got " + duration.dump());
    }
    const json& points = piece.at("control_points");
    if (!points.is_array() || points.empty()) {
      throw JsonFormatError(at + ".control_points: expected a non-empty array");
    }
    if (piece.contains("degree") &&
        (!piece.at("degree").is_number_integer() ||
         piece.at("degree").get<std::int64_t>() + 1 != static_cast<std::int64_t>(points.size()))) {
      throw JsonFormatError(at + ".degree: " + piece.at("degree").dump() + " does not fit " +
                            std::to_string(points.size()) + " control points");
    }
    Points cps;
    for (std::size_t k = 0; k < points.size(); ++k) {
      cps.push_back(vectorFromJson(points[k], at + ".control_points[" + std::to_string(k) + "]"));
    }
    pieces.emplace_back(std::move(cps), duration.get<double>());
  }
  return splines::PiecewiseBezier(std::move(pieces));
}

}  // namespace mrnav::recording
