#include "planning/dream/discrete_search.hpp"

#include "collision/separating_hyperplane.hpp"
#include "planning/dream/sweep_collision.hpp"
#include "planning/rlss/collision_queries.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>

namespace mrnav::planning::dream {
namespace {

/// Resolution of the duplicate-state key: positions [m] and times [s] closer than this are the
/// same state (FORWARD sums reached in different orders differ by rounding only).
constexpr double kKeyResolution = 1e-4;
/// A teammate plane counts as violated when the buffered plane is crossed by more than this [m].
constexpr double kViolationTolerance = 1e-9;
/// Longest sub-segment of one broadphase query [m] (keeps long REACHGOAL queries small).
constexpr double kQueryChunk = 1.0;
/// Smallest block of the D arena [entries] (32 B each).
constexpr std::size_t kMinBlockEntries = 8192;

std::uint64_t stateKey(const Vector3& p, int dir, double t) {
  // FNV-style mix of the rounded coordinates; a collision would merge two states, so the key
  // table stores the full rounded tuple hash of 64 bits (collision probability ~ n^2 / 2^64).
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](long long v) {
    h ^= static_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    h *= 1099511628211ULL;
  };
  mix(std::llround(p.x() / kKeyResolution));
  mix(std::llround(p.y() / kKeyResolution));
  mix(std::llround(p.z() / kKeyResolution));
  mix(dir);
  mix(std::llround(t / kKeyResolution));
  return h;
}

double rounded(double x) { return std::nearbyint(x / kCostResolution); }

}  // namespace

struct DreamSearch::Node {
  Vector3 p{Vector3::Zero()};
  double t{0.0};
  CostVector g{};
  double not_static{1.0};   // p(not C_s(x^{1:l}))
  double not_dynamic{1.0};  // lower bound of p(not C_d(x^{1:l}))
  int parent{-1};
  int dir{0};
  int o_head{-1};
  int h_head{-1};
  int h_count{0};
  int d_begin{0};
  int d_count{0};
  Action action{Action::kStart};
  bool expanded{false};
};

CostVector orderKey(const CostVector& c) {
  CostVector key = c;
  for (std::size_t i = 0; i <= kTeam; ++i) {
    key[i] = rounded(c[i]);
  }
  return key;
}

bool lexicographicLess(const CostVector& a, const CostVector& b) {
  return orderKey(a) < orderKey(b);
}

void StateIndex::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  size_ = 0;
}

std::size_t StateIndex::home(std::uint64_t key) const {
  // The keys are FNV-style hashes already; a multiplicative mix spreads their high bits too.
  return static_cast<std::size_t>((key * 0x9e3779b97f4a7c15ULL) >> 17) & (slots_.size() - 1);
}

void StateIndex::grow() {
  std::vector<Slot> old = std::move(slots_);
  slots_.assign(old.empty() ? 1024 : 2 * old.size(), Slot{});
  for (const Slot& s : old) {
    if (s.value >= 0) {
      std::size_t i = home(s.key);
      while (slots_[i].value >= 0) {
        i = (i + 1) & (slots_.size() - 1);
      }
      slots_[i] = s;
    }
  }
}

int& StateIndex::findOrInsert(std::uint64_t key, int value, bool& inserted) {
  if (2 * (size_ + 1) > slots_.size()) {
    grow();
  }
  std::size_t i = home(key);
  while (slots_[i].value >= 0) {
    if (slots_[i].key == key) {
      inserted = false;
      return slots_[i].value;
    }
    i = (i + 1) & (slots_.size() - 1);
  }
  slots_[i] = Slot{key, value};
  ++size_;
  inserted = true;
  return slots_[i].value;
}

int StateIndex::find(std::uint64_t key) const {
  if (slots_.empty()) {
    return -1;
  }
  std::size_t i = home(key);
  while (slots_[i].value >= 0) {
    if (slots_[i].key == key) {
      return slots_[i].value;
    }
    i = (i + 1) & (slots_.size() - 1);
  }
  return -1;
}

ObstacleKey obstacleKey(const geometry::AlignedBox& box, double resolution) {
  constexpr long long kOffset = 1LL << 20;
  constexpr std::uint64_t kMask = (1ULL << 21) - 1;
  const auto axis = [&](double v) {
    return static_cast<std::uint64_t>(std::llround(v / resolution) + kOffset) & kMask;
  };
  return (axis(box.min().x()) << 42) | (axis(box.min().y()) << 21) | axis(box.min().z());
}

const char* toString(SearchStatus s) {
  switch (s) {
    case SearchStatus::kOptimal:
      return "optimal";
    case SearchStatus::kBestEffort:
      return "best_effort";
    case SearchStatus::kStopped:
      return "stopped";
  }
  return "unknown";
}

std::size_t RunArena::beginRun(std::size_t max_length) {
  const std::size_t offset = size_ & mask_;
  if (offset != 0 && offset + max_length > mask_ + 1) {
    size_ += mask_ + 1 - offset;  // the run would cross the boundary: next block
  }
  return size_;
}

void RunArena::addBlock() {
  blocks_.emplace_back();
  blocks_.back().resize(mask_ + 1);
}

void RunArena::clear(std::size_t min_block_entries) {
  unsigned shift = 0;
  while ((std::size_t{1} << shift) < min_block_entries) {
    ++shift;
  }
  if (shift != shift_ || blocks_.empty()) {
    blocks_.clear();
    shift_ = shift;
    mask_ = (std::size_t{1} << shift) - 1;
  }
  size_ = 0;
}

DreamSearch::DreamSearch() = default;
DreamSearch::~DreamSearch() = default;

bool DreamSearch::OpenGreater::operator()(const Open& a, const Open& b) const {
  // std heap is a max-heap: "greater" sinks. Lower f first (lexicographicLess, through the
  // precomputed orderKey); on ties goal states first, then the deeper state (larger travelled
  // distance).
  if (a.key < b.key) {
    return false;
  }
  if (b.key < a.key) {
    return true;
  }
  if (a.goal != b.goal) {
    return b.goal;
  }
  return a.g_distance < b.g_distance;
}

void DreamSearch::setUp(const SearchInput& input) {
  input_ = &input;
  nodes_.clear();
  lists_.clear();
  open_.clear();
  index_.clear();
  resolution_ = input.obstacles != nullptr ? input.obstacles->resolution() : 1.0;

  // R_rot: first column along the velocity (towards the goal at rest, docs/dream.md).
  Vector3 x = input.velocity;
  if (x.norm() < 1e-6) {
    x = input.goal - input.start;
  }
  x = x.norm() < 1e-6 ? Vector3::UnitX() : Vector3(x.normalized());
  const Vector3 helper = std::abs(x.z()) < 0.9 ? Vector3::UnitZ() : Vector3::UnitY();
  const Vector3 y = helper.cross(x).normalized();
  const Vector3 z = x.cross(y);
  rotation_.col(0) = x;
  rotation_.col(1) = y;
  rotation_.col(2) = z;
  directions_.clear();
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx == 0 && dy == 0 && dz == 0) {
          continue;
        }
        directions_.push_back(rotation_ * Vector3(dx, dy, dz).normalized());
      }
    }
  }

  shifted_planes_.clear();
  if (input.teammates != nullptr) {
    for (const TeammateConstraint& c : *input.teammates) {
      shifted_planes_.push_back(collision::shiftByShape(c.plane, input.shape));
    }
  }

  models_.clear();
  std::size_t obstacle_count = 0;
  if (input.dynamic != nullptr) {
    obstacle_count = input.dynamic->size();
    for (std::size_t j = 0; j < input.dynamic->size(); ++j) {
      const DynamicObstacle& o = (*input.dynamic)[j];
      for (std::size_t k = 0; k < o.behaviors.size(); ++k) {
        models_.push_back(BehaviorModel{static_cast<int>(j), static_cast<int>(k),
                                        o.behaviors[k].probability});
      }
    }
  }
  mass_before_.assign(obstacle_count, 0.0);
  mass_after_.assign(obstacle_count, 0.0);
  dyn_.clear(std::max(kMinBlockEntries, 8 * models_.size()));
}

bool DreamSearch::inList(int head, std::uint64_t value) const {
  for (int i = head; i >= 0; i = lists_[static_cast<std::size_t>(i)].prev) {
    if (lists_[static_cast<std::size_t>(i)].value == value) {
      return true;
    }
  }
  return false;
}

std::vector<std::uint64_t> DreamSearch::listValues(int head) const {
  std::vector<std::uint64_t> values;
  for (int i = head; i >= 0; i = lists_[static_cast<std::size_t>(i)].prev) {
    values.push_back(lists_[static_cast<std::size_t>(i)].value);
  }
  std::sort(values.begin(), values.end());
  return values;
}

void DreamSearch::staticHits(const Vector3& a, const Vector3& b) {
  hits_.clear();
  if (input_->obstacles == nullptr) {
    return;
  }
  const double length = (b - a).norm();
  const int chunks = std::max(1, static_cast<int>(std::ceil(length / kQueryChunk)));
  for (int c = 0; c < chunks; ++c) {
    const Vector3 c0 = a + (b - a) * (static_cast<double>(c) / chunks);
    const Vector3 c1 = a + (b - a) * (static_cast<double>(c + 1) / chunks);
    boxes_.clear();
    input_->obstacles->boxesIntersecting(sweepBounds(input_->shape, c0, c1), boxes_);
    for (const map::ObstacleBox& o : boxes_) {
      if (rlss::sweptBoxIntersects(input_->shape, c0, c1, o.box)) {
        hits_.emplace_back(obstacleKey(o.box, resolution_), o.existence_probability);
      }
    }
  }
  if (chunks > 1) {
    std::sort(hits_.begin(), hits_.end());
    hits_.erase(std::unique(hits_.begin(), hits_.end(),
                            [](const auto& x, const auto& y) { return x.first == y.first; }),
                hits_.end());
  }
}

bool DreamSearch::violates(int plane, const Vector3& p) const {
  return shifted_planes_[static_cast<std::size_t>(plane)].signedDistance(p) > kViolationTolerance;
}

int DreamSearch::makeStart() {
  Node n;
  n.p = input_->start;
  n.dir = static_cast<int>(std::find(directions_.begin(), directions_.end(), rotation_.col(0)) -
                           directions_.begin());
  // x1.O: obstacles intersecting R(p).
  staticHits(n.p, n.p);
  for (const auto& [key, probability] : hits_) {
    lists_.push_back(ListNode{key, n.o_head});
    n.o_head = static_cast<int>(lists_.size()) - 1;
    n.not_static *= 1.0 - probability;
  }
  // x1.D: the models of the obstacles that do not collide initially.
  n.d_begin = static_cast<int>(dyn_.beginRun(models_.size()));
  if (input_->dynamic != nullptr) {
    for (std::size_t j = 0; j < input_->dynamic->size(); ++j) {
      const DynamicObstacle& o = (*input_->dynamic)[j];
      const bool collides = sweepsIntersect(input_->shape, n.p, n.p, o.shape, o.position, o.position);
      double mass = 0.0;
      for (std::size_t m = 0; m < models_.size(); ++m) {
        if (models_[m].obstacle != static_cast<int>(j)) {
          continue;
        }
        mass += models_[m].probability;
        if (!collides) {
          dyn_.push(ModelPosition{static_cast<int>(m), o.position});
        }
      }
      if (collides) {
        n.not_dynamic *= std::max(0.0, 1.0 - mass);
      }
    }
  }
  n.d_count = static_cast<int>(dyn_.size()) - n.d_begin;
  // x1.H: planes violated at p.
  for (int i = 0; i < static_cast<int>(shifted_planes_.size()); ++i) {
    if (violates(i, n.p)) {
      lists_.push_back(ListNode{static_cast<std::uint64_t>(i), n.h_head});
      n.h_head = static_cast<int>(lists_.size()) - 1;
      ++n.h_count;
    }
  }
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

int DreamSearch::makeMove(int parent_index, const Vector3& to, double duration, Action action) {
  const Node parent = nodes_[static_cast<std::size_t>(parent_index)];
  const std::size_t lists_mark = lists_.size();
  const std::size_t dyn_begin = dyn_.size();
  Node n = parent;
  n.parent = parent_index;
  n.p = to;
  n.t = parent.t + duration;
  n.action = action;
  n.expanded = false;
  const Vector3& from = parent.p;

  // O+ and the conditional p(not C_s(x^{l-1:l}) | not C_s(x^{1:l-1})) (Sec. 6.3.3.1).
  staticHits(from, to);
  for (const auto& [key, probability] : hits_) {
    if (!inList(parent.o_head, key)) {
      lists_.push_back(ListNode{key, n.o_head});
      n.o_head = static_cast<int>(lists_.size()) - 1;
      n.not_static *= 1.0 - probability;
    }
  }

  // D: advance every surviving model by its movement and interaction models and keep those
  // whose sweep misses the robot's sweep (Sec. 6.3.3.2).
  const Vector3 velocity = (to - from) / duration;
  const std::size_t dyn_mark = dyn_.size();
  n.d_begin = static_cast<int>(dyn_.beginRun(static_cast<std::size_t>(parent.d_count)));
  int current_obstacle = -1;
  const auto closeGroup = [&]() {
    if (current_obstacle >= 0) {
      const auto j = static_cast<std::size_t>(current_obstacle);
      if (mass_before_[j] > 0.0) {
        n.not_dynamic *= mass_after_[j] / mass_before_[j];
      }
      mass_before_[j] = 0.0;
      mass_after_[j] = 0.0;
    }
  };
  for (int i = 0; i < parent.d_count; ++i) {
    const ModelPosition entry = dyn_[static_cast<std::size_t>(parent.d_begin + i)];
    const BehaviorModel& model = models_[static_cast<std::size_t>(entry.model)];
    if (model.obstacle != current_obstacle) {
      closeGroup();
      current_obstacle = model.obstacle;
    }
    const DynamicObstacle& o = (*input_->dynamic)[static_cast<std::size_t>(model.obstacle)];
    const BehaviorHypothesis& b = o.behaviors[static_cast<std::size_t>(model.behavior)];
    const Vector3& desired = desired_[static_cast<std::size_t>(i)];
    const Vector3 v = b.interaction->velocity(entry.position, desired, from, velocity);
    const Vector3 end = entry.position + v * duration;
    const auto j = static_cast<std::size_t>(model.obstacle);
    mass_before_[j] += model.probability;
    if (!sweepsIntersect(input_->shape, from, to, o.shape, entry.position, end)) {
      mass_after_[j] += model.probability;
      dyn_.push(ModelPosition{entry.model, end});
    }
  }
  closeGroup();
  n.d_count = static_cast<int>(dyn_.size()) - n.d_begin;
  // Siblings often reach the same D (the interaction models see the robot's position, which
  // siblings share, and equal durations move the models alike): share an equal earlier run.
  if (sibling_begin_ >= 0 && sibling_count_ == n.d_count) {
    bool same = true;
    for (int i = 0; same && i < n.d_count; ++i) {
      const ModelPosition& x = dyn_[static_cast<std::size_t>(sibling_begin_ + i)];
      const ModelPosition& y = dyn_[static_cast<std::size_t>(n.d_begin + i)];
      same = x.model == y.model && x.position == y.position;
    }
    if (same) {
      dyn_.truncate(dyn_mark);
      n.d_begin = sibling_begin_;
    }
  }
  if (n.d_begin != sibling_begin_) {
    sibling_begin_ = n.d_begin;
    sibling_count_ = n.d_count;
  }

  // H+: planes violated at x+.p (the half-spaces are convex, so the segment violates a plane
  // only if an end does).
  for (int i = 0; i < static_cast<int>(shifted_planes_.size()); ++i) {
    if (violates(i, to) && !inList(parent.h_head, static_cast<std::uint64_t>(i))) {
      lists_.push_back(ListNode{static_cast<std::uint64_t>(i), n.h_head});
      n.h_head = static_cast<int>(lists_.size()) - 1;
      ++n.h_count;
    }
  }

  if (input_->teammate_hard_constraints && n.h_count > parent.h_count &&
      parent.t < input_->teammate_horizon) {
    lists_.resize(lists_mark);  // the Constraint strategy: the move is not a state
    truncateDyn(dyn_begin);
    return -1;
  }

  // Costs: integrals of the linear interpolations Ps, Pd and Pc (cut off at T_team).
  const double ps0 = 1.0 - parent.not_static;
  const double ps1 = 1.0 - n.not_static;
  const double pd0 = 1.0 - parent.not_dynamic;
  const double pd1 = 1.0 - n.not_dynamic;
  n.g[kStatic] += 0.5 * (ps0 + ps1) * duration;
  n.g[kDynamic] += 0.5 * (pd0 + pd1) * duration;
  const double cut = input_->teammate_horizon;
  if (parent.t < cut) {
    const double end_t = std::min(n.t, cut);
    const double c0 = parent.h_count;
    const double c_end = c0 + (n.h_count - c0) * (end_t - parent.t) / duration;
    n.g[kTeam] += 0.5 * (c0 + c_end) * (end_t - parent.t);
  }
  n.g[kDistance] += (to - from).norm();
  n.g[kDuration] += duration;
  nodes_.push_back(n);
  return static_cast<int>(nodes_.size()) - 1;
}

void DreamSearch::prepareDesired(int parent_index) {
  const Node& parent = nodes_[static_cast<std::size_t>(parent_index)];
  sibling_begin_ = -1;
  desired_.resize(static_cast<std::size_t>(parent.d_count));
  for (int i = 0; i < parent.d_count; ++i) {
    const ModelPosition& entry = dyn_[static_cast<std::size_t>(parent.d_begin + i)];
    const BehaviorModel& model = models_[static_cast<std::size_t>(entry.model)];
    const DynamicObstacle& o = (*input_->dynamic)[static_cast<std::size_t>(model.obstacle)];
    desired_[static_cast<std::size_t>(i)] =
        o.behaviors[static_cast<std::size_t>(model.behavior)].movement->desiredVelocity(entry.position);
  }
}

void DreamSearch::truncateDyn(std::size_t size) {
  dyn_.truncate(size);
  if (sibling_begin_ >= 0 && static_cast<std::size_t>(sibling_begin_) >= size) {
    sibling_begin_ = -1;  // the run to share is gone
  }
}

CostVector DreamSearch::heuristic(const Node& n) const {
  CostVector h{};
  h[kDistance] = (n.p - input_->goal).norm();
  h[kDuration] = std::max(input_->horizon - n.t, h[kDistance] / input_->max_speed);
  if (n.action == Action::kReachGoal) {
    h[kDuration] = 0.0;  // a goal state (x.t >= tau' and x.p = g)
    h[kDistance] = 0.0;
  }
  h[kStatic] = (1.0 - n.not_static) * h[kDuration];
  h[kDynamic] = (1.0 - n.not_dynamic) * h[kDuration];
  h[kTeam] = n.h_count * std::max(0.0, std::min(h[kDuration], input_->teammate_horizon - n.t));
  h[kRotation] = 0.0;
  return h;
}

void DreamSearch::push(int node) {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  const CostVector h = heuristic(n);
  Open o;
  for (std::size_t i = 0; i < 6; ++i) {
    o.key[i] = n.g[i] + h[i];
  }
  o.key = orderKey(o.key);
  o.g_distance = n.g[kDistance];
  o.node = node;
  o.goal = n.action == Action::kReachGoal;
  open_.push_back(o);
  std::push_heap(open_.begin(), open_.end(), OpenGreater{});
}

PathState DreamSearch::materialise(int node) const {
  const Node& n = nodes_[static_cast<std::size_t>(node)];
  PathState s;
  s.p = n.p;
  s.t = n.t;
  s.action = n.action;
  s.cost = n.g;
  s.static_probability = 1.0 - n.not_static;
  s.dynamic_probability = 1.0 - n.not_dynamic;
  s.colliding = listValues(n.o_head);
  s.surviving.reserve(static_cast<std::size_t>(n.d_count));
  for (int i = 0; i < n.d_count; ++i) {
    s.surviving.push_back(dyn_[static_cast<std::size_t>(n.d_begin + i)]);
  }
  for (std::uint64_t v : listValues(n.h_head)) {
    s.violated.push_back(static_cast<int>(v));
  }
  return s;
}

SearchResult DreamSearch::search(const SearchInput& input, const core::StopCondition& stop) {
  setUp(input);
  SearchResult result;
  const int start = makeStart();
  bool inserted = false;
  index_.findOrInsert(stateKey(nodes_[0].p, nodes_[0].dir, 0.0), start, inserted);
  push(start);
  int best_goal = -1;
  int goal_found = -1;
  int closest = -1;  // teammate_hard_constraints: the expanded state closest to the goal
  double closest_distance = std::numeric_limits<double>::infinity();

  const auto insert = [&](int child, std::size_t lists_mark, std::size_t dyn_mark) {
    if (child < 0) {
      return;  // discarded by makeMove (teammate_hard_constraints)
    }
    const Node& c = nodes_[static_cast<std::size_t>(child)];
    const std::uint64_t key = stateKey(c.p, c.dir, c.t);
    bool fresh = false;
    int& stored = index_.findOrInsert(key, child, fresh);
    if (!fresh) {
      const Node& existing = nodes_[static_cast<std::size_t>(stored)];
      if (!lexicographicLess(c.g, existing.g)) {
        nodes_.pop_back();  // dominated duplicate: rewind the arenas
        lists_.resize(lists_mark);
        truncateDyn(dyn_mark);
        return;
      }
      if (existing.expanded) {
        ++result.reopened;
      }
      stored = child;
    }
    ++result.generated;
    push(child);
  };

  while (!open_.empty()) {
    if ((input.max_expansions > 0 && result.expansions >= input.max_expansions) ||
        ((result.expansions & 7) == 0 && stop.stopRequested())) {
      break;
    }
    std::pop_heap(open_.begin(), open_.end(), OpenGreater{});
    const Open top = open_.back();
    open_.pop_back();
    if (top.goal) {
      goal_found = top.node;
      break;
    }
    const Node n = nodes_[static_cast<std::size_t>(top.node)];
    if (index_.find(stateKey(n.p, n.dir, n.t)) != top.node) {
      continue;  // superseded by a re-opening
    }
    nodes_[static_cast<std::size_t>(top.node)].expanded = true;
    ++result.expansions;
    if (input.teammate_hard_constraints && n.action != Action::kRotate &&
        (n.p - input.goal).norm() < closest_distance) {
      closest = top.node;
      closest_distance = (n.p - input.goal).norm();
    }

    // A ROTATE state differs from its parent only by Delta and one more rotation, so its
    // REACHGOAL and ROTATE successors are dominated by the parent's own (same state, lower
    // J_rotation) and are not generated; only its FORWARD successors are new.
    const bool rotated = n.action == Action::kRotate;
    prepareDesired(top.node);
    // REACHGOAL: duration max(tau' - x.t, |g - x.p| / gamma~_1).
    const double distance = (input.goal - n.p).norm();
    const double duration = std::max(input.horizon - n.t, distance / input.max_speed);
    if (!rotated && duration > 1e-9) {
      const std::size_t dyn_mark = dyn_.size();
      const int child = makeMove(top.node, input.goal, duration, Action::kReachGoal);
      if (child >= 0) {
        ++result.generated;
        push(child);
        Node& c = nodes_[static_cast<std::size_t>(child)];
        if (best_goal < 0 || lexicographicLess(c.g, nodes_[static_cast<std::size_t>(best_goal)].g)) {
          best_goal = child;
        } else if (lexicographicLess(nodes_[static_cast<std::size_t>(best_goal)].g, c.g)) {
          // A goal state is never expanded, and one costlier than the best goal so far can be
          // neither returned (best effort) nor selected (its f = g sorts after the best's), so
          // its D is never read: release it.
          truncateDyn(dyn_mark);
          c.d_begin = static_cast<int>(dyn_mark);
          c.d_count = 0;
        }
      }
    }
    // FORWARD(s, t) along x.Delta.
    const Vector3 direction = directions_[static_cast<std::size_t>(n.dir)];
    for (std::size_t i = 0; i < input.forward_speeds.size(); ++i) {
      const double t = input.forward_durations[i];
      const Vector3 to = n.p + direction * (input.forward_speeds[i] * t);
      if (!input.positions.contains(to)) {
        continue;
      }
      const std::size_t lists_mark = lists_.size();
      const std::size_t dyn_mark = dyn_.size();
      insert(makeMove(top.node, to, t, Action::kForward), lists_mark, dyn_mark);
    }
    // ROTATE(Delta') for every other direction.
    for (int d = 0; d < static_cast<int>(directions_.size()); ++d) {
      if (rotated) {
        break;
      }
      if (d == n.dir) {
        continue;
      }
      Node r = n;
      r.parent = top.node;
      r.dir = d;
      r.action = Action::kRotate;
      r.expanded = false;
      r.g[kRotation] += 1.0;
      nodes_.push_back(r);
      insert(static_cast<int>(nodes_.size()) - 1, lists_.size(), dyn_.size());
    }
  }

  int chosen = goal_found;
  if (goal_found >= 0) {
    result.status = SearchStatus::kOptimal;
  } else if (best_goal >= 0) {
    chosen = best_goal;
    result.status = SearchStatus::kBestEffort;
  } else if (closest > 0) {
    // The Constraint strategy when every path to the goal crosses a DSHT plane: the path to the
    // expanded state closest to the goal, inside the planes (the robot waits there for the
    // planes to move).
    chosen = closest;
    result.status = SearchStatus::kBestEffort;
  } else {
    result.status = SearchStatus::kStopped;
    return result;
  }
  std::vector<int> chain;
  for (int i = chosen; i >= 0; i = nodes_[static_cast<std::size_t>(i)].parent) {
    chain.push_back(i);
  }
  std::reverse(chain.begin(), chain.end());
  for (int i : chain) {
    if (nodes_[static_cast<std::size_t>(i)].action != Action::kRotate) {
      result.path.push_back(materialise(i));
    }
  }
  return result;
}

}  // namespace mrnav::planning::dream
