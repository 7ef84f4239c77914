// kestrel_lcm_to_csv's library (kestrel_record/log_to_csv.hpp) on logs
// written here with LCM's own writer: the CSV layout, the tick summary
// (a missing, repeated or late tick is reported, exactly once), and bad
// logs (undecodable events, a log cut short, a corrupted header, garbage
// between events) counted, never a crash.
#include <gtest/gtest.h>
#include <lcm/lcm-cpp.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "kestrel_lcm/imu_t.hpp"
#include "kestrel_lcm/mocap_t.hpp"
#include "kestrel_lcm/rotor_feedback_t.hpp"
#include "kestrel_record/decoded_message.hpp"
#include "kestrel_record/log_to_csv.hpp"
#include "kestrel_record/tick_account.hpp"

namespace fs = std::filesystem;
using kestrel_record::convertLog;

namespace {

class Workdir {
 public:
  Workdir() {
    char tmpl[] = "/tmp/test_lcm_log_conversion.XXXXXX";
    path_ = ::mkdtemp(tmpl);
  }
  ~Workdir() { fs::remove_all(path_); }
  std::string operator/(const std::string& f) const { return path_ + "/" + f; }

 private:
  std::string path_;
};

void appendRaw(lcm::LogFile& log, const std::string& channel, std::vector<uint8_t> bytes, int64_t utime) {
  lcm::LogEvent e;
  e.eventnum = 0;
  e.timestamp = utime;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(bytes.size());
  e.data = bytes.data();
  ASSERT_EQ(log.writeEvent(&e), 0);
}

template <typename Msg>
void append(lcm::LogFile& log, const std::string& channel, const Msg& m, int64_t utime) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  appendRaw(log, channel, std::move(bytes), utime);
}

kestrel_lcm::imu_t imu(int64_t tick) {
  kestrel_lcm::imu_t m{};
  m.tick = tick;
  m.t = 0.001 * static_cast<double>(tick);
  m.origin_ns = 1000 + tick;
  for (int i = 0; i < 3; ++i) m.gyro[i] = 0.1 * (i + 1) + 0.2 * static_cast<double>(tick);
  m.truth_attitude[0] = 1.0;
  return m;
}

// An IMU log of the given ticks, in that order, on channel ardrone/imu.
void writeImuLog(const std::string& path, const std::vector<int64_t>& ticks) {
  lcm::LogFile log(path, "w");
  ASSERT_TRUE(log.good());
  for (const int64_t k : ticks) append(log, "ardrone/imu", imu(k), 1700000000000000 + k);
}

std::vector<std::string> readLines(const std::string& path) {
  std::ifstream f(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(f, l);) lines.push_back(l);
  return lines;
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

std::vector<int64_t> range(int64_t from, int64_t to) {
  std::vector<int64_t> v;
  for (int64_t k = from; k < to; ++k) v.push_back(k);
  return v;
}

// kestrel_lcm.lcm's structs and their fields, in declaration order.
std::vector<std::pair<std::string, std::vector<std::string>>> lcmFileStructs() {
  std::ifstream f(std::string(KESTREL_CONFIG_DIR) + "/../src/kestrel_lcm/lcm/kestrel_lcm.lcm");
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  const std::regex open(R"(^\s*struct\s+(\w+)\s*\{)"), field(R"(^\s*\w+\s+(\w+)\s*(\[[^\]]*\])?\s*;)");
  for (std::string line; std::getline(f, line);) {
    line = line.substr(0, line.find("//"));
    std::smatch m;
    if (std::regex_search(line, m, open)) out.emplace_back(m[1], std::vector<std::string>{});
    else if (!out.empty() && std::regex_search(line, m, field)) out.back().second.push_back(m[1]);
  }
  return out;
}

}  // namespace

TEST(LcmFields, EveryStructOfTheLcmFileInDeclarationOrder) {
  const auto structs = lcmFileStructs();
  ASSERT_EQ(structs.size(), 7u) << "kestrel_lcm.lcm: expected the seven fast-path structs";
  ASSERT_EQ(kestrel_record::knownTypes().size(), structs.size());
  for (const auto& [type, fields] : structs)
    EXPECT_EQ(kestrel_record::fieldNames(type), fields)
        << type << ": lcm_fields.hpp lists other fields (or another order) than kestrel_lcm.lcm";
}

TEST(TickAccount, CountsLostDuplicatedAndLateTicks) {
  kestrel_record::TickAccount a;
  for (const int64_t k : {10, 11, 13, 12, 12, 15, 14, 16}) a.add(k);
  EXPECT_EQ(a.messages(), 8);
  EXPECT_EQ(a.firstTick(), 10);
  EXPECT_EQ(a.lastTick(), 16);
  EXPECT_EQ(a.lost(), 0) << "every tick 10..16 came";
  EXPECT_EQ(a.duplicated(), 1) << "tick 12 came twice";
  EXPECT_EQ(a.outOfOrder(), 2) << "12 after 13, 14 after 15";
  kestrel_record::TickAccount gap;
  for (const int64_t k : {0, 1, 2, 5, 6}) gap.add(k);
  EXPECT_EQ(gap.lost(), 2) << "ticks 3 and 4 missing";
  EXPECT_EQ(kestrel_record::TickAccount().lost(), 0);
}

TEST(LogToCsv, CsvLayoutAndValuesReadBackExactly) {
  Workdir w;
  {
    lcm::LogFile log(w / "run.log", "w");
    ASSERT_TRUE(log.good());
    for (int64_t k = 0; k < 5; ++k) {
      append(log, "ardrone/imu", imu(k), 100 + k);
      kestrel_lcm::mocap_t mc{};
      mc.tick = k;
      mc.has_measurement = k % 2;
      mc.attitude[0] = 1.0;
      append(log, "ardrone/mocap", mc, 200 + k);
      kestrel_lcm::rotor_feedback_t fb{};
      fb.tick = k;
      fb.n = k == 2 ? 2 : 4;  // one message with fewer rotors: empty cells
      fb.speed.assign(static_cast<size_t>(fb.n), 300.0 + static_cast<double>(k));
      fb.power.assign(static_cast<size_t>(fb.n), 1.0 / 3.0);
      append(log, "ardrone/rotor_feedback", fb, 300 + k);
    }
  }
  const auto s = convertLog(w / "run.log", w / "csv");
  EXPECT_TRUE(s.clean());
  EXPECT_EQ(s.vehicle, "ardrone");
  EXPECT_EQ(s.events, 15);
  ASSERT_EQ(s.links.size(), 3u);
  const auto imu_lines = readLines(w / "csv/imu.csv");
  ASSERT_EQ(imu_lines.size(), 6u) << "header + 5 rows";
  EXPECT_EQ(imu_lines[0],
            "log_utime,tick,t,origin_ns,gyro_0,gyro_1,gyro_2,specific_force_0,specific_force_1,specific_force_2,"
            "truth_attitude_0,truth_attitude_1,truth_attitude_2,truth_attitude_3,truth_angular_velocity_0,"
            "truth_angular_velocity_1,truth_angular_velocity_2");
  const auto row3 = splitCsv(imu_lines[4]);
  ASSERT_EQ(row3.size(), 17u);
  EXPECT_EQ(row3[0], "103");
  EXPECT_EQ(row3[1], "3");
  EXPECT_EQ(std::strtod(row3[2].c_str(), nullptr), imu(3).t) << "t printed as " << row3[2];
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(std::strtod(row3[4 + i].c_str(), nullptr), imu(3).gyro[i]) << "gyro_" << i << " printed as " << row3[4 + i];
  const auto mocap_lines = readLines(w / "csv/mocap.csv");
  ASSERT_EQ(mocap_lines.size(), 6u);
  EXPECT_EQ(splitCsv(mocap_lines[0])[4], "has_measurement");
  EXPECT_EQ(splitCsv(mocap_lines[1])[4], "0");
  EXPECT_EQ(splitCsv(mocap_lines[2])[4], "1");
  const auto fb_lines = readLines(w / "csv/rotor_feedback.csv");
  ASSERT_EQ(fb_lines.size(), 6u);
  EXPECT_EQ(fb_lines[0], "log_utime,tick,t,origin_ns,n,speed_0,speed_1,speed_2,speed_3,power_0,power_1,power_2,power_3");
  EXPECT_EQ(fb_lines[3], "302,2,0,0,2,302,302,,,0.33333333333333331,0.33333333333333331,,")
      << "n = 2 of the widest 4: two empty cells per array";
  std::ifstream j(w / "csv/summary.json");
  const auto summary = nlohmann::json::parse(j);
  EXPECT_EQ(summary["links"]["imu"]["messages"], 5);
  EXPECT_EQ(summary["links"]["imu"]["lost"], 0);
  EXPECT_EQ(summary["links"]["rotor_feedback"]["type"], "rotor_feedback_t");
}

TEST(LogToCsv, OneMissingTickIsOneLost) {
  Workdir w;
  std::vector<int64_t> ticks = range(0, 1000);
  ticks.erase(ticks.begin() + 500);
  writeImuLog(w / "gap.log", ticks);
  const auto s = convertLog(w / "gap.log", w / "csv");
  const auto& imu = s.links.at("imu").ticks;
  EXPECT_EQ(imu.lost(), 1) << "tick 500 missing";
  EXPECT_EQ(imu.duplicated(), 0);
  EXPECT_EQ(imu.outOfOrder(), 0);
  EXPECT_EQ(imu.messages(), 999);
  EXPECT_FALSE(s.clean());
  std::ifstream j(w / "csv/summary.json");
  EXPECT_EQ(nlohmann::json::parse(j)["links"]["imu"]["lost"], 1);
}

TEST(LogToCsv, RepeatedAndLateTicksAreReported) {
  Workdir w;
  writeImuLog(w / "dup.log", {0, 1, 2, 2, 4, 3, 5});
  const auto s = convertLog(w / "dup.log", w / "csv");
  const auto& imu = s.links.at("imu").ticks;
  EXPECT_EQ(imu.lost(), 0);
  EXPECT_EQ(imu.duplicated(), 1);
  EXPECT_EQ(imu.outOfOrder(), 1);
  EXPECT_EQ(readLines(w / "csv/imu.csv").size(), 8u) << "every message is a row, the repeated one too";
}

TEST(LogToCsv, UndecodableEventsAreCountedNotConverted) {
  Workdir w;
  {
    lcm::LogFile log(w / "bad.log", "w");
    append(log, "ardrone/imu", imu(0), 1);
    appendRaw(log, "ardrone/imu", {1, 2, 3}, 2);  // shorter than a fingerprint
    std::vector<uint8_t> bytes(static_cast<size_t>(imu(1).getEncodedSize()));
    imu(1).encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    bytes[0] ^= 0xff;  // another fingerprint
    appendRaw(log, "ardrone/imu", bytes, 3);
    bytes[0] ^= 0xff;
    bytes.pop_back();  // the right type, a byte short
    appendRaw(log, "ardrone/imu", bytes, 4);
    // A rotor_feedback_t whose count claims a million rotors.
    kestrel_lcm::rotor_feedback_t fb{};
    fb.n = 1;
    fb.speed = {1.0};
    fb.power = {1.0};
    std::vector<uint8_t> f(static_cast<size_t>(fb.getEncodedSize()));
    fb.encode(f.data(), 0, static_cast<int>(f.size()));
    f[32] = 0x00; f[33] = 0x0f; f[34] = 0x42; f[35] = 0x40;  // n = 1000000 (offset: hash, tick, t, origin_ns)
    appendRaw(log, "ardrone/rotor_feedback", f, 5);
    append(log, "ardrone/imu", imu(1), 6);
  }
  const auto s = convertLog(w / "bad.log", w / "csv");
  EXPECT_EQ(s.links.at("imu").undecodable, 3);
  EXPECT_EQ(s.links.at("imu").ticks.messages(), 2);
  EXPECT_EQ(s.links.at("imu").ticks.lost(), 0);
  EXPECT_EQ(s.links.at("rotor_feedback").undecodable, 1);
  EXPECT_NE(s.links.at("rotor_feedback").first_problem.find("1000000"), std::string::npos)
      << s.links.at("rotor_feedback").first_problem;
  EXPECT_FALSE(fs::exists(w / "csv/rotor_feedback.csv")) << "no decodable event, no CSV";
  EXPECT_FALSE(s.clean());
}

TEST(LogToCsv, ALogCutShortKeepsItsWholeEvents) {
  Workdir w;
  writeImuLog(w / "cut.log", range(0, 100));
  const auto whole = fs::file_size(w / "cut.log");
  fs::resize_file(w / "cut.log", whole - 10);
  const auto s = convertLog(w / "cut.log", w / "csv");
  EXPECT_EQ(s.links.at("imu").ticks.messages(), 99) << "the last event lost its tail";
  EXPECT_EQ(s.links.at("imu").ticks.lost(), 0);
  EXPECT_GT(s.unread_bytes, 0);
  EXPECT_FALSE(s.stopped_because.empty());
  EXPECT_FALSE(s.clean());
}

TEST(LogToCsv, ACorruptedLengthStopsReadingWithoutAllocatingIt) {
  Workdir w;
  writeImuLog(w / "len.log", range(0, 10));
  const auto event_bytes = fs::file_size(w / "len.log") / 10;
  {
    std::fstream f(w / "len.log", std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(5 * event_bytes + 24));  // the 6th event's data length
    const char huge[4] = {0x7f, static_cast<char>(0xff), static_cast<char>(0xff), static_cast<char>(0xff)};
    f.write(huge, 4);
  }
  const auto s = convertLog(w / "len.log", w / "csv");
  EXPECT_EQ(s.links.at("imu").ticks.messages(), 5);
  EXPECT_NE(s.stopped_because.find("claims"), std::string::npos) << s.stopped_because;
  EXPECT_EQ(s.unread_bytes, static_cast<int64_t>(5 * event_bytes));
}

TEST(LogToCsv, GarbageBetweenEventsIsSkippedAndCountedWithTheEventBeforeIt) {
  Workdir w;
  writeImuLog(w / "a.log", range(0, 5));
  writeImuLog(w / "b.log", range(5, 10));
  const std::string garbage = "bytes that are no LCM event";
  {
    std::ofstream out(w / "g.log", std::ios::binary);
    out << std::ifstream(w / "a.log", std::ios::binary).rdbuf();
    out << garbage;
    out << std::ifstream(w / "b.log", std::ios::binary).rdbuf();
  }
  const auto s = convertLog(w / "g.log", w / "csv");
  // LCM's reader refuses an event followed by garbage ("Invalid header
  // after log data"): tick 4 goes with the garbage, the events after it
  // are read.
  const auto event_bytes = static_cast<int64_t>(fs::file_size(w / "a.log") / 5);
  EXPECT_EQ(s.links.at("imu").ticks.messages(), 9);
  EXPECT_EQ(s.links.at("imu").ticks.lost(), 1) << "tick 4, the event before the garbage";
  EXPECT_EQ(s.links.at("imu").ticks.lastTick(), 9);
  EXPECT_EQ(s.skipped_bytes, event_bytes + static_cast<int64_t>(garbage.size()));
  EXPECT_EQ(s.unread_bytes, 0);
  EXPECT_FALSE(s.clean());
}

TEST(LogToCsv, SeveralVehiclesNeedAChoice) {
  Workdir w;
  {
    lcm::LogFile log(w / "two.log", "w");
    append(log, "a/imu", imu(0), 1);
    append(log, "b/imu", imu(0), 2);
    append(log, "b/imu", imu(1), 3);
  }
  try {
    convertLog(w / "two.log", w / "csv");
    FAIL() << "expected a refusal: the log holds vehicles a and b";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--vehicle"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(w / "csv")) << "nothing written on a refusal";
  const auto s = convertLog(w / "two.log", w / "csv", "b");
  EXPECT_EQ(s.links.at("imu").ticks.messages(), 2);
  EXPECT_EQ(s.other_vehicles, 1);
  EXPECT_THROW(convertLog(w / "two.log", w / "csv", "c"), std::runtime_error);
}

TEST(LogToCsv, AMissingOrForeignFileIsAClearError) {
  Workdir w;
  EXPECT_THROW(convertLog(w / "none.log", w / "csv"), std::runtime_error);
  { std::ofstream(w / "text.log") << "not an event log\n"; }
  const auto s = convertLog(w / "text.log", w / "csv");
  EXPECT_EQ(s.events, 0);
  EXPECT_GT(s.unread_bytes + s.skipped_bytes, 0);
}
