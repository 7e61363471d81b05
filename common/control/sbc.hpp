#pragma once
/// Safety barrier certificates for double integrators (Wang, Ames, Egerstedt, IEEE T-RO 2017;
/// dissertation ref. [121]), the short-horizon decision making module of MRNAV (Ch. 7.2.3,
/// App. C.6, Fig. 7.3): it makes the Lee controller's desired acceleration safe in a minimally
/// invasive way against teammates (cooperative, responsibility shared), static obstacles (zero
/// velocity) and dynamic obstacles (constant velocity), every shape a bounding sphere.
///
/// Robot i: p' = v, v' = u, |u|_inf <= alpha_i. For a neighbour j with dp = p_i - p_j,
/// dv = v_i - v_j, a = alpha_i + alpha_j (a = alpha_i for obstacles) and D_s = r_i + r_j + margin:
///   h_ij = sqrt(2 a (|dp| - D_s)) + dp'dv / |dp|,   required  h' >= -gamma h^3,
///   b_ij = gamma h^3 |dp| - (dv'dp)^2 / |dp|^2 + |dv|^2 + a dv'dp / sqrt(2 a (|dp| - D_s)),
///   row:  -dp'u_i <= s_ij b_ij  with s_ij = alpha_i / a for teammates, 1 for obstacles.
/// QP: minimise |u_i - u_desired|^2 s.t. every row and |u_i|_inf <= alpha_i; when it is
/// infeasible, brake: u_i = -alpha_i v_i / |v_i|.

#include "control/projection_qp.hpp"
#include "core/config.hpp"
#include "core/types.hpp"
#include "qp/qp.hpp"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace mrnav::control {

/// Parameters of the safety barrier filter (docs/control.md).
struct SbcConfig {
  /// alpha_i: the ego robot's acceleration bound per axis [m/s^2], > 0; the QP's box and the
  /// braking capability the barrier assumes (a public use with the Hummingbird takes 2).
  double max_acceleration{2.0};
  /// Lower bound on the teammates' alpha_j [m/s^2], >= 0; 0 = the ego's own alpha (homogeneous
  /// team, App. C.6).
  double teammate_max_acceleration{0.0};
  /// gamma of h' >= -gamma h^3 [s/m^2], > 0: how fast h may decay towards 0; small values are
  /// conservative (the guarantee is continuous-time, the loop discrete).
  double gamma{0.2};
  /// Added to the sum of the two bounding-sphere radii to give D_s [m], >= 0.
  double margin{0.1};
  /// Neighbours farther than this beyond D_s (|dp| - D_s) get no row [m], > 0. It must exceed
  /// the stopping distance v_close^2 / (2 a) of the fastest closing speed, or h is already
  /// negative when a neighbour comes into range (5 m covers 4.4 m/s against a static obstacle
  /// and 6.3 m/s between two teammates at alpha = 2).
  double sensing_range{5.0};
  /// QP solver: `active_set` (exact dual active set for 3 variables, projection_qp.hpp) or a
  /// qp::Backend name (mrnav_ipm, alglib_dense_ipm, ...) through the project's QP layer.
  std::string solver{"active_set"};

  template <class V>
  void visitFields(V& v) {
    v("max_acceleration", max_acceleration, "alpha_i, acceleration bound per axis [m/s^2], > 0");
    v("teammate_max_acceleration", teammate_max_acceleration,
      "lower bound on teammates' alpha_j [m/s^2], >= 0, 0 = own alpha");
    v("gamma", gamma, "barrier decay rate gamma of h' >= -gamma h^3 [s/m^2], > 0");
    v("margin", margin, "added to the sum of bounding radii to give D_s [m], >= 0");
    v("sensing_range", sensing_range, "neighbours beyond D_s + this get no row [m], > 0");
    v("solver", solver, "active_set | a qp backend name (mrnav_ipm, alglib_dense_ipm, ...)");
  }
  void validate(core::Violations& out, const std::string& path) const;
};

/// What a neighbour is to the barrier.
enum class NeighbourKind {
  kTeammate,         ///< runs the same filter: takes alpha_j / (alpha_i + alpha_j) of the row
  kStaticObstacle,   ///< no control, velocity 0
  kDynamicObstacle,  ///< no control, constant velocity
};
[[nodiscard]] const char* toString(NeighbourKind k);

/// A neighbour as a bounding sphere.
struct SbcNeighbour {
  NeighbourKind kind{NeighbourKind::kStaticObstacle};
  Vector3 position{Vector3::Zero()};  ///< sphere centre [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world; ignored for static obstacles
  double radius{0.0};                 ///< [m], >= 0
  /// Teammates only: alpha_j [m/s^2]; <= 0 uses SbcConfig's teammate bound.
  double max_acceleration{0.0};
};

/// The ego robot as a bounding sphere.
struct SbcEgo {
  Vector3 position{Vector3::Zero()};  ///< sphere centre [m], world
  Vector3 velocity{Vector3::Zero()};  ///< [m/s], world
  double radius{0.0};                 ///< [m], >= 0
};

/// h_ij, b_ij and their ingredients for one pair.
struct BarrierTerms {
  double distance{0.0};         ///< |dp| [m]
  double safety_distance{0.0};  ///< D_s [m]
  double a{0.0};                ///< alpha_i + alpha_j, or alpha_i for obstacles [m/s^2]
  double share{1.0};            ///< s_ij [-]
  double h{0.0};                ///< barrier value [m/s]
  double b{0.0};                ///< right-hand side before the share [m^2/s^2]
  /// |dp| <= D_s: h is undefined there; it is evaluated at |dp| = D_s + 1e-4 m, which forbids
  /// approaching further and lets the pair separate.
  bool inside{false};
};

/// Bounding spheres covering the box [min_corner, max_corner] (static obstacles): the box is cut
/// into equal cells along each axis, as close to cubes of its smallest edge as possible (edges
/// below `min_edge` [m] count as `min_edge`), at most `max_spheres` cells (cells grow when more
/// would be needed), and each cell gives its bounding sphere. A cube gives one sphere; a
/// 0.4 x 0.4 x 4 m pillar gives 10 of radius 0.35 m instead of one of radius 2.02 m.
[[nodiscard]] std::vector<SbcNeighbour> coveringSpheres(const Vector3& min_corner, const Vector3& max_corner,
                                                        double min_edge = 0.1, int max_spheres = 512);

/// h and b of Wang et al. for dp = p_i - p_j, dv = v_i - v_j; requires |dp| > 0.
[[nodiscard]] BarrierTerms barrierTerms(const Vector3& dp, const Vector3& dv, double a, double safety_distance,
                                        double gamma);

enum class SbcStatus {
  kUnmodified,  ///< the desired acceleration satisfies every row and the box
  kModified,    ///< the QP moved it
  kBraking,     ///< the QP is infeasible (or its solver failed): u = -alpha v / |v|
};
[[nodiscard]] const char* toString(SbcStatus s);

struct SbcResult {
  Vector3 acceleration{Vector3::Zero()};  ///< safe acceleration [m/s^2], world, |.|_inf <= alpha_i
  SbcStatus status{SbcStatus::kUnmodified};
  int rows{0};              ///< barrier rows in the QP (neighbours within sensing range)
  int active_rows{0};       ///< rows and box sides active at the solution
  int inside{0};            ///< neighbours with |dp| <= D_s (BarrierTerms::inside)
  int ignored{0};           ///< neighbours skipped: coincident centre or non-finite data
  bool solver_failed{false};  ///< braking because the solver failed, not because of infeasibility
  double min_h{std::numeric_limits<double>::infinity()};  ///< smallest h_ij of the rows [m/s]
};

/// The filter. Value type; filter() keeps no state and may run in several threads.
class SafetyBarrierFilter {
 public:
  /// Throws core::ConfigError for an invalid config.
  explicit SafetyBarrierFilter(const SbcConfig& config);

  /// The safe acceleration closest to `desired` [m/s^2]. Non-finite ego data or `desired` give
  /// braking with solver_failed set; non-finite neighbours are ignored and counted.
  [[nodiscard]] SbcResult filter(const SbcEgo& ego, const Vector3& desired,
                                 const std::vector<SbcNeighbour>& neighbours) const;

  /// The barrier rows (scaled to unit normals) filter() would use, for tests and diagnostics.
  [[nodiscard]] std::vector<HalfSpace> rows(const SbcEgo& ego, const std::vector<SbcNeighbour>& neighbours,
                                            SbcResult* counts = nullptr) const;

  [[nodiscard]] const SbcConfig& config() const { return config_; }

 private:
  SbcConfig config_;
  std::shared_ptr<const qp::Solver> solver_;  ///< null for active_set
};

}  // namespace mrnav::control
