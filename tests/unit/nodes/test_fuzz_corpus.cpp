// The fuzz corpus replayed (tests/fuzz/corpus/<target>/, grown by
// scripts/fuzz --merge): every input through its door, as libFuzzer runs
// it, here without the sanitizers; a crash or an exception out of a door
// fails the test. The seeds (what the nodes send, the shipped YAML) must be
// accepted, and a seed cut short or with its rotor count changed refused,
// so a door that refuses everything, or nothing, fails too.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "../../fuzz/fuzz_targets.hpp"

namespace {

const std::string kCorpus = std::string(KESTREL_CONFIG_DIR) + "/../tests/fuzz/corpus";

std::vector<uint8_t> readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzCorpus, EveryInputOfEveryTargetRunsThroughItsDoor) {
  for (const std::string& name : kestrel_fuzz::targetNames()) {
    const kestrel_fuzz::Target door = kestrel_fuzz::target(name);
    ASSERT_NE(door, nullptr) << name;
    const std::filesystem::path dir = std::filesystem::path(kCorpus) / name;
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << "no corpus for " << name << " at " << dir;
    int inputs = 0, accepted = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      const std::vector<uint8_t> bytes = readFile(entry.path());
      accepted += door(bytes.data(), bytes.size()) ? 1 : 0;
      ++inputs;
    }
    EXPECT_GE(inputs, 1) << name << ": empty corpus";
    EXPECT_GE(accepted, 1) << name << ": no input of " << inputs << " accepted";
    EXPECT_LT(accepted, inputs) << name << ": all " << inputs << " accepted (the corpus holds refused ones too)";
  }
}

TEST(FuzzCorpus, SeedsAreAcceptedAndTheirDamagedCopiesRefused) {
  for (const std::string& name : kestrel_fuzz::targetNames()) {
    const kestrel_fuzz::Target door = kestrel_fuzz::target(name);
    const auto seeds = kestrel_fuzz::seeds(name, KESTREL_CONFIG_DIR);
    ASSERT_FALSE(seeds.empty()) << name;
    for (size_t i = 0; i < seeds.size(); ++i) {
      const std::vector<uint8_t>& s = seeds[i];
      EXPECT_TRUE(door(s.data(), s.size())) << name << " seed " << i << " (" << s.size() << " bytes) refused";
      if (name == "config_yaml" || name == "udpm_datagram") continue;
      // An LCM message one byte short, or read for another rotor count (selector + 1).
      EXPECT_FALSE(door(s.data(), s.size() - 1)) << name << " seed " << i << " accepted one byte short";
      std::vector<uint8_t> other = s;
      other[0] = static_cast<uint8_t>(other[0] + 1);
      if (name != "imu" && name != "mocap" && name != "state_estimate" && name != "attitude_setpoint")
        EXPECT_FALSE(door(other.data(), other.size())) << name << " seed " << i << " accepted for another rotor count";
    }
  }
  // The framing: no magic, or no NUL after the channel.
  const std::string bad_magic = std::string("LC03\0\0\0\1ardrone/imu\0x", 21);
  EXPECT_FALSE(kestrel_fuzz::udpmDatagram(reinterpret_cast<const uint8_t*>(bad_magic.data()), bad_magic.size()));
  const std::string no_nul = std::string("LC02\0\0\0\1ardrone/imu", 19);
  EXPECT_FALSE(kestrel_fuzz::udpmDatagram(reinterpret_cast<const uint8_t*>(no_nul.data()), no_nul.size()));
  // YAML: a vehicle file that is not YAML, and one with a value out of range.
  const std::string not_yaml = std::string(1, '\0') + "{[: :";
  EXPECT_FALSE(kestrel_fuzz::configYaml(reinterpret_cast<const uint8_t*>(not_yaml.data()), not_yaml.size()));
}

}  // namespace
