#include "map/generators.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <initializer_list>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "map/sampling.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;

std::string describe(const Vector3& v) {
  std::ostringstream out;
  out << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return out.str();
}

bool isMultiple(double value, double resolution) {
  const double q = value / resolution;
  return std::abs(q - std::round(q)) <= 1e-6 * std::max(1.0, std::abs(q));
}

int voxels(double length, double resolution) {
  return static_cast<int>(std::lround(length / resolution));
}

void validateWorkspace(const Vector3& lo, const Vector3& hi, core::Violations& out,
                       const std::string& path) {
  const bool ok = lo.allFinite() && hi.allFinite() && (lo.array() < hi.array()).all();
  if (!ok) {
    out.add(
        core::joinPath(path, "workspace_max"),
        "must be finite and > workspace_min per axis, got " + describe(lo) + " .. " + describe(hi));
  }
}

void requirePositive(double value, core::Violations& out, const std::string& path) {
  out.require(std::isfinite(value) && value > 0.0, path, "finite and > 0", value);
}

void requireProbability(double value, core::Violations& out, const std::string& path) {
  out.require(value > 0.5 && value <= 1.0, path, "in (0.5, 1]", value);
}

/// Inclusive index range of voxels (edge r, voxel i spans [i r, (i + 1) r]) whose centres lie in
/// [lo, hi]; empty when first > last.
struct IndexRange {
  int first{0};
  int last{-1};
  [[nodiscard]] int count() const { return std::max(0, last - first + 1); }
};

IndexRange centresIn(double lo, double hi, double r) {
  return IndexRange{static_cast<int>(std::ceil(lo / r - 0.5)),
                    static_cast<int>(std::floor(hi / r - 0.5))};
}

/// Index-space box of voxel columns [x0, x1] x [y0, y1] over layers [z0, z1], in metres.
AlignedBox columnBox(int x0, int x1, int y0, int y1, const IndexRange& layers, double r) {
  return AlignedBox(Vector3(x0 * r, y0 * r, layers.first * r),
                    Vector3((x1 + 1) * r, (y1 + 1) * r, (layers.last + 1) * r));
}

bool violatesKeepOut(const AlignedBox& box, const std::vector<KeepOutRegion>& keep_out) {
  return std::any_of(keep_out.begin(), keep_out.end(), [&](const KeepOutRegion& region) {
    return box.distance(region.center) < region.radius;
  });
}

/// The forest region of Sec. 6.4.1.4 in voxel indices.
struct ForestRegion {
  IndexRange xs;
  IndexRange ys;
  IndexRange layers;
  std::vector<char> inside;  // per column of xs x ys, x-major
  std::size_t column_count{0};

  [[nodiscard]] std::size_t column(int ix, int iy) const {
    return static_cast<std::size_t>(ix - xs.first) * static_cast<std::size_t>(ys.count()) +
           static_cast<std::size_t>(iy - ys.first);
  }
  [[nodiscard]] bool contains(int ix, int iy) const {
    return ix >= xs.first && ix <= xs.last && iy >= ys.first && iy <= ys.last &&
           inside[column(ix, iy)] != 0;
  }
};

ForestRegion forestRegion(const ForestConfig& c) {
  const double r = c.resolution;
  ForestRegion region;
  region.xs = centresIn(c.workspace_min.x(), c.workspace_max.x(), r);
  region.ys = centresIn(c.workspace_min.y(), c.workspace_max.y(), r);
  region.layers = centresIn(c.workspace_min.z(),
                            std::min(c.workspace_max.z(), c.workspace_min.z() + c.tree_height), r);
  if (region.xs.count() == 0 || region.ys.count() == 0 || region.layers.count() == 0) {
    throw std::invalid_argument("forest: the forest region holds no voxel");
  }
  region.inside.assign(
      static_cast<std::size_t>(region.xs.count()) * static_cast<std::size_t>(region.ys.count()), 0);
  for (int ix = region.xs.first; ix <= region.xs.last; ++ix) {
    for (int iy = region.ys.first; iy <= region.ys.last; ++iy) {
      const double dx = (ix + 0.5) * r - c.forest_center.x();
      const double dy = (iy + 0.5) * r - c.forest_center.y();
      if (c.forest_radius == 0.0 || dx * dx + dy * dy <= c.forest_radius * c.forest_radius) {
        region.inside[region.column(ix, iy)] = 1;
        ++region.column_count;
      }
    }
  }
  if (region.column_count == 0) {
    throw std::invalid_argument("forest: the forest region holds no voxel");
  }
  return region;
}

}  // namespace

void KeepOutRegion::validate(core::Violations& out, const std::string& path) const {
  if (!center.allFinite()) {
    out.add(core::joinPath(path, "center"), "must be finite, got " + describe(center));
  }
  out.require(std::isfinite(radius) && radius >= 0.0, core::joinPath(path, "radius"),
              "finite and >= 0", radius);
}

void GeneratorCommon::validateCommon(core::Violations& out, const std::string& path) const {
  validateWorkspace(workspace_min, workspace_max, out, path);
  requirePositive(resolution, out, core::joinPath(path, "resolution"));
  requireProbability(existence_probability, out, core::joinPath(path, "existence_probability"));
}

void ForestConfig::validate(core::Violations& out, const std::string& path) const {
  validateCommon(out, path);
  if (!forest_center.allFinite()) {
    out.add(core::joinPath(path, "forest_center"),
            "must be finite, got " + describe(forest_center));
  }
  out.require(std::isfinite(forest_radius) && forest_radius >= 0.0,
              core::joinPath(path, "forest_radius"), "finite and >= 0", forest_radius);
  out.require(density >= 0.0 && density < 1.0, core::joinPath(path, "density"), "in [0, 1)",
              density);
  requirePositive(tree_radius, out, core::joinPath(path, "tree_radius"));
  requirePositive(tree_height, out, core::joinPath(path, "tree_height"));
}

void MazeConfig::validate(core::Violations& out, const std::string& path) const {
  validateCommon(out, path);
  if (!maze_center.allFinite()) {
    out.add(core::joinPath(path, "maze_center"), "must be finite, got " + describe(maze_center));
  }
  out.require(cell_count >= 1, core::joinPath(path, "cell_count"), ">= 1", cell_count);
  requirePositive(wall_height, out, core::joinPath(path, "wall_height"));
  out.require(extra_opening_probability >= 0.0 && extra_opening_probability <= 1.0,
              core::joinPath(path, "extra_opening_probability"), "in [0, 1]",
              extra_opening_probability);
  out.require(entrances_per_side >= 0 && entrances_per_side <= cell_count,
              core::joinPath(path, "entrances_per_side"), "in [0, cell_count]", entrances_per_side);
  out.require(low_wall_probability >= 0.0 && low_wall_probability <= 1.0,
              core::joinPath(path, "low_wall_probability"), "in [0, 1]", low_wall_probability);
  out.require(low_wall_probability == 0.0 || (std::isfinite(low_wall_height) &&
                                               low_wall_height > 0.0 &&
                                               low_wall_height < wall_height),
              core::joinPath(path, "low_wall_height"), "in (0, wall_height)", low_wall_height);
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    return;  // the multiples below are meaningless
  }
  const auto requireMultiple = [&](double value, const char* key) {
    out.require(std::isfinite(value) && value > 0.0 && isMultiple(value, resolution),
                core::joinPath(path, key), "a positive multiple of resolution", value);
  };
  requireMultiple(cell_size, "cell_size");
  requireMultiple(wall_thickness, "wall_thickness");
  requireMultiple(door_width, "door_width");
  out.require(cell_size > wall_thickness, core::joinPath(path, "cell_size"), "> wall_thickness",
              cell_size);
  out.require(door_width <= cell_size - wall_thickness + 1e-9 * resolution,
              core::joinPath(path, "door_width"), "<= cell_size - wall_thickness", door_width);
  const double half = 0.5 * (cell_count * cell_size + wall_thickness);
  const Vector3 lo(maze_center.x() - half, maze_center.y() - half, workspace_min.z());
  const Vector3 hi(maze_center.x() + half, maze_center.y() + half, workspace_max.z());
  if ((lo.head<2>().array() < workspace_min.head<2>().array()).any() ||
      (hi.head<2>().array() > workspace_max.head<2>().array()).any()) {
    out.add(core::joinPath(path, "cell_count"), "maze footprint " + describe(lo) + " .. " +
                                                    describe(hi) +
                                                    " must lie inside the workspace");
  }
}

ObstacleMap generateForest(const ForestConfig& config, std::uint64_t seed) {
  core::validateConfig(config, "forest");
  const double r = config.resolution;
  const ForestRegion region = forestRegion(config);
  const auto target = static_cast<std::size_t>(
      std::llround(config.density * static_cast<double>(region.column_count)));

  std::vector<char> blocked(region.inside.size(), 0);
  for (int ix = region.xs.first; ix <= region.xs.last; ++ix) {
    for (int iy = region.ys.first; iy <= region.ys.last; ++iy) {
      if (region.contains(ix, iy) &&
          violatesKeepOut(columnBox(ix, ix, iy, iy, region.layers, r), config.keep_out)) {
        blocked[region.column(ix, iy)] = 1;
      }
    }
  }

  // Tree axes are sampled uniformly over the forest footprint (disc clipped to the workspace).
  Vector3 sample_lo = config.workspace_min;
  Vector3 sample_hi = config.workspace_max;
  if (config.forest_radius > 0.0) {
    sample_lo = sample_lo.cwiseMax(config.forest_center - Vector3::Constant(config.forest_radius));
    sample_hi = sample_hi.cwiseMin(config.forest_center + Vector3::Constant(config.forest_radius));
  }
  std::mt19937_64 rng(seed);
  const auto sampleAxis = [&]() {
    while (true) {
      const double x = sample_lo.x() + detail::uniform01(rng) * (sample_hi.x() - sample_lo.x());
      const double y = sample_lo.y() + detail::uniform01(rng) * (sample_hi.y() - sample_lo.y());
      const double dx = x - config.forest_center.x();
      const double dy = y - config.forest_center.y();
      if (config.forest_radius == 0.0 ||
          dx * dx + dy * dy <= config.forest_radius * config.forest_radius) {
        return std::pair<double, double>{x, y};
      }
    }
  };

  std::vector<char> occupied(region.inside.size(), 0);
  std::size_t count = 0;
  const std::size_t max_attempts = 100000 + 100 * region.column_count;
  std::size_t attempts = 0;
  std::vector<std::size_t> tree_columns;
  const double tr2 = config.tree_radius * config.tree_radius;
  while (count < target) {
    if (attempts++ >= max_attempts) {
      std::ostringstream message;
      message << "generateForest: reached only rho = "
              << static_cast<double>(count) / static_cast<double>(region.column_count) << " of "
              << config.density << " after " << max_attempts
              << " tree placements; keep-out regions block too much of the forest";
      throw std::runtime_error(message.str());
    }
    const auto [cx, cy] = sampleAxis();
    tree_columns.clear();
    bool rejected = false;
    const auto consider = [&](int ix, int iy) {
      if (!region.contains(ix, iy)) {
        return;
      }
      const std::size_t c = region.column(ix, iy);
      if (blocked[c] != 0) {
        rejected = true;
      }
      if (std::find(tree_columns.begin(), tree_columns.end(), c) == tree_columns.end()) {
        tree_columns.push_back(c);
      }
    };
    consider(static_cast<int>(std::floor(cx / r)), static_cast<int>(std::floor(cy / r)));
    for (int ix = static_cast<int>(std::floor((cx - config.tree_radius) / r));
         ix <= static_cast<int>(std::floor((cx + config.tree_radius) / r)); ++ix) {
      for (int iy = static_cast<int>(std::floor((cy - config.tree_radius) / r));
           iy <= static_cast<int>(std::floor((cy + config.tree_radius) / r)); ++iy) {
        const double dx = (ix + 0.5) * r - cx;
        const double dy = (iy + 0.5) * r - cy;
        if (dx * dx + dy * dy <= tr2) {
          consider(ix, iy);
        }
      }
    }
    if (rejected) {
      continue;
    }
    const auto fresh = static_cast<std::size_t>(std::count_if(
        tree_columns.begin(), tree_columns.end(), [&](std::size_t c) { return occupied[c] == 0; }));
    if (fresh == 0) {
      continue;
    }
    if (count + fresh > target && count + fresh - target > target - count) {
      break;  // this tree would overshoot rho by more than stopping undershoots it
    }
    for (const std::size_t c : tree_columns) {
      occupied[c] = 1;
    }
    count += fresh;
  }

  std::vector<ObstacleBox> trunks;
  for (int ix = region.xs.first; ix <= region.xs.last; ++ix) {
    for (int iy = region.ys.first; iy <= region.ys.last; ++iy) {
      if (region.contains(ix, iy) && occupied[region.column(ix, iy)] != 0) {
        trunks.push_back(
            ObstacleBox{columnBox(ix, ix, iy, iy, region.layers, r), config.existence_probability});
      }
    }
  }
  ObstacleMap map(r);
  map.addBoxes(trunks);
  return map;
}

double forestDensity(const ObstacleMap& map, const ForestConfig& config) {
  if (map.resolution() != config.resolution) {
    throw std::invalid_argument("forestDensity: map and config resolutions differ");
  }
  const double r = config.resolution;
  const ForestRegion region = forestRegion(config);
  std::size_t occupied = 0;
  map.forEachBox([&](const ObstacleBox& obstacle) {
    const Vector3 c = obstacle.box.center() / r;
    const int ix = static_cast<int>(std::floor(c.x()));
    const int iy = static_cast<int>(std::floor(c.y()));
    const int iz = static_cast<int>(std::floor(c.z()));
    if (region.contains(ix, iy) && iz >= region.layers.first && iz <= region.layers.last) {
      ++occupied;
    }
  });
  return static_cast<double>(occupied) /
         (static_cast<double>(region.column_count) * static_cast<double>(region.layers.count()));
}

ObstacleMap generateMaze(const MazeConfig& config, std::uint64_t seed) {
  core::validateConfig(config, "maze");
  const double r = config.resolution;
  const int n = config.cell_count;
  const int pitch = voxels(config.cell_size, r);
  const int wall = voxels(config.wall_thickness, r);
  const int door = voxels(config.door_width, r);
  const int span = n * pitch + wall;  // footprint side in voxels
  const int x0 = static_cast<int>(std::lround(config.maze_center.x() / r - 0.5 * span));
  const int y0 = static_cast<int>(std::lround(config.maze_center.y() / r - 0.5 * span));
  const IndexRange layers = centresIn(
      config.workspace_min.z(),
      std::min(config.workspace_max.z(), config.workspace_min.z() + config.wall_height), r);
  if (layers.count() == 0) {
    throw std::invalid_argument("generateMaze: walls are thinner than one voxel layer");
  }
  const IndexRange low_layers = centresIn(
      config.workspace_min.z(),
      std::min(config.workspace_max.z(), config.workspace_min.z() + config.low_wall_height), r);
  if (config.low_wall_probability > 0.0 && low_layers.count() == 0) {
    throw std::invalid_argument("generateMaze: low walls are thinner than one voxel layer");
  }

  // Wall segments: vertical[i][j] lies on x-line i (0..n) next to cell row j; horizontal[j][i]
  // lies on y-line j next to cell column i. true = has a door.
  const auto lines = static_cast<std::size_t>(n + 1);
  const auto cells = static_cast<std::size_t>(n);
  std::vector<char> vertical(lines * cells, 0);
  std::vector<char> horizontal(lines * cells, 0);
  const auto at = [&](std::size_t line, std::size_t cell) { return line * cells + cell; };

  std::mt19937_64 rng(seed);
  // Randomised depth-first search over the cells: a random spanning tree.
  std::vector<char> visited(cells * cells, 0);
  std::vector<std::size_t> stack{detail::uniformIndex(rng, cells * cells)};
  visited[stack.back()] = 1;
  while (!stack.empty()) {
    const std::size_t current = stack.back();
    const std::size_t ci = current / cells;
    const std::size_t cj = current % cells;
    std::array<std::size_t, 4> options{};
    std::size_t option_count = 0;
    // Moves: 0 = -x, 1 = +x, 2 = -y, 3 = +y.
    const std::array<bool, 4> open_move{
        ci > 0 && visited[current - cells] == 0, ci + 1 < cells && visited[current + cells] == 0,
        cj > 0 && visited[current - 1] == 0, cj + 1 < cells && visited[current + 1] == 0};
    for (std::size_t move = 0; move < 4; ++move) {
      if (open_move[move]) {
        options[option_count++] = move;
      }
    }
    if (option_count == 0) {
      stack.pop_back();
      continue;
    }
    std::size_t next = current;
    switch (options[detail::uniformIndex(rng, option_count)]) {
      case 0:
        vertical[at(ci, cj)] = 1;
        next = current - cells;
        break;
      case 1:
        vertical[at(ci + 1, cj)] = 1;
        next = current + cells;
        break;
      case 2:
        horizontal[at(cj, ci)] = 1;
        next = current - 1;
        break;
      default:
        horizontal[at(cj + 1, ci)] = 1;
        next = current + 1;
        break;
    }
    visited[next] = 1;
    stack.push_back(next);
  }
  // Loops: extra doors in inner walls off the tree.
  for (auto* walls : {&vertical, &horizontal}) {
    for (std::size_t line = 1; line < cells; ++line) {
      for (std::size_t cell = 0; cell < cells; ++cell) {
        if ((*walls)[at(line, cell)] == 0 &&
            detail::uniform01(rng) < config.extra_opening_probability) {
          (*walls)[at(line, cell)] = 1;
        }
      }
    }
  }
  // Entrances: distinct random cells per outer side (partial Fisher-Yates).
  for (auto* walls : {&vertical, &horizontal}) {
    for (const std::size_t line : {std::size_t{0}, cells}) {
      std::vector<std::size_t> order(cells);
      std::iota(order.begin(), order.end(), 0);
      for (std::size_t k = 0; k < static_cast<std::size_t>(config.entrances_per_side); ++k) {
        std::swap(order[k], order[k + detail::uniformIndex(rng, cells - k)]);
        (*walls)[at(line, order[k])] = 1;
      }
    }
  }

  // Rasterise in footprint-local voxel coordinates (u along x, v along y): 0 free, kFull a
  // full-height wall, kLow a low wall.
  constexpr char kFull = 1;
  constexpr char kLow = 2;
  const auto side = static_cast<std::size_t>(span);
  std::vector<char> solid(side * side, 0);
  const auto fill = [&](int u0, int u1, int v0, int v1, char value) {
    for (int u = u0; u < u1; ++u) {
      for (int v = v0; v < v1; ++v) {
        solid[static_cast<std::size_t>(u) * side + static_cast<std::size_t>(v)] = value;
      }
    }
  };
  for (int line = 0; line <= n; ++line) {
    fill(line * pitch, line * pitch + wall, 0, span, kFull);
    fill(0, span, line * pitch, line * pitch + wall, kFull);
  }
  if (config.low_wall_probability > 0.0) {
    // Own stream (seed mixed with a constant), so corridors and doors do not depend on it.
    std::mt19937_64 low_rng(seed ^ 0x9e3779b97f4a7c15ULL);
    for (std::size_t line = 0; line < lines; ++line) {
      for (std::size_t cell = 0; cell < cells; ++cell) {
        const int across = static_cast<int>(line) * pitch;
        const int along = static_cast<int>(cell) * pitch + wall;
        if (detail::uniform01(low_rng) < config.low_wall_probability) {
          fill(across, across + wall, along, along + pitch - wall, kLow);
        }
        if (detail::uniform01(low_rng) < config.low_wall_probability) {
          fill(along, along + pitch - wall, across, across + wall, kLow);
        }
      }
    }
  }
  const int slack = pitch - wall - door;  // door offsets along the corridor: 0..slack
  for (std::size_t line = 0; line < lines; ++line) {
    for (std::size_t cell = 0; cell < cells; ++cell) {
      const int along = static_cast<int>(cell) * pitch + wall;
      const int across = static_cast<int>(line) * pitch;
      if (vertical[at(line, cell)] != 0) {
        const int s = along + static_cast<int>(
                                  detail::uniformIndex(rng, static_cast<std::size_t>(slack + 1)));
        fill(across, across + wall, s, s + door, 0);
      }
      if (horizontal[at(line, cell)] != 0) {
        const int s = along + static_cast<int>(
                                  detail::uniformIndex(rng, static_cast<std::size_t>(slack + 1)));
        fill(s, s + door, across, across + wall, 0);
      }
    }
  }

  std::vector<ObstacleBox> walls;
  for (int u = 0; u < span; ++u) {
    int v = 0;
    while (v < span) {
      // The wall kind at (u, vv), 0 where there is none or a keep-out region carves it.
      const auto kindAt = [&](int vv) -> char {
        const char kind = solid[static_cast<std::size_t>(u) * side + static_cast<std::size_t>(vv)];
        if (kind == 0 ||
            violatesKeepOut(columnBox(x0 + u, x0 + u, y0 + vv, y0 + vv,
                                      kind == kLow ? low_layers : layers, r),
                            config.keep_out)) {
          return 0;
        }
        return kind;
      };
      const char kind = kindAt(v);
      if (kind == 0) {
        ++v;
        continue;
      }
      const int start = v;
      while (v < span && kindAt(v) == kind) {
        ++v;
      }
      walls.push_back(ObstacleBox{columnBox(x0 + u, x0 + u, y0 + start, y0 + v - 1,
                                            kind == kLow ? low_layers : layers, r),
                                  config.existence_probability});
    }
  }
  ObstacleMap map(r);
  map.addBoxes(walls);
  return map;
}

}  // namespace mrnav::map
