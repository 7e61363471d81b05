#include "geometry/convex_polytope.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace mrnav::geometry {

ConvexPolytope::ConvexPolytope(Points vertices) : vertices_(std::move(vertices)) {
  if (vertices_.empty()) {
    throw std::invalid_argument("ConvexPolytope: needs at least one vertex");
  }
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    if (!vertices_[i].allFinite()) {
      throw std::invalid_argument("ConvexPolytope: vertex " + std::to_string(i) + " is not finite");
    }
  }
}

ConvexPolytope::ConvexPolytope(const AlignedBox& box) {
  const auto corners = box.vertices();
  vertices_.assign(corners.begin(), corners.end());
}

AlignedBox ConvexPolytope::boundingBox() const { return AlignedBox::around(vertices_); }

double ConvexPolytope::support(const Vector3& direction) const {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vector3& v : vertices_) {
    best = std::max(best, direction.dot(v));
  }
  return best;
}

double ConvexPolytope::minAlong(const Vector3& direction) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Vector3& v : vertices_) {
    best = std::min(best, direction.dot(v));
  }
  return best;
}

ConvexPolytope ConvexPolytope::translated(const Vector3& t) const {
  ConvexPolytope moved = *this;
  for (Vector3& v : moved.vertices_) {
    v += t;
  }
  return moved;
}

bool ConvexPolytope::inHalfSpace(const Hyperplane& h, double tolerance) const {
  return std::all_of(vertices_.begin(), vertices_.end(),
                     [&](const Vector3& v) { return h.inHalfSpace(v, tolerance); });
}

ConvexPolytope sweep(const ConvexPolytope& shape_at_origin, const Vector3& a, const Vector3& b) {
  if (!a.allFinite() || !b.allFinite()) {
    throw std::invalid_argument("sweep: segment end points must be finite");
  }
  const Points& shape = shape_at_origin.vertices();
  if (a == b) {
    return shape_at_origin.translated(a);
  }
  Points swept;
  swept.reserve(2 * shape.size());
  for (const Vector3& v : shape) {
    swept.push_back(v + a);
  }
  for (const Vector3& v : shape) {
    swept.push_back(v + b);
  }
  return ConvexPolytope(std::move(swept));
}

ConvexPolytope sweep(const AlignedBox& shape_at_origin, const Vector3& a, const Vector3& b) {
  if (!a.allFinite() || !b.allFinite()) {
    throw std::invalid_argument("sweep: segment end points must be finite");
  }
  const auto corners = shape_at_origin.vertices();
  Points swept;
  swept.reserve(16);
  const auto add_unique = [&swept](const Vector3& p) {
    if (std::find(swept.begin(), swept.end(), p) == swept.end()) {
      swept.push_back(p);
    }
  };
  for (const Vector3& v : corners) {
    add_unique(v + a);
  }
  for (const Vector3& v : corners) {
    add_unique(v + b);
  }
  return ConvexPolytope(std::move(swept));
}

Hyperplane bufferBy(const Hyperplane& h, const ConvexPolytope& shape_at_origin) {
  // offset' = offset + h(n): shifted() grows the half-space by its argument.
  return h.shifted(-shape_at_origin.support(h.normal()));
}

Hyperplane bufferBy(const Hyperplane& h, const AlignedBox& shape_at_origin) {
  return h.shifted(-shape_at_origin.support(h.normal()));
}

HalfSpacePolytope shrinkWorkspace(const HalfSpacePolytope& workspace,
                                  const ConvexPolytope& shape_at_origin) {
  HalfSpacePolytope shrunk;
  shrunk.faces.reserve(workspace.faces.size());
  for (const Hyperplane& face : workspace.faces) {
    shrunk.faces.push_back(bufferBy(face, shape_at_origin));
  }
  return shrunk;
}

AlignedBox shrinkWorkspace(const AlignedBox& workspace, const AlignedBox& shape_at_origin) {
  const Vector3 lo = workspace.min() - shape_at_origin.min();
  const Vector3 hi = workspace.max() - shape_at_origin.max();
  if ((lo.array() > hi.array()).any()) {
    throw std::invalid_argument("shrinkWorkspace: shape of size " +
                                std::to_string(shape_at_origin.size().maxCoeff()) +
                                " m (largest edge) does not fit in the workspace");
  }
  return AlignedBox(lo, hi);
}

HalfSpacePolytope toHalfSpaces(const AlignedBox& box) {
  HalfSpacePolytope result;
  result.faces.reserve(6);
  for (int axis = 0; axis < 3; ++axis) {
    const Vector3 e = Vector3::Unit(axis);
    result.faces.emplace_back(e, -box.max()[axis]);
    result.faces.emplace_back(-e, box.min()[axis]);
  }
  return result;
}

}  // namespace mrnav::geometry
