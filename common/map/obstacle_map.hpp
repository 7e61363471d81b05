#pragma once
/// Static obstacles as leaf-level occupied boxes of an OctoMap octree (Sec. 4.6, 6.4.1.1).
///
/// Every occupied leaf voxel of the octree is one obstacle (Sec. 4.6: "each leaf-level occupied
/// axis aligned box of the octree is used as a separate obstacle"). Pruned inner nodes are
/// expanded: an occupied node covering 2^k voxels per axis is reported as (2^k)^3 boxes of edge
/// `resolution()`, so the obstacle set does not depend on how OctoMap happened to prune (and
/// survives a .bt/.ot round trip unchanged). A voxel is an obstacle when its occupancy
/// probability is > 0.5; that probability is the box's existence probability (Sec. 6.4.1.1).
///
/// Queries run on a flat index rebuilt after every edit: voxels sorted by key with a dense table
/// of (x, y) columns, so a box query visits only the columns it overlaps and binary searches
/// each by z. Results are appended in `boxes()` order (x-major, then y, then z for maps up to
/// 2048 x 2048 columns). Queries are const and safe to run concurrently; edits are not.
/// See docs/map.md.

#include <cstddef>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "geometry/aligned_box.hpp"
#include "geometry/convex_polytope.hpp"

namespace mrnav::map {

/// One static obstacle: a leaf voxel [m, world frame] and its existence probability in (0.5, 1]
/// (Sec. 6.4.1.1).
struct ObstacleBox {
  geometry::AlignedBox box;
  double existence_probability{1.0};

  friend bool operator==(const ObstacleBox& a, const ObstacleBox& b) {
    return a.box == b.box && a.existence_probability == b.existence_probability;
  }
  friend bool operator!=(const ObstacleBox& a, const ObstacleBox& b) { return !(a == b); }
};

/// Octree of static obstacles with fast box and distance queries (Sec. 4.6) and the sensing
/// imperfection operations of Sec. 6.4.1.1. Regular value type (deep copies); a moved-from map
/// may only be assigned to or destroyed.
class ObstacleMap {
 public:
  /// Empty map whose leaf voxels have edge `resolution` [m]; throws std::invalid_argument unless
  /// resolution is finite and > 0.
  explicit ObstacleMap(double resolution);
  ObstacleMap(const ObstacleMap& other);
  ObstacleMap& operator=(const ObstacleMap& other);
  ObstacleMap(ObstacleMap&& other) noexcept;
  ObstacleMap& operator=(ObstacleMap&& other) noexcept;
  ~ObstacleMap();

  /// Reads an OctoMap file: `.bt` (binary: occupied voxels get existence probability 1.0, free
  /// and unknown voxels are not obstacles) or `.ot` (full log-odds, probabilities kept). Throws
  /// std::runtime_error naming the file when it is missing, unreadable, of another extension or
  /// tree type, truncated or malformed.
  [[nodiscard]] static ObstacleMap load(const std::string& path);
  /// Writes the octree as `.bt` (occupied = probability > 0.5, probabilities lost) or `.ot`
  /// (probabilities kept up to float log-odds), chosen by extension. Throws std::runtime_error
  /// naming the file on any failure.
  void save(const std::string& path) const;

  /// Marks every leaf voxel the box covers as an obstacle with `existence_probability` in
  /// (0.5, 1], overwriting earlier values. A voxel is covered when it overlaps the box by more
  /// than 1e-9 * resolution along every axis; along an axis where the box is thinner than that,
  /// the voxel containing the box's min coordinate counts. Throws std::invalid_argument for a
  /// probability outside (0.5, 1] or a box outside the octree's key range (+-32768 voxels).
  void addBox(const geometry::AlignedBox& box, double existence_probability = 1.0);
  /// addBox() for each element, rebuilding the query index once; same preconditions.
  void addBoxes(const std::vector<ObstacleBox>& boxes);
  /// Removes every obstacle voxel the box covers (addBox()'s covering rule): the voxels become
  /// known-free (probability 0) in the octree.
  void removeBox(const geometry::AlignedBox& box);

  /// Appends every obstacle box that intersects `query` (closed sets: touching counts).
  void boxesIntersecting(const geometry::AlignedBox& query, std::vector<ObstacleBox>& out) const;
  /// Whether any obstacle box intersects `query` (closed sets).
  [[nodiscard]] bool anyIntersecting(const geometry::AlignedBox& query) const;
  /// Appends every obstacle box whose Euclidean distance to the convex hull of `shape` is
  /// <= `distance` [m] (Sec. 4.6: obstacles no more than the obstacle check distance from the
  /// swept robot). Broadphase: the shape's bounding box inflated by `distance`; narrowphase:
  /// isWithinDistance (convex_distance.hpp), so boxes up to 1e-9 * max(1, distance) m beyond
  /// `distance` may be included but none within it is missed. Throws std::invalid_argument for a
  /// negative or non-finite distance or a shape without vertices.
  void boxesNear(const geometry::ConvexPolytope& shape, double distance,
                 std::vector<ObstacleBox>& out) const;

  /// Sec. 6.4.1.1 increaseUncertainty: every obstacle's existence probability p is replaced by a
  /// sample drawn uniformly between 0.5 and p (in (0.5, p], so no obstacle disappears). The set
  /// of obstacle boxes, hence the density, is unchanged.
  void increaseUncertainty(std::mt19937_64& rng);
  /// Sec. 6.4.1.1 leakObstacles(p_leak): each obstacle present before the call, independently
  /// with probability p_leak, leaks into one of its 26 neighbouring voxels chosen uniformly; the
  /// leaked voxel becomes an obstacle with the source's existence probability (an existing
  /// obstacle there keeps the larger of the two). Originals are kept, so the density only grows,
  /// and obstacles created by this call do not leak again in it (apply it n times for L(p)^n).
  /// Throws std::invalid_argument unless 0 <= p_leak <= 1.
  void leakObstacles(double p_leak, std::mt19937_64& rng);
  /// leakObstacles() whose leaks are discarded when the leaked voxel is not inside `limits`
  /// (e.g. the workspace, so obstacles do not leak below the ground).
  void leakObstacles(double p_leak, const geometry::AlignedBox& limits, std::mt19937_64& rng);
  /// Sec. 6.4.1.1 deleteObstacles: each obstacle with existence probability p is deleted
  /// independently with its non-existence probability 1 - p (the voxel becomes known-free).
  void deleteObstacles(std::mt19937_64& rng);

  /// Leaf voxel edge length [m].
  [[nodiscard]] double resolution() const;
  /// Number of obstacle boxes (occupied leaf voxels).
  [[nodiscard]] std::size_t size() const;
  /// Whether the map holds no obstacle box.
  [[nodiscard]] bool empty() const { return size() == 0; }
  /// Smallest box containing every obstacle box; std::nullopt for an empty map.
  [[nodiscard]] std::optional<geometry::AlignedBox> bounds() const;
  /// Every obstacle box, in the deterministic index order queries append in.
  [[nodiscard]] const std::vector<ObstacleBox>& boxes() const;
  /// Calls `fn(const ObstacleBox&)` for every obstacle box in `boxes()` order.
  template <class Fn>
  void forEachBox(Fn&& fn) const {
    for (const ObstacleBox& obstacle : boxes()) {
      fn(obstacle);
    }
  }
  /// Number of leaves of the underlying octree (occupied or free, pruned nodes counted once);
  /// for diagnostics and comparison with the dissertation's leaf counts.
  [[nodiscard]] std::size_t octreeLeafCount() const;

 private:
  struct Impl;
  explicit ObstacleMap(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mrnav::map
