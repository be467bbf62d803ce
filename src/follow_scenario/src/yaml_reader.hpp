#pragma once
// The checked YAML reader of scenario and family files (internal to follow_scenario):
// every error is one line "FILE:LINE:COL: key: what", unknown keys are refused, numbers
// are range-checked.
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <set>
#include <string>

#include "follow_scenario/scenario.hpp"

namespace follow::scenario::detail {

/// The YAML document of `path`; throws ScenarioError naming a missing file (as `what`)
/// or the line and column of a syntax error. Keep it non-const: a const node answers a
/// missing key with an invalid node that throws, where a plain one gives an undefined one.
inline YAML::Node load_yaml(const std::string& path, const std::string& what) {
  if (!std::filesystem::exists(path)) throw ScenarioError(path + ": " + what + " does not exist");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::ParserException& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1) +
                        ": not valid YAML: " + e.msg);
  }
}

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
    std::string at = file_;
    if (node.IsDefined() && node.Mark().line >= 0)
      at += ":" + std::to_string(node.Mark().line + 1) + ":" + std::to_string(node.Mark().column + 1);
    throw ScenarioError(at + ": " + key + ": " + what);
  }

  // Refuses keys nobody reads: a typo must not silently fall back to a default.
  void only(const YAML::Node& map, const std::string& key, std::initializer_list<const char*> allowed) const {
    if (!map.IsDefined()) return;
    if (!map.IsMap()) fail(map, key, "expected a mapping");
    std::set<std::string> ok(allowed.begin(), allowed.end());
    for (const auto& kv : map) {
      const std::string k = kv.first.as<std::string>();
      if (!ok.count(k)) {
        std::string list;
        for (const auto& a : ok) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, key.empty() ? k : key + "." + k, "unknown key (known: " + list + ")");
      }
    }
  }

  template <class T>
  T get(const YAML::Node& map, const std::string& key, const std::string& path, T fallback) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return fallback;
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      fail(n, path, "cannot read '" + YAML::Dump(n) + "' as " + type_name<T>());
    }
  }

  double number(const YAML::Node& map, const std::string& key, const std::string& path, double fallback,
                double lo, double hi) const {
    const double v = get<double>(map, key, path, fallback);
    if (!(v >= lo && v <= hi) || !std::isfinite(v))
      fail(map[key], path, std::to_string(v) + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  }

  Range range(const YAML::Node& map, const std::string& key, const std::string& path, Range fallback, double lo,
              double hi) const {
    const YAML::Node n = map[key];
    if (!n.IsDefined() || n.IsNull()) return fallback;
    if (n.IsScalar()) {
      const double v = number(map, key, path, 0, lo, hi);
      return {v, v};
    }
    if (!n.IsSequence() || n.size() != 2) fail(n, path, "expected [low, high]");
    Range r{n[0].as<double>(), n[1].as<double>()};
    if (!(r.lo >= lo && r.hi <= hi && r.lo <= r.hi))
      fail(n, path, "[" + std::to_string(r.lo) + ", " + std::to_string(r.hi) + "] must lie in [" +
                        std::to_string(lo) + ", " + std::to_string(hi) + "] with low <= high");
    return r;
  }

  Eigen::Vector2d point(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || n.size() != 2) fail(n, path, "expected a point [x, y]");
    try {
      return {n[0].as<double>(), n[1].as<double>()};
    } catch (const YAML::Exception&) {
      fail(n, path, "expected numbers [x, y]");
    }
  }

  /// The i-th element of sequence `seq` as T.
  template <class T>
  T get(const YAML::Node& seq, std::size_t i, const std::string& path) const {
    try {
      return seq[i].as<T>();
    } catch (const YAML::Exception&) {
      fail(seq[i], path, "cannot read '" + YAML::Dump(seq[i]) + "' as " + type_name<T>());
    }
  }

  /// [r, g, b] or [r, g, b, a], each in [0, 1].
  Colour colour(const YAML::Node& n, const std::string& path) const {
    if (!n.IsSequence() || (n.size() != 3 && n.size() != 4)) fail(n, path, "expected a colour [r, g, b]");
    double c[4] = {0, 0, 0, 1};
    for (std::size_t i = 0; i < n.size(); ++i) {
      c[i] = get<double>(n, i, path);
      if (!(c[i] >= 0.0 && c[i] <= 1.0)) fail(n[i], path, std::to_string(c[i]) + " is outside [0, 1]");
    }
    return {c[0], c[1], c[2], c[3]};
  }

  const std::string& file() const { return file_; }

 private:
  template <class T>
  static const char* type_name() {
    if constexpr (std::is_same_v<T, double>) return "a number";
    else if constexpr (std::is_same_v<T, int> || std::is_same_v<T, std::uint64_t>) return "an integer";
    else if constexpr (std::is_same_v<T, bool>) return "true or false";
    else return "a string";
  }
  std::string file_;
};

}  // namespace follow::scenario::detail
