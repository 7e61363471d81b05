#pragma once
/// Basic value types shared by every MRNAV library. All quantities are SI (m, s, rad).
///
/// MRNAV is three-dimensional throughout: every experiment of the dissertation (Sec. 4.6, 5.6,
/// 6.4, 7.3) is 3D, so points are fixed-size `Eigen::Vector3d` rather than a dimension template
/// (see docs/design-decisions.md).

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace mrnav {

inline constexpr int kDim = 3;
using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using VectorX = Eigen::VectorXd;
using MatrixX = Eigen::MatrixXd;
using Points = std::vector<Vector3, Eigen::aligned_allocator<Vector3>>;

/// Identifier of a robot (teammate); strong type so it cannot be mixed with indices.
struct RobotId {
  std::uint32_t value{0};
  friend bool operator==(RobotId a, RobotId b) { return a.value == b.value; }
  friend bool operator!=(RobotId a, RobotId b) { return a.value != b.value; }
  friend bool operator<(RobotId a, RobotId b) { return a.value < b.value; }
};

/// Order of a time derivative (0 = position, 1 = velocity, 2 = acceleration, ...).
struct DerivativeOrder {
  int value{0};
  constexpr explicit DerivativeOrder(int v) : value(v) {}
  friend bool operator==(DerivativeOrder a, DerivativeOrder b) { return a.value == b.value; }
};

}  // namespace mrnav

template <>
struct std::hash<mrnav::RobotId> {
  std::size_t operator()(mrnav::RobotId id) const noexcept { return std::hash<std::uint32_t>{}(id.value); }
};
