#include "map/convex_distance.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <string>

namespace mrnav::map {
namespace {

using geometry::AlignedBox;
using geometry::ConvexPolytope;

constexpr double kRelativeTolerance = 1e-10;
constexpr double kAbsoluteTolerance = 1e-12;
constexpr double kDecisionSlack = 1e-9;
constexpr int kMaxIterations = 128;

/// Points of the Minkowski difference spanning the current simplex.
struct Simplex {
  std::array<Vector3, 4> points{Vector3::Zero(), Vector3::Zero(), Vector3::Zero(), Vector3::Zero()};
  int size{0};
};

Vector3 boxSupport(const AlignedBox& box, const Vector3& d) {
  return Vector3(d.x() >= 0.0 ? box.max().x() : box.min().x(),
                 d.y() >= 0.0 ? box.max().y() : box.min().y(),
                 d.z() >= 0.0 ? box.max().z() : box.min().z());
}

const Vector3& hullSupport(const Points& vertices, const Vector3& d) {
  std::size_t best = 0;
  double best_value = d.dot(vertices[0]);
  for (std::size_t i = 1; i < vertices.size(); ++i) {
    const double value = d.dot(vertices[i]);
    if (value > best_value) {
      best_value = value;
      best = i;
    }
  }
  return vertices[best];
}

void keep(Simplex& s, std::initializer_list<Vector3> points) {
  s.size = 0;
  for (const Vector3& p : points) {
    s.points[static_cast<std::size_t>(s.size++)] = p;
  }
}

/// Closest point of segment [a, b] to the origin; reduces `s` to the supporting subset.
Vector3 closestOnSegment(const Vector3& a, const Vector3& b, Simplex& s) {
  const Vector3 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? -a.dot(ab) / length2 : 0.0;
  if (t <= 0.0) {
    keep(s, {a});
    return a;
  }
  if (t >= 1.0) {
    keep(s, {b});
    return b;
  }
  keep(s, {a, b});
  return a + t * ab;
}

/// Closest point of triangle abc to the origin by Voronoi-region tests; reduces `s`.
Vector3 closestOnTriangle(const Vector3& a, const Vector3& b, const Vector3& c, Simplex& s) {
  const Vector3 ab = b - a;
  const Vector3 ac = c - a;
  const double d1 = -ab.dot(a);
  const double d2 = -ac.dot(a);
  if (d1 <= 0.0 && d2 <= 0.0) {
    keep(s, {a});
    return a;
  }
  const double d3 = -ab.dot(b);
  const double d4 = -ac.dot(b);
  if (d3 >= 0.0 && d4 <= d3) {
    keep(s, {b});
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    keep(s, {a, b});
    return a + (d1 / (d1 - d3)) * ab;
  }
  const double d5 = -ab.dot(c);
  const double d6 = -ac.dot(c);
  if (d6 >= 0.0 && d5 <= d6) {
    keep(s, {c});
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    keep(s, {a, c});
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) {
    keep(s, {b, c});
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  const double sum = va + vb + vc;
  if (!(sum > 0.0)) {
    // Degenerate (collinear) triangle: the closest point lies on one of its edges.
    Simplex best_simplex;
    Vector3 best = closestOnSegment(a, b, best_simplex);
    const std::array<std::array<const Vector3*, 2>, 2> other_edges{{{&a, &c}, {&b, &c}}};
    for (const auto& edge : other_edges) {
      Simplex candidate_simplex;
      const Vector3 candidate = closestOnSegment(*edge[0], *edge[1], candidate_simplex);
      if (candidate.squaredNorm() < best.squaredNorm()) {
        best = candidate;
        best_simplex = candidate_simplex;
      }
    }
    s = best_simplex;
    return best;
  }
  keep(s, {a, b, c});
  return a + (vb / sum) * ab + (vc / sum) * ac;
}

/// Closest point of tetrahedron abcd to the origin; size 4 is kept when it contains the origin.
Vector3 closestOnTetrahedron(const Vector3& a, const Vector3& b, const Vector3& c, const Vector3& d,
                             Simplex& s) {
  struct Face {
    const Vector3* p;
    const Vector3* q;
    const Vector3* r;
    const Vector3* opposite;
  };
  const std::array<Face, 4> faces{
      {{&a, &b, &c, &d}, {&a, &c, &d, &b}, {&a, &d, &b, &c}, {&b, &d, &c, &a}}};
  bool outside_any = false;
  double best_norm2 = std::numeric_limits<double>::infinity();
  Vector3 best = Vector3::Zero();
  Simplex best_simplex;
  for (const Face& face : faces) {
    const Vector3 normal = (*face.q - *face.p).cross(*face.r - *face.p);
    const double origin_side = -normal.dot(*face.p);
    const double opposite_side = normal.dot(*face.opposite - *face.p);
    // A flat tetrahedron (opposite_side == 0) has no inside: every face is examined.
    if (origin_side * opposite_side < 0.0 || opposite_side == 0.0) {
      outside_any = true;
      Simplex candidate_simplex;
      const Vector3 candidate = closestOnTriangle(*face.p, *face.q, *face.r, candidate_simplex);
      const double norm2 = candidate.squaredNorm();
      if (norm2 < best_norm2) {
        best_norm2 = norm2;
        best = candidate;
        best_simplex = candidate_simplex;
      }
    }
  }
  if (!outside_any) {
    keep(s, {a, b, c, d});
    return Vector3::Zero();
  }
  s = best_simplex;
  return best;
}

Vector3 closestOnSimplex(Simplex& s) {
  // The helpers rewrite `s`, so they must not read their inputs from it.
  const std::array<Vector3, 4> p = s.points;
  switch (s.size) {
    case 1:
      return p[0];
    case 2:
      return closestOnSegment(p[0], p[1], s);
    case 3:
      return closestOnTriangle(p[0], p[1], p[2], s);
    default:
      return closestOnTetrahedron(p[0], p[1], p[2], p[3], s);
  }
}

/// GJK on box - hull(vertices). Returns an upper bound on the distance, except that it returns
/// early with a value <= stop_at_or_below as soon as the upper bound reaches that value, and with
/// a lower bound > stop_above as soon as a lower bound exceeds that value.
double gjk(const AlignedBox& box, const Points& vertices, double stop_at_or_below,
           double stop_above) {
  // Any point of the difference may seed the simplex; its norm bounds the distance from above.
  Vector3 v = box.center() - vertices[0];
  Simplex simplex;
  keep(simplex, {v});
  for (int iteration = 0; iteration < kMaxIterations; ++iteration) {
    const double vv = v.squaredNorm();
    if (vv <= kAbsoluteTolerance * kAbsoluteTolerance) {
      return 0.0;
    }
    const Vector3 w = boxSupport(box, -v) - hullSupport(vertices, v);
    const double vw = v.dot(w);
    if (vw > 0.0 && vw * vw > stop_above * stop_above * vv) {
      return vw / std::sqrt(vv);
    }
    if (vv - vw <= kRelativeTolerance * vv) {
      return std::sqrt(vv);
    }
    for (int i = 0; i < simplex.size; ++i) {
      if (simplex.points[static_cast<std::size_t>(i)] == w) {
        return std::sqrt(vv);
      }
    }
    simplex.points[static_cast<std::size_t>(simplex.size++)] = w;
    const Vector3 next = closestOnSimplex(simplex);
    if (simplex.size == 4) {
      return 0.0;
    }
    const double next_vv = next.squaredNorm();
    if (next_vv >= vv) {
      return std::sqrt(vv);
    }
    v = next;
    if (stop_at_or_below >= 0.0 && next_vv <= stop_at_or_below * stop_at_or_below) {
      return std::sqrt(next_vv);
    }
  }
  return v.norm();
}

void requireVertices(const ConvexPolytope& shape, const char* function) {
  if (shape.vertices().empty()) {
    throw std::invalid_argument(std::string(function) + ": shape has no vertices");
  }
}

}  // namespace

double boxPolytopeDistance(const AlignedBox& box, const ConvexPolytope& shape) {
  requireVertices(shape, "boxPolytopeDistance");
  return gjk(box, shape.vertices(), -1.0, std::numeric_limits<double>::infinity());
}

bool isWithinDistance(const AlignedBox& box, const ConvexPolytope& shape, double threshold) {
  requireVertices(shape, "isWithinDistance");
  if (std::isnan(threshold)) {
    throw std::invalid_argument("isWithinDistance: threshold is NaN");
  }
  if (threshold < 0.0) {
    return false;
  }
  const double limit = threshold + kDecisionSlack * std::max(1.0, threshold);
  return gjk(box, shape.vertices(), threshold, limit) <= limit;
}

}  // namespace mrnav::map
