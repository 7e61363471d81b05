#include "planning/dream/sweep_collision.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>

namespace mrnav::planning::dream {

bool sweepsIntersect(const geometry::AlignedBox& a, const Vector3& a0, const Vector3& a1,
                     const geometry::AlignedBox& b, const Vector3& b0, const Vector3& b1,
                     double tolerance) {
  // x in sweep(a) and x in sweep(b)  <=>  0 in c + M + s da' - u db' with the Minkowski box
  // M = a - b, c its centre offset and the segment generators halved and centred.
  const Vector3 da = 0.5 * (a1 - a0);
  const Vector3 db = 0.5 * (b1 - b0);
  const Vector3 half = 0.5 * (a.size() + b.size());
  const Vector3 c = (a0 + da + a.center()) - (b0 + db + b.center());
  const auto separated = [&](const Vector3& n) {
    const double radius = half.x() * std::abs(n.x()) + half.y() * std::abs(n.y()) +
                          half.z() * std::abs(n.z()) + std::abs(n.dot(da)) + std::abs(n.dot(db));
    return std::abs(n.dot(c)) > radius + tolerance * n.norm();
  };
  // Box axes first: they are the cheap AABB test.
  for (int i = 0; i < 3; ++i) {
    if (std::abs(c[i]) > half[i] + std::abs(da[i]) + std::abs(db[i]) + tolerance) {
      return false;
    }
  }
  const double scale = std::max({1.0, da.norm(), db.norm()});
  const double tiny = 1e-12 * scale * scale;
  const std::array<Vector3, 2> segments{da, db};
  for (const Vector3& g : segments) {
    for (int i = 0; i < 3; ++i) {
      const Vector3 n = Vector3::Unit(i).cross(g);
      if (n.squaredNorm() > tiny && separated(n)) {
        return false;
      }
    }
  }
  const Vector3 n = da.cross(db);
  return !(n.squaredNorm() > tiny && separated(n));
}

geometry::AlignedBox sweepBounds(const geometry::AlignedBox& shape, const Vector3& p0,
                                 const Vector3& p1) {
  return geometry::AlignedBox(shape.min() + p0.cwiseMin(p1), shape.max() + p0.cwiseMax(p1));
}

double pointSegmentDistance(const Vector3& x, const Vector3& a, const Vector3& b) {
  const Vector3 d = b - a;
  const double len2 = d.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((x - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + s * d - x).norm();
}

double segmentSegmentDistance(const Vector3& a0, const Vector3& a1, const Vector3& b0,
                              const Vector3& b1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9).
  const Vector3 d1 = a1 - a0;
  const Vector3 d2 = b1 - b0;
  const Vector3 r = a0 - b0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double f = d2.dot(r);
  constexpr double kEps = 1e-18;
  double s = 0.0;
  double t = 0.0;
  if (a <= kEps && e <= kEps) {
    return r.norm();
  }
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kEps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2);
      const double denom = a * e - b * b;
      s = denom > kEps ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return ((a0 + s * d1) - (b0 + t * d2)).norm();
}

}  // namespace mrnav::planning::dream
