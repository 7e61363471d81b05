#include "map/octree_format.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace mrnav::map::detail {
namespace {

constexpr int kTreeDepth = 16;
constexpr const char* kBinaryFirstLine = "# Octomap OcTree binary file";
constexpr const char* kFullFirstLine = "# Octomap OcTree file";

[[noreturn]] void fail(const std::string& message) { throw std::runtime_error(message); }

bool nextLine(const std::string& bytes, std::size_t& pos, std::string& line) {
  if (pos >= bytes.size()) {
    return false;
  }
  const std::size_t end = bytes.find('\n', pos);
  if (end == std::string::npos) {
    line = bytes.substr(pos);
    pos = bytes.size();
  } else {
    line = bytes.substr(pos, end - pos);
    pos = end + 1;
  }
  if (!line.empty() && line.back() == '\r') {
    line.pop_back();
  }
  return true;
}

OctreeHeader parseHeader(const std::string& bytes, OctreeEncoding encoding) {
  const std::string first = encoding == OctreeEncoding::kBinary ? kBinaryFirstLine : kFullFirstLine;
  std::size_t pos = 0;
  std::string line;
  if (!nextLine(bytes, pos, line) || line.compare(0, first.size(), first) != 0) {
    fail("not an OctoMap " + std::string(encoding == OctreeEncoding::kBinary ? ".bt" : ".ot") +
         " file (first line must start with '" + first + "')");
  }
  OctreeHeader header;
  bool has_id = false;
  bool has_size = false;
  bool has_res = false;
  while (true) {
    if (!nextLine(bytes, pos, line)) {
      fail("header ends before the 'data' line");
    }
    std::istringstream tokens(line);
    std::string keyword;
    tokens >> keyword;
    if (keyword.empty() || keyword[0] == '#') {
      continue;
    }
    if (keyword == "data") {
      break;
    }
    std::string value;
    tokens >> value;
    std::string extra;
    if (value.empty() || (tokens >> extra)) {
      fail("malformed header line '" + line + "'");
    }
    if (keyword == "id") {
      header.id = value;
      has_id = true;
    } else if (keyword == "size") {
      std::istringstream in(value);
      unsigned long long count = 0;
      if (value[0] == '-' || !(in >> count) || !in.eof()) {
        fail("header 'size' must be a non-negative integer, got '" + value + "'");
      }
      header.node_count = static_cast<std::size_t>(count);
      has_size = true;
    } else if (keyword == "res") {
      std::istringstream in(value);
      double res = 0.0;
      if (!(in >> res) || !in.eof() || !std::isfinite(res) || res <= 0.0) {
        fail("header 'res' must be a finite number > 0, got '" + value + "'");
      }
      header.resolution = res;
      has_res = true;
    } else {
      fail("unknown header keyword '" + keyword + "'");
    }
  }
  if (!has_id || !has_size || !has_res) {
    fail("header lacks one of 'id', 'size', 'res'");
  }
  if (header.id != "OcTree") {
    fail("tree type '" + header.id + "' is not supported (only 'OcTree')");
  }
  header.data_offset = pos;
  return header;
}

/// Walks the node stream iteratively; returns the number of nodes.
std::size_t walkNodes(const std::string& bytes, std::size_t pos, OctreeEncoding encoding) {
  const std::size_t record = encoding == OctreeEncoding::kBinary ? 2 : sizeof(float) + 1;
  std::size_t count = 1;  // the root
  // Depths of nodes whose record is still to be read, in stream (depth-first) order.
  std::vector<int> pending{0};
  while (!pending.empty()) {
    const int depth = pending.back();
    pending.pop_back();
    if (bytes.size() - pos < record) {
      fail("node stream is truncated");
    }
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data() + pos);
    pos += record;
    std::vector<int> children;
    if (encoding == OctreeEncoding::kFull) {
      float log_odds = 0.0F;
      std::memcpy(&log_odds, data, sizeof(float));
      if (std::isnan(log_odds)) {
        fail("node stream holds a NaN log-odds value");
      }
      const unsigned mask = data[sizeof(float)];
      for (int child = 0; child < 8; ++child) {
        if (((mask >> static_cast<unsigned>(child)) & 1U) != 0) {
          children.push_back(depth + 1);
        }
      }
    } else {
      const unsigned codes =
          static_cast<unsigned>(data[0]) | (static_cast<unsigned>(data[1]) << 8U);
      for (unsigned child = 0; child < 8; ++child) {
        const unsigned code = (codes >> (2U * child)) & 3U;
        if (code != 0) {
          ++count;
        }
        if (code == 3U) {
          children.push_back(depth + 1);
        }
      }
    }
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (*it > (encoding == OctreeEncoding::kBinary ? kTreeDepth - 1 : kTreeDepth)) {
        fail("node stream is deeper than the 16 levels of an OcTree");
      }
      if (encoding == OctreeEncoding::kFull) {
        ++count;
      }
      pending.push_back(*it);
    }
  }
  if (pos != bytes.size()) {
    fail("unexpected " + std::to_string(bytes.size() - pos) + " trailing bytes after the tree");
  }
  return count;
}

}  // namespace

OctreeHeader validateOctree(const std::string& bytes, OctreeEncoding encoding) {
  const OctreeHeader header = parseHeader(bytes, encoding);
  std::size_t nodes = 0;
  if (header.data_offset < bytes.size()) {
    nodes = walkNodes(bytes, header.data_offset, encoding);
  }
  if (nodes != header.node_count) {
    fail("header declares " + std::to_string(header.node_count) + " nodes but the stream holds " +
         std::to_string(nodes));
  }
  return header;
}

}  // namespace mrnav::map::detail
