// Strict YAML reading: every key must be known and given once, every value of the right type (a
// number finite); errors name the key.
#pragma once

#include "swarmsweep/config/config_error.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <type_traits>

namespace swarmsweep::config {

class YamlSection {
 public:
  YamlSection(YAML::Node node, std::string path);

  // Reads `key` into `value` if present (keeping the default otherwise).
  template <class T>
  void get(const std::string& key, T& value) {
    const YAML::Node child = take(key);
    if (!child) return;
    try {
      value = child.as<T>();
    } catch (const YAML::Exception&) {
      fail(key, "expected " + type_name(T{}) + ", got '" + scalar_text(child) + "'");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(value)) fail(key, "expected a finite number, got '" + scalar_text(child) + "'");
    }
  }
  // A nested mapping; absent = empty (all defaults).
  YamlSection section(const std::string& key);
  bool has(const std::string& key) const { return node_ && node_[key]; }
  YAML::Node raw(const std::string& key) { return take(key); }

  // Throws on any key that was never read.
  void finish() const;
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  std::string key_path(const std::string& key) const;

 private:
  YAML::Node take(const std::string& key);
  static std::string scalar_text(const YAML::Node& node);
  static std::string type_name(double);
  static std::string type_name(int);
  static std::string type_name(std::uint64_t);
  static std::string type_name(bool);
  static std::string type_name(const std::string&);

  YAML::Node node_;
  std::string path_;
  std::set<std::string> used_;
};

// Range checks that throw ConfigError naming the key.
void require_positive(const YamlSection& s, const std::string& key, double value);
void require_non_negative(const YamlSection& s, const std::string& key, double value);
void require_range(const YamlSection& s, const std::string& key, double value, double lo, double hi);

}  // namespace swarmsweep::config
