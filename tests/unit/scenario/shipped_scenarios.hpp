#pragma once
/// The scenario files the project ships (tests/data/scenarios and deploy/scenarios, except the
/// deliberately malformed `*bad*` ones), sorted, for tests that must hold for every one of them.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

namespace mrnav::scenario::testing {

inline std::vector<std::filesystem::path> shippedScenarios() {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path data(MRNAV_TEST_DATA_DIR);
  for (const auto& dir : {data / "scenarios", data / ".." / ".." / "deploy" / "scenarios"}) {
    for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
      if (entry.path().extension() == ".yaml" &&
          entry.path().stem().string().find("bad") == std::string::npos) {
        files.push_back(entry.path());
      }
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace mrnav::scenario::testing
