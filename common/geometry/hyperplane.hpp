#pragma once
/// Hyperplanes and half-spaces (Def. 1-2): H = {x | n.x + a = 0}, H- = {x | n.x + a <= 0}.

#include "core/types.hpp"

#include <vector>

namespace mrnav::geometry {

/// Hyperplane with unit normal `normal()` and offset `offset()`; the associated half-space is
/// {x | normal.x + offset <= 0}. Construction normalises (n, a) by |n| and throws
/// std::invalid_argument when |n| is (near) zero or not finite.
class Hyperplane {
 public:
  Hyperplane() = default;
  Hyperplane(const Vector3& normal, double offset);
  /// Plane through `point` with outward normal `normal` (normalised).
  static Hyperplane throughPoint(const Vector3& normal, const Vector3& point);

  [[nodiscard]] const Vector3& normal() const { return normal_; }
  [[nodiscard]] double offset() const { return offset_; }
  /// n.p + a: negative inside the half-space, distance to the plane since |n| = 1.
  [[nodiscard]] double signedDistance(const Vector3& p) const { return normal_.dot(p) + offset_; }
  [[nodiscard]] bool inHalfSpace(const Vector3& p, double tolerance = 0.0) const {
    return signedDistance(p) <= tolerance;
  }
  /// Same plane, opposite half-space.
  [[nodiscard]] Hyperplane flipped() const;
  /// Half-space moved by `distance` along the normal (positive grows the half-space).
  [[nodiscard]] Hyperplane shifted(double distance) const;

  friend bool operator==(const Hyperplane& a, const Hyperplane& b) {
    return a.normal_ == b.normal_ && a.offset_ == b.offset_;
  }

 private:
  Vector3 normal_{Vector3::UnitX()};
  double offset_{0.0};
};

/// Intersection of half-spaces (Def. 4), e.g. a workspace. Empty list = all of R^3.
struct HalfSpacePolytope {
  std::vector<Hyperplane> faces;
  [[nodiscard]] bool contains(const Vector3& p, double tolerance = 0.0) const;
};

}  // namespace mrnav::geometry
