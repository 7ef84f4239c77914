// One logged fast-path message decoded into CSV text, field by field in the
// order of kestrel_lcm.lcm (lcm_fields.hpp). The type is known by LCM's
// fingerprint (the first 8 bytes of every encoded message), so whatever
// the channel is called the right type decodes it. Before LCM's decode the
// bytes must have the type's shape (kestrel_nodes/lcm_codec.hpp, WireShape):
// a per-rotor count the size does not hold is refused, never handed to
// LCM's decode (which would resize to any count the bytes claim).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace kestrel_record {

// A scalar is one cell, an array one cell per element. Integers and
// booleans (0/1) as whole numbers, doubles with %.17g (they read back to
// the same bits).
struct FieldCells {
  std::string name;
  bool array{false};
  std::vector<std::string> cells;
};

struct DecodedMessage {
  std::string type;  // the LCM type's name, e.g. "imu_t"
  int64_t tick{0};
  std::vector<FieldCells> fields;
};

// Decodes data[0, size) as one of the seven types. Returns "" with out
// filled, or why the bytes are not one of them (out unchanged).
std::string decodeMessage(const uint8_t* data, int size, DecodedMessage& out);

// The seven type names the decoder knows, and each one's field names in
// order (what the CSV columns come from; the tests compare them with the
// .lcm file).
std::vector<std::string> knownTypes();
std::vector<std::string> fieldNames(const std::string& type);

}  // namespace kestrel_record
