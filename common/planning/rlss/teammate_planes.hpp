#pragma once
/// Velocity-aware teammate planes (not in the text; docs/rlss.md "Velocity-aware teammate
/// planes"). Alg. 3 (lines 5-7) separates the ego robot from each teammate within r~ by the SVM
/// of their two shapes, which both robots compute identically (Def. 9-10). Any plane that both
/// robots of a pair compute identically and that separates their shapes is as safe (Sec. 4.5.3.1:
/// each robot keeps piece 1 on its side). The SVM of two boxes turns by up to 90 degrees within
/// one period when their projections on an axis start or stop overlapping (a crossing teammate
/// comes to lie head-on); a robot that approached the old plane at speed then cannot stop behind
/// the new one within gamma_2. This plane instead turns from the pair's last plane towards the
/// SVM only as far as both robots can still brake, and splits the gap between them by their
/// braking distances.

#include "collision/separating_hyperplane.hpp"
#include "core/types.hpp"
#include "geometry/aligned_box.hpp"

#include <limits>

namespace mrnav::planning::rlss {

/// What a pair of robots both know, in the pair's canonical order (`first` is the robot with the
/// lower id), so that both robots compute the same plane bit for bit.
struct TeammatePair {
  geometry::AlignedBox first;   ///< shape of the lower-id robot at its current position
  geometry::AlignedBox second;  ///< shape of the higher-id robot at its current position
  /// Velocity estimates from the sensed positions of this call and the last one (both robots
  /// compute the same); non-finite when unknown.
  Vector3 first_velocity{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
  Vector3 second_velocity{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
  /// Unit normal (first towards second) of the plane the pair used at the last call, or
  /// non-finite when the pair was not within r~ then.
  Vector3 last_normal{Vector3::Constant(std::numeric_limits<double>::quiet_NaN())};
};

/// Candidate fractions of the turn from the last normal to the SVM normal, most turned first.
inline constexpr double kTeammateTurnSteps[] = {0.75, 0.5, 0.25, 0.0};

/// Separating plane of a teammate pair, `first` on its negative side and `margin` the gap
/// between the two shapes along its normal. The braking distance of a robot moving at speed u
/// towards a plane is d = u^2 / (2 a), a = `deceleration` [m/s^2]; a plane lets both robots
/// brake when the gap along its normal holds both braking distances, and it then splits the gap
/// so that both keep the same room beyond them (each keeping at least a tenth of the gap).
/// Candidates, in this order: the SVM (Alg. 3; returned unchanged when both can brake with it
/// in the middle of the gap, as in the text), the normals turned from `last_normal` towards the
/// SVM's by kTeammateTurnSteps (0: the last normal), and the axis normals; a candidate counts
/// when the shapes are at least 1 mm apart along it. Returns the first candidate that lets
/// both brake, else the one asking the least excess max_r(d_r - g_r) (g_r: robot r's distance
/// to the plane). Returns the SVM unchanged when the shapes are not separated, when a velocity
/// is unknown, or when `deceleration` <= 0.
[[nodiscard]] collision::Separation teammatePlane(const TeammatePair& pair, double deceleration);

}  // namespace mrnav::planning::rlss
