#include "kestrel_record/decoded_message.hpp"

#include <cinttypes>
#include <cstdio>
#include <exception>

#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_record/lcm_fields.hpp"

namespace kestrel_record {
namespace {

std::string formatDouble(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

// The visitor of lcm_fields.hpp that turns each field into its cells.
class CellFormatter {
 public:
  explicit CellFormatter(std::vector<FieldCells>& out) : out_(out) {}
  void number(const char* name, double v) { scalar(name, formatDouble(v)); }
  void number(const char* name, int64_t v) { scalar(name, std::to_string(v)); }
  void number(const char* name, int32_t v) { scalar(name, std::to_string(v)); }
  void number(const char* name, int8_t v) { scalar(name, std::to_string(static_cast<int>(v))); }
  void flag(const char* name, int8_t v) { scalar(name, v != 0 ? "1" : "0"); }
  void numbers(const char* name, const double* v, size_t n) {
    FieldCells f{name, true, {}};
    f.cells.reserve(n);
    for (size_t i = 0; i < n; ++i) f.cells.push_back(formatDouble(v[i]));
    out_.push_back(std::move(f));
  }

 private:
  void scalar(const char* name, std::string text) { out_.push_back(FieldCells{name, false, {std::move(text)}}); }
  std::vector<FieldCells>& out_;
};

int64_t bigEndian(const uint8_t* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = (v << 8) | p[i];
  return bytes == 4 ? static_cast<int64_t>(static_cast<int32_t>(v)) : static_cast<int64_t>(v);
}

// The wire shape the bytes must have to be decoded as Lcm: for a type with
// a per-rotor count, the shape of the count the bytes carry (so a count
// the message's size does not hold is refused at the door).
template <typename Lcm>
std::string admitAndFill(const uint8_t* data, int size, const char* type, DecodedMessage& out) {
  kestrel_nodes::WireShape shape = kestrel_nodes::LcmCodec(0).shape<Lcm>();
  if (shape.count_offset >= 0) {
    if (size < shape.count_offset + 4) return std::string(type) + ": " + std::to_string(size) + " bytes, too short for its count n";
    const int64_t n = bigEndian(data + shape.count_offset, 4);
    if (n < 0 || n > size / 8)
      return std::string(type) + ": count n = " + std::to_string(n) + " does not fit a message of " + std::to_string(size) + " bytes";
    shape = kestrel_nodes::LcmCodec(static_cast<size_t>(n)).shape<Lcm>();
  }
  Lcm msg;
  const kestrel_nodes::Decoded d = kestrel_nodes::admitAndDecode(shape, data, size, msg);
  if (!d.ok()) return std::string(type) + ": " + d.what();
  DecodedMessage m;
  m.type = type;
  m.tick = msg.tick;
  CellFormatter f(m.fields);
  try {
    visitFields(msg, f);
  } catch (const std::exception& e) {
    return std::string(type) + ": " + e.what();
  }
  out = std::move(m);
  return "";
}

struct TypeEntry {
  const char* name;
  int64_t hash;
  std::string (*decode)(const uint8_t*, int, const char*, DecodedMessage&);
};

const std::vector<TypeEntry>& types() {
  static const std::vector<TypeEntry> all = {
      {"imu_t", kestrel_lcm::imu_t::getHash(), &admitAndFill<kestrel_lcm::imu_t>},
      {"mocap_t", kestrel_lcm::mocap_t::getHash(), &admitAndFill<kestrel_lcm::mocap_t>},
      {"rotor_feedback_t", kestrel_lcm::rotor_feedback_t::getHash(), &admitAndFill<kestrel_lcm::rotor_feedback_t>},
      {"state_estimate_t", kestrel_lcm::state_estimate_t::getHash(), &admitAndFill<kestrel_lcm::state_estimate_t>},
      {"attitude_setpoint_t", kestrel_lcm::attitude_setpoint_t::getHash(), &admitAndFill<kestrel_lcm::attitude_setpoint_t>},
      {"rotor_thrust_setpoint_t", kestrel_lcm::rotor_thrust_setpoint_t::getHash(),
       &admitAndFill<kestrel_lcm::rotor_thrust_setpoint_t>},
      {"motor_command_t", kestrel_lcm::motor_command_t::getHash(), &admitAndFill<kestrel_lcm::motor_command_t>},
  };
  return all;
}

// A message of each type with one rotor, for the field names.
template <typename Lcm>
std::vector<std::string> namesOf() {
  Lcm m{};
  std::vector<FieldCells> cells;
  CellFormatter f(cells);
  visitFields(m, f);
  std::vector<std::string> names;
  for (const auto& c : cells) names.push_back(c.name);
  return names;
}

}  // namespace

std::string decodeMessage(const uint8_t* data, int size, DecodedMessage& out) {
  if (size < 8) return std::to_string(size) + " bytes: shorter than LCM's 8-byte type fingerprint";
  const int64_t hash = bigEndian(data, 8);
  for (const auto& t : types())
    if (t.hash == hash) return t.decode(data, size, t.name, out);
  char buf[64];
  std::snprintf(buf, sizeof(buf), "fingerprint 0x%016" PRIx64, static_cast<uint64_t>(hash));
  return std::string(buf) + " is none of the seven fast-path types (kestrel_lcm.lcm)";
}

std::vector<std::string> knownTypes() {
  std::vector<std::string> names;
  for (const auto& t : types()) names.push_back(t.name);
  return names;
}

std::vector<std::string> fieldNames(const std::string& type) {
  if (type == "imu_t") return namesOf<kestrel_lcm::imu_t>();
  if (type == "mocap_t") return namesOf<kestrel_lcm::mocap_t>();
  if (type == "rotor_feedback_t") return namesOf<kestrel_lcm::rotor_feedback_t>();
  if (type == "state_estimate_t") return namesOf<kestrel_lcm::state_estimate_t>();
  if (type == "attitude_setpoint_t") return namesOf<kestrel_lcm::attitude_setpoint_t>();
  if (type == "rotor_thrust_setpoint_t") return namesOf<kestrel_lcm::rotor_thrust_setpoint_t>();
  if (type == "motor_command_t") return namesOf<kestrel_lcm::motor_command_t>();
  return {};
}

}  // namespace kestrel_record
