#include "collision/intersection.hpp"

#include "collision/detail/gjk.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <vector>

namespace mrnav::collision {
namespace {

using detail::PointSpan;

// Distance between two boxes with per-axis closest coordinates (midpoint of overlaps).
DistanceResult boxDistance(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  DistanceResult out;
  Vector3 gap = Vector3::Zero();
  for (Eigen::Index k = 0; k < 3; ++k) {
    if (a.max()[k] < b.min()[k]) {
      out.closest_a[k] = a.max()[k];
      out.closest_b[k] = b.min()[k];
      gap[k] = b.min()[k] - a.max()[k];
    } else if (b.max()[k] < a.min()[k]) {
      out.closest_a[k] = a.min()[k];
      out.closest_b[k] = b.max()[k];
      gap[k] = a.min()[k] - b.max()[k];
    } else {
      const double mid =
          0.5 * (std::max(a.min()[k], b.min()[k]) + std::min(a.max()[k], b.max()[k]));
      out.closest_a[k] = mid;
      out.closest_b[k] = mid;
    }
  }
  out.distance = gap.norm();
  out.intersecting = out.distance == 0.0;
  return out;
}

DistanceResult gjkDistance(PointSpan a, PointSpan b) {
  const detail::NearestPoints nearest = detail::nearestPoints(a, b);
  DistanceResult out;
  out.distance = nearest.distance;
  out.intersecting = nearest.intersecting;
  out.closest_a = nearest.closest_a;
  out.closest_b = nearest.closest_b;
  return out;
}

double gjkSignedDistance(PointSpan a, PointSpan b) {
  const detail::NearestPoints nearest = detail::nearestPoints(a, b);
  if (!nearest.intersecting) {
    return nearest.distance;
  }
  return std::min(0.0, -detail::penetration(a, b).depth);
}

}  // namespace

bool segmentIntersectsBox(const Vector3& a, const Vector3& b, const Vector3& lo,
                          const Vector3& hi) {
  double t0 = 0.0;
  double t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    const double d = b[k] - a[k];
    if (d == 0.0) {
      if (a[k] < lo[k] || a[k] > hi[k]) {
        return false;
      }
      continue;
    }
    const double inv = 1.0 / d;
    double ta = (lo[k] - a[k]) * inv;
    double tb = (hi[k] - a[k]) * inv;
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) {
      return false;
    }
  }
  return true;
}

bool intersects(const geometry::AlignedBox& a, const geometry::AlignedBox& b, double tolerance) {
  return boxDistance(a, b).distance <= tolerance;
}

bool intersects(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b,
                double tolerance) {
  const auto corners = a.vertices();
  return detail::intersects(detail::span(corners), detail::span(b.vertices()), tolerance);
}

bool intersects(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b,
                double tolerance) {
  const auto corners = b.vertices();
  return detail::intersects(detail::span(a.vertices()), detail::span(corners), tolerance);
}

bool intersects(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b,
                double tolerance) {
  return detail::intersects(detail::span(a.vertices()), detail::span(b.vertices()), tolerance);
}

DistanceResult distance(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  return boxDistance(a, b);
}

DistanceResult distance(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b) {
  const auto corners = a.vertices();
  return gjkDistance(detail::span(corners), detail::span(b.vertices()));
}

DistanceResult distance(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b) {
  const auto corners = b.vertices();
  return gjkDistance(detail::span(a.vertices()), detail::span(corners));
}

DistanceResult distance(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b) {
  return gjkDistance(detail::span(a.vertices()), detail::span(b.vertices()));
}

double signedDistance(const geometry::AlignedBox& a, const geometry::AlignedBox& b) {
  const DistanceResult d = boxDistance(a, b);
  if (!d.intersecting) {
    return d.distance;
  }
  // The Minkowski difference is a box; its nearest face to the origin gives the depth.
  double depth = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < 3; ++k) {
    depth = std::min({depth, a.max()[k] - b.min()[k], b.max()[k] - a.min()[k]});
  }
  return -depth;
}

double signedDistance(const geometry::AlignedBox& a, const geometry::ConvexPolytope& b) {
  const auto corners = a.vertices();
  return gjkSignedDistance(detail::span(corners), detail::span(b.vertices()));
}

double signedDistance(const geometry::ConvexPolytope& a, const geometry::AlignedBox& b) {
  const auto corners = b.vertices();
  return gjkSignedDistance(detail::span(a.vertices()), detail::span(corners));
}

double signedDistance(const geometry::ConvexPolytope& a, const geometry::ConvexPolytope& b) {
  return gjkSignedDistance(detail::span(a.vertices()), detail::span(b.vertices()));
}

struct FclShape::Impl {
  std::shared_ptr<fcl::CollisionGeometryd> geometry;
  fcl::Transform3d pose{fcl::Transform3d::Identity()};
};

namespace {

std::shared_ptr<fcl::CollisionGeometryd> makeConvex(const geometry::ConvexPolytope& polytope) {
  const detail::ConvexHull hull = detail::convexHull(detail::span(polytope.vertices()));
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  auto faces = std::make_shared<std::vector<int>>();
  int num_faces = 0;
  if (hull.dimension == 3) {
    // Keep only the vertices referenced by a facet, renumbered in order.
    std::vector<int> renumber(hull.points.size(), -1);
    for (const auto& f : hull.faces) {
      faces->push_back(3);
      for (const int v : f) {
        int& index = renumber[static_cast<std::size_t>(v)];
        if (index < 0) {
          index = static_cast<int>(vertices->size());
          vertices->push_back(hull.points[static_cast<std::size_t>(v)]);
        }
        faces->push_back(index);
      }
      ++num_faces;
    }
  } else if (hull.dimension == 2) {
    // A flat polytope: its polygon seen from both sides.
    const int n = static_cast<int>(hull.polygon.size());
    for (const int v : hull.polygon) {
      vertices->push_back(hull.points[static_cast<std::size_t>(v)]);
    }
    faces->push_back(n);
    for (int k = 0; k < n; ++k) {
      faces->push_back(k);
    }
    faces->push_back(n);
    for (int k = n - 1; k >= 0; --k) {
      faces->push_back(k);
    }
    num_faces = 2;
  } else {
    // Segment or point: no faces; FCL's support search runs over the vertices.
    vertices->assign(hull.points.begin(), hull.points.end());
  }
  return std::make_shared<fcl::Convexd>(vertices, num_faces, faces, false);
}

DistanceResult runFclDistance(const FclShape& a, const FclShape& b, fcl::GJKSolverType solver,
                              bool signed_distance, double& min_distance) {
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.enable_signed_distance = signed_distance;
  request.distance_tolerance = 1e-10;
  request.gjk_solver_type = solver;
  fcl::DistanceResultd result;
  min_distance = fcl::distance(a.impl().geometry.get(), a.impl().pose, b.impl().geometry.get(),
                               b.impl().pose, request, result);
  DistanceResult out;
  out.intersecting = min_distance <= 0.0;
  out.distance = std::max(0.0, min_distance);
  out.closest_a = result.nearest_points[0];
  out.closest_b = result.nearest_points[1];
  return out;
}

// Each FCL GJK solver stops early on some pairs (libccd: boxes and flat convexes, fcl issue
// #508; the independent solver: about 0.2 % of swept-box/box pairs in our tests). Both return
// the norm of a point of the Minkowski difference, an upper bound on the distance, so the
// smaller of the two is kept.
DistanceResult bestFclDistance(const FclShape& a, const FclShape& b) {
  double raw = 0.0;
  const DistanceResult libccd = runFclDistance(a, b, fcl::GST_LIBCCD, false, raw);
  const DistanceResult indep = runFclDistance(a, b, fcl::GST_INDEP, false, raw);
  DistanceResult out = indep.distance < libccd.distance ? indep : libccd;
  out.intersecting = libccd.intersecting || indep.intersecting;
  if (out.intersecting) {
    out.distance = 0.0;
  }
  return out;
}

}  // namespace

FclShape::FclShape(const geometry::AlignedBox& box) {
  auto impl = std::make_shared<Impl>();
  impl->geometry = std::make_shared<fcl::Boxd>(box.size());
  impl->pose.translation() = box.center();
  impl_ = std::move(impl);
}

FclShape::FclShape(const geometry::ConvexPolytope& polytope) {
  auto impl = std::make_shared<Impl>();
  impl->geometry = makeConvex(polytope);
  impl_ = std::move(impl);
}

FclShape::~FclShape() = default;
FclShape::FclShape(const FclShape&) = default;
FclShape& FclShape::operator=(const FclShape&) = default;
FclShape::FclShape(FclShape&&) noexcept = default;
FclShape& FclShape::operator=(FclShape&&) noexcept = default;

bool fclIntersects(const FclShape& a, const FclShape& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  return fcl::collide(a.impl().geometry.get(), a.impl().pose, b.impl().geometry.get(),
                      b.impl().pose, request, result) > 0;
}

DistanceResult fclDistance(const FclShape& a, const FclShape& b) {
  DistanceResult out = bestFclDistance(a, b);
  if (out.intersecting) {
    out.closest_b = out.closest_a;
  }
  return out;
}

double fclSignedDistance(const FclShape& a, const FclShape& b) {
  const DistanceResult unsigned_result = bestFclDistance(a, b);
  if (!unsigned_result.intersecting) {
    return unsigned_result.distance;
  }
  double raw = 0.0;
  try {
    // Only the libccd solver computes penetration depths (EPA).
    static_cast<void>(runFclDistance(a, b, fcl::GST_LIBCCD, true, raw));
  } catch (const std::exception&) {
    // FCL's EPA throws on configurations it cannot resolve (fcl issue #390).
    return std::numeric_limits<double>::quiet_NaN();
  }
  return std::min(raw, 0.0);
}

}  // namespace mrnav::collision
