#pragma once
/// Validation of serialized OctoMap octrees before OctoMap parses them (internal).
///
/// OctoMap's readers trust their input: a truncated or corrupt stream makes them read
/// uninitialised bytes and recurse without bound. ObstacleMap::load() therefore checks the
/// header and walks the node stream here, with bounds and depth checks, and hands OctoMap only
/// well-formed data.

#include <cstddef>
#include <string>

namespace mrnav::map::detail {

/// `.bt`: 2 bytes of child codes per inner node. `.ot`: float log-odds + child mask per node.
enum class OctreeEncoding { kBinary, kFull };

/// What the header of a serialized octree declares.
struct OctreeHeader {
  std::string id;
  std::size_t node_count{0};
  double resolution{0.0};
  std::size_t data_offset{0};
};

/// Parses the header and checks the node stream of `bytes`: tree id "OcTree", finite resolution
/// > 0, a node stream that is complete, no deeper than 16 levels, free of NaN log-odds, holds
/// exactly the declared number of nodes and is followed by no trailing bytes. Throws
/// std::runtime_error with a description (without the file name) on the first problem.
OctreeHeader validateOctree(const std::string& bytes, OctreeEncoding encoding);

}  // namespace mrnav::map::detail
