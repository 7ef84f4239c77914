// What the fuzzers feed (scripts/fuzz, libFuzzer; tests/unit/nodes/
// test_fuzz_corpus.cpp replays the corpus in every scripts/test run): every
// door a byte from outside passes through.
//   LCM, one target per link: the bytes as a subscription gets them (after
//     the datagram's channel), through the door (WireShape, LCM's decode:
//     admitAndDecode), the codec's field checks (LcmCodec::decode), and the
//     tick scheduler's tick checks (Input::keep, in lockstep and realtime).
//     The first byte picks the vehicle's rotor count (4, 6 or 8), the rest
//     is the message.
//   LCM datagrams: UdpmSocket's parse of the framing ("LC02", sequence, channel).
//   YAML: the first byte picks the loader (vehicle, controllers, links and
//     latency, mission, scenario, realtime scheduling), the rest is the file.
// Each returns whether the input was accepted (the seeds are: the replay
// test checks that, so a door that refuses everything fails it); a refused
// input must be refused cleanly, anything else (a crash, a sanitizer report,
// an exception out of a door) is a finding.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace kestrel_fuzz {

bool imu(const uint8_t* data, size_t size);
bool mocap(const uint8_t* data, size_t size);
bool rotorFeedback(const uint8_t* data, size_t size);
bool stateEstimate(const uint8_t* data, size_t size);
bool attitudeSetpoint(const uint8_t* data, size_t size);
bool rotorThrustSetpoint(const uint8_t* data, size_t size);
bool motorCommand(const uint8_t* data, size_t size);
bool udpmDatagram(const uint8_t* data, size_t size);
bool configYaml(const uint8_t* data, size_t size);

// A target by its name (the corpus folder's: imu, mocap, rotor_feedback,
// state_estimate, attitude_setpoint, rotor_thrust_setpoint, motor_command,
// udpm_datagram, config_yaml); null for another name.
using Target = bool (*)(const uint8_t*, size_t);
Target target(const std::string& name);
const std::vector<std::string>& targetNames();

// Valid inputs of a target, to start its corpus (scripts/fuzz --seed):
// a message of each link as the nodes encode it, the shipped YAML files.
std::vector<std::vector<uint8_t>> seeds(const std::string& name, const std::string& config_dir);

}  // namespace kestrel_fuzz
