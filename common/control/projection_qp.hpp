#pragma once
/// Exact solver for the safety barrier QP: the Euclidean projection of a point of R^3 onto a
/// polyhedron, minimise 0.5 |x - target|^2 s.t. a_k'x <= b_k. Dual active-set method of Goldfarb
/// and Idnani (Math. Programming 27, 1983) specialised to H = I and n = 3: it starts at the
/// unconstrained minimum, adds the most violated row, drops rows whose multiplier would turn
/// negative, and proves infeasibility when a violated row is a non-negative combination of the
/// active ones. Finite; no allocation beyond the caller's rows. A violated row whose normal lies
/// within asin(1e-5) of the span of the active normals is treated as dependent on them, which
/// keeps the active set well conditioned; for nearly parallel opposing rows that can report
/// kInfeasible for a set whose only points are ~1e5 times the rows' offsets away.

#include "core/types.hpp"

#include <array>
#include <vector>

namespace mrnav::control {

/// One half-space a'x <= b (a need not be unit; zero rows are ignored).
struct HalfSpace {
  Vector3 normal{Vector3::Zero()};
  double bound{0.0};
};

enum class ProjectionStatus {
  kOptimal,         ///< x is the projection (every row satisfied within the tolerance)
  kInfeasible,      ///< the half-spaces have no common point
  kIterationLimit,  ///< did not finish within the step cap (degenerate cycling); x is the last iterate
  kNumericalFailure,  ///< the final point violates a row by more than 1e-7 (round-off); x is that point
};
[[nodiscard]] const char* toString(ProjectionStatus s);

struct ProjectionResult {
  ProjectionStatus status{ProjectionStatus::kOptimal};
  Vector3 x{Vector3::Zero()};       ///< the projection when kOptimal
  int iterations{0};                ///< primal/dual steps taken
  int num_active{0};                ///< rows in the final active set (<= 3)
  std::array<int, 3> active{-1, -1, -1};    ///< their indices into `rows`
  std::array<double, 3> multipliers{};      ///< their Lagrange multipliers, >= 0
};

/// Projects `target` onto {x : a_k'x <= b_k + tolerance |a_k|}. `tolerance` is a distance [units
/// of x], > 0; `max_iterations` <= 0 means 8 (rows + 3).
[[nodiscard]] ProjectionResult projectOntoPolyhedron(const Vector3& target, const std::vector<HalfSpace>& rows,
                                                     double tolerance = 1e-10, int max_iterations = 0);

}  // namespace mrnav::control
