#pragma once
/// Exact collision queries of RLSS for a box robot among box obstacles and box robots: the free
/// space F = W \ (O u S) of Alg. 2 line 1, queried through the map's box broadphase.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"

#include <cstdint>
#include <vector>

namespace mrnav::planning::rlss {

/// Exact closed-set test: does `shape` (at the origin) swept along the segment a -> b touch or
/// overlap `box`? Uses sweep(R0, a, b) n Q != {} <=> [a, b] n (Q (-) R0) != {} (Minkowski
/// difference of two boxes is a box), so touching counts as intersecting.
[[nodiscard]] bool sweptBoxIntersects(const geometry::AlignedBox& shape, const Vector3& a,
                                      const Vector3& b, const geometry::AlignedBox& box);

/// Replaces boxes whose union is exactly a box (equal extents on two axes, overlapping or
/// touching on the third, within `tolerance` [m]) by that union, one sweep per axis; the union
/// of the set is unchanged. Deterministic for a given input order.
void mergeAdjacentBoxes(std::vector<geometry::AlignedBox>& boxes, double tolerance = 1e-9);

/// Positions p with R0 + p inside `workspace` (Alg. 3 line 2, BUFFER-WORKSPACE), shrunk by
/// `margin` per axis where the box is thicker than 2 * margin, and extended per axis to contain
/// `anchor` (the current position, which must stay feasible). Throws std::invalid_argument when
/// the shape does not fit into the workspace.
[[nodiscard]] geometry::AlignedBox positionBounds(const geometry::AlignedBox& workspace,
                                                  const geometry::AlignedBox& shape, double margin,
                                                  const Vector3& anchor);

/// Index (0..26) of a direction vector with components in {-1, 0, 1}; 13 is the zero direction.
[[nodiscard]] constexpr int directionIndex(int dx, int dy, int dz) {
  return (dx + 1) * 9 + (dy + 1) * 3 + (dz + 1);
}
inline constexpr int kZeroDirection = 13;
/// Direction vector of an index in 0..26.
[[nodiscard]] Eigen::Vector3i directionVector(int index);

/// Free space F = W \ (O u S) for the robot `shape`: a movement is valid when the shape swept
/// along it stays inside the workspace (shrunk by a margin) and touches no obstacle box of the
/// map and no robot box (Alg. 2, Sec. 4.5.2). Identity type that keeps its query buffers.
class FreeSpace {
 public:
  /// `map` may be null (no obstacles); `robots` are copied; `positions` is the box of valid robot
  /// positions (positionBounds()); `chunk_length` > 0 bounds the broadphase box of long segments.
  void reset(const map::ObstacleMap* map, const std::vector<geometry::AlignedBox>& robots,
             const geometry::AlignedBox& shape, const geometry::AlignedBox& positions,
             double chunk_length);

  /// Positions p whose shape R0 + p lies in the workspace (shrunk by the margin).
  [[nodiscard]] const geometry::AlignedBox& positions() const { return positions_; }
  /// True when the swept shape along a -> b is inside the workspace and collision free.
  [[nodiscard]] bool segmentFree(const Vector3& a, const Vector3& b);
  /// Bit d (direction index, zero direction never set) is set when the move from `center` to
  /// center + step * direction(d) is free; one broadphase query for all 26 moves.
  [[nodiscard]] std::uint32_t freeMoves(const Vector3& center, double step);
  /// Number of exact segment/box tests so far (diagnostics).
  [[nodiscard]] long long exactTests() const { return exact_tests_; }

 private:
  void gather(const geometry::AlignedBox& query);
  [[nodiscard]] bool hitsGathered(const Vector3& a, const Vector3& b);

  const map::ObstacleMap* map_{nullptr};
  std::vector<geometry::AlignedBox> robots_;
  geometry::AlignedBox shape_;
  geometry::AlignedBox positions_;
  double chunk_length_{1.0};
  // Minkowski-expanded obstacles and robots of the last gather (lo, hi pairs).
  std::vector<Vector3, Eigen::aligned_allocator<Vector3>> lo_;
  std::vector<Vector3, Eigen::aligned_allocator<Vector3>> hi_;
  std::vector<map::ObstacleBox> boxes_;
  long long exact_tests_{0};
};

}  // namespace mrnav::planning::rlss
