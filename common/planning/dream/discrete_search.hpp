#pragma once
/// Discrete search of DREAM (Sec. 6.3.3): cost-algebraic A* with re-openings over states
/// (p, Delta, t, O, D, H), actions FORWARD(s, t), ROTATE(Delta') and REACHGOAL, six
/// lexicographically ordered costs with admissible heuristics, and a time-limited best-effort
/// return.
///
/// State sets (docs/dream.md "State sets"): O and H are persistent singly linked lists in an
/// arena owned by the search (a state stores the head of its list; a child that adds nothing
/// shares its parent's head, one that adds k elements appends k nodes), so an expansion costs
/// what changed. D is stored as a contiguous run, sorted by model index, of the surviving
/// (behaviour model, position) pairs in a second arena: every time-changing action moves every
/// surviving model, so D must be rewritten by FORWARD and REACHGOAL, while ROTATE shares the
/// run. Nothing is copied per state besides its fixed-size record (position, time, costs,
/// probabilities and the list heads).

#include "core/stop_condition.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "map/obstacle_map.hpp"
#include "planning/dream/dream_config.hpp"
#include "planning/planner.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace mrnav::planning::dream {

/// The six cost terms J = (J_static, J_dynamic, J_team, J_distance, J_duration, J_rotation).
using CostVector = std::array<double, 6>;
enum CostTerm { kStatic = 0, kDynamic = 1, kTeam = 2, kDistance = 3, kDuration = 4, kRotation = 5 };

/// Lexicographic order of cost vectors (Def. 15). The three probability terms are compared at
/// a resolution of kCostResolution (rounded), so that rounding noise in products of
/// probabilities does not outrank the distance term (docs/dream.md "Comparing costs").
[[nodiscard]] bool lexicographicLess(const CostVector& a, const CostVector& b);
inline constexpr double kCostResolution = 1e-9;

/// The comparison key of lexicographicLess: the probability terms rounded to kCostResolution,
/// the others as they are. lexicographicLess(a, b) == (orderKey(a) < orderKey(b)), so a key
/// computed once per open-list entry replaces six roundings per heap comparison.
[[nodiscard]] CostVector orderKey(const CostVector& c);

/// Map from 64-bit state keys to node indices with open addressing (linear probing, capacity a
/// power of two, at most half full). It keeps its capacity across clear(), so a search that
/// reuses it allocates nothing once it has grown to the largest search so far.
class StateIndex {
 public:
  void clear();
  /// The value stored for `key`, inserting `value` when absent; `inserted` tells which.
  int& findOrInsert(std::uint64_t key, int value, bool& inserted);
  /// The value stored for `key`, or -1.
  [[nodiscard]] int find(std::uint64_t key) const;
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return slots_.size(); }

 private:
  struct Slot {
    std::uint64_t key{0};
    int value{-1};  // -1 = empty
  };
  void grow();
  [[nodiscard]] std::size_t home(std::uint64_t key) const;
  std::vector<Slot> slots_;
  std::size_t size_{0};
};

enum class Action : std::uint8_t { kStart, kForward, kRotate, kReachGoal };

/// Identity of a static obstacle: its leaf voxel key (min corner / resolution, rounded, 21 bits
/// per axis).
using ObstacleKey = std::uint64_t;
[[nodiscard]] ObstacleKey obstacleKey(const geometry::AlignedBox& box, double resolution);

/// One behaviour model of a dynamic obstacle as the search sees it.
struct BehaviorModel {
  int obstacle{0};           ///< index into SearchInput::dynamic
  int behavior{0};           ///< index into that obstacle's behaviors
  double probability{0.0};   ///< p^dyn_{j,k}
};

/// A (behaviour model, position) pair of a state's D.
struct ModelPosition {
  int model{0};  ///< index into DreamSearch::models()
  Vector3 position{Vector3::Zero()};
};

/// A state of the returned state sequence, with its sets materialised.
struct PathState {
  Vector3 p{Vector3::Zero()};
  double t{0.0};
  Action action{Action::kStart};
  CostVector cost{};
  double static_probability{0.0};   ///< p_s: probability of colliding with a static obstacle
  double dynamic_probability{0.0};  ///< p_d: upper bound of colliding with a dynamic obstacle
  std::vector<ObstacleKey> colliding;   ///< O, sorted
  std::vector<ModelPosition> surviving; ///< D, sorted by model
  std::vector<int> violated;            ///< H: indices into SearchInput::teammates, sorted
};

struct SearchInput {
  Vector3 start{Vector3::Zero()};
  /// Current velocity: the grid is rotated so that Delta = (1, 0, 0) points along it.
  Vector3 velocity{Vector3::Zero()};
  Vector3 goal{Vector3::Zero()};
  double horizon{0.0};  ///< tau' [s]
  geometry::AlignedBox shape;      ///< R0
  geometry::AlignedBox positions;  ///< FORWARD actions must end in this box (the workspace)
  const map::ObstacleMap* obstacles{nullptr};
  const std::vector<DynamicObstacle>* dynamic{nullptr};
  const std::vector<TeammateConstraint>* teammates{nullptr};
  /// The search's maximum speed gamma~_1 and FORWARD speeds, capped (cap_search_speed).
  double max_speed{5.0};
  std::vector<double> forward_speeds;
  std::vector<double> forward_durations;
  double teammate_horizon{1.0};  ///< T_team [s]
  /// Sec. 6.4.2.12, the "Constraint" strategy: a move that starts before T_team and ends
  /// beyond a DSHT plane the path did not already violate (at the start) is discarded instead
  /// of costed in J_team. When no goal path is left, the search returns the path to the
  /// expanded state closest to the goal (best effort).
  bool teammate_hard_constraints{false};
  int max_expansions{0};         ///< 0 = none
};

enum class SearchStatus {
  kOptimal,     ///< a goal state was selected for expansion: optimal under J
  kBestEffort,  ///< cut off by the stop condition or budget; best goal path so far
  kStopped,     ///< stopped before any goal state was generated
};
[[nodiscard]] const char* toString(SearchStatus s);

struct SearchResult {
  SearchStatus status{SearchStatus::kStopped};
  /// x1..xN with the ROTATE states removed (Sec. 6.3.3 end).
  std::vector<PathState> path;
  int expansions{0};
  int generated{0};
  int reopened{0};
};

/// Storage of the D runs: blocks of a fixed number of ModelPosition entries, each run
/// contiguous within one block (a run that would cross a block boundary starts the next block).
/// Unlike one vector, growth never copies the stored runs nor over-allocates by the doubling
/// factor: the memory is the entries used rounded up to a block, plus at most one longest run of
/// slack per block. It keeps its blocks across clear() for the same block size.
class RunArena {
 public:
  /// Starts a run of at most `max_length` entries; returns the index of its first entry.
  std::size_t beginRun(std::size_t max_length);
  /// Appends to the current run (at most the announced length).
  void push(const ModelPosition& entry) {
    const std::size_t block = size_ >> shift_;
    if (block == blocks_.size()) {
      addBlock();
    }
    blocks_[block][size_ & mask_] = entry;
    ++size_;
  }
  [[nodiscard]] const ModelPosition& operator[](std::size_t i) const {
    return blocks_[i >> shift_][i & mask_];
  }
  /// End index of the stored entries: the next run begins at or after it.
  [[nodiscard]] std::size_t size() const { return size_; }
  /// Drops every entry at index >= `size` (the blocks stay allocated).
  void truncate(std::size_t size) { size_ = size; }
  /// Empties the arena and sets the block size for the runs to come to the smallest power of
  /// two >= `min_block_entries` (a size change releases the blocks).
  void clear(std::size_t min_block_entries);
  [[nodiscard]] std::size_t blockCount() const { return blocks_.size(); }
  [[nodiscard]] std::size_t blockEntries() const { return mask_ + 1; }

 private:
  void addBlock();
  std::vector<std::vector<ModelPosition>> blocks_;
  unsigned shift_{0};
  std::size_t mask_{0};
  std::size_t size_{0};
};

/// The search as a reusable object: keeps its arenas between calls. Identity type, not
/// thread-safe.
class DreamSearch {
 public:
  DreamSearch();
  ~DreamSearch();
  DreamSearch(const DreamSearch&) = delete;
  DreamSearch& operator=(const DreamSearch&) = delete;

  /// Runs A* until a goal state is selected, `stop` fires or the budget is spent.
  [[nodiscard]] SearchResult search(const SearchInput& input, const core::StopCondition& stop);
  /// The behaviour models of the last search (index = ModelPosition::model).
  [[nodiscard]] const std::vector<BehaviorModel>& models() const { return models_; }
  /// Rotation R_rot of the last search: its first column is the grid's (1, 0, 0).
  [[nodiscard]] const Matrix3& rotation() const { return rotation_; }

 private:
  struct Node;
  struct ListNode {
    std::uint64_t value;
    int prev;
  };
  struct Open {
    CostVector key;  // orderKey(g + h)
    double g_distance;
    int node;
    bool goal;
  };
  struct OpenGreater {
    bool operator()(const Open& a, const Open& b) const;
  };

  void setUp(const SearchInput& input);
  int makeStart();
  /// Appends the child of `parent` reached by moving to `to` in `duration` (FORWARD or
  /// REACHGOAL); returns its index, or -1 when teammate_hard_constraints discards the move.
  /// Reads desired_, which prepareDesired(parent) must have set.
  int makeMove(int parent, const Vector3& to, double duration, Action action);
  /// desired_[i] = the movement model's desired velocity at the parent's i-th D entry: it
  /// depends on the obstacle position only, so all children of one expansion share it.
  void prepareDesired(int parent);
  /// Drops the D entries at index >= size (and the sibling run if it was among them).
  void truncateDyn(std::size_t size);
  void push(int node);
  [[nodiscard]] CostVector heuristic(const Node& n) const;
  [[nodiscard]] bool inList(int head, std::uint64_t value) const;
  [[nodiscard]] std::vector<std::uint64_t> listValues(int head) const;
  /// Static obstacles swept by R0 along a -> b (keys, probabilities) into scratch.
  void staticHits(const Vector3& a, const Vector3& b);
  [[nodiscard]] bool violates(int plane, const Vector3& p) const;
  [[nodiscard]] PathState materialise(int node) const;

  const SearchInput* input_{nullptr};
  Matrix3 rotation_{Matrix3::Identity()};
  std::vector<Vector3> directions_;  // 26 unit directions in the world frame, index = Delta
  std::vector<geometry::Hyperplane> shifted_planes_;  // teammate planes buffered by R0
  std::vector<BehaviorModel> models_;
  std::vector<Node> nodes_;
  std::vector<ListNode> lists_;
  RunArena dyn_;
  std::vector<Open> open_;
  StateIndex index_;
  double resolution_{1.0};
  // Scratch.
  std::vector<map::ObstacleBox> boxes_;
  std::vector<std::pair<ObstacleKey, double>> hits_;
  std::vector<double> mass_before_;
  std::vector<double> mass_after_;
  std::vector<Vector3> desired_;  // per D entry of the parent being expanded
  int sibling_begin_{-1};         // D run of the last kept child of this expansion, -1 = none
  int sibling_count_{0};
};

}  // namespace mrnav::planning::dream
