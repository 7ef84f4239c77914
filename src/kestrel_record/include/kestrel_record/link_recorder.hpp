// Every fast link of one chain into one LCM event log, the format
// lcm-logger writes (LCM's own writer, lcm::LogFile), so lcm-logplayer,
// lcm-spy and kestrel_lcm_to_csv read it. lcm-logger joins one URL, and the
// links sit on seven ports; the recorder opens one socket per distinct URL
// of the links it is given (the same kestrel_nodes::UdpmSocket the nodes
// read with: the URL's receive buffer, the URL's interface, LCM's wire
// format, the kernel's receive time and its count of dropped datagrams),
// and its thread does nothing but read them and append to the log.
//
// Every message on those sockets is written, whatever its channel (another
// vehicle's on a shared port too): the log is what was on the wire. Event
// time stamps are the kernel's receive times, on the epoch clock in
// microseconds as lcm-logger writes them.
#pragma once
#include <lcm/lcm-cpp.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "kestrel_config/config.hpp"
#include "kestrel_nodes/loop_timing.hpp"
#include "kestrel_nodes/udpm_socket.hpp"

namespace kestrel_record {

class LinkRecorder {
 public:
  // links as the chain's nodes use them (vehicle name, slot and interface
  // applied: kestrel_nodes::loadNodeSetup); vehicle: the channel prefix.
  // Throws std::runtime_error naming the URL or the path that failed.
  LinkRecorder(const kestrel_config::LinksConfig& links, const std::string& vehicle, const std::string& log_path);
  LinkRecorder(const LinkRecorder&) = delete;
  LinkRecorder& operator=(const LinkRecorder&) = delete;

  // Reads and appends until keep_going() says no (asked at least every
  // 50 ms), then reads every socket dry once more and closes the log
  // (flushed). The log is flushed to the file once a second meanwhile.
  void run(const std::function<bool()>& keep_going);

  // For the timing report and diagnostics (any thread): messages,
  // socket_drops, malformed, write_failures.
  void report(kestrel_nodes::TimingReport& out) const;
  // After run: per link its channel, URL, messages; per socket its
  // receive buffer and drops; the totals.
  nlohmann::json summary() const;
  // The receive buffers the kernel granted below what a URL asked for
  // (one line each; empty when every one was granted).
  std::vector<std::string> bufferShortfalls() const;

 private:
  struct Socket {
    std::string url;
    std::unique_ptr<kestrel_nodes::UdpmSocket> socket;
    std::atomic<int64_t> messages{0};
  };
  void drainAll();
  void append(const char* channel, const uint8_t* data, int size, int64_t received_ns);

  std::vector<std::unique_ptr<Socket>> sockets_;
  std::map<std::string, std::string> link_channels_;  // link -> channel
  std::map<std::string, std::string> link_urls_;      // link -> URL
  std::map<std::string, int64_t> channel_messages_;   // the reading thread's, read after run
  std::unique_ptr<lcm::LogFile> log_;
  std::string log_path_;
  lcm::LogEvent event_;  // reused: its channel string keeps its storage
  int64_t epoch_minus_monotonic_ns_{0};
  std::atomic<int64_t> messages_{0}, bytes_{0}, write_failures_{0};
  double cpu_s_{0.0}, wall_s_{0.0};
};

}  // namespace kestrel_record
