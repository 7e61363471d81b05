#include "map/obstacle_map.hpp"

#include <octomap/OcTree.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <initializer_list>
#include <iomanip>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "map/convex_distance.hpp"
#include "map/octree_format.hpp"
#include "map/sampling.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;

constexpr int kKeyOffset = 32768;  // OctoMap's tree_max_val: key k covers [(k - 32768) r, ...)
constexpr int kMaxKey = 65535;
constexpr unsigned kTreeDepth = 16;
constexpr double kCoverTolerance = 1e-9;
constexpr std::size_t kMaxVoxels = std::size_t{1} << 24U;
constexpr std::size_t kMaxColumns = std::size_t{1} << 22U;

struct VoxelKey {
  std::uint16_t x{0};
  std::uint16_t y{0};
  std::uint16_t z{0};
  [[nodiscard]] int operator[](int axis) const { return axis == 0 ? x : (axis == 1 ? y : z); }
  friend bool operator==(const VoxelKey& a, const VoxelKey& b) {
    return a.x == b.x && a.y == b.y && a.z == b.z;
  }
};

/// Inclusive key ranges per axis.
struct KeyRange {
  std::array<int, 3> lo{};
  std::array<int, 3> hi{};
  [[nodiscard]] double count() const {
    double n = 1.0;
    for (int axis = 0; axis < 3; ++axis) {
      n *= static_cast<double>(hi[static_cast<std::size_t>(axis)] -
                               lo[static_cast<std::size_t>(axis)] + 1);
    }
    return n;
  }
};

void configureTree(octomap::OcTree& tree) {
  // Store probabilities exactly as given (no clamping into OctoMap's sensor-model band) and
  // classify a voxel as occupied iff its probability is > 0.5 (the smallest double above 0.5).
  tree.setClampingThresMin(0.0);
  tree.setClampingThresMax(1.0);
  tree.setOccupancyThres(std::nextafter(0.5, 1.0));
}

void requireProbability(double p, const char* function) {
  if (!(p > 0.5 && p <= 1.0)) {
    std::ostringstream message;
    message << function << ": existence probability must be in (0.5, 1], got " << p;
    throw std::invalid_argument(message.str());
  }
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

[[noreturn]] void fileError(const char* function, const std::string& path,
                            const std::string& what) {
  throw std::runtime_error(std::string(function) + ": '" + path + "': " + what);
}

/// The 26 voxel offsets of the Moore neighbourhood, in a fixed order.
std::array<std::array<int, 3>, 26> neighbourOffsets() {
  std::array<std::array<int, 3>, 26> offsets{};
  std::size_t n = 0;
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (dx != 0 || dy != 0 || dz != 0) {
          offsets[n++] = {dx, dy, dz};
        }
      }
    }
  }
  return offsets;
}

}  // namespace

struct ObstacleMap::Impl {
  explicit Impl(std::unique_ptr<octomap::OcTree> octree)
      : tree(std::move(octree)), resolution(tree->getResolution()) {
    configureTree(*tree);
  }
  Impl(const Impl& other)
      : tree(std::make_unique<octomap::OcTree>(*other.tree)),
        resolution(other.resolution),
        boxes(other.boxes),
        keys(other.keys),
        key_min(other.key_min),
        key_max(other.key_max),
        column_shift(other.column_shift),
        columns_y(other.columns_y),
        column_start(other.column_start),
        bounds(other.bounds) {
    configureTree(*tree);
  }
  Impl& operator=(const Impl&) = delete;

  std::unique_ptr<octomap::OcTree> tree;
  double resolution;
  // Flat index: obstacle voxels sorted by (column x, column y, z, x, y); a column covers
  // 2^column_shift x 2^column_shift voxel columns (1 x 1 unless the map is very wide).
  std::vector<ObstacleBox> boxes;
  std::vector<VoxelKey> keys;
  std::array<int, 3> key_min{1, 1, 1};
  std::array<int, 3> key_max{0, 0, 0};
  unsigned column_shift{0};
  int columns_y{0};
  std::vector<std::uint32_t> column_start;
  std::optional<AlignedBox> bounds;

  [[nodiscard]] AlignedBox voxelBox(const VoxelKey& key) const {
    const Vector3 lo(static_cast<double>(key.x - kKeyOffset),
                     static_cast<double>(key.y - kKeyOffset),
                     static_cast<double>(key.z - kKeyOffset));
    return AlignedBox(lo * resolution, (lo + Vector3::Ones()) * resolution);
  }

  [[nodiscard]] int columnX(int x) const { return (x - key_min[0]) >> column_shift; }
  [[nodiscard]] int columnY(int y) const { return (y - key_min[1]) >> column_shift; }

  /// Voxels the box covers (see addBox()); throws std::invalid_argument outside the key range.
  [[nodiscard]] KeyRange coveredKeys(const AlignedBox& box, const char* function) const {
    KeyRange range;
    for (int axis = 0; axis < 3; ++axis) {
      const double lo = std::floor(box.min()[axis] / resolution + kCoverTolerance);
      double hi = std::ceil(box.max()[axis] / resolution - kCoverTolerance) - 1.0;
      hi = std::max(hi, lo);
      if (lo < -kKeyOffset || hi > kMaxKey - kKeyOffset) {
        std::ostringstream message;
        message << function << ": box exceeds the octree's range of +-" << kKeyOffset * resolution
                << " m along axis " << axis;
        throw std::invalid_argument(message.str());
      }
      range.lo[static_cast<std::size_t>(axis)] = static_cast<int>(lo) + kKeyOffset;
      range.hi[static_cast<std::size_t>(axis)] = static_cast<int>(hi) + kKeyOffset;
    }
    return range;
  }

  /// Calls visit(index) for indexed voxels that may intersect `query` (a superset of those that
  /// do, in index order) until visit returns false; returns false when stopped early.
  template <class Visit>
  bool visitCandidates(const AlignedBox& query, Visit&& visit) const {
    if (keys.empty()) {
      return true;
    }
    std::array<int, 3> lo{};
    std::array<int, 3> hi{};
    for (int axis = 0; axis < 3; ++axis) {
      const auto a = static_cast<std::size_t>(axis);
      // One voxel of margin on each side absorbs rounding; the exact test follows.
      double l = std::floor(query.min()[axis] / resolution) - 1.0 + kKeyOffset;
      double h = std::floor(query.max()[axis] / resolution) + 1.0 + kKeyOffset;
      l = std::max(l, static_cast<double>(key_min[a]));
      h = std::min(h, static_cast<double>(key_max[a]));
      if (!(l <= h)) {
        return true;
      }
      lo[a] = static_cast<int>(l);
      hi[a] = static_cast<int>(h);
    }
    const int cx_end = columnX(hi[0]);
    const int cy_begin = columnY(lo[1]);
    const int cy_end = columnY(hi[1]);
    for (int cx = columnX(lo[0]); cx <= cx_end; ++cx) {
      for (int cy = cy_begin; cy <= cy_end; ++cy) {
        const auto column = static_cast<std::size_t>(cx) * static_cast<std::size_t>(columns_y) +
                            static_cast<std::size_t>(cy);
        const std::uint32_t begin = column_start[column];
        const std::uint32_t end = column_start[column + 1];
        if (begin == end) {
          continue;
        }
        const auto first = std::lower_bound(
            keys.begin() + begin, keys.begin() + end, lo[2],
            [](const VoxelKey& key, int z) { return static_cast<int>(key.z) < z; });
        for (auto i = static_cast<std::size_t>(first - keys.begin()); i < end; ++i) {
          const VoxelKey& key = keys[i];
          if (key.z > hi[2]) {
            break;
          }
          if (column_shift > 0 &&
              (key.x < lo[0] || key.x > hi[0] || key.y < lo[1] || key.y > hi[1])) {
            continue;
          }
          if (!visit(i)) {
            return false;
          }
        }
      }
    }
    return true;
  }

  /// Rebuilds the flat index from the octree's occupied leaves (pruned leaves expanded).
  void rebuild() {
    std::vector<std::pair<VoxelKey, float>> cells;
    std::size_t total = 0;
    for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end; ++it) {
      if (!tree->isNodeOccupied(*it)) {
        continue;
      }
      const unsigned level = kTreeDepth - it.getDepth();
      const std::size_t span = std::size_t{1} << level;
      if (level > 8 || total + span * span * span > kMaxVoxels) {
        throw std::runtime_error("ObstacleMap: occupied volume exceeds " +
                                 std::to_string(kMaxVoxels) + " leaf voxels");
      }
      total += span * span * span;
      const octomap::OcTreeKey base = it.getIndexKey();
      const float log_odds = it->getLogOdds();
      for (std::size_t dx = 0; dx < span; ++dx) {
        for (std::size_t dy = 0; dy < span; ++dy) {
          for (std::size_t dz = 0; dz < span; ++dz) {
            cells.push_back({VoxelKey{static_cast<std::uint16_t>(base[0] + dx),
                                      static_cast<std::uint16_t>(base[1] + dy),
                                      static_cast<std::uint16_t>(base[2] + dz)},
                             log_odds});
          }
        }
      }
    }
    keys.clear();
    boxes.clear();
    column_start.clear();
    bounds.reset();
    key_min = {1, 1, 1};
    key_max = {0, 0, 0};
    column_shift = 0;
    columns_y = 0;
    if (cells.empty()) {
      return;
    }
    key_min = {kMaxKey, kMaxKey, kMaxKey};
    key_max = {0, 0, 0};
    for (const auto& cell : cells) {
      for (int axis = 0; axis < 3; ++axis) {
        const auto a = static_cast<std::size_t>(axis);
        key_min[a] = std::min(key_min[a], cell.first[axis]);
        key_max[a] = std::max(key_max[a], cell.first[axis]);
      }
    }
    const auto columnCount = [&](unsigned shift) {
      const auto nx = static_cast<std::size_t>(((key_max[0] - key_min[0]) >> shift) + 1);
      const auto ny = static_cast<std::size_t>(((key_max[1] - key_min[1]) >> shift) + 1);
      return nx * ny;
    };
    while (columnCount(column_shift) > kMaxColumns) {
      ++column_shift;
    }
    columns_y = ((key_max[1] - key_min[1]) >> column_shift) + 1;
    const auto order = [&](const VoxelKey& k) {
      return std::make_tuple(columnX(k.x), columnY(k.y), k.z, k.x, k.y);
    };
    std::sort(cells.begin(), cells.end(),
              [&](const auto& a, const auto& b) { return order(a.first) < order(b.first); });
    column_start.assign(columnCount(column_shift) + 1, 0);
    keys.reserve(cells.size());
    boxes.reserve(cells.size());
    for (const auto& [key, log_odds] : cells) {
      keys.push_back(key);
      boxes.push_back(ObstacleBox{voxelBox(key), octomap::probability(log_odds)});
      const auto column =
          static_cast<std::size_t>(columnX(key.x)) * static_cast<std::size_t>(columns_y) +
          static_cast<std::size_t>(columnY(key.y));
      ++column_start[column + 1];
    }
    for (std::size_t c = 1; c < column_start.size(); ++c) {
      column_start[c] += column_start[c - 1];
    }
    const VoxelKey lo{static_cast<std::uint16_t>(key_min[0]),
                      static_cast<std::uint16_t>(key_min[1]),
                      static_cast<std::uint16_t>(key_min[2])};
    const VoxelKey hi{static_cast<std::uint16_t>(key_max[0]),
                      static_cast<std::uint16_t>(key_max[1]),
                      static_cast<std::uint16_t>(key_max[2])};
    bounds = voxelBox(lo).merged(voxelBox(hi));
  }

  /// Lazy-evaluated edits leave inner nodes stale; refresh them, prune, and re-index.
  void finishEdits() {
    tree->updateInnerOccupancy();
    tree->prune();
    rebuild();
  }

  void setVoxel(const VoxelKey& key, double probability) {
    tree->setNodeValue(octomap::OcTreeKey(key.x, key.y, key.z), octomap::logodds(probability),
                       true);
  }

  /// Deletion marks the voxel known-free (probability 0) instead of calling deleteNode(), which
  /// in OctoMap 1.9.7 destroys a node whose child array is still allocated once its last child
  /// is removed (an assertion failure, or a leak with assertions off).
  void markFree(const VoxelKey& key) { setVoxel(key, 0.0); }
};

ObstacleMap::ObstacleMap(double resolution) {
  if (!std::isfinite(resolution) || resolution <= 0.0) {
    std::ostringstream message;
    message << "ObstacleMap: resolution must be finite and > 0, got " << resolution;
    throw std::invalid_argument(message.str());
  }
  impl_ = std::make_unique<Impl>(std::make_unique<octomap::OcTree>(resolution));
}

ObstacleMap::ObstacleMap(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
ObstacleMap::ObstacleMap(const ObstacleMap& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
ObstacleMap& ObstacleMap::operator=(const ObstacleMap& other) {
  if (this != &other) {
    impl_ = std::make_unique<Impl>(*other.impl_);
  }
  return *this;
}
ObstacleMap::ObstacleMap(ObstacleMap&& other) noexcept = default;
ObstacleMap& ObstacleMap::operator=(ObstacleMap&& other) noexcept = default;
ObstacleMap::~ObstacleMap() = default;

ObstacleMap ObstacleMap::load(const std::string& path) {
  constexpr const char* kFunction = "ObstacleMap::load";
  const bool binary = endsWith(path, ".bt");
  if (!binary && !endsWith(path, ".ot")) {
    fileError(kFunction, path, "unsupported extension (expected .bt or .ot)");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    fileError(kFunction, path, "cannot open file for reading");
  }
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  if (file.bad()) {
    fileError(kFunction, path, "read error");
  }
  detail::OctreeHeader header;
  try {
    header = detail::validateOctree(
        bytes, binary ? detail::OctreeEncoding::kBinary : detail::OctreeEncoding::kFull);
  } catch (const std::runtime_error& e) {
    fileError(kFunction, path, e.what());
  }
  // Headers are parsed above; OctoMap reads only the validated node stream (its file-level
  // readers print progress to stderr).
  std::istringstream stream(bytes.substr(header.data_offset));
  auto tree = std::make_unique<octomap::OcTree>(header.resolution);
  // Occupied .bt leaves take the clamping maximum: probability 1 after configureTree().
  configureTree(*tree);
  if (header.node_count > 0) {
    if (binary) {
      tree->readBinaryData(stream);
    } else {
      tree->readData(stream);
    }
    if (!stream) {
      fileError(kFunction, path, "OctoMap could not read the node stream");
    }
  }
  auto impl = std::make_unique<Impl>(std::move(tree));
  try {
    impl->rebuild();
  } catch (const std::runtime_error& e) {
    fileError(kFunction, path, e.what());
  }
  return ObstacleMap(std::move(impl));
}

void ObstacleMap::save(const std::string& path) const {
  constexpr const char* kFunction = "ObstacleMap::save";
  const bool binary = endsWith(path, ".bt");
  if (!binary && !endsWith(path, ".ot")) {
    fileError(kFunction, path, "unsupported extension (expected .bt or .ot)");
  }
  std::ofstream file(path, std::ios::binary | std::ios::trunc);
  if (!file) {
    fileError(kFunction, path, "cannot open file for writing");
  }
  // The header is written here because OctoMap's file-level writers print to stderr; the format
  // is OctoMap's (readable by octovis and AbstractOcTree::read), with the resolution in full
  // precision.
  const octomap::OcTree& tree = *impl_->tree;
  file << (binary ? "# Octomap OcTree binary file\n" : "# Octomap OcTree file\n")
       << "# written by MRNAV\nid " << tree.getTreeType() << "\nsize " << tree.calcNumNodes()
       << "\nres " << std::setprecision(17) << tree.getResolution() << "\ndata\n";
  if (binary) {
    tree.writeBinaryData(file);
  } else {
    tree.writeData(file);
  }
  file.close();
  if (!file) {
    fileError(kFunction, path, "write error");
  }
}

void ObstacleMap::addBox(const AlignedBox& box, double existence_probability) {
  addBoxes({ObstacleBox{box, existence_probability}});
}

void ObstacleMap::addBoxes(const std::vector<ObstacleBox>& boxes) {
  constexpr const char* kFunction = "ObstacleMap::addBoxes";
  std::vector<KeyRange> ranges;
  ranges.reserve(boxes.size());
  double total = static_cast<double>(size());
  for (const ObstacleBox& obstacle : boxes) {
    requireProbability(obstacle.existence_probability, kFunction);
    ranges.push_back(impl_->coveredKeys(obstacle.box, kFunction));
    total += ranges.back().count();
    if (total > static_cast<double>(kMaxVoxels)) {
      throw std::invalid_argument(std::string(kFunction) + ": more than " +
                                  std::to_string(kMaxVoxels) + " leaf voxels");
    }
  }
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    const KeyRange& r = ranges[b];
    for (int x = r.lo[0]; x <= r.hi[0]; ++x) {
      for (int y = r.lo[1]; y <= r.hi[1]; ++y) {
        for (int z = r.lo[2]; z <= r.hi[2]; ++z) {
          impl_->setVoxel(VoxelKey{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                                   static_cast<std::uint16_t>(z)},
                          boxes[b].existence_probability);
        }
      }
    }
  }
  impl_->finishEdits();
}

void ObstacleMap::removeBox(const AlignedBox& box) {
  const KeyRange r = impl_->coveredKeys(box, "ObstacleMap::removeBox");
  std::vector<VoxelKey> doomed;
  impl_->visitCandidates(box, [&](std::size_t i) {
    const VoxelKey& key = impl_->keys[i];
    if (key.x >= r.lo[0] && key.x <= r.hi[0] && key.y >= r.lo[1] && key.y <= r.hi[1] &&
        key.z >= r.lo[2] && key.z <= r.hi[2]) {
      doomed.push_back(key);
    }
    return true;
  });
  for (const VoxelKey& key : doomed) {
    impl_->markFree(key);
  }
  impl_->finishEdits();
}

void ObstacleMap::boxesIntersecting(const AlignedBox& query, std::vector<ObstacleBox>& out) const {
  const auto& boxes = impl_->boxes;
  impl_->visitCandidates(query, [&](std::size_t i) {
    if (boxes[i].box.intersects(query)) {
      out.push_back(boxes[i]);
    }
    return true;
  });
}

bool ObstacleMap::anyIntersecting(const AlignedBox& query) const {
  const auto& boxes = impl_->boxes;
  return !impl_->visitCandidates(query,
                                 [&](std::size_t i) { return !boxes[i].box.intersects(query); });
}

void ObstacleMap::boxesNear(const geometry::ConvexPolytope& shape, double distance,
                            std::vector<ObstacleBox>& out) const {
  if (!std::isfinite(distance) || distance < 0.0) {
    std::ostringstream message;
    message << "ObstacleMap::boxesNear: distance must be finite and >= 0, got " << distance;
    throw std::invalid_argument(message.str());
  }
  if (shape.vertices().empty()) {
    throw std::invalid_argument("ObstacleMap::boxesNear: shape has no vertices");
  }
  const AlignedBox broad = shape.boundingBox().inflated(distance);
  const auto& boxes = impl_->boxes;
  impl_->visitCandidates(broad, [&](std::size_t i) {
    if (boxes[i].box.intersects(broad) && isWithinDistance(boxes[i].box, shape, distance)) {
      out.push_back(boxes[i]);
    }
    return true;
  });
}

void ObstacleMap::increaseUncertainty(std::mt19937_64& rng) {
  const double floor_probability = std::nextafter(0.5, 1.0);
  for (std::size_t i = 0; i < impl_->keys.size(); ++i) {
    const double p = impl_->boxes[i].existence_probability;
    const double sampled = p - detail::uniform01(rng) * (p - 0.5);
    impl_->setVoxel(impl_->keys[i], std::max(sampled, floor_probability));
  }
  impl_->finishEdits();
}

void ObstacleMap::leakObstacles(double p_leak, std::mt19937_64& rng) {
  const double big = static_cast<double>(kKeyOffset) * impl_->resolution * 2.0;
  leakObstacles(p_leak, AlignedBox(Vector3::Constant(-big), Vector3::Constant(big)), rng);
}

void ObstacleMap::leakObstacles(double p_leak, const AlignedBox& limits, std::mt19937_64& rng) {
  if (!(p_leak >= 0.0 && p_leak <= 1.0)) {
    std::ostringstream message;
    message << "ObstacleMap::leakObstacles: p_leak must be in [0, 1], got " << p_leak;
    throw std::invalid_argument(message.str());
  }
  static const auto kOffsets = neighbourOffsets();
  std::vector<std::pair<VoxelKey, double>> leaks;
  for (std::size_t i = 0; i < impl_->keys.size(); ++i) {
    if (detail::uniform01(rng) >= p_leak) {
      continue;
    }
    const auto& offset = kOffsets[detail::uniformIndex(rng, kOffsets.size())];
    const VoxelKey& source = impl_->keys[i];
    const int x = source.x + offset[0];
    const int y = source.y + offset[1];
    const int z = source.z + offset[2];
    if (std::min({x, y, z}) < 0 || std::max({x, y, z}) > kMaxKey) {
      continue;
    }
    const VoxelKey target{static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y),
                          static_cast<std::uint16_t>(z)};
    if (!limits.contains(impl_->voxelBox(target))) {
      continue;
    }
    leaks.emplace_back(target, impl_->boxes[i].existence_probability);
  }
  for (const auto& [target, probability] : leaks) {
    // Two leaks into one voxel, or a leak onto an obstacle: the larger probability wins.
    const octomap::OcTreeNode* node =
        impl_->tree->search(octomap::OcTreeKey(target.x, target.y, target.z));
    const bool occupied = node != nullptr && impl_->tree->isNodeOccupied(node);
    if (!occupied || probability > node->getOccupancy()) {
      impl_->setVoxel(target, probability);
    }
  }
  impl_->finishEdits();
}

void ObstacleMap::deleteObstacles(std::mt19937_64& rng) {
  std::vector<VoxelKey> doomed;
  for (std::size_t i = 0; i < impl_->keys.size(); ++i) {
    if (detail::uniform01(rng) < 1.0 - impl_->boxes[i].existence_probability) {
      doomed.push_back(impl_->keys[i]);
    }
  }
  for (const VoxelKey& key : doomed) {
    impl_->markFree(key);
  }
  impl_->finishEdits();
}

double ObstacleMap::resolution() const { return impl_->resolution; }
std::size_t ObstacleMap::size() const { return impl_->boxes.size(); }
std::optional<AlignedBox> ObstacleMap::bounds() const { return impl_->bounds; }
const std::vector<ObstacleBox>& ObstacleMap::boxes() const { return impl_->boxes; }
std::size_t ObstacleMap::octreeLeafCount() const { return impl_->tree->getNumLeafNodes(); }

}  // namespace mrnav::map
