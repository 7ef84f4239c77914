#include "section.hpp"

#include <cmath>

namespace kestrel_config {

Section Section::load(const std::string& file) {
  try {
    return Section(file, YAML::LoadFile(file), "");
  } catch (const YAML::Exception& e) {
    throw ConfigError(file + ": cannot read YAML: " + e.what());
  }
}

YAML::Node Section::at(const std::string& key) const {
  if (!has(key)) throw ConfigError(file_ + ": missing field '" + field(key) + "'");
  return node_[key];
}

Section Section::child(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsMap()) fail(key, "must be a map");
  return Section(file_, n, field(key));
}

std::optional<Section> Section::optionalChild(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<Section> Section::list(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsSequence()) fail(key, "must be a list");
  std::vector<Section> out;
  for (size_t i = 0; i < n.size(); ++i) out.emplace_back(file_, n[i], field(key) + "[" + std::to_string(i) + "]");
  return out;
}

double Section::number(const std::string& key) const {
  const YAML::Node n = at(key);
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
}

Eigen::Vector3d Section::vec3(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsSequence() || n.size() != 3) fail(key, "must be a list of 3 numbers");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = n[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key + "[" + std::to_string(i) + "]", "must be a number");
    }
  }
  return v;
}

std::string Section::text(const std::string& key) const {
  const YAML::Node n = at(key);
  try {
    return n.as<std::string>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a string");
  }
}

bool Section::flag(const std::string& key) const {
  const YAML::Node n = at(key);
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

uint64_t Section::seed(const std::string& key, uint64_t fallback) const {
  if (!has(key)) return fallback;
  try {
    return at(key).as<uint64_t>();
  } catch (const YAML::Exception&) {
    fail(key, "must be a non-negative integer");
  }
}

Eigen::Vector3d Section::selfVec3() const {
  if (!node_.IsSequence() || node_.size() != 3) throw ConfigError(file_ + ": field '" + path_ + "' must be [x, y, z]");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) {
    try {
      v[i] = node_[i].as<double>();
    } catch (const YAML::Exception&) {
      v[i] = std::nan("");
    }
    if (!std::isfinite(v[i])) throw ConfigError(file_ + ": field '" + path_ + "' must be a finite number");
  }
  return v;
}

double Section::selfNumber() const {
  double v = std::nan("");
  try {
    v = node_.as<double>();
  } catch (const YAML::Exception&) {
  }
  if (!std::isfinite(v)) throw ConfigError(file_ + ": field '" + path_ + "' must be a finite number");
  return v;
}

std::vector<std::string> Section::keys() const {
  std::vector<std::string> out;
  if (node_.IsMap())
    for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

void Section::onlyKeys(const std::vector<std::string>& known) const {
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.as<std::string>();
    bool ok = false;
    std::string names;
    for (const std::string& n : known) {
      ok |= k == n;
      names += (names.empty() ? "" : ", ") + n;
    }
    if (!ok) fail(k, "is not known (expected one of " + names + ")");
  }
}

}  // namespace kestrel_config
