#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>

#include "map/obstacle_map.hpp"
#include "test_maps.hpp"

namespace mrnav::map {
namespace {

using geometry::AlignedBox;

std::string tempPath(const std::string& name) { return ::testing::TempDir() + "mrnav_map_" + name; }

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

/// Expects load(path) to throw std::runtime_error whose message names the file and contains
/// `fragment`.
void expectLoadError(const std::string& path, const std::string& fragment) {
  try {
    (void)ObstacleMap::load(path);
    ADD_FAILURE() << "expected std::runtime_error for " << path;
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(fragment), std::string::npos) << what;
  }
}

TEST(MapIo, FullOtRoundTripKeepsProbabilities) {
  const ObstacleMap map = testing_support::randomBoxMap(21, 200);
  const std::string path = tempPath("roundtrip.ot");
  map.save(path);
  const ObstacleMap back = ObstacleMap::load(path);
  EXPECT_DOUBLE_EQ(back.resolution(), map.resolution());
  EXPECT_EQ(back.boxes(), map.boxes());
}

TEST(MapIo, BinaryBtRoundTripKeepsOccupancyWithProbabilityOne) {
  const ObstacleMap map = testing_support::randomBoxMap(22, 200);
  const std::string path = tempPath("roundtrip.bt");
  map.save(path);
  const ObstacleMap back = ObstacleMap::load(path);
  ASSERT_EQ(back.size(), map.size());
  for (std::size_t i = 0; i < map.size(); ++i) {
    EXPECT_EQ(back.boxes()[i].box, map.boxes()[i].box);
    EXPECT_EQ(back.boxes()[i].existence_probability, 1.0);
  }
}

TEST(MapIo, EmptyMapRoundTrips) {
  for (const char* name : {"empty.bt", "empty.ot"}) {
    const ObstacleMap map(0.25);
    map.save(tempPath(name));
    const ObstacleMap back = ObstacleMap::load(tempPath(name));
    EXPECT_TRUE(back.empty());
    EXPECT_DOUBLE_EQ(back.resolution(), 0.25);
  }
}

TEST(MapIo, SavingTwiceGivesIdenticalFiles) {
  const ObstacleMap map = testing_support::randomBoxMap(23, 50);
  map.save(tempPath("a.ot"));
  ObstacleMap(map).save(tempPath("b.ot"));
  EXPECT_EQ(readBytes(tempPath("a.ot")), readBytes(tempPath("b.ot")));
}

TEST(MapIo, ReadsFilesWrittenByOctoMap) {
  // tests/data/maps/octomap_small.*: OctoMap 1.9.7 updateNode() hits at three voxels (one hit
  // twice) and a miss at a fourth, written with OcTree::write() and OcTree::writeBinary().
  const std::string base = std::string(MRNAV_TEST_DATA_DIR) + "/maps/octomap_small";
  const ObstacleMap full = ObstacleMap::load(base + ".ot");
  ASSERT_EQ(full.size(), 3U);
  const std::vector<std::pair<AlignedBox, double>> expected{
      {AlignedBox(Vector3(-1.0, 2.0, 1.5), Vector3(-0.5, 2.5, 2.0)), 0.7},
      {AlignedBox(Vector3(0.0, 0.0, 0.0), Vector3(0.5, 0.5, 0.5)), 0.7},
      {AlignedBox(Vector3(1.0, 0.0, 0.0), Vector3(1.5, 0.5, 0.5)),
       0.7 * 0.7 / (0.7 * 0.7 + 0.3 * 0.3)}};
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(full.boxes()[i].box, expected[i].first);
    EXPECT_NEAR(full.boxes()[i].existence_probability, expected[i].second, 1e-6);
  }
  const ObstacleMap binary = ObstacleMap::load(base + ".bt");
  ASSERT_EQ(binary.size(), 3U);
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(binary.boxes()[i].box, expected[i].first);
    EXPECT_EQ(binary.boxes()[i].existence_probability, 1.0);
  }
}

TEST(MapIo, WrittenFilesAreReadableByOctoMap) {
  const ObstacleMap map = testing_support::randomBoxMap(26, 30);
  map.save(tempPath("interop.ot"));
  map.save(tempPath("interop.bt"));
  std::unique_ptr<octomap::AbstractOcTree> full(
      octomap::AbstractOcTree::read(tempPath("interop.ot")));
  ASSERT_NE(dynamic_cast<octomap::OcTree*>(full.get()), nullptr);
  octomap::OcTree binary(0.1);
  ASSERT_TRUE(binary.readBinary(tempPath("interop.bt")));
  EXPECT_DOUBLE_EQ(binary.getResolution(), 0.5);
  std::size_t occupied = 0;
  for (auto it = binary.begin_leafs(); it != binary.end_leafs(); ++it) {
    occupied += binary.isNodeOccupied(*it) ? std::size_t{1} << (3 * (16 - it.getDepth())) : 0;
  }
  EXPECT_EQ(occupied, map.size());
}

TEST(MapIo, MissingFileNamesTheFile) {
  expectLoadError(tempPath("does_not_exist.bt"), "cannot open");
}

TEST(MapIo, UnknownExtensionIsRejected) {
  writeBytes(tempPath("map.txt"), "hello");
  expectLoadError(tempPath("map.txt"), "extension");
  const ObstacleMap map(0.5);
  EXPECT_THROW(map.save(tempPath("map.png")), std::runtime_error);
}

TEST(MapIo, GarbageFileIsRejected) {
  writeBytes(tempPath("garbage.ot"), "this is not an octree\n\x01\x02");
  expectLoadError(tempPath("garbage.ot"), "not an OctoMap");
  writeBytes(tempPath("garbage.bt"), "");
  expectLoadError(tempPath("garbage.bt"), "not an OctoMap");
}

TEST(MapIo, TruncatedFilesAreRejected) {
  const ObstacleMap map = testing_support::randomBoxMap(24, 100);
  for (const char* name : {"trunc.bt", "trunc.ot"}) {
    const std::string path = tempPath(name);
    map.save(path);
    const std::string bytes = readBytes(path);
    for (std::size_t cut : {std::size_t{1}, std::size_t{7}, bytes.size() / 2}) {
      writeBytes(path, bytes.substr(0, bytes.size() - cut));
      expectLoadError(path, "");
    }
  }
}

TEST(MapIo, TrailingBytesAreRejected) {
  const ObstacleMap map = testing_support::randomBoxMap(25, 10);
  const std::string path = tempPath("trailing.ot");
  map.save(path);
  writeBytes(path, readBytes(path) + "xyz");
  expectLoadError(path, "trailing");
}

TEST(MapIo, CorruptHeadersAreRejected) {
  const std::string body = "# Octomap OcTree file\nid OcTree\nsize 0\n";
  writeBytes(tempPath("negres.ot"), body + "res -0.5\ndata\n");
  expectLoadError(tempPath("negres.ot"), "res");
  writeBytes(tempPath("color.ot"),
             "# Octomap OcTree file\nid ColorOcTree\nsize 0\nres 0.1\ndata\n");
  expectLoadError(tempPath("color.ot"), "ColorOcTree");
  writeBytes(tempPath("nodata.ot"), body + "res 0.5\n");
  expectLoadError(tempPath("nodata.ot"), "data");
  writeBytes(tempPath("count.ot"), "# Octomap OcTree file\nid OcTree\nsize 3\nres 0.5\ndata\n");
  expectLoadError(tempPath("count.ot"), "declares 3 nodes");
}

TEST(MapIo, CorruptNodeStreamIsRejected) {
  // A chain of single children deeper than 16 levels.
  std::string bytes = "# Octomap OcTree binary file\nid OcTree\nsize 18\nres 0.5\ndata\n";
  for (int level = 0; level < 17; ++level) {
    bytes += std::string("\x03\x00", 2);
  }
  writeBytes(tempPath("deep.bt"), bytes);
  expectLoadError(tempPath("deep.bt"), "deeper");
}

TEST(MapIo, SaveToMissingDirectoryNamesTheFile) {
  const ObstacleMap map(0.5);
  const std::string path = tempPath("no_such_dir/map.bt");
  try {
    map.save(path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos);
  }
}

}  // namespace
}  // namespace mrnav::map
