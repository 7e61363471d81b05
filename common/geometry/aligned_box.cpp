#include "geometry/aligned_box.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mrnav::geometry {
namespace {

std::string describe(const Vector3& v) {
  std::ostringstream out;
  out << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return out.str();
}

}  // namespace

AlignedBox::AlignedBox(const Vector3& min, const Vector3& max) : min_(min), max_(max) {
  if (!min.allFinite() || !max.allFinite()) {
    throw std::invalid_argument("AlignedBox: corners must be finite, got min " + describe(min) +
                                " max " + describe(max));
  }
  if ((min.array() > max.array()).any()) {
    throw std::invalid_argument("AlignedBox: min must be <= max per axis, got min " +
                                describe(min) + " max " + describe(max));
  }
}

AlignedBox AlignedBox::fromCenterSize(const Vector3& center, const Vector3& size) {
  if (!size.allFinite() || (size.array() < 0.0).any()) {
    throw std::invalid_argument("AlignedBox::fromCenterSize: size must be finite and >= 0, got " +
                                describe(size));
  }
  const Vector3 half = 0.5 * size;
  return AlignedBox(center - half, center + half);
}

double AlignedBox::volume() const { return size().prod(); }

std::array<Vector3, 8> AlignedBox::vertices() const {
  std::array<Vector3, 8> corners;
  for (int index = 0; index < 8; ++index) {
    for (int axis = 0; axis < 3; ++axis) {
      corners[static_cast<std::size_t>(index)][axis] =
          ((index >> axis) & 1) != 0 ? max_[axis] : min_[axis];
    }
  }
  return corners;
}

bool AlignedBox::contains(const Vector3& p) const {
  return (p.array() >= min_.array()).all() && (p.array() <= max_.array()).all();
}

bool AlignedBox::contains(const AlignedBox& other) const {
  return (other.min_.array() >= min_.array()).all() && (other.max_.array() <= max_.array()).all();
}

bool AlignedBox::intersects(const AlignedBox& other) const {
  return (min_.array() <= other.max_.array()).all() && (other.min_.array() <= max_.array()).all();
}

double AlignedBox::support(const Vector3& direction) const {
  double s = 0.0;
  for (int axis = 0; axis < 3; ++axis) {
    s += direction[axis] * (direction[axis] >= 0.0 ? max_[axis] : min_[axis]);
  }
  return s;
}

double AlignedBox::distance(const AlignedBox& other) const {
  const Vector3 gap = (other.min_ - max_).cwiseMax(min_ - other.max_).cwiseMax(Vector3::Zero());
  return gap.norm();
}

double AlignedBox::distance(const Vector3& p) const {
  const Vector3 gap = (min_ - p).cwiseMax(p - max_).cwiseMax(Vector3::Zero());
  return gap.norm();
}

AlignedBox AlignedBox::translated(const Vector3& t) const { return AlignedBox(min_ + t, max_ + t); }

AlignedBox AlignedBox::inflated(double margin) const {
  if (!std::isfinite(margin)) {
    throw std::invalid_argument("AlignedBox::inflated: margin must be finite");
  }
  const Vector3 grow = Vector3::Constant(margin);
  if (((max_ - min_).array() + 2.0 * margin < 0.0).any()) {
    throw std::invalid_argument("AlignedBox::inflated: margin " + std::to_string(margin) +
                                " would invert a box of size " + describe(size()));
  }
  // Guard against rounding making min exceed max for a margin that exactly collapses an axis.
  const Vector3 lo = min_ - grow;
  const Vector3 hi = max_ + grow;
  return AlignedBox(lo.cwiseMin(hi), hi.cwiseMax(lo));
}

AlignedBox AlignedBox::around(const Points& points) {
  if (points.empty()) {
    return AlignedBox();
  }
  Vector3 lo = points.front();
  Vector3 hi = points.front();
  for (const Vector3& q : points) {
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return AlignedBox(lo, hi);
}

AlignedBox AlignedBox::merged(const AlignedBox& other) const {
  return AlignedBox(min_.cwiseMin(other.min_), max_.cwiseMax(other.max_));
}

}  // namespace mrnav::geometry
