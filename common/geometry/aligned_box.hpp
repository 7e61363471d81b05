#pragma once
/// Axis-aligned boxes: robot shapes, octree leaves and workspaces (Sec. 4.4).

#include "core/types.hpp"

#include <array>

namespace mrnav::geometry {

/// Closed axis-aligned box [min, max] in the world frame [m]; invariant min <= max per axis
/// (checked at construction, throws std::invalid_argument).
class AlignedBox {
 public:
  AlignedBox() = default;
  AlignedBox(const Vector3& min, const Vector3& max);
  /// Box centred at `center` with full edge lengths `size` (all >= 0).
  static AlignedBox fromCenterSize(const Vector3& center, const Vector3& size);

  [[nodiscard]] const Vector3& min() const { return min_; }
  [[nodiscard]] const Vector3& max() const { return max_; }
  [[nodiscard]] Vector3 center() const { return 0.5 * (min_ + max_); }
  [[nodiscard]] Vector3 size() const { return max_ - min_; }
  [[nodiscard]] double volume() const;
  /// The 8 corners; bit k of the index selects max along axis k.
  [[nodiscard]] std::array<Vector3, 8> vertices() const;

  [[nodiscard]] bool contains(const Vector3& p) const;
  [[nodiscard]] bool contains(const AlignedBox& other) const;
  /// Closed-set intersection test (touching boxes intersect).
  [[nodiscard]] bool intersects(const AlignedBox& other) const;
  /// Support function: max over the box of direction . x.
  [[nodiscard]] double support(const Vector3& direction) const;
  /// Euclidean distance between the boxes, 0 when they intersect.
  [[nodiscard]] double distance(const AlignedBox& other) const;
  /// Euclidean distance from a point, 0 inside.
  [[nodiscard]] double distance(const Vector3& p) const;

  /// Translated copy.
  [[nodiscard]] AlignedBox translated(const Vector3& t) const;
  /// Grown by `margin` on every side (negative shrinks; throws if it would invert the box).
  [[nodiscard]] AlignedBox inflated(double margin) const;
  /// Smallest box containing both.
  [[nodiscard]] AlignedBox merged(const AlignedBox& other) const;
  /// Smallest box containing `points` (an empty box at the origin when there are none).
  [[nodiscard]] static AlignedBox around(const Points& points);

  friend bool operator==(const AlignedBox& a, const AlignedBox& b) {
    return a.min_ == b.min_ && a.max_ == b.max_;
  }

 private:
  Vector3 min_{Vector3::Zero()};
  Vector3 max_{Vector3::Zero()};
};

}  // namespace mrnav::geometry
