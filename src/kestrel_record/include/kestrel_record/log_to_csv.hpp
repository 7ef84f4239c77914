// An LCM event log of the fast path (lcm_recorder's lcm.log, or lcm-logger's)
// into one CSV per link and a summary of each link's ticks
// (docs/recording.md, "The CSV files"):
//   OUT/<link>.csv    link = the channel without its vehicle prefix
//                     ("ardrone/imu" -> imu.csv). Columns: log_utime (the
//                     event's time stamp, microseconds since the epoch),
//                     then every field of the message in kestrel_lcm.lcm's
//                     order, an array as name_0, name_1, ...; an array
//                     sized by n gets the largest n in the log, with empty
//                     cells where a message has fewer. Booleans 0/1,
//                     doubles %.17g. One row per decodable event, in log order.
//   OUT/summary.json  per link: channel, type, messages, first and last
//                     tick, lost, duplicated and out-of-order ticks
//                     (tick_account.hpp), undecodable events; and the log's
//                     events, bytes, unread and skipped bytes, events
//                     LCM's reader refused.
// Two passes over the log: the first sizes the columns and counts, the
// second writes the rows.
#pragma once
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>

#include "kestrel_record/tick_account.hpp"

namespace kestrel_record {

struct LinkSummary {
  std::string channel;
  std::string type;  // empty when no event of the channel decoded
  TickAccount ticks;
  int64_t undecodable{0};
  std::string first_problem;  // why the first undecodable event was refused
};

struct ConversionSummary {
  std::string log_path;
  std::string vehicle;
  int64_t events{0};
  int64_t file_bytes{0};
  int64_t unread_bytes{0};   // after the last whole event (a log cut short)
  int64_t skipped_bytes{0};  // corruption between events
  int64_t refused_events{0};  // whole events LCM's reader refused (followed by garbage), in skipped_bytes
  std::string stopped_because;
  int64_t other_vehicles{0};  // events of other vehicles' channels (--vehicle)
  std::map<std::string, LinkSummary> links;  // by link name
  // Whether every link's ticks are whole (none lost, duplicated or out of
  // order), every event decoded and the log was read to its end.
  bool clean() const;
  nlohmann::json toJson() const;
};

// vehicle: the prefix whose channels are converted; empty: the log's one
// vehicle. Throws std::runtime_error (nothing written) when the log cannot
// be read, out_dir cannot be made, or the log holds several vehicles and
// none was chosen. Writes out_dir/<link>.csv and out_dir/summary.json.
ConversionSummary convertLog(const std::string& log_path, const std::string& out_dir, const std::string& vehicle = "");

// The link a channel names: the channel without "VEHICLE/" (the whole
// channel when it has no '/'), and its vehicle ("" then).
std::string linkOfChannel(const std::string& channel);
std::string vehicleOfChannel(const std::string& channel);

}  // namespace kestrel_record
