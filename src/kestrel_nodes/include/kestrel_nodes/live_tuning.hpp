// Live tuning over dynamic_reconfigure (docs/tuning.md): one server per node,
// on the node's private namespace (e.g. /ardrone/position_controller), for
// the fields its core struct declares tunable (tunableFields(), a subset of
// the same FieldTable the YAML loader reads through).
//
// The .cfg files (src/kestrel_nodes/cfg/) give names, types and descriptions
// only; their limits are +-inf so that dynamic_reconfigure never clamps a
// value on its own. The server's published minimum, maximum and default are
// set here from the table's limits and the loaded file. A request is written
// into a copy of the parameters flying and checked by the struct's own
// validate(), the YAML's checks (kestrel::tunedCopy): refused, it changes
// nothing, is logged as a WARN naming the field and the limit, and the
// server's config stays the old one (what the service call returns). An
// accepted one is logged (old -> new) and handed to `accept`, which passes
// it to the loop without blocking it (a LoopHandoff the loop pops at the
// start of its next tick).
//
// Everything here runs on the ROS callback thread, under the server's mutex
// (its requests and change() alike), so `accept` has one producer at a time:
// the LoopHandoff's single-producer rule holds.
#pragma once
#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/server.h>
#include <ros/ros.h>

#include <boost/thread/recursive_mutex.hpp>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "kestrel/common/field_values.hpp"

namespace kestrel_nodes {

// Config <-> the table's named values (through dynamic_reconfigure's message).
template <class Config>
std::vector<kestrel::FieldValue> configValues(const Config& c) {
  dynamic_reconfigure::Config msg;
  c.__toMessage__(msg);
  std::vector<kestrel::FieldValue> out;
  for (const auto& d : msg.doubles) out.push_back(kestrel::FieldValue::ofNumber(d.name, d.value));
  for (const auto& b : msg.bools) out.push_back(kestrel::FieldValue::ofFlag(b.name, b.value != 0));
  for (const auto& s : msg.strs) out.push_back(kestrel::FieldValue::ofText(s.name, s.value));
  return out;
}

// False (and the names in `missing`) when a value has no parameter of its name and type in Config.
template <class Config>
bool valuesToConfig(const std::vector<kestrel::FieldValue>& values, Config& c, std::string* missing = nullptr) {
  dynamic_reconfigure::Config msg;
  for (const kestrel::FieldValue& v : values) {
    if (v.kind == kestrel::FieldValue::Kind::kNumber) {
      dynamic_reconfigure::DoubleParameter d;
      d.name = v.name;
      d.value = v.number;
      msg.doubles.push_back(d);
    } else if (v.kind == kestrel::FieldValue::Kind::kFlag) {
      dynamic_reconfigure::BoolParameter b;
      b.name = v.name;
      b.value = v.flag;
      msg.bools.push_back(b);
    } else {
      dynamic_reconfigure::StrParameter s;
      s.name = v.name;
      s.value = v.text;
      msg.strs.push_back(s);
    }
  }
  c = Config::__getDefault__();
  const bool ok = c.__fromMessage__(msg);
  if (!ok && missing) {
    const std::vector<kestrel::FieldValue> known = configValues(c);
    for (const kestrel::FieldValue& v : values) {
      bool found = false;
      for (const kestrel::FieldValue& k : known) found = found || (k.name == v.name && k.kind == v.kind);
      if (!found) *missing += (missing->empty() ? "" : ", ") + v.name;
    }
  }
  return ok;
}

template <class Config, class P>
class LiveTuning {
 public:
  // The request's copy is checked by validate(flying, candidate, check)
  // (the struct's validate(), plus what it derives); accept(params) takes an
  // accepted one to the loop and returns false when it cannot (nothing
  // changes then, and the request is refused).
  using Validate = std::function<void(const P&, P&, kestrel::ParamCheck&)>;
  using Accept = std::function<bool(const P&)>;

  LiveTuning(const ros::NodeHandle& pnh, std::string who, std::string section, kestrel::FieldTable<P> table,
             const P& initial, Validate validate, Accept accept)
      : who_(std::move(who)),
        section_(std::move(section)),
        table_(std::move(table)),
        current_(initial),
        validate_(std::move(validate)),
        accept_(std::move(accept)),
        server_(mutex_, pnh) {
    std::vector<kestrel::FieldValue> lo = kestrel::fieldValues(table_, initial), hi = lo;
    for (size_t i = 0; i < lo.size(); ++i) {
      if (lo[i].kind == kestrel::FieldValue::Kind::kNumber) {
        kestrel::fieldLimits(table_, lo[i].name, lo[i].number, hi[i].number);
      } else if (lo[i].kind == kestrel::FieldValue::Kind::kFlag) {
        lo[i].flag = false;
        hi[i].flag = true;
      }
    }
    Config c;
    std::string missing;
    if (!valuesToConfig(lo, c, &missing))
      throw std::logic_error(who_ + ": the reconfigure .cfg has no parameter for " + missing);
    server_.setConfigMin(c);
    valuesToConfig(hi, c);
    server_.setConfigMax(c);
    valuesToConfig(kestrel::fieldValues(table_, initial), c);
    server_.setConfigDefault(c);
    server_.updateConfig(c);
    server_.setCallback([this](Config& config, uint32_t) { onRequest(config); });
  }

  // A change from elsewhere (another service) through the same checks, the
  // log and the handoff; the server's config follows it. False, with the
  // reason in `message`, when refused.
  bool change(const std::function<void(P&)>& edit, std::string& message) {
    boost::recursive_mutex::scoped_lock l(mutex_);
    P wanted = current_;
    edit(wanted);
    Config c;
    valuesToConfig(kestrel::fieldValues(table_, wanted), c);
    const bool ok = consider(c, message);
    server_.updateConfig(c);
    return ok;
  }

 private:
  void onRequest(Config& config) {
    std::string message;
    consider(config, message);
  }

  // config: the request in, the config the server keeps out (the new one, or the old).
  bool consider(Config& config, std::string& message) {
    kestrel::ParamCheck check(section_);
    P candidate;
    auto validate = [this](P& p, kestrel::ParamCheck& c) { validate_(current_, p, c); };
    if (!kestrel::tunedCopy(table_, current_, configValues(config), validate, candidate, check)) {
      message = "reconfigure refused, nothing changed: " + check.summary();
      ROS_WARN("%s: %s", who_.c_str(), message.c_str());
      valuesToConfig(kestrel::fieldValues(table_, current_), config);
      return false;
    }
    const std::string changes = kestrel::describeChanges(table_, current_, candidate);
    valuesToConfig(kestrel::fieldValues(table_, candidate), config);  // with what the checks derived
    if (changes.empty()) {
      message = "no change";
      return true;
    }
    if (!accept_(candidate)) {
      message = "reconfigure refused, nothing changed: the loop has not taken the previous changes yet (is it running?)";
      ROS_WARN("%s: %s", who_.c_str(), message.c_str());
      valuesToConfig(kestrel::fieldValues(table_, current_), config);
      return false;
    }
    current_ = candidate;
    message = changes + ", from the next tick";
    ROS_INFO("%s: %s", who_.c_str(), message.c_str());
    return true;
  }

  std::string who_, section_;
  kestrel::FieldTable<P> table_;
  P current_;
  Validate validate_;
  Accept accept_;
  boost::recursive_mutex mutex_;
  dynamic_reconfigure::Server<Config> server_;
};

}  // namespace kestrel_nodes
