#include "search/grid_path.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <queue>
#include <unordered_map>
#include <vector>

#include "map/obstacle_map.hpp"

namespace mrnav::search {
namespace {

using geometry::AlignedBox;

/// Integer grid coordinates relative to the start.
struct Cell {
  std::int64_t i{0};
  std::int64_t j{0};
  std::int64_t k{0};
};

/// Closed slab test: does the segment a -> b meet the box [lo, hi]?
bool segmentMeetsBox(const Vector3& a, const Vector3& b, const Vector3& lo, const Vector3& hi) {
  double t_enter = 0.0;
  double t_exit = 1.0;
  for (int axis = 0; axis < 3; ++axis) {
    const double d = b[axis] - a[axis];
    if (d == 0.0) {
      if (a[axis] < lo[axis] || a[axis] > hi[axis]) {
        return false;
      }
      continue;
    }
    double ta = (lo[axis] - a[axis]) / d;
    double tb = (hi[axis] - a[axis]) / d;
    if (ta > tb) {
      std::swap(ta, tb);
    }
    t_enter = std::max(t_enter, ta);
    t_exit = std::min(t_exit, tb);
    if (t_enter > t_exit) {
      return false;
    }
  }
  return true;
}

/// The robot shape R0 swept along a -> b meets obstacle O exactly when the segment meets the
/// Minkowski sum O + (-R0) = [O.min - R0.max, O.max - R0.min] (App. A, Lemma 5 for boxes).
class SweepChecker {
 public:
  SweepChecker(const map::ObstacleMap& obstacles, const AlignedBox& shape)
      : obstacles_(obstacles), shape_(shape) {}

  /// Loads the obstacles near `center` that any sweep of length <= reach per axis can meet.
  void gather(const Vector3& center, double reach) {
    const AlignedBox region(center + shape_.min() - Vector3::Constant(reach),
                            center + shape_.max() + Vector3::Constant(reach));
    found_.clear();
    obstacles_.boxesIntersecting(region, found_);
    expanded_lo_.clear();
    expanded_hi_.clear();
    for (const map::ObstacleBox& o : found_) {
      expanded_lo_.push_back(o.box.min() - shape_.max());
      expanded_hi_.push_back(o.box.max() - shape_.min());
    }
  }

  /// True when the sweep a -> b is free of the gathered obstacles.
  [[nodiscard]] bool free(const Vector3& a, const Vector3& b) const {
    for (std::size_t n = 0; n < expanded_lo_.size(); ++n) {
      if (segmentMeetsBox(a, b, expanded_lo_[n], expanded_hi_[n])) {
        return false;
      }
    }
    return true;
  }

 private:
  const map::ObstacleMap& obstacles_;
  AlignedBox shape_;
  std::vector<map::ObstacleBox> found_;
  Points expanded_lo_;
  Points expanded_hi_;
};

struct Entry {
  double f{0.0};
  double g{0.0};
  std::int64_t key{0};
};

/// Min-heap on f; ties prefer the deeper node (larger g), then the smaller key, so that the
/// expansion order (and hence the returned path) is fully deterministic.
struct EntryAfter {
  bool operator()(const Entry& a, const Entry& b) const {
    if (a.f != b.f) {
      return a.f > b.f;
    }
    if (a.g != b.g) {
      return a.g < b.g;
    }
    return a.key > b.key;
  }
};

struct NodeRecord {
  double g{0.0};
  std::int64_t parent{-1};
  bool closed{false};
};

}  // namespace

bool sweepFree(const map::ObstacleMap& obstacles, const AlignedBox& shape, const Vector3& a,
               const Vector3& b) {
  const AlignedBox region = shape.translated(a).merged(shape.translated(b));
  std::vector<map::ObstacleBox> found;
  obstacles.boxesIntersecting(region, found);
  for (const map::ObstacleBox& o : found) {
    if (segmentMeetsBox(a, b, o.box.min() - shape.max(), o.box.max() - shape.min())) {
      return false;
    }
  }
  return true;
}

std::optional<Points> shortestGridPath(const map::ObstacleMap& obstacles,
                                       const GridPathQuery& query,
                                       const core::StopCondition& stop) {
  if (!(query.step > 0.0) || !std::isfinite(query.step) || !query.start.allFinite() ||
      !query.goal.allFinite()) {
    return std::nullopt;
  }
  // Positions p with R0 + p inside the workspace.
  const Vector3 free_lo = query.workspace.min() - query.shape.min();
  const Vector3 free_hi = query.workspace.max() - query.shape.max();
  if ((free_lo.array() > free_hi.array()).any()) {
    return std::nullopt;
  }
  auto inside = [&](const Vector3& p) {
    return (p.array() >= free_lo.array()).all() && (p.array() <= free_hi.array()).all();
  };
  if (!inside(query.start) || !inside(query.goal)) {
    return std::nullopt;
  }

  SweepChecker checker(obstacles, query.shape);
  checker.gather(query.start, 0.0);
  if (!checker.free(query.start, query.start)) {
    return std::nullopt;
  }
  checker.gather(query.goal, 0.0);
  if (!checker.free(query.goal, query.goal)) {
    return std::nullopt;
  }

  const double step = query.step;
  constexpr double kSlack = 1e-9;
  std::array<std::int64_t, 3> lo{};
  std::array<std::int64_t, 3> count{};
  for (int axis = 0; axis < 3; ++axis) {
    const auto a = static_cast<std::size_t>(axis);
    lo[a] =
        static_cast<std::int64_t>(std::ceil((free_lo[axis] - query.start[axis]) / step - kSlack));
    const auto hi =
        static_cast<std::int64_t>(std::floor((free_hi[axis] - query.start[axis]) / step + kSlack));
    count[a] = hi - lo[a] + 1;
  }
  auto keyOf = [&](const Cell& c) {
    return ((c.i - lo[0]) * count[1] + (c.j - lo[1])) * count[2] + (c.k - lo[2]);
  };
  auto cellOf = [&](std::int64_t key) {
    Cell c;
    c.k = key % count[2] + lo[2];
    key /= count[2];
    c.j = key % count[1] + lo[1];
    c.i = key / count[1] + lo[0];
    return c;
  };
  auto inGrid = [&](const Cell& c) {
    return c.i >= lo[0] && c.i < lo[0] + count[0] && c.j >= lo[1] && c.j < lo[1] + count[1] &&
           c.k >= lo[2] && c.k < lo[2] + count[2];
  };
  auto positionOf = [&](const Cell& c) {
    return Vector3(query.start.x() + step * static_cast<double>(c.i),
                   query.start.y() + step * static_cast<double>(c.j),
                   query.start.z() + step * static_cast<double>(c.k));
  };
  const std::int64_t goal_key = -2;  // pseudo-node: the exact goal position

  std::unordered_map<std::int64_t, NodeRecord> nodes;
  std::priority_queue<Entry, std::vector<Entry>, EntryAfter> open;
  const std::int64_t start_key = keyOf(Cell{});
  nodes[start_key] = NodeRecord{0.0, -1, false};
  open.push(Entry{(query.goal - query.start).norm(), 0.0, start_key});
  NodeRecord goal_record{std::numeric_limits<double>::infinity(), -1, false};

  std::size_t expansions = 0;
  while (!open.empty()) {
    if ((++expansions & 255U) == 0U && stop.stopRequested()) {
      return std::nullopt;
    }
    const Entry top = open.top();
    open.pop();
    if (top.key == goal_key) {
      Points reversed;
      reversed.push_back(query.goal);
      for (std::int64_t k = goal_record.parent; k != -1; k = nodes.at(k).parent) {
        reversed.push_back(positionOf(cellOf(k)));
      }
      Points path(reversed.rbegin(), reversed.rend());
      if (path.size() >= 2 && path[path.size() - 2] == query.goal) {
        path.pop_back();
      }
      return path;
    }
    NodeRecord& record = nodes.at(top.key);
    if (record.closed || top.g > record.g) {
      continue;
    }
    record.closed = true;
    const double g = record.g;
    const Cell cell = cellOf(top.key);
    const Vector3 p = positionOf(cell);
    checker.gather(p, step);

    if (((query.goal - p).cwiseAbs().array() <= step).all() && checker.free(p, query.goal)) {
      const double g_goal = g + (query.goal - p).norm();
      if (g_goal < goal_record.g) {
        goal_record.g = g_goal;
        goal_record.parent = top.key;
        open.push(Entry{g_goal, g_goal, goal_key});
      }
    }
    for (int di = -1; di <= 1; ++di) {
      for (int dj = -1; dj <= 1; ++dj) {
        for (int dk = -1; dk <= 1; ++dk) {
          if (di == 0 && dj == 0 && dk == 0) {
            continue;
          }
          const Cell next{cell.i + di, cell.j + dj, cell.k + dk};
          if (!inGrid(next)) {
            continue;
          }
          const std::int64_t key = keyOf(next);
          auto it = nodes.find(key);
          if (it != nodes.end() && it->second.closed) {
            continue;
          }
          const double edge = step * std::sqrt(static_cast<double>(di * di + dj * dj + dk * dk));
          const double g_next = g + edge;
          if (it != nodes.end() && g_next >= it->second.g) {
            continue;
          }
          const Vector3 q = positionOf(next);
          if (!checker.free(p, q)) {
            continue;
          }
          nodes[key] = NodeRecord{g_next, top.key, false};
          open.push(Entry{g_next + (query.goal - q).norm(), g_next, key});
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace mrnav::search
