#include "kestrel_record/link_recorder.hpp"

#include <poll.h>
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace kestrel_record {
namespace {

int64_t clockNs(clockid_t id) {
  timespec t{};
  clock_gettime(id, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
}

double threadCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_THREAD, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

}  // namespace

LinkRecorder::LinkRecorder(const kestrel_config::LinksConfig& links, const std::string& vehicle,
                           const std::string& log_path)
    : log_path_(log_path) {
  for (const auto& [name, link] : links.links) {
    link_channels_[name] = kestrel_config::channelName(vehicle, link);
    link_urls_[name] = link.url;
    bool open = false;
    for (const auto& s : sockets_) open = open || s->url == link.url;
    if (open) continue;  // links sharing a URL share its socket, as in a node (lcm_bus.cpp)
    auto s = std::make_unique<Socket>();
    s->url = link.url;
    s->socket = std::make_unique<kestrel_nodes::UdpmSocket>(link.udpm);
    sockets_.push_back(std::move(s));
  }
  if (sockets_.empty()) throw std::runtime_error("the links file names no link: nothing to record");
  log_ = std::make_unique<lcm::LogFile>(log_path, "w");
  if (!log_->good()) throw std::runtime_error("cannot write the log " + log_path);
  event_.eventnum = 0;
}

std::vector<std::string> LinkRecorder::bufferShortfalls() const {
  std::vector<std::string> out;
  // The kernel reports twice what it holds; the URL asks in payload bytes.
  for (const auto& s : sockets_) {
    const kestrel_nodes::UdpmSocket& k = *s->socket;
    if (k.requestedBufferBytes() > 0 && k.grantedBufferBytes() / 2 < k.requestedBufferBytes())
      out.push_back(s->url + ": receive buffer " + std::to_string(k.grantedBufferBytes() / 2) + " bytes, asked for " +
                    std::to_string(k.requestedBufferBytes()) + " (raise net.core.rmem_max, or run as root)");
  }
  return out;
}

void LinkRecorder::append(const char* channel, const uint8_t* data, int size, int64_t received_ns) {
  const int64_t monotonic = received_ns > 0 ? received_ns : clockNs(CLOCK_MONOTONIC);
  event_.timestamp = (monotonic + epoch_minus_monotonic_ns_) / 1000;
  event_.channel.assign(channel);
  event_.datalen = size;
  event_.data = const_cast<uint8_t*>(data);  // LogFile::writeEvent only reads it
  if (log_->writeEvent(&event_) != 0) kestrel_nodes::LoopTiming::increment(write_failures_);
  ++event_.eventnum;
  ++channel_messages_[event_.channel];
  kestrel_nodes::LoopTiming::increment(messages_);
  kestrel_nodes::LoopTiming::increment(bytes_, size);
}

void LinkRecorder::drainAll() {
  for (auto& s : sockets_) {
    const int n = s->socket->drain([this](const char* channel, const uint8_t* data, int size, int64_t received_ns) {
      append(channel, data, size, received_ns);
    });
    if (n > 0) kestrel_nodes::LoopTiming::increment(s->messages, n);
  }
}

void LinkRecorder::run(const std::function<bool()>& keep_going) {
  // The kernel stamps datagrams on the epoch clock; UdpmSocket hands them
  // over on CLOCK_MONOTONIC: back to the epoch, as lcm-logger's stamps are.
  epoch_minus_monotonic_ns_ = clockNs(CLOCK_REALTIME) - clockNs(CLOCK_MONOTONIC);
  const double cpu_start = threadCpuSeconds();
  const int64_t wall_start = clockNs(CLOCK_MONOTONIC);
  std::vector<pollfd> fds;
  for (const auto& s : sockets_) fds.push_back({s->socket->fd(), POLLIN, 0});
  int64_t last_flush = wall_start;
  while (keep_going()) {
    ::poll(fds.data(), fds.size(), 50);
    drainAll();
    const int64_t now = clockNs(CLOCK_MONOTONIC);
    if (now - last_flush > 1000000000LL) {  // a killed recorder loses at most a second
      std::fflush(log_->getFilePtr());
      last_flush = now;
    }
  }
  drainAll();  // what arrived before the stop
  if (std::fflush(log_->getFilePtr()) != 0) kestrel_nodes::LoopTiming::increment(write_failures_);
  log_.reset();  // closes the file
  cpu_s_ = threadCpuSeconds() - cpu_start;
  wall_s_ = 1e-9 * static_cast<double>(clockNs(CLOCK_MONOTONIC) - wall_start);
}

void LinkRecorder::report(kestrel_nodes::TimingReport& out) const {
  int64_t drops = 0, malformed = 0;
  for (const auto& s : sockets_) {
    drops += std::max<int64_t>(0, s->socket->dropped());
    malformed += s->socket->malformed();
  }
  out.counters.emplace_back("messages", messages_.load(std::memory_order_relaxed));
  out.counters.emplace_back("socket_drops", drops);
  out.counters.emplace_back("malformed", malformed);
  out.counters.emplace_back("write_failures", write_failures_.load(std::memory_order_relaxed));
}

nlohmann::json LinkRecorder::summary() const {
  nlohmann::json j;
  j["log"] = log_path_;
  j["messages"] = messages_.load();
  j["message_bytes"] = bytes_.load();
  j["write_failures"] = write_failures_.load();
  j["reader_cpu_s"] = cpu_s_;
  j["wall_s"] = wall_s_;
  nlohmann::json links = nlohmann::json::object();
  int64_t expected = 0;
  for (const auto& [name, channel] : link_channels_) {
    const auto it = channel_messages_.find(channel);
    const int64_t n = it == channel_messages_.end() ? 0 : it->second;
    expected += n;
    links[name] = {{"channel", channel}, {"url", link_urls_.at(name)}, {"messages", n}};
  }
  j["links"] = links;
  j["other_channels_messages"] = messages_.load() - expected;
  nlohmann::json sockets = nlohmann::json::array();
  int64_t drops = 0;
  for (const auto& s : sockets_) {
    const int64_t d = s->socket->dropped();
    drops += std::max<int64_t>(0, d);
    sockets.push_back({{"url", s->url},
                       {"messages", s->messages.load()},
                       {"socket_drops", d},
                       {"malformed", s->socket->malformed()},
                       {"receive_buffer_bytes", s->socket->grantedBufferBytes() / 2}});
  }
  j["sockets"] = sockets;
  j["socket_drops"] = drops;
  return j;
}

}  // namespace kestrel_record
