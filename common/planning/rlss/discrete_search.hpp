#pragma once
/// Discrete planning of RLSS (Sec. 4.5.2, Alg. 2): best-effort A* on a grid aligned to the
/// robot's position with the ROTATE / FORWARD / REACHGOAL actions of Table 4.1, segment
/// extraction (Lemma 3), the prepend e0 = e1 and the duration assignment.

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "planning/rlss/collision_queries.hpp"
#include "planning/rlss/rlss_config.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace mrnav::planning::rlss {

/// The search grid: cell centres origin + step * i for integer i (Sec. 4.5.2: the robot's
/// position always coincides with a cell centre, so origin = p).
struct SearchGrid {
  Vector3 origin{Vector3::Zero()};
  double step{1.0};
  [[nodiscard]] Vector3 center(const Eigen::Vector3i& cell) const {
    return origin + step * cell.cast<double>();
  }
  /// Cell whose centre is nearest to x, floor((x - origin) / step + 1/2) per axis (floor, not
  /// round, so that indexing is consistent at negative coordinates).
  [[nodiscard]] Eigen::Vector3i cellOf(const Vector3& x) const;
};

/// Table 4.1 actions.
enum class SearchActionType {
  kRotate,     ///< change the current direction (cost 1)
  kForward,    ///< move one step along the current direction (cost |Delta|)
  kReachGoal,  ///< connect the current position to the goal (cost 1 + |pi - g| / sigma)
};
[[nodiscard]] const char* toString(SearchActionType t);

struct SearchAction {
  SearchActionType type{SearchActionType::kRotate};
  /// Direction index (directionIndex()) after the action; unused for kReachGoal.
  int direction{kZeroDirection};
};

enum class SearchStatus {
  kReachedGoal,  ///< a least-cost path to the goal was found
  kBestEffort,   ///< the goal is unreachable (or the budget was spent): path to the expanded
                 ///< state with the lowest heuristic
  kStopped,      ///< the stop condition fired
};
[[nodiscard]] const char* toString(SearchStatus s);

/// Outcome and diagnostics of best-effort A*.
struct SearchResult {
  SearchStatus status{SearchStatus::kBestEffort};
  /// Action sequence, of the form ((ROTATE)(FORWARD)+)*(REACHGOAL){0,1} (Lemma 3).
  std::vector<SearchAction> actions;
  Vector3 end{Vector3::Zero()};  ///< position the actions lead to
  double cost{0.0};              ///< path cost in Table 4.1 units
  int expansions{0};             ///< states expanded
  int cells{0};                  ///< grid cells touched
  bool budget_spent{false};      ///< max_expansions was reached before the search finished
};

/// Best-effort A* (Sec. 4.5.2). ROTATE and the FORWARD that must follow it (Lemma 3.1) are
/// expanded as one move of cost 1 + |Delta|, and REACHGOAL is validated lazily when its entry
/// is popped; both preserve the least-cost plans of Table 4.1. Identity type: keeps its tables.
class BestEffortAStar {
 public:
  BestEffortAStar() = default;
  BestEffortAStar(const BestEffortAStar&) = delete;
  BestEffortAStar& operator=(const BestEffortAStar&) = delete;

  /// Searches from `start` (direction 0) toward `goal` on the grid of step `step` aligned to
  /// `start`, with movement validity from `free_space`. Precondition: step > 0, max_expansions > 0.
  [[nodiscard]] SearchResult search(FreeSpace& free_space, const Vector3& start,
                                    const Vector3& goal, double step, int max_expansions,
                                    const core::StopCondition& stop);

 private:
  struct Cell {
    Eigen::Vector3i index{Eigen::Vector3i::Zero()};
    std::uint32_t free_mask{0};
    bool mask_known{false};
    bool goal_pushed{false};
    std::int8_t goal_valid{-1};  // -1 unknown, 0 blocked, 1 free
    std::int32_t states[27];     // state per arrival direction, -1 none
    std::int32_t neighbors[27];  // cell index per move, -1 not looked up yet
  };
  struct State {
    std::int32_t cell{0};
    std::int32_t parent{-1};
    double g{0.0};
    double h{0.0};
    std::int8_t direction{kZeroDirection};
    bool closed{false};
  };
  struct Entry {
    double f;
    double h;
    std::int32_t state;
    bool goal;  // REACHGOAL from the state's cell
  };
  std::int32_t cellIndex(const Eigen::Vector3i& index);
  void rehash(std::size_t capacity);
  void reconstruct(std::int32_t state, bool reach_goal, SearchResult& out) const;

  std::vector<Cell> cells_;
  std::vector<State> states_;
  std::vector<Entry> heap_;
  std::vector<std::uint64_t> keys_;
  std::vector<std::int32_t> slots_;
};

/// Endpoints e1..eL of the discrete segments from an action sequence (Alg. 2 line 3): each
/// (ROTATE)(FORWARD)+ run and the REACHGOAL become one segment; e1 = start. A REACHGOAL shorter
/// than kMinReachGoalLength is dropped (it would give a degenerate piece).
[[nodiscard]] Points extractSegments(const Vector3& start, const Vector3& goal, double step,
                                     const std::vector<SearchAction>& actions);
/// REACHGOAL segments shorter than this are dropped by extractSegments() [m].
inline constexpr double kMinReachGoalLength = 1e-3;

/// Splits every segment of `endpoints` longer than `max_length` (> 0) into the fewest equal
/// collinear parts no longer than it; the polyline is unchanged. No-op for max_length <= 0.
void splitLongSegments(Points& endpoints, double max_length);

/// Discrete path handed to trajectory optimisation: L + 1 endpoints and L durations.
struct DiscretePath {
  Points endpoints;               ///< e0..eL (e0 = e1 = p when prepended)
  std::vector<double> durations;  ///< T1..TL [s], all > 0
};

/// Alg. 2 lines 4-10: prepends e0 = e1 (when `prepend`), sets T1 = s and distributes
/// max(desired_duration, total length / max_speed) over the other segments in proportion to
/// their lengths. Without prepend the first real segment gets s; a path of a single point always
/// becomes one zero-length segment of duration s. Every other piece lasts at least
/// `min_piece_duration` (not in the text; 0 = no floor): a robot a few millimetres from its goal
/// would otherwise get a piece of well under 1 ms, whose QP the solver cannot converge on
/// (docs/rlss.md "Minimum piece duration"). Precondition: endpoints non-empty, speeds > 0,
/// min_piece_duration >= 0.
[[nodiscard]] DiscretePath assignDurations(const Points& endpoints, double desired_duration,
                                           double max_speed, double safety_duration, bool prepend,
                                           double min_piece_duration = 0.0);

/// Alg. 2 lines 4-10 on a route (p first): splitLongSegments() with max_segment_length, then
/// assignDurations() with config's s, prepend and min_piece_duration.
[[nodiscard]] DiscretePath timeRoute(const Points& route, double desired_duration,
                                     double max_speed, const RlssConfig& config);

/// Path hysteresis: the previous route `previous` (its first point is the old position) entered
/// from p by a free segment to the end of the old segment closest to p (the next vertex when
/// that end is nearer than `min_entry_length`: a shorter first piece would get a tiny duration),
/// every later segment still free; when its end is not g, it is left at the first vertex b at or
/// after the entry with a free segment to g, which is appended. Returns an empty polyline when
/// no such route exists. `free_space` must be reset for p.
[[nodiscard]] Points reuseRoute(FreeSpace& free_space, const Vector3& p, const Points& previous,
                                const Vector3& goal, double min_entry_length);

/// Length of a polyline [m].
[[nodiscard]] double polylineLength(const Points& points);

/// Inputs of Alg. 2 besides the free space.
struct DiscretePlanningInput {
  Vector3 goal{Vector3::Zero()};      ///< g from goal selection
  double goal_time{0.0};              ///< T': absolute time g should be reached by [s]
  Vector3 position{Vector3::Zero()};  ///< p
  double time{0.0};                   ///< current timestamp T~ [s]
  double max_speed{1.0};              ///< gamma_1 [m/s]
  /// The previous call's route (DiscretePlanningResult::route), or null / empty: no hysteresis.
  const Points* previous_route{nullptr};
  /// Path hysteresis h for this call, >= 0, 0 = off (RlssConfig::path_hysteresis, or
  /// stall_path_hysteresis while the robot is stalled).
  double hysteresis{0.0};
};

struct DiscretePlanningResult {
  SearchResult search;
  DiscretePath path;
  /// The first search spent its budget without leaving p, and `search` is the second one with
  /// max_search_expansions * stuck_search_factor.
  bool widened{false};
  /// The route the path was built from, p first, before splitting and prepend: the search's
  /// segments, or the previous route when path hysteresis kept it (`reused`).
  Points route;
  bool reused{false};
  [[nodiscard]] bool stopped() const { return search.status == SearchStatus::kStopped; }
};

/// Alg. 2: best-effort A* from p toward g in `free_space` (already reset to W \ (O u S)),
/// segment extraction, optional splitting of long segments (max_segment_length), prepend and
/// durations, with sigma, s, the budget and prepend from `config`. When the budget is spent and
/// the best state found is p itself (within sigma / 2), searches once more with the budget
/// multiplied by stuck_search_factor. When the search reaches g and `previous_route` is set,
/// path hysteresis (`input.hysteresis`, reuseRoute()) may keep the previous route.
[[nodiscard]] DiscretePlanningResult planDiscretePath(FreeSpace& free_space, BestEffortAStar& astar,
                                                      const DiscretePlanningInput& input,
                                                      const RlssConfig& config,
                                                      const core::StopCondition& stop);

}  // namespace mrnav::planning::rlss
