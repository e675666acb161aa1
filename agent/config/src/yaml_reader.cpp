#include "swarmsweep/config/yaml_reader.hpp"

#include <cstdint>
#include <string>

namespace swarmsweep::config {

YamlSection::YamlSection(YAML::Node node, std::string path) : node_(node), path_(std::move(path)) {
  const std::string where = path_.empty() ? std::string("top level") : path_;
  if (node_ && !node_.IsNull() && !node_.IsMap()) throw ConfigError("config: " + where + ": expected a mapping of keys");
  if (!node_ || !node_.IsMap()) return;
  // yaml-cpp keeps both of a repeated key and answers with the first: the second would be ignored.
  std::set<std::string> keys;
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) throw ConfigError("config: " + where + ": keys must be plain names");
    if (!keys.insert(kv.first.Scalar()).second) throw ConfigError("config: duplicate key '" + key_path(kv.first.Scalar()) + "'");
  }
}

std::string YamlSection::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void YamlSection::fail(const std::string& key, const std::string& why) const {
  throw ConfigError("config: " + key_path(key) + ": " + why);
}

YAML::Node YamlSection::take(const std::string& key) {
  used_.insert(key);
  if (!node_ || node_.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
  YAML::Node child = node_[key];
  if (!child.IsDefined()) return YAML::Node(YAML::NodeType::Undefined);
  return child;
}

YamlSection YamlSection::section(const std::string& key) {
  YAML::Node child = take(key);
  if (child && !child.IsNull() && !child.IsMap()) fail(key, "expected a mapping of keys");
  return YamlSection(child ? child : YAML::Node(), key_path(key));
}

void YamlSection::finish() const {
  if (!node_ || !node_.IsMap()) return;
  for (const auto& kv : node_) {
    const auto key = kv.first.as<std::string>();
    if (!used_.count(key)) throw ConfigError("config: unknown key '" + key_path(key) + "'");
  }
}

std::string YamlSection::scalar_text(const YAML::Node& node) {
  if (node.IsScalar()) return node.Scalar();
  if (node.IsSequence()) return "a list";
  if (node.IsMap()) return "a mapping";
  return "nothing";
}

std::string YamlSection::type_name(double) { return "a number"; }
std::string YamlSection::type_name(int) { return "an integer"; }
std::string YamlSection::type_name(std::uint64_t) { return "a non-negative integer"; }
std::string YamlSection::type_name(bool) { return "true or false"; }
std::string YamlSection::type_name(const std::string&) { return "a string"; }

void require_positive(const YamlSection& s, const std::string& key, double value) {
  if (!(value > 0)) s.fail(key, "must be positive, got " + std::to_string(value));
}

void require_non_negative(const YamlSection& s, const std::string& key, double value) {
  if (!(value >= 0)) s.fail(key, "must not be negative, got " + std::to_string(value));
}

void require_range(const YamlSection& s, const std::string& key, double value, double lo, double hi) {
  if (!(value >= lo && value <= hi)) {
    s.fail(key, "must be within [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                    std::to_string(value));
  }
}

}  // namespace swarmsweep::config
