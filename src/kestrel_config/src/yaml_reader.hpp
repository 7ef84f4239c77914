// Typed reads from one YAML file that name the file and the field on
// failure. Private to kestrel_config.
#pragma once
#include "kestrel/attitude/law_registry.hpp"
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <string>

#include "kestrel/common/param_check.hpp"
#include "kestrel_config/config.hpp"

namespace kestrel_config {

class YamlReader {
 public:
  explicit YamlReader(const std::string& path) : path_(path) {
    try {
      root_ = YAML::LoadFile(path);
    } catch (const std::exception& e) {
      throw ConfigError(path + ": cannot read YAML: " + e.what());
    }
  }
  const YAML::Node& root() const { return root_; }

  YAML::Node node(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    if (!parent.IsMap() || !parent[key]) throw ConfigError(path_ + ": missing field '" + field + "'");
    return parent[key];
  }
  double number(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    const YAML::Node n = node(parent, key, field);
    try {
      return n.as<double>();
    } catch (const std::exception&) {
      throw ConfigError(path_ + ": field '" + field + "' must be a number");
    }
  }
  double number(const YAML::Node& parent, const std::string& key, const std::string& field, double fallback) const {
    return parent.IsMap() && parent[key] ? number(parent, key, field) : fallback;
  }
  std::string text(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    const YAML::Node n = node(parent, key, field);
    try {
      return n.as<std::string>();
    } catch (const std::exception&) {
      throw ConfigError(path_ + ": field '" + field + "' must be a string");
    }
  }
  Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& key, const std::string& field) const {
    const YAML::Node n = node(parent, key, field);
    if (!n.IsSequence() || n.size() != 3) throw ConfigError(path_ + ": field '" + field + "' must be a list of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      try {
        v[i] = n[i].as<double>();
      } catch (const std::exception&) {
        throw ConfigError(path_ + ": field '" + field + "[" + std::to_string(i) + "]' must be a number");
      }
    }
    return v;
  }
  bool has(const YAML::Node& parent, const std::string& key) const { return parent.IsMap() && parent[key]; }
  bool flag(const YAML::Node& parent, const std::string& key, const std::string& field, bool fallback) const {
    if (!has(parent, key)) return fallback;
    try {
      return parent[key].as<bool>();
    } catch (const std::exception&) {
      throw ConfigError(path_ + ": field '" + field + "' must be true or false");
    }
  }
  Eigen::Vector3d vec3(const YAML::Node& parent, const std::string& key, const std::string& field,
                       const Eigen::Vector3d& fallback) const {
    return has(parent, key) ? vec3(parent, key, field) : fallback;
  }
  uint64_t seed(const YAML::Node& parent, const std::string& key, const std::string& field, uint64_t fallback) const {
    if (!has(parent, key)) return fallback;
    try {
      return parent[key].as<uint64_t>();
    } catch (const std::exception&) {
      throw ConfigError(path_ + ": field '" + field + "' must be a non-negative integer");
    }
  }
  void check(const kestrel::ParamCheck& c) const {
    if (!c.ok()) throw ConfigError(path_ + ": " + c.summary());
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  YAML::Node root_;
};

// One block of gains per attitude law under `att` (field names `f`.<law>.*):
// every block required (all = true, the controllers file) or only those
// present (a scenario's attitude_gains override). Defined in config.cpp.
void readAttitudeGains(const YamlReader& r, const YAML::Node& att, const std::string& f, bool all,
                       kestrel::AttitudeLawParams& a);

}  // namespace kestrel_config
