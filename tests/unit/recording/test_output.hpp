#pragma once
// Where the recording tests leave their MCAP files: $MRNAV_RECORDING_TEST_OUT when set (the
// viewer.writer_mcap_read_back test reads them back with @mcap/core), else the gtest temp dir.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace mrnav::recording::test {

inline std::string outputPath(const std::string& name) {
  const char* dir = std::getenv("MRNAV_RECORDING_TEST_OUT");
  return (dir != nullptr && *dir != '\0' ? std::string(dir) + "/" : ::testing::TempDir()) + name;
}

/// Writes the mcap_check.mjs arguments that `path` must satisfy to path + ".expect".
inline void writeExpectation(const std::string& path, const std::string& arguments) {
  std::ofstream(path + ".expect") << arguments << "\n";
}

}  // namespace mrnav::recording::test
