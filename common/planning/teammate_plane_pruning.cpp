#include "planning/teammate_plane_pruning.hpp"

#include <algorithm>

namespace mrnav::planning {
namespace {

/// A plane is dropped only when its test holds by this much [m], so that rounding in the
/// support evaluation cannot drop a plane that a region point violates by a few ulps.
constexpr double kRoundingMargin = 1e-9;

}  // namespace

void prunePlanes(const std::vector<geometry::Hyperplane>& planes,
                 const geometry::AlignedBox& region, PlanePruning& out) {
  out.kept.clear();
  out.dropped.clear();
  out.contained = 0;
  out.implied = 0;
  // implies(a, b): plane a implies plane b on the region. Equal normals compare the offsets
  // exactly (no rounding), so identical planes are deduplicated.
  const auto implies = [&](const geometry::Hyperplane& a, const geometry::Hyperplane& b) {
    if (a.normal() == b.normal()) {
      return b.offset() <= a.offset();
    }
    return region.support(b.normal() - a.normal()) + b.offset() - a.offset() <= -kRoundingMargin;
  };
  for (std::size_t k = 0; k < planes.size(); ++k) {
    const geometry::Hyperplane& b = planes[k];
    if (region.support(b.normal()) + b.offset() <= -kRoundingMargin) {
      ++out.contained;
      out.dropped.push_back(k);
      continue;
    }
    if (std::any_of(out.kept.begin(), out.kept.end(),
                    [&](std::size_t a) { return implies(planes[a], b); })) {
      ++out.implied;
      out.dropped.push_back(k);
      continue;
    }
    // b replaces the kept planes it implies.
    std::size_t w = 0;
    for (const std::size_t a : out.kept) {
      if (implies(b, planes[a])) {
        ++out.implied;
        out.dropped.push_back(a);
      } else {
        out.kept[w++] = a;
      }
    }
    out.kept.resize(w);
    out.kept.push_back(k);
  }
  std::sort(out.kept.begin(), out.kept.end());
  std::sort(out.dropped.begin(), out.dropped.end());
}

}  // namespace mrnav::planning
