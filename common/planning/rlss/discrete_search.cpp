#include "planning/rlss/discrete_search.hpp"

#include "core/demand.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace mrnav::planning::rlss {

namespace {

constexpr std::int64_t kKeyOffset = std::int64_t{1} << 20;
constexpr std::size_t kInitialCapacity = 1024;
constexpr int kStopPollPeriod = 64;

std::uint64_t packKey(const Eigen::Vector3i& c) {
  const auto part = [](int v) {
    return static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kKeyOffset) & 0x1FFFFFULL;
  };
  return (part(c.x()) << 42) | (part(c.y()) << 21) | part(c.z());
}

std::uint64_t mix(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

const std::array<double, 27>& directionNorms() {
  static const std::array<double, 27> norms = [] {
    std::array<double, 27> n{};
    for (int d = 0; d < 27; ++d) {
      n[static_cast<std::size_t>(d)] = directionVector(d).cast<double>().norm();
    }
    return n;
  }();
  return norms;
}

/// Max-heap order on "priority": lower f first, then lower h (goal entries have h = 0), then the
/// older state, so that the search is deterministic.
struct EntryLess {
  template <class E>
  bool operator()(const E& a, const E& b) const {
    if (a.f != b.f) {
      return a.f > b.f;
    }
    if (a.h != b.h) {
      return a.h > b.h;
    }
    if (a.goal != b.goal) {
      return !a.goal;
    }
    return a.state > b.state;
  }
};

}  // namespace

Eigen::Vector3i SearchGrid::cellOf(const Vector3& x) const {
  const Vector3 u = (x - origin) / step;
  return Eigen::Vector3i(static_cast<int>(std::floor(u.x() + 0.5)),
                         static_cast<int>(std::floor(u.y() + 0.5)),
                         static_cast<int>(std::floor(u.z() + 0.5)));
}

const char* toString(SearchActionType t) {
  switch (t) {
    case SearchActionType::kRotate:
      return "ROTATE";
    case SearchActionType::kForward:
      return "FORWARD";
    case SearchActionType::kReachGoal:
      return "REACHGOAL";
  }
  return "unknown";
}

const char* toString(SearchStatus s) {
  switch (s) {
    case SearchStatus::kReachedGoal:
      return "reached_goal";
    case SearchStatus::kBestEffort:
      return "best_effort";
    case SearchStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

void BestEffortAStar::rehash(std::size_t capacity) {
  keys_.assign(capacity, 0);
  slots_.assign(capacity, -1);
  const std::size_t mask = capacity - 1;
  for (std::size_t c = 0; c < cells_.size(); ++c) {
    const std::uint64_t key = packKey(cells_[c].index);
    std::size_t slot = mix(key) & mask;
    while (slots_[slot] >= 0) {
      slot = (slot + 1) & mask;
    }
    keys_[slot] = key;
    slots_[slot] = static_cast<std::int32_t>(c);
  }
}

std::int32_t BestEffortAStar::cellIndex(const Eigen::Vector3i& index) {
  if ((cells_.size() + 1) * 2 > slots_.size()) {
    rehash(std::max(kInitialCapacity, slots_.size() * 2));
  }
  const std::uint64_t key = packKey(index);
  const std::size_t mask = slots_.size() - 1;
  std::size_t slot = mix(key) & mask;
  while (slots_[slot] >= 0) {
    if (keys_[slot] == key) {
      return slots_[slot];
    }
    slot = (slot + 1) & mask;
  }
  Cell cell;
  cell.index = index;
  std::fill(std::begin(cell.states), std::end(cell.states), -1);
  std::fill(std::begin(cell.neighbors), std::end(cell.neighbors), -1);
  cells_.push_back(cell);
  keys_[slot] = key;
  slots_[slot] = static_cast<std::int32_t>(cells_.size() - 1);
  return slots_[slot];
}

void BestEffortAStar::reconstruct(std::int32_t state, bool reach_goal, SearchResult& out) const {
  std::vector<std::int32_t> chain;
  for (std::int32_t s = state; s >= 0; s = states_[static_cast<std::size_t>(s)].parent) {
    chain.push_back(s);
  }
  std::reverse(chain.begin(), chain.end());
  out.actions.clear();
  int current = kZeroDirection;
  for (std::size_t k = 1; k < chain.size(); ++k) {
    const int d = states_[static_cast<std::size_t>(chain[k])].direction;
    if (d != current) {
      out.actions.push_back({SearchActionType::kRotate, d});
      current = d;
    }
    out.actions.push_back({SearchActionType::kForward, d});
  }
  if (reach_goal) {
    out.actions.push_back({SearchActionType::kReachGoal, current});
  }
}

SearchResult BestEffortAStar::search(FreeSpace& free_space, const Vector3& start,
                                     const Vector3& goal, double step, int max_expansions,
                                     const core::StopCondition& stop) {
  MRNAV_DEMAND(step > 0.0 && max_expansions > 0,
               "BestEffortAStar::search: step and budget must be > 0");
  SearchResult result;
  result.end = start;
  cells_.clear();
  states_.clear();
  heap_.clear();
  if (slots_.empty()) {
    rehash(kInitialCapacity);
  } else {
    std::fill(slots_.begin(), slots_.end(), -1);
  }
  if ((goal - start).norm() <= kMinReachGoalLength) {
    result.status = SearchStatus::kReachedGoal;
    result.end = goal;
    return result;
  }

  const SearchGrid grid{start, step};
  const auto& norms = directionNorms();
  const auto heuristic = [&](const Eigen::Vector3i& cell) {
    return (grid.center(cell) - goal).norm() / step;
  };

  const std::int32_t start_cell = cellIndex(Eigen::Vector3i::Zero());
  State s0;
  s0.cell = start_cell;
  s0.h = heuristic(Eigen::Vector3i::Zero());
  states_.push_back(s0);
  cells_[static_cast<std::size_t>(start_cell)].states[kZeroDirection] = 0;
  heap_.push_back({s0.h, s0.h, 0, false});

  std::int32_t best = 0;
  const EntryLess less;
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), less);
    const Entry entry = heap_.back();
    heap_.pop_back();
    const auto si = static_cast<std::size_t>(entry.state);
    if (entry.goal) {
      Cell& cell = cells_[static_cast<std::size_t>(states_[si].cell)];
      if (cell.goal_valid < 0) {
        cell.goal_valid = free_space.segmentFree(grid.center(cell.index), goal) ? 1 : 0;
      }
      if (cell.goal_valid == 1) {
        result.status = SearchStatus::kReachedGoal;
        result.cost = entry.f;
        result.end = goal;
        result.cells = static_cast<int>(cells_.size());
        reconstruct(entry.state, true, result);
        return result;
      }
      continue;
    }
    if (states_[si].closed) {
      continue;
    }
    if (result.expansions >= max_expansions) {
      result.budget_spent = true;
      break;
    }
    if (result.expansions % kStopPollPeriod == 0 && stop.stopRequested()) {
      result.status = SearchStatus::kStopped;
      result.cells = static_cast<int>(cells_.size());
      return result;
    }
    states_[si].closed = true;
    ++result.expansions;
    const State state = states_[si];
    const State& best_state = states_[static_cast<std::size_t>(best)];
    if (state.h < best_state.h || (state.h == best_state.h && state.g < best_state.g)) {
      best = entry.state;
    }

    const auto ci = static_cast<std::size_t>(state.cell);
    if (!cells_[ci].mask_known) {
      cells_[ci].free_mask = free_space.freeMoves(grid.center(cells_[ci].index), step);
      cells_[ci].mask_known = true;
    }
    if (!cells_[ci].goal_pushed) {
      // The first expansion of a cell has the least g of all its states (they share h), so
      // REACHGOAL is only worth trying from it.
      cells_[ci].goal_pushed = true;
      heap_.push_back({state.g + 1.0 + state.h, 0.0, entry.state, true});
      std::push_heap(heap_.begin(), heap_.end(), less);
    }
    const std::uint32_t mask = cells_[ci].free_mask;
    const Eigen::Vector3i here = cells_[ci].index;
    for (int d = 0; d < 27; ++d) {
      if ((mask & (1U << d)) == 0U) {
        continue;
      }
      const double cost = norms[static_cast<std::size_t>(d)] + (d == state.direction ? 0.0 : 1.0);
      const double g = state.g + cost;
      const Eigen::Vector3i next = here + directionVector(d);
      std::int32_t nc = cells_[ci].neighbors[d];
      if (nc < 0) {
        nc = cellIndex(next);
        cells_[ci].neighbors[d] = nc;
      }
      std::int32_t& slot = cells_[static_cast<std::size_t>(nc)].states[d];
      if (slot >= 0) {
        State& existing = states_[static_cast<std::size_t>(slot)];
        if (existing.closed || g >= existing.g) {
          continue;
        }
        existing.g = g;
        existing.parent = entry.state;
        heap_.push_back({g + existing.h, existing.h, slot, false});
      } else {
        State s;
        s.cell = nc;
        s.parent = entry.state;
        s.g = g;
        s.h = heuristic(next);
        s.direction = static_cast<std::int8_t>(d);
        states_.push_back(s);
        slot = static_cast<std::int32_t>(states_.size() - 1);
        heap_.push_back({g + s.h, s.h, slot, false});
      }
      std::push_heap(heap_.begin(), heap_.end(), less);
    }
  }

  result.status = SearchStatus::kBestEffort;
  const State& b = states_[static_cast<std::size_t>(best)];
  result.cost = b.g;
  result.end = grid.center(cells_[static_cast<std::size_t>(b.cell)].index);
  result.cells = static_cast<int>(cells_.size());
  reconstruct(best, false, result);
  return result;
}

Points extractSegments(const Vector3& start, const Vector3& goal, double step,
                       const std::vector<SearchAction>& actions) {
  Points endpoints{start};
  Vector3 position = start;
  int direction = kZeroDirection;
  bool in_run = false;
  for (const SearchAction& a : actions) {
    switch (a.type) {
      case SearchActionType::kRotate:
        if (in_run) {
          endpoints.push_back(position);
          in_run = false;
        }
        direction = a.direction;
        break;
      case SearchActionType::kForward:
        MRNAV_DEMAND(direction != kZeroDirection, "extractSegments: FORWARD with zero direction");
        position += step * directionVector(direction).cast<double>();
        in_run = true;
        break;
      case SearchActionType::kReachGoal:
        if (in_run) {
          endpoints.push_back(position);
          in_run = false;
        }
        if ((goal - position).norm() > kMinReachGoalLength) {
          endpoints.push_back(goal);
          position = goal;
        }
        break;
    }
  }
  if (in_run) {
    endpoints.push_back(position);
  }
  return endpoints;
}

void splitLongSegments(Points& endpoints, double max_length) {
  if (!(max_length > 0.0) || endpoints.size() < 2) {
    return;
  }
  Points out;
  out.reserve(endpoints.size());
  out.push_back(endpoints.front());
  for (std::size_t i = 1; i < endpoints.size(); ++i) {
    const Vector3 a = endpoints[i - 1];
    const Vector3 b = endpoints[i];
    const int parts = std::max(1, static_cast<int>(std::ceil((b - a).norm() / max_length - 1e-9)));
    for (int k = 1; k < parts; ++k) {
      out.push_back(a + (b - a) * (static_cast<double>(k) / parts));
    }
    out.push_back(b);
  }
  endpoints.swap(out);
}

DiscretePath assignDurations(const Points& endpoints, double desired_duration, double max_speed,
                             double safety_duration, bool prepend, double min_piece_duration) {
  MRNAV_DEMAND(!endpoints.empty() && max_speed > 0.0 && safety_duration > 0.0 &&
                   min_piece_duration >= 0.0,
               "assignDurations: needs endpoints, positive speed and safety duration and a "
               "non-negative minimum piece duration");
  DiscretePath path;
  path.endpoints.reserve(endpoints.size() + 1);
  if (prepend || endpoints.size() == 1) {
    path.endpoints.push_back(endpoints.front());
  }
  path.endpoints.insert(path.endpoints.end(), endpoints.begin(), endpoints.end());
  const std::size_t segments = path.endpoints.size() - 1;
  double total = 0.0;
  for (std::size_t i = 1; i <= segments; ++i) {
    total += (path.endpoints[i] - path.endpoints[i - 1]).norm();
  }
  const double duration = std::max(desired_duration, total / max_speed);
  path.durations.assign(segments, safety_duration);
  for (std::size_t i = 2; i <= segments; ++i) {
    const double length = (path.endpoints[i] - path.endpoints[i - 1]).norm();
    if (length > 0.0 && total > 0.0 && duration > 0.0) {
      path.durations[i - 1] = std::max(min_piece_duration, duration * length / total);
    }
  }
  return path;
}

double polylineLength(const Points& points) {
  double total = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) {
    total += (points[i] - points[i - 1]).norm();
  }
  return total;
}

Points reuseRoute(FreeSpace& free_space, const Vector3& p, const Points& previous,
                  const Vector3& goal, double min_entry_length) {
  const std::size_t n = previous.size();
  if (n < 2) {
    return {};
  }
  // rest[j]: length from previous[j] to its end when every segment after j is still free.
  std::vector<double> rest(n, -1.0);
  rest[n - 1] = 0.0;
  for (std::size_t j = n - 1; j-- > 1;) {
    if (!free_space.segmentFree(previous[j], previous[j + 1])) {
      break;
    }
    rest[j] = rest[j + 1] + (previous[j + 1] - previous[j]).norm();
  }
  // Entry: the end of the old segment closest to p (where the robot is along the route), or
  // the next vertex when that end is nearer than min_entry_length. No shortcut beyond it: a
  // shortcut hugs obstacles, and a zero-clearance sweep makes a degenerate QP.
  std::size_t entry = 0;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k < n; ++k) {
    const Vector3 a = previous[k - 1];
    const Vector3 d = previous[k] - a;
    const double squared = d.squaredNorm();
    const double u = squared > 0.0 ? std::clamp((p - a).dot(d) / squared, 0.0, 1.0) : 0.0;
    const double distance = (a + u * d - p).norm();
    if (distance < closest) {
      closest = distance;
      entry = k;
    }
  }
  if ((previous[entry] - p).norm() < min_entry_length) {
    ++entry;
  }
  if (entry >= n || rest[entry] < 0.0 || !free_space.segmentFree(p, previous[entry])) {
    return {};
  }
  // Exit: when the goal moved (progress reference), leave the old route at its first vertex
  // from which the new goal is in free sight, so the route does not grow by a short segment
  // per call.
  std::size_t exit = n - 1;
  const bool moved = (previous.back() - goal).norm() > kMinReachGoalLength;
  if (moved) {
    exit = n;
    for (std::size_t b = entry; b < n; ++b) {
      if (free_space.segmentFree(previous[b], goal)) {
        exit = b;
        break;
      }
    }
    if (exit == n) {
      return {};
    }
  }
  Points route{p};
  for (std::size_t j = entry; j <= exit; ++j) {
    if ((previous[j] - route.back()).norm() > kMinReachGoalLength) {
      route.push_back(previous[j]);
    }
  }
  if (moved && (goal - route.back()).norm() > kMinReachGoalLength) {
    route.push_back(goal);
  }
  return route;
}

DiscretePlanningResult planDiscretePath(FreeSpace& free_space, BestEffortAStar& astar,
                                        const DiscretePlanningInput& input,
                                        const RlssConfig& config, const core::StopCondition& stop) {
  DiscretePlanningResult out;
  out.search = astar.search(free_space, input.position, input.goal, config.search_step,
                            config.max_search_expansions, stop);
  // The budget ran out and the best state found is where the robot already is: a pocket whose
  // way out is longer than the budget reaches. Search once more with a larger budget.
  if (out.search.budget_spent && out.search.status == SearchStatus::kBestEffort &&
      config.stuck_search_factor > 1 &&
      (out.search.end - input.position).norm() < 0.5 * config.search_step) {
    const long long budget =
        static_cast<long long>(config.max_search_expansions) * config.stuck_search_factor;
    out.search = astar.search(free_space, input.position, input.goal, config.search_step,
                              static_cast<int>(std::min<long long>(budget, 1'000'000'000LL)),
                              stop);
    out.widened = true;
  }
  if (out.stopped()) {
    return out;
  }
  out.route = extractSegments(input.position, input.goal, config.search_step, out.search.actions);
  if (input.hysteresis > 0.0 && input.previous_route != nullptr &&
      out.search.status == SearchStatus::kReachedGoal) {
    Points kept = reuseRoute(free_space, input.position, *input.previous_route, input.goal,
                             0.5 * config.search_step);
    if (kept.size() >= 2 &&
        polylineLength(kept) <= (1.0 + input.hysteresis) * polylineLength(out.route)) {
      out.route = std::move(kept);
      out.reused = true;
    }
  }
  out.path = timeRoute(out.route, input.goal_time - input.time, input.max_speed, config);
  return out;
}

DiscretePath timeRoute(const Points& route, double desired_duration, double max_speed,
                       const RlssConfig& config) {
  Points endpoints = route;
  splitLongSegments(endpoints, config.max_segment_length);
  return assignDurations(endpoints, desired_duration, max_speed, config.safety_duration,
                         config.prepend, config.min_piece_duration);
}

}  // namespace mrnav::planning::rlss
