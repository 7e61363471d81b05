// Property test of the DSHT bookkeeping (Sec. 5.5.3): random asynchronous schedules of 2-4 robots
// (random planning start times and durations, plan failures, exponential message delays,
// Bernoulli drops, re-orderings and duplicates) replayed over one HyperplaneTrajectories per
// robot; after every event the pairwise shared-hyperplane invariant is checked exactly. A failing
// schedule is shrunk by delta debugging over its event list and printed.

#include "planning/dsht/hyperplane_trajectories.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace mrnav::planning::dsht {
namespace {

using geometry::AlignedBox;
using geometry::Hyperplane;

enum class Kind { kFrame, kPlanStart, kPlanEnd, kDeliver };

const char* kindName(Kind kind) {
  switch (kind) {
    case Kind::kFrame:
      return "frame";
    case Kind::kPlanStart:
      return "plan_start";
    case Kind::kPlanEnd:
      return "plan_end";
    case Kind::kDeliver:
      return "deliver";
  }
  return "?";
}

struct Event {
  Kind kind{Kind::kFrame};
  double time{0.0};
  int id{0};        // unique within the schedule
  int robot{0};     // kPlanStart/kPlanEnd: the planner; kDeliver: the receiver
  int from{0};      // kDeliver: the sender
  int frame{0};     // kFrame: frame index
  int plan_end{0};  // kDeliver: id of the kPlanEnd whose success signal this delivers
  bool success{false};
};

// Ways of breaking the protocol on purpose, to show that the checker detects unsafe bookkeeping.
enum class Mutation {
  kNone,
  kStampPlanEnd,   // broadcast the first frame at or after the plan's end, not its information
  kBoundTooSmall,  // give the library a U below what the schedule honours
};

struct Schedule {
  std::uint64_t seed{0};
  std::vector<RobotId> ids;
  DshtConfig config;
  std::vector<std::vector<Vector3>> positions;  // [frame][robot]
  std::vector<Event> events;
  double end_time{0.0};
  bool bound_contract{false};  // U > 0: replays that break the bound are not counterexamples
  Mutation mutation{Mutation::kNone};
};

enum class Verdict { kPass, kFail, kInvalid };

struct Outcome {
  Verdict verdict{Verdict::kPass};
  std::string what;
  double needed_bound{0.0};  // max over robots and instants of t - (stamp of executing plan)
};

// Exact identity of a plane as operator== sees it (-0.0 and 0.0 compare equal, so both map to
// the bits of +0.0), led by a hash so that sorting and merging mostly compare one word.
struct Key {
  std::uint64_t hash{0};
  std::array<std::uint64_t, 4> bits{};
  friend bool operator<(const Key& a, const Key& b) {
    return a.hash != b.hash ? a.hash < b.hash : a.bits < b.bits;
  }
  friend bool operator==(const Key& a, const Key& b) {
    return a.hash == b.hash && a.bits == b.bits;
  }
};

Key keyOf(const Hyperplane& plane) {
  const double values[4] = {plane.normal().x() + 0.0, plane.normal().y() + 0.0,
                            plane.normal().z() + 0.0, plane.offset() + 0.0};
  Key key;
  std::memcpy(key.bits.data(), values, sizeof(values));
  std::uint64_t h = 0x9e3779b97f4a7c15ULL;
  for (const std::uint64_t word : key.bits) {
    h = (h ^ word) * 0x100000001b3ULL;
    h ^= h >> 29;
  }
  key.hash = h;
  return key;
}

// Per teammate (by robot index): the sorted keys of the planes and of their negations.
struct PlaneSets {
  std::vector<std::vector<Key>> planes;
  std::vector<std::vector<Key>> negated;
};

// Robot ids are below kMaxId; index_of maps an id to its robot index.
constexpr std::uint32_t kMaxId = 40;
using IndexOf = std::array<int, kMaxId>;

void index(const std::vector<TeammatePlane>& constraints, const IndexOf& index_of, std::size_t n,
           PlaneSets& sets) {
  sets.planes.resize(n);
  sets.negated.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    sets.planes[k].clear();
    sets.negated[k].clear();
  }
  for (const TeammatePlane& c : constraints) {
    const auto k = static_cast<std::size_t>(index_of[c.teammate.value]);
    sets.planes[k].push_back(keyOf(c.plane));
    sets.negated[k].push_back(keyOf(c.plane.flipped()));
  }
  for (std::size_t k = 0; k < n; ++k) {
    std::sort(sets.planes[k].begin(), sets.planes[k].end());
    std::sort(sets.negated[k].begin(), sets.negated[k].end());
  }
}

// True when some plane of robot a's set against robot b is exactly the negation of a plane of
// robot b's set against robot a (a, b robot indices).
bool shareAPlane(const PlaneSets& sa, std::size_t b, const PlaneSets& sb, std::size_t a) {
  const std::vector<Key>& x = sa.negated[b];
  const std::vector<Key>& y = sb.planes[a];
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < x.size() && j < y.size()) {
    if (x[i] == y[j]) {
      return true;
    }
    if (x[i] < y[j]) {
      ++i;
    } else {
      ++j;
    }
  }
  return false;
}

AlignedBox shapeAt(const Vector3& p) {
  return AlignedBox::fromCenterSize(p, Vector3::Constant(0.3));
}

std::string describe(const Schedule& s, const std::vector<Event>& events) {
  std::ostringstream out;
  out << "seed " << s.seed << ", robots";
  for (const RobotId id : s.ids) {
    out << ' ' << id.value;
  }
  out << ", rate " << s.config.detection_rate << " Hz, capacity " << s.config.capacity_per_teammate
      << ", U " << s.config.max_success_interval << " s, omega " << toString(s.config.separator)
      << ", " << events.size() << " events:\n";
  for (const Event& e : events) {
    out << "  t=" << e.time << " " << kindName(e.kind) << " #" << e.id;
    switch (e.kind) {
      case Kind::kFrame:
        out << " frame " << e.frame;
        break;
      case Kind::kPlanStart:
        out << " robot " << s.ids[static_cast<std::size_t>(e.robot)].value;
        break;
      case Kind::kPlanEnd:
        out << " robot " << s.ids[static_cast<std::size_t>(e.robot)].value
            << (e.success ? " success" : " failure");
        break;
      case Kind::kDeliver:
        out << " signal of #" << e.plan_end << " from "
            << s.ids[static_cast<std::size_t>(e.from)].value << " to "
            << s.ids[static_cast<std::size_t>(e.robot)].value;
        break;
    }
    out << '\n';
  }
  return out.str();
}

// Replays `events` of `s` and checks after every event, for every pair (i, j):
//  (1) the plans i and j execute are constrained by a shared hyperplane (collision avoidance);
//  (2) the plan i executes shares a hyperplane with j's active set whenever j may plan;
//  (3) the active sets of i and j share a hyperplane whenever both may plan.
Outcome replay(const Schedule& s, const std::vector<Event>& events) {
  const auto n = static_cast<int>(s.ids.size());
  const auto un = static_cast<std::size_t>(n);
  std::vector<HyperplaneTrajectories> robots;
  robots.reserve(un);
  for (const RobotId id : s.ids) {
    robots.emplace_back(id, s.config, 0.0);
  }
  struct Plan {
    std::vector<TeammatePlane> constraints;
    double stamp{0.0};
  };
  std::vector<std::optional<Plan>> planning(un);
  IndexOf index_of{};
  for (std::size_t i = 0; i < un; ++i) {
    index_of[s.ids[i].value] = static_cast<int>(i);
  }
  std::vector<PlaneSets> in_force(un);
  std::vector<bool> has_in_force(un, false);  // false before frame 0 is sensed
  std::vector<double> executing_stamp(un, 0.0);
  std::map<int, double> broadcast;  // plan_end id -> stamp
  std::vector<ActiveSet> active(un);
  std::vector<PlaneSets> active_sets(un);
  std::vector<bool> has_active(un, false);
  bool started = false;  // navigation starts with frame 0; before it nothing is constrained
  Outcome outcome;
  const double bound = s.config.max_success_interval;

  const auto contractHolds = [&](double t) {
    for (std::size_t i = 0; i < un; ++i) {
      outcome.needed_bound = std::max(outcome.needed_bound, t - executing_stamp[i]);
      if (s.bound_contract && t - executing_stamp[i] > bound) {
        return false;
      }
    }
    return true;
  };

  for (const Event& e : events) {
    if (!contractHolds(e.time)) {
      outcome.verdict = Verdict::kInvalid;
      return outcome;
    }
    const auto r = static_cast<std::size_t>(e.robot);
    switch (e.kind) {
      case Kind::kFrame: {
        const std::vector<Vector3>& p = s.positions[static_cast<std::size_t>(e.frame)];
        for (std::size_t i = 0; i < un; ++i) {
          for (std::size_t j = 0; j < un; ++j) {
            if (i != j) {
              robots[i].addSample(e.time, s.ids[j], shapeAt(p[i]), shapeAt(p[j]));
            }
          }
        }
        if (e.frame == 0) {
          started = true;
          // Every robot is stationary at its start until its first plan, constrained by H(0).
          for (std::size_t i = 0; i < un; ++i) {
            const ActiveSet initial = robots[i].activeSet(e.time);
            if (initial.ready()) {
              index(initial.constraints, index_of, un, in_force[i]);
              has_in_force[i] = true;
            }
          }
        }
        break;
      }
      case Kind::kPlanStart: {
        if (planning[r]) {
          break;
        }
        ActiveSet set = robots[r].activeSet(e.time);
        if (set.ready()) {
          planning[r] = Plan{std::move(set.constraints), set.information_time};
        }
        break;
      }
      case Kind::kPlanEnd: {
        if (!planning[r]) {
          break;
        }
        if (e.success) {
          const OwnSuccess own = robots[r].onOwnPlanSuccess(planning[r]->stamp, e.time);
          if (!own.accepted) {
            outcome.verdict = Verdict::kFail;
            outcome.what = "own success with stamp " + std::to_string(planning[r]->stamp) +
                           " rejected at event #" + std::to_string(e.id);
            return outcome;
          }
          index(planning[r]->constraints, index_of, un, in_force[r]);
          has_in_force[r] = true;
          executing_stamp[r] = planning[r]->stamp;
          double stamp = own.signal.stamp;
          if (s.mutation == Mutation::kStampPlanEnd) {
            stamp = std::ceil(e.time * s.config.detection_rate) / s.config.detection_rate;
          }
          broadcast[e.id] = stamp;
        }
        planning[r].reset();
        break;
      }
      case Kind::kDeliver: {
        const auto it = broadcast.find(e.plan_end);
        if (it != broadcast.end()) {
          robots[r].onSuccessSignal(
              SuccessSignal{s.ids[static_cast<std::size_t>(e.from)], it->second});
        }
        break;
      }
    }
    if (!started) {
      continue;
    }
    for (std::size_t i = 0; i < un; ++i) {
      robots[i].activeSet(e.time, active[i]);
      has_active[i] = active[i].ready();
      if (has_active[i]) {
        index(active[i].constraints, index_of, un, active_sets[i]);
      }
    }
    for (std::size_t i = 0; i < un; ++i) {
      for (std::size_t j = 0; j < un; ++j) {
        if (i == j) {
          continue;
        }
        const RobotId a = s.ids[i];
        const RobotId b = s.ids[j];
        std::string broken;
        if (i < j && has_in_force[i] && has_in_force[j] &&
            !shareAPlane(in_force[i], j, in_force[j], i)) {
          broken = "(1) executing plans share no hyperplane";
        } else if (has_in_force[i] && has_active[j] &&
                   !shareAPlane(in_force[i], j, active_sets[j], i)) {
          broken = "(2) executing plan of the first and active set of the second share none";
        } else if (i < j && has_active[i] && has_active[j] &&
                   !shareAPlane(active_sets[i], j, active_sets[j], i)) {
          broken = "(3) active sets share no hyperplane";
        }
        if (!broken.empty()) {
          outcome.verdict = Verdict::kFail;
          outcome.what = broken + " for robots " + std::to_string(a.value) + ", " +
                         std::to_string(b.value) + " after event #" + std::to_string(e.id) +
                         " (t=" + std::to_string(e.time) + ")";
          return outcome;
        }
      }
    }
  }
  if (!contractHolds(s.end_time)) {
    outcome.verdict = Verdict::kInvalid;
  }
  return outcome;
}

// Delta debugging (ddmin) over the event list: a smallest sub-list (1-minimal) that still fails.
std::vector<Event> shrink(const Schedule& s, std::vector<Event> events) {
  std::size_t chunks = 2;
  while (events.size() >= 2) {
    const std::size_t size = (events.size() + chunks - 1) / chunks;
    bool reduced = false;
    for (std::size_t c = 0; c * size < events.size() && !reduced; ++c) {
      const auto first = events.begin() + static_cast<std::ptrdiff_t>(c * size);
      const auto last =
          events.begin() + static_cast<std::ptrdiff_t>(std::min(events.size(), (c + 1) * size));
      std::vector<Event> subset(first, last);
      std::vector<Event> complement(events.begin(), first);
      complement.insert(complement.end(), last, events.end());
      if (replay(s, subset).verdict == Verdict::kFail) {
        events = std::move(subset);
        chunks = 2;
        reduced = true;
      } else if (replay(s, complement).verdict == Verdict::kFail) {
        events = std::move(complement);
        chunks = std::max<std::size_t>(chunks - 1, 2);
        reduced = true;
      }
    }
    if (!reduced) {
      if (chunks >= events.size()) {
        break;
      }
      chunks = std::min(events.size(), 2 * chunks);
    }
  }
  return events;
}

Schedule generate(std::uint64_t seed, Mutation mutation) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Schedule s;
  s.seed = seed;
  s.mutation = mutation;
  const int n = 2 + static_cast<int>(rng() % 3);
  while (static_cast<int>(s.ids.size()) < n) {
    const RobotId id{static_cast<std::uint32_t>(rng() % kMaxId)};
    if (std::find(s.ids.begin(), s.ids.end(), id) == s.ids.end()) {
      s.ids.push_back(id);
    }
  }
  const double roll = unit(rng);
  s.config.detection_rate = roll < 0.7 ? 30.0 : (roll < 0.85 ? 10.0 : 60.0);
  s.config.separator = unit(rng) < 0.5 ? SeparatorKind::kVoronoi : SeparatorKind::kSvm;
  s.config.capacity_per_teammate = unit(rng) < 0.3 ? 2 + static_cast<int>(rng() % 7) : 900;
  s.bound_contract =
      mutation == Mutation::kBoundTooSmall ||
      (mutation == Mutation::kNone && s.config.capacity_per_teammate == 900 && unit(rng) < 0.3);
  s.end_time = uniform(0.2, 0.7);
  const int frames = static_cast<int>(std::floor(s.end_time * s.config.detection_rate));

  std::normal_distribution<double> step(0.0, 0.03);
  std::vector<Vector3> p(static_cast<std::size_t>(n));
  std::vector<bool> moving(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    p[static_cast<std::size_t>(i)] = Vector3(uniform(0, 3), uniform(0, 3), uniform(0, 3));
    moving[static_cast<std::size_t>(i)] = unit(rng) < 0.8;  // stationary robots merge runs
  }
  int next_id = 0;
  const auto push = [&](Kind kind, double time, int robot) -> Event& {
    Event e;
    e.kind = kind;
    e.time = time;
    e.robot = robot;
    e.id = next_id++;
    s.events.push_back(e);
    return s.events.back();
  };
  for (int k = 0; k <= frames; ++k) {
    for (int i = 0; i < n; ++i) {
      if (moving[static_cast<std::size_t>(i)] && k > 0) {
        p[static_cast<std::size_t>(i)] += Vector3(step(rng), step(rng), step(rng));
      }
    }
    s.positions.push_back(p);
    push(Kind::kFrame, k / s.config.detection_rate, 0).frame = k;
  }

  const double mean_delay = unit(rng) < 0.2 ? 0.0 : uniform(0.0, 0.4);
  const double drop = unit(rng) < 0.3 ? 0.0 : uniform(0.0, 0.9);
  std::exponential_distribution<double> delay(mean_delay > 0.0 ? 1.0 / mean_delay : 1.0);
  for (int i = 0; i < n; ++i) {
    const double success_rate = uniform(0.3, 1.0);
    double t = uniform(0.0, 0.1);
    while (t < s.end_time) {
      if (unit(rng) < 0.2) {  // start exactly on a frame instant
        t = std::ceil(t * s.config.detection_rate) / s.config.detection_rate;
      }
      push(Kind::kPlanStart, t, i);
      const double end = t + uniform(0.005, 0.2);
      if (end > s.end_time) {
        break;
      }
      const bool success = unit(rng) < success_rate;
      Event& finish = push(Kind::kPlanEnd, end, i);  // only valid until the next push
      finish.success = success;
      const int finish_id = finish.id;
      if (success) {
        for (int j = 0; j < n; ++j) {
          if (j == i) {
            continue;
          }
          const int copies = unit(rng) < 0.05 ? 2 : 1;  // occasional duplicate
          for (int c = 0; c < copies; ++c) {
            if (unit(rng) < drop) {
              continue;
            }
            const double arrival = end + (mean_delay > 0.0 ? delay(rng) : 0.0);
            if (arrival > s.end_time) {
              continue;
            }
            Event& deliver = push(Kind::kDeliver, arrival, j);
            deliver.from = i;
            deliver.plan_end = finish_id;
          }
        }
      }
      t = end + uniform(0.0, 0.15);
    }
  }
  std::stable_sort(s.events.begin(), s.events.end(),
                   [](const Event& a, const Event& b) { return a.time < b.time; });

  if (s.bound_contract) {
    // U is what the schedule honours: the largest age of an executing plan's stamp (the replay
    // without U has the same stamps, since a large capacity never holds).
    Schedule probe = s;
    probe.bound_contract = false;
    probe.mutation = Mutation::kNone;
    const double needed = replay(probe, probe.events).needed_bound;
    double bound = needed;
    if (mutation == Mutation::kBoundTooSmall) {
      bound = 0.5 * needed;
      s.bound_contract = false;  // the schedule breaks this U on purpose
    }
    s.config.max_success_interval = std::max(bound, 1e-3);
    s.config.capacity_per_teammate = std::max(
        900,
        static_cast<int>(std::ceil(s.config.max_success_interval * s.config.detection_rate)) + 2);
  }
  return s;
}

struct Sweep {
  int failures{0};
  int invalid{0};
  std::string first_report;
  std::size_t first_size{0};
  std::size_t shrunk_size{0};
};

Sweep sweep(std::uint64_t first_seed, int count, Mutation mutation, bool stop_at_first) {
  Sweep result;
  for (int c = 0; c < count; ++c) {
    const Schedule s = generate(first_seed + static_cast<std::uint64_t>(c), mutation);
    const Outcome o = replay(s, s.events);
    if (o.verdict == Verdict::kInvalid) {
      ++result.invalid;
      continue;
    }
    if (o.verdict != Verdict::kFail) {
      continue;
    }
    ++result.failures;
    if (result.failures == 1) {
      const std::vector<Event> minimal = shrink(s, s.events);
      result.first_size = s.events.size();
      result.shrunk_size = minimal.size();
      result.first_report = replay(s, minimal).what + "\nminimal schedule (" +
                            std::to_string(minimal.size()) + " of " +
                            std::to_string(s.events.size()) + " events), " + describe(s, minimal);
    }
    if (stop_at_first) {
      break;
    }
  }
  return result;
}

TEST(DshtProperty, PairsShareAHyperplaneUnderRandomAsynchronousSchedules) {
  constexpr int kSchedules = 100000;
  const Sweep result = sweep(1, kSchedules, Mutation::kNone, false);
  EXPECT_EQ(result.failures, 0) << result.first_report;
  EXPECT_EQ(result.invalid, 0);  // U schedules honour their U by construction
}

// The checker is not vacuous: broadcasting the plan's end instead of its information time lets a
// teammate discard the only shared hyperplane, and the sweep finds and shrinks such a schedule.
TEST(DshtProperty, CheckerFindsAndShrinksWrongStamps) {
  const Sweep result = sweep(1, 5000, Mutation::kStampPlanEnd, true);
  ASSERT_EQ(result.failures, 1);
  EXPECT_LT(result.shrunk_size, result.first_size);
  EXPECT_LE(result.shrunk_size, 12U) << result.first_report;
  std::cout << "counterexample found: " << result.first_report;
}

// U is only safe when every robot honours it (Sec. 5.5.3): with half the U the schedule honours,
// T~ - U discards hyperplanes a teammate still executes against.
TEST(DshtProperty, CheckerFindsSchedulesThatBreakU) {
  const Sweep result = sweep(1, 5000, Mutation::kBoundTooSmall, true);
  ASSERT_EQ(result.failures, 1);
  std::cout << "counterexample found: " << result.first_report;
}

}  // namespace
}  // namespace mrnav::planning::dsht
