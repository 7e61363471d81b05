#include "core/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace mrnav::core {

namespace {
std::string joinLines(const std::vector<std::string>& lines) {
  std::string text = "invalid configuration:";
  for (const auto& l : lines) {
    text += "\n  " + l;
  }
  return text;
}
}  // namespace

ConfigError::ConfigError(std::vector<std::string> violations)
    : std::runtime_error(joinLines(violations)), violations_(std::move(violations)) {}

void Violations::add(const std::string& path, const std::string& message) {
  items_.push_back((path.empty() ? std::string("<root>") : path) + ": " + message);
}

void Violations::throwIfAny() const {
  if (!items_.empty()) {
    throw ConfigError(items_);
  }
}

std::string joinPath(const std::string& prefix, const std::string& key) {
  if (prefix.empty() || prefix == "<root>") {
    return key;
  }
  return prefix + "." + key;
}

namespace detail {

std::string describeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Undefined:
      return "nothing";
    case YAML::NodeType::Null:
      return "null";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a sequence of " + std::to_string(node.size());
    case YAML::NodeType::Map:
      return "a map";
  }
  return "?";
}

std::string shortestRoundTrip(double value) {
  if (std::isnan(value)) {
    return ".nan";
  }
  if (std::isinf(value)) {
    return value > 0 ? ".inf" : "-.inf";
  }
  char buffer[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof(buffer), "%.*g", precision, value);
    if (std::strtod(buffer, nullptr) == value) {
      break;
    }
  }
  return buffer;
}

void Loader::reportUnknown() const {
  if (!node_.IsMap()) {
    return;
  }
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    if (std::find(known_.begin(), known_.end(), key) == known_.end()) {
      std::string expected;
      for (const auto& k : known_) {
        expected += (expected.empty() ? "" : ", ") + k;
      }
      out_.add(joinPath(path_, key), "unknown key (expected one of: " + expected + ")");
    }
  }
}

}  // namespace detail

YAML::Node loadYamlFile(const std::string& file) {
  std::ifstream in(file);
  if (!in) {
    throw ConfigError({file + ": cannot open file"});
  }
  try {
    return YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw ConfigError({file + ": YAML syntax error: " + e.what()});
  }
}

}  // namespace mrnav::core
