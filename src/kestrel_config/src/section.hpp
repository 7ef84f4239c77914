// A cursor on one section of one YAML file: it knows the file and the
// section's path ("scenario.wind.turbulence"), so every typed read and every
// refusal names the file and the full field without the caller spelling it.
// Reading a whole parameter struct goes through its FieldTable (the same
// table its validate() checks), which also refuses keys the table does not
// know. Private to kestrel_config.
#pragma once
#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "kestrel/attitude/law_registry.hpp"
#include "kestrel/chain/chain_config.hpp"
#include "kestrel/common/field_table.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel_config/config.hpp"

namespace kestrel_config {

class Section {
 public:
  // The whole file (path "").
  static Section load(const std::string& file);
  Section(std::string file, YAML::Node node, std::string path)
      : file_(std::move(file)), node_(std::move(node)), path_(std::move(path)) {}

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  std::string field(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const std::string& key) const { return node_.IsMap() && node_[key]; }

  Section child(const std::string& key) const;                  // required map
  std::optional<Section> optionalChild(const std::string& key) const;
  std::vector<Section> list(const std::string& key) const;      // required sequence: key[0], key[1], ...

  // A list element that is itself a value ([x, y, z] or a number).
  Eigen::Vector3d selfVec3() const;
  double selfNumber() const;
  std::vector<std::string> keys() const;  // of a map section

  double number(const std::string& key) const;
  double number(const std::string& key, double fallback) const { return has(key) ? number(key) : fallback; }
  Eigen::Vector3d vec3(const std::string& key) const;
  Eigen::Vector3d vec3(const std::string& key, const Eigen::Vector3d& fallback) const {
    return has(key) ? vec3(key) : fallback;
  }
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const { return has(key) ? text(key) : fallback; }
  bool flag(const std::string& key) const;
  bool flag(const std::string& key, bool fallback) const { return has(key) ? flag(key) : fallback; }
  uint64_t seed(const std::string& key, uint64_t fallback) const;
  // An enum through its EnumNames table; refusal lists the names.
  template <class E, class Names>
  E choice(const std::string& key, const Names& names, E fallback) const {
    return has(key) ? choice<E>(key, names) : fallback;
  }
  template <class E, class Names>
  E choice(const std::string& key, const Names& names) const {  // required
    const std::string s = text(key);
    E e{};
    if (!names.parse(s, e)) fail(key, "must be one of " + names.list() + " (got '" + s + "')");
    return e;
  }

  // Refuses a key that is not in `known` (a misspelt optional key would
  // otherwise silently mean "default").
  void onlyKeys(const std::vector<std::string>& known) const;

  // Reads every field of `table` that the section gives into `p`. Required
  // fields must be there unless `override_only` (a scenario's override of a
  // struct already loaded). Keys neither in the table nor in `extra_keys`
  // are refused.
  template <class P>
  void read(const kestrel::FieldTable<P>& table, P& p, bool override_only = false,
            const std::vector<std::string>& extra_keys = {}) const;

  // Runs p.validate() with this section's path in front of every field.
  template <class P, class... Args>
  void validate(const P& p, const Args&... args) const {
    kestrel::ParamCheck c(path_);
    p.validate(c, args...);
    check(c);
  }
  // Runs a check with this section's path in front of every field.
  template <class F>
  void checkWith(const F& f) const {
    kestrel::ParamCheck c(path_);
    f(c);
    check(c);
  }
  void check(const kestrel::ParamCheck& c) const {
    if (!c.ok()) throw ConfigError(file_ + ": " + c.summary());
  }
  [[noreturn]] void fail(const std::string& key, const std::string& why) const {
    throw ConfigError(file_ + ": field '" + field(key) + "' " + why);
  }

 private:
  YAML::Node at(const std::string& key) const;  // required
  std::string file_;
  YAML::Node node_;
  std::string path_;
};

template <class P>
void Section::read(const kestrel::FieldTable<P>& table, P& p, bool override_only,
                   const std::vector<std::string>& extra_keys) const {
  using Kind = typename kestrel::FieldTable<P>::Kind;
  if (node_.IsMap()) {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.as<std::string>();
      const auto* f = table.find(k);
      bool extra = false;
      for (const std::string& e : extra_keys) extra |= e == k;
      if ((!f || f->need == kestrel::Need::kDerived) && !extra) {
        std::string known = table.keys();
        for (const std::string& e : extra_keys) known += (known.empty() ? "" : ", ") + e;
        fail(k, "is not known (expected one of " + known + ")");
      }
    }
  } else if (node_ && !node_.IsNull()) {
    throw ConfigError(file_ + ": field '" + path_ + "' must be a map");
  }
  for (const auto& f : table.fields()) {
    if (f.need == kestrel::Need::kDerived) continue;
    if (!has(f.key)) {
      if (f.need == kestrel::Need::kRequired && !override_only) at(f.key);  // throws "missing field"
      continue;
    }
    switch (f.kind) {
      case Kind::kNumber: f.number(p) = f.unit.toStored(number(f.key)); break;
      case Kind::kVector: {
        const Eigen::Vector3d v = vec3(f.key);
        f.vector(p) = {f.unit.toStored(v.x()), f.unit.toStored(v.y()), f.unit.toStored(v.z())};
        break;
      }
      case Kind::kFlag: f.flag(p) = flag(f.key); break;
      case Kind::kSeed: f.seed(p) = seed(f.key, f.seed(p)); break;
      case Kind::kCount: {
        const double v = number(f.key);
        if (v != std::floor(v) || std::abs(v) > 1e9) fail(f.key, "must be a whole number (got " + std::to_string(v) + ")");
        f.count(p) = static_cast<int>(v);
        break;
      }
      case Kind::kChoice: {
        const std::string s = text(f.key);
        if (!f.parse(p, s)) fail(f.key, "must be one of " + f.choices + " (got '" + s + "')");
        break;
      }
    }
  }
}

// One block of gains per attitude law under `att`: every block required
// (all = true, the controllers file) or only those present, each key then
// optional (a scenario's attitude_gains override). Defined in config.cpp.
void readAttitudeGains(const Section& att, bool all, kestrel::AttitudeLawParams& a);
// A latency block (links file, or a scenario's override) into the chain, checked.
void readLatency(const Section& lat, kestrel::ChainConfig& c, bool override_only);

// A scenario's `mission:` block (loadMission reads it from a file).
kestrel::MissionParams readMission(const Section& mission);

}  // namespace kestrel_config
