#include "map/convex_distance.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "collision/intersection.hpp"

namespace mrnav::map {
namespace {

// Half of the documented slack 1e-9 * max(1, threshold) is added to the tolerance of the test,
// so that a final GJK iterate slightly above the distance (duality gap 1e-12 |v|^2) and rounded
// analytic bounds are still accepted; the other half covers the collision library's rounding
// allowance, 1e-13 of max(max|a - b|, extents, coordinate magnitudes) <= 3.5e-13 of the largest
// coordinate magnitude, i.e. <= 5e-10 m for coordinates within 1 km.
constexpr double kToleranceSlack = 0.5e-9;

void requireVertices(const geometry::ConvexPolytope& shape, const char* function) {
  if (shape.vertices().empty()) {
    throw std::invalid_argument(std::string(function) + ": shape has no vertices");
  }
}

}  // namespace

double boxPolytopeDistance(const geometry::AlignedBox& box, const geometry::ConvexPolytope& shape) {
  requireVertices(shape, "boxPolytopeDistance");
  return collision::distance(box, shape).distance;
}

bool isWithinDistance(const geometry::AlignedBox& box, const geometry::ConvexPolytope& shape,
                      double threshold) {
  requireVertices(shape, "isWithinDistance");
  if (std::isnan(threshold)) {
    throw std::invalid_argument("isWithinDistance: threshold is NaN");
  }
  if (threshold < 0.0) {
    return false;
  }
  const double tolerance = threshold + kToleranceSlack * std::max(1.0, threshold);
  // Analytic bounds decide most boxes of a boxesNear query without GJK: the distance is at most
  // that of any vertex and at least that of the shape's bounding box (one pass, squared norms:
  // AlignedBox::distance takes a square root per vertex and made BM_MapNearQuery 10-25 % slower).
  const double tolerance2 = tolerance * tolerance;
  const Points& vertices = shape.vertices();
  Vector3 lo = vertices.front();
  Vector3 hi = vertices.front();
  for (const Vector3& v : vertices) {
    if ((box.min() - v).cwiseMax(v - box.max()).cwiseMax(0.0).squaredNorm() <= tolerance2) {
      return true;
    }
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  if ((lo - box.max()).cwiseMax(box.min() - hi).cwiseMax(0.0).squaredNorm() > tolerance2) {
    return false;
  }
  return collision::intersects(box, shape, tolerance);
}

}  // namespace mrnav::map
