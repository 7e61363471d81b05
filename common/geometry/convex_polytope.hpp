#pragma once
/// Convex polytopes in vertex form (Def. 4-5): the convex hull of a finite point set.

#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"

namespace mrnav::geometry {

/// Convex hull of `vertices()` (not necessarily minimal). Invariant: at least one vertex, all
/// finite (throws std::invalid_argument otherwise).
class ConvexPolytope {
 public:
  ConvexPolytope() = default;
  explicit ConvexPolytope(Points vertices);
  /// The 8 corners of a box.
  explicit ConvexPolytope(const AlignedBox& box);

  [[nodiscard]] const Points& vertices() const { return vertices_; }
  [[nodiscard]] AlignedBox boundingBox() const;
  /// max over vertices of n.v (the support function h(n)).
  [[nodiscard]] double support(const Vector3& direction) const;
  /// min over vertices of n.v.
  [[nodiscard]] double minAlong(const Vector3& direction) const;
  [[nodiscard]] ConvexPolytope translated(const Vector3& t) const;
  /// True when every vertex lies in the half-space (within tolerance).
  [[nodiscard]] bool inHalfSpace(const Hyperplane& h, double tolerance = 0.0) const;

 private:
  Points vertices_;
};

/// Region swept by `shape_at_origin` translated along the segment a -> b (App. A, Lemma 5):
/// ConvexHull(R0 + a  U  R0 + b); for a box this is the hull of <= 16 vertices.
[[nodiscard]] ConvexPolytope sweep(const ConvexPolytope& shape_at_origin, const Vector3& a,
                                   const Vector3& b);
/// Box specialisation of sweep(): 16 vertices, duplicates removed when a == b.
[[nodiscard]] ConvexPolytope sweep(const AlignedBox& shape_at_origin, const Vector3& a,
                                   const Vector3& b);

/// Minkowski buffering of a half-space by a robot shape (Sec. 4.5.3.1):
/// H' = (n, a + max_{y in R0} n.y), so that p in H' implies R0 + p in H.
[[nodiscard]] Hyperplane bufferBy(const Hyperplane& h, const ConvexPolytope& shape_at_origin);
[[nodiscard]] Hyperplane bufferBy(const Hyperplane& h, const AlignedBox& shape_at_origin);

/// Workspace shrinking (Alg. 3 line 2): positions p with R0 + p inside the workspace.
[[nodiscard]] HalfSpacePolytope shrinkWorkspace(const HalfSpacePolytope& workspace,
                                                const ConvexPolytope& shape_at_origin);
/// Box workspace shrunk by a box shape: [lo - R0.min, hi - R0.max]; throws
/// std::invalid_argument when the shape does not fit.
[[nodiscard]] AlignedBox shrinkWorkspace(const AlignedBox& workspace, const AlignedBox& shape_at_origin);
/// The six faces of a box as outward half-spaces.
[[nodiscard]] HalfSpacePolytope toHalfSpaces(const AlignedBox& box);

}  // namespace mrnav::geometry
