#pragma once
/// Pruning of DSHT constraints (not in the text; docs/dsht.md "Pruning in async RLSS",
/// docs/dream.md "Teammate plane pruning"). Under long delays a DSHT active set (Sec. 5.5.3)
/// holds every plane of every teammate since its tail; async RLSS imposes them all on every piece
/// (Sec. 5.6.2) and DREAM on every piece before T_team (Sec. 6.3.4), so the QP grows with the
/// delay and the team size. Most of them cannot bind on a piece whose control points are boxed
/// in a region: this drops exactly those, so the QP's feasible set over the region is unchanged.

#include "core/types.hpp"
#include "geometry/aligned_box.hpp"
#include "geometry/hyperplane.hpp"

#include <cstddef>
#include <vector>

namespace mrnav::planning {

/// What prunePlanes() kept and why it dropped the rest.
struct PlanePruning {
  std::vector<std::size_t> kept;     ///< indices into the input planes, ascending
  std::vector<std::size_t> dropped;  ///< the other indices, ascending
  int contained{0};  ///< dropped: the region lies in the plane's half-space
  int implied{0};    ///< dropped: a kept plane implies it on the region
};

/// Splits `planes` (constraints n.x + a <= 0) into kept and dropped ones such that every x in
/// `region` that satisfies the kept planes satisfies all of them (the feasible set within the
/// region is unchanged). A plane B is dropped when
///   (1) contained: max_{x in region} n_B.x + a_B <= 0, or
///   (2) implied by a kept plane A: max_{x in region} (n_B - n_A).x + a_B - a_A <= 0, because
///       for x in the region n_B.x + a_B = (n_A.x + a_A) + (n_B - n_A).x + a_B - a_A, which is
///       <= n_A.x + a_A <= 0 when A holds. Equal normals reduce this to a_B <= a_A (the tighter
///       of two parallel planes is kept; of identical planes the first).
/// Greedy in input order: a plane that implies kept planes replaces them (implication on the
/// region is transitive, so the planes they implied stay implied). O(n k) support evaluations
/// for n planes and k kept ones. `out` is overwritten (its buffers are reused).
void prunePlanes(const std::vector<geometry::Hyperplane>& planes,
                 const geometry::AlignedBox& region, PlanePruning& out);

}  // namespace mrnav::planning
