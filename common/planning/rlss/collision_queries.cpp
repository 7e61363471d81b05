#include "planning/rlss/collision_queries.hpp"

#include "collision/intersection.hpp"
#include "geometry/convex_polytope.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace mrnav::planning::rlss {

using geometry::AlignedBox;

bool sweptBoxIntersects(const AlignedBox& shape, const Vector3& a, const Vector3& b,
                        const AlignedBox& box) {
  return collision::segmentIntersectsBox(a, b, box.min() - shape.max(), box.max() - shape.min());
}

void mergeAdjacentBoxes(std::vector<AlignedBox>& boxes, double tolerance) {
  if (boxes.size() < 2) {
    return;
  }
  std::vector<AlignedBox> merged;
  merged.reserve(boxes.size());
  for (int axis : {2, 1, 0}) {
    const int u = (axis + 1) % 3;
    const int w = (axis + 2) % 3;
    const auto key = [axis, u, w](const AlignedBox& b) {
      return std::make_tuple(b.min()[u], b.max()[u], b.min()[w], b.max()[w], b.min()[axis],
                             b.max()[axis]);
    };
    std::sort(boxes.begin(), boxes.end(),
              [&key](const AlignedBox& x, const AlignedBox& y) { return key(x) < key(y); });
    merged.clear();
    for (const AlignedBox& b : boxes) {
      if (!merged.empty()) {
        const AlignedBox& c = merged.back();
        const bool same_section = std::abs(c.min()[u] - b.min()[u]) <= tolerance &&
                                  std::abs(c.max()[u] - b.max()[u]) <= tolerance &&
                                  std::abs(c.min()[w] - b.min()[w]) <= tolerance &&
                                  std::abs(c.max()[w] - b.max()[w]) <= tolerance;
        if (same_section && b.min()[axis] <= c.max()[axis] + tolerance) {
          merged.back() = c.merged(b);
          continue;
        }
      }
      merged.push_back(b);
    }
    boxes.swap(merged);
  }
}

Eigen::Vector3i directionVector(int index) {
  return Eigen::Vector3i(index / 9 - 1, (index / 3) % 3 - 1, index % 3 - 1);
}

AlignedBox positionBounds(const AlignedBox& workspace, const AlignedBox& shape, double margin,
                          const Vector3& anchor) {
  const AlignedBox exact = geometry::shrinkWorkspace(workspace, shape);
  Vector3 lo;
  Vector3 hi;
  for (int a = 0; a < 3; ++a) {
    double l = exact.min()[a];
    double u = exact.max()[a];
    if (u - l > 2.0 * margin) {
      l += margin;
      u -= margin;
    }
    lo[a] = std::min(l, anchor[a]);
    hi[a] = std::max(u, anchor[a]);
  }
  return AlignedBox(lo, hi);
}

void FreeSpace::reset(const map::ObstacleMap* map, const std::vector<AlignedBox>& robots,
                      const AlignedBox& shape, const AlignedBox& positions, double chunk_length) {
  if (!(chunk_length > 0.0)) {
    throw std::invalid_argument("FreeSpace::reset: chunk length must be > 0");
  }
  map_ = map;
  robots_ = robots;
  shape_ = shape;
  positions_ = positions;
  chunk_length_ = chunk_length;
  exact_tests_ = 0;
}

void FreeSpace::gather(const AlignedBox& query) {
  lo_.clear();
  hi_.clear();
  boxes_.clear();
  if (map_ != nullptr) {
    map_->boxesIntersecting(query, boxes_);
  }
  for (const map::ObstacleBox& o : boxes_) {
    lo_.push_back(o.box.min() - shape_.max());
    hi_.push_back(o.box.max() - shape_.min());
  }
  for (const AlignedBox& r : robots_) {
    if (r.intersects(query)) {
      lo_.push_back(r.min() - shape_.max());
      hi_.push_back(r.max() - shape_.min());
    }
  }
}

bool FreeSpace::hitsGathered(const Vector3& a, const Vector3& b) {
  const Vector3 seg_lo = a.cwiseMin(b);
  const Vector3 seg_hi = a.cwiseMax(b);
  for (std::size_t i = 0; i < lo_.size(); ++i) {
    if ((seg_hi.array() < lo_[i].array()).any() || (seg_lo.array() > hi_[i].array()).any()) {
      continue;
    }
    ++exact_tests_;
    if (collision::segmentIntersectsBox(a, b, lo_[i], hi_[i])) {
      return true;
    }
  }
  return false;
}

bool FreeSpace::segmentFree(const Vector3& a, const Vector3& b) {
  if (!positions_.contains(a) || !positions_.contains(b)) {
    return false;
  }
  const double length = (b - a).norm();
  const int chunks = std::max(1, static_cast<int>(std::ceil(length / chunk_length_)));
  Vector3 from = a;
  for (int k = 1; k <= chunks; ++k) {
    const Vector3 to = (k == chunks) ? b : Vector3(a + (b - a) * (static_cast<double>(k) / chunks));
    gather(AlignedBox(from.cwiseMin(to) + shape_.min(), from.cwiseMax(to) + shape_.max()));
    if (hitsGathered(from, to)) {
      return false;
    }
    from = to;
  }
  return true;
}

std::uint32_t FreeSpace::freeMoves(const Vector3& center, double step) {
  if (!positions_.contains(center)) {
    return 0U;
  }
  const Vector3 reach = Vector3::Constant(step);
  gather(AlignedBox(center - reach + shape_.min(), center + reach + shape_.max()));
  std::uint32_t mask = 0U;
  for (int d = 0; d < 27; ++d) {
    if (d == kZeroDirection) {
      continue;
    }
    const Vector3 end = center + step * directionVector(d).cast<double>();
    if (!positions_.contains(end)) {
      continue;
    }
    if (!hitsGathered(center, end)) {
      mask |= (1U << d);
    }
  }
  return mask;
}

}  // namespace mrnav::planning::rlss
