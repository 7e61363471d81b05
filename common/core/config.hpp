#pragma once
/// Strict, self-describing configuration structs (conventions: "Configuration").
///
/// A config struct lists its fields once, in a member template
///
///   template <class V> void visitFields(V& v) {
///     v("max_velocity", max_velocity, "maximum speed [m/s], > 0");
///     v("qp", qp, "trajectory optimisation");          // nested config struct
///   }
///   void validate(mrnav::core::Violations& out, const std::string& path) const;  // optional
///
/// and that one list drives YAML loading (unknown keys are errors, missing keys keep their
/// defaults), validation with dotted paths, and printing of the effective values.
/// Supported field types: bool, integers, double, std::string, Vector3, std::vector<double>,
/// std::vector<std::string>, enums with ADL `toString(E)` / `parseEnum(const std::string&, E&)`,
/// nested config structs, and std::vector of nested config structs.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/types.hpp"

namespace mrnav::core {

/// Thrown once per load with every violation found, each prefixed by its dotted path.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> violations);
  [[nodiscard]] const std::vector<std::string>& violations() const { return violations_; }

 private:
  std::vector<std::string> violations_;
};

/// Accumulates violations; `throwIfAny()` raises one ConfigError listing all of them.
class Violations {
 public:
  void add(const std::string& path, const std::string& message);
  /// Adds "path: must be <what>, got <value>" when `ok` is false.
  template <class T>
  void require(bool ok, const std::string& path, const std::string& what, const T& value) {
    if (!ok) {
      std::ostringstream s;
      s << "must be " << what << ", got " << value;
      add(path, s.str());
    }
  }
  [[nodiscard]] bool empty() const { return items_.empty(); }
  [[nodiscard]] const std::vector<std::string>& items() const { return items_; }
  void throwIfAny() const;

 private:
  std::vector<std::string> items_;
};

/// Joins a dotted path.
std::string joinPath(const std::string& prefix, const std::string& key);

/// The body of an enum's `parseEnum(text, value)`: finds the value in `all` whose ADL
/// `toString()` equals `text`; false (value unchanged) when none does.
template <class E, class Range>
[[nodiscard]] bool parseEnumByName(const std::string& text, E& value, const Range& all) {
  for (const E candidate : all) {
    if (text == toString(candidate)) {
      value = candidate;
      return true;
    }
  }
  return false;
}
template <class E>
[[nodiscard]] bool parseEnumByName(const std::string& text, E& value,
                                   std::initializer_list<E> all) {
  return parseEnumByName<E, std::initializer_list<E>>(text, value, all);
}

namespace detail {

template <class T, class = void>
struct IsConfig : std::false_type {};
struct NullVisitor {
  template <class F>
  void operator()(const char*, F&, const char*) {}
};
template <class T>
struct IsConfig<T,
                std::void_t<decltype(std::declval<T&>().visitFields(std::declval<NullVisitor&>()))>>
    : std::true_type {};

template <class T, class = void>
struct HasValidate : std::false_type {};
template <class T>
struct HasValidate<T, std::void_t<decltype(std::declval<const T&>().validate(
                          std::declval<Violations&>(), std::declval<const std::string&>()))>>
    : std::true_type {};

template <class T>
struct IsVector : std::false_type {};
template <class T, class A>
struct IsVector<std::vector<T, A>> : std::true_type {};

std::string describeNode(const YAML::Node& node);
/// Shortest decimal text that reads back as exactly `value` (0.1 prints as "0.1").
std::string shortestRoundTrip(double value);

class Loader {
 public:
  Loader(const YAML::Node& node, std::string path, Violations& out)
      : node_(node), path_(std::move(path)), out_(out) {}

  template <class F>
  void operator()(const char* key, F& field, const char* /*doc*/) {
    known_.emplace_back(key);
    if (!node_.IsMap()) {
      return;
    }
    const YAML::Node child = node_[key];
    if (!child.IsDefined() || child.IsNull()) {
      return;
    }
    load(child, joinPath(path_, key), field, out_);
  }

  /// Reports keys of the node that no field claimed.
  void reportUnknown() const;

  template <class F>
  static void load(const YAML::Node& n, const std::string& path, F& field, Violations& out) {
    if constexpr (IsConfig<F>::value) {
      if (!n.IsMap()) {
        out.add(path, "must be a map, got " + describeNode(n));
        return;
      }
      Loader inner(n, path, out);
      field.visitFields(inner);
      inner.reportUnknown();
    } else if constexpr (std::is_same_v<F, Vector3>) {
      if (!n.IsSequence() || n.size() != 3) {
        out.add(path, "must be a sequence of 3 numbers, got " + describeNode(n));
        return;
      }
      for (int i = 0; i < 3; ++i) {
        double v = 0;
        if (!scalar(n[i], joinPath(path, std::to_string(i)), v, out)) {
          return;
        }
        field[i] = v;
      }
    } else if constexpr (IsVector<F>::value) {
      if (!n.IsSequence()) {
        out.add(path, "must be a sequence, got " + describeNode(n));
        return;
      }
      F result;
      result.resize(n.size());
      for (std::size_t i = 0; i < n.size(); ++i) {
        load(n[i], path + "[" + std::to_string(i) + "]", result[i], out);
      }
      field = std::move(result);
    } else if constexpr (std::is_enum_v<F>) {
      std::string text;
      if (!scalar(n, path, text, out)) {
        return;
      }
      F value{};
      if (!parseEnum(text, value)) {
        out.add(path, "unknown value '" + text + "'");
        return;
      }
      field = value;
    } else {
      F value{};
      if (scalar(n, path, value, out)) {
        field = value;
      }
    }
  }

 private:
  template <class S>
  static bool scalar(const YAML::Node& n, const std::string& path, S& value, Violations& out) {
    if (!n.IsScalar()) {
      out.add(path, "must be a scalar, got " + describeNode(n));
      return false;
    }
    try {
      value = n.as<S>();
      return true;
    } catch (const YAML::Exception&) {
      out.add(path, "cannot be read as " + typeName<S>() + ", got '" + n.Scalar() + "'");
      return false;
    }
  }
  template <class S>
  static std::string typeName() {
    if constexpr (std::is_same_v<S, bool>) {
      return "a boolean";
    } else if constexpr (std::is_integral_v<S>) {
      return std::is_signed_v<S> ? "an integer" : "a non-negative integer";
    } else if constexpr (std::is_floating_point_v<S>) {
      return "a number";
    } else {
      return "a string";
    }
  }

  const YAML::Node& node_;
  std::string path_;
  Violations& out_;
  std::vector<std::string> known_;
};

class Validator {
 public:
  Validator(std::string path, Violations& out) : path_(std::move(path)), out_(out) {}
  template <class F>
  void operator()(const char* key, const F& field, const char* /*doc*/) {
    run(joinPath(path_, key), field, out_);
  }
  template <class F>
  static void run(const std::string& path, const F& field, Violations& out) {
    if constexpr (IsConfig<F>::value) {
      Validator inner(path, out);
      const_cast<F&>(field).visitFields(inner);  // visitFields only reads through this visitor
      if constexpr (HasValidate<F>::value) {
        field.validate(out, path);
      }
    } else if constexpr (IsVector<F>::value) {
      for (std::size_t i = 0; i < field.size(); ++i) {
        run(path + "[" + std::to_string(i) + "]", field[i], out);
      }
    }
  }

 private:
  std::string path_;
  Violations& out_;
};

class Printer {
 public:
  Printer(YAML::Emitter& e, bool with_docs) : e_(e), with_docs_(with_docs) {}
  template <class F>
  void operator()(const char* key, const F& field, const char* doc) {
    e_ << YAML::Key << key << YAML::Value;
    emit(field);
    if (with_docs_ && doc != nullptr && *doc != '\0') {
      e_ << YAML::Comment(doc);
    }
  }
  template <class F>
  void emit(const F& field) {
    if constexpr (IsConfig<F>::value) {
      e_ << YAML::BeginMap;
      const_cast<F&>(field).visitFields(*this);
      e_ << YAML::EndMap;
    } else if constexpr (std::is_same_v<F, Vector3>) {
      e_ << YAML::Flow << YAML::BeginSeq << field.x() << field.y() << field.z() << YAML::EndSeq;
    } else if constexpr (IsVector<F>::value) {
      e_ << YAML::BeginSeq;
      for (const auto& item : field) {
        emit(item);
      }
      e_ << YAML::EndSeq;
    } else if constexpr (std::is_enum_v<F>) {
      e_ << std::string(toString(field));
    } else if constexpr (std::is_floating_point_v<F>) {
      e_ << shortestRoundTrip(static_cast<double>(field));
    } else {
      e_ << field;
    }
  }

 private:
  YAML::Emitter& e_;
  bool with_docs_;
};

}  // namespace detail

/// Loads `Config` from a YAML node strictly and validates it; throws ConfigError listing every
/// violation (unknown keys, wrong types, out-of-range values) with its dotted path under `path`.
template <class Config>
Config loadConfig(const YAML::Node& node, const std::string& path = "") {
  Config config{};
  Violations out;
  if (node.IsDefined() && !node.IsNull()) {
    detail::Loader::load(node, path.empty() ? std::string("<root>") : path, config, out);
  }
  if (out.empty()) {
    detail::Validator::run(path, config, out);
  }
  out.throwIfAny();
  return config;
}

/// Validates an in-memory config; throws ConfigError listing every violation.
template <class Config>
void validateConfig(const Config& config, const std::string& path = "") {
  Violations out;
  detail::Validator::run(path, config, out);
  out.throwIfAny();
}

/// `config` after validateConfig(): for constructors that validate in their initialiser list.
template <class Config>
[[nodiscard]] Config validated(Config config, const std::string& path = "") {
  validateConfig(config, path);
  return config;
}

/// YAML text of the effective values (with field documentation as comments if requested).
template <class Config>
std::string describeConfig(const Config& config, bool with_docs = false) {
  YAML::Emitter e;
  detail::Printer p(e, with_docs);
  p.emit(config);
  return e.c_str();
}

/// Reads a YAML file; throws ConfigError naming the file on I/O or syntax errors.
YAML::Node loadYamlFile(const std::string& file);

}  // namespace mrnav::core
