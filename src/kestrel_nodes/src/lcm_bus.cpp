#include "kestrel_nodes/lcm_bus.hpp"

#include <ros/console.h>
#include <time.h>

#include <algorithm>
#include <stdexcept>

namespace kestrel_nodes {

LcmBus::LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle)
    : links_(links), vehicle_(vehicle) {}

std::string LcmBus::channel(const std::string& link) const {
  return kestrel_config::channelName(vehicle_, links_.at(link));
}

lcm::LCM& LcmBus::instance(const std::string& link) {
  const std::string& url = links_.at(link).url;
  auto it = by_url_.find(url);
  if (it != by_url_.end()) return *it->second;
  auto l = std::make_unique<lcm::LCM>(url);
  if (!l->good()) throw std::runtime_error("LCM: cannot open provider " + url + " for link '" + link + "'");
  lcm::LCM& ref = *l;
  by_url_[url] = std::move(l);
  return ref;
}

LcmBus::Outlet& LcmBus::outlet(const std::string& link) {
  auto it = outlets_.find(link);
  if (it != outlets_.end()) return *it->second;
  auto o = std::make_unique<Outlet>();
  o->lcm_ = &instance(link);
  o->channel_ = channel(link);
  Outlet& ref = *o;
  outlets_[link] = std::move(o);
  return ref;
}

UdpmSocket& LcmBus::socket(const std::string& link) {
  const kestrel_config::Link& l = links_.at(link);
  for (size_t i = 0; i < receiver_urls_.size(); ++i)
    if (receiver_urls_[i] == l.url) return *receivers_[i]->socket;
  auto r = std::make_unique<Receiver>();
  r->socket = std::make_unique<UdpmSocket>(l.udpm);
  // The kernel reports twice what it holds; the URL asks in payload bytes.
  const UdpmSocket& s = *r->socket;
  if (s.requestedBufferBytes() > 0 && s.grantedBufferBytes() / 2 < s.requestedBufferBytes())
    ROS_WARN_STREAM("link '" << link << "' (" << l.url << "): receive buffer " << s.grantedBufferBytes() / 2
                             << " bytes, asked for " << s.requestedBufferBytes()
                             << ": less slack for a stalled thread (raise net.core.rmem_max, or run as root)");
  fds_.push_back({r->socket->fd(), POLLIN, 0});
  receiver_urls_.push_back(l.url);
  receivers_.push_back(std::move(r));
  return *receivers_.back()->socket;
}

void LcmBus::report(TimingReport& out) const {
  int64_t undecodable = 0, dropped = 0;
  for (const auto& h : handlers_) undecodable += h->undecodable.load(std::memory_order_relaxed);
  for (const auto& r : receivers_) {
    undecodable += r->malformed.load(std::memory_order_relaxed);
    dropped += std::max<int64_t>(0, r->socket->dropped());
  }
  out.counters.emplace_back("undecodable", undecodable);
  out.counters.emplace_back("socket_drops", dropped);
}

// Reads one socket dry, handing each message to the handlers of its channel.
int LcmBus::drain(size_t receiver) {
  Receiver& r = *receivers_[receiver];
  UdpmSocket* s = r.socket.get();
  int delivered = 0;
  s->drain([&](const char* channel, const uint8_t* data, int size) {
    for (auto& h : handlers_) {
      if (h->socket == s && std::strcmp(h->channel.c_str(), channel) == 0) {
        h->deliver(data, size);
        ++delivered;
      }
    }
  });
  r.malformed.store(s->malformed(), std::memory_order_relaxed);
  return delivered;
}

// Drains every ready socket. A message that arrives meanwhile on another
// socket waits for the next poll, which returns at once: the tick scheduler
// decides what is ready, so no second poll is spent looking for it here.
int LcmBus::deliver(int ready) {
  int delivered = 0;
  if (ready <= 0) return 0;
  for (size_t i = 0; i < fds_.size(); ++i)
    if (fds_[i].revents & POLLIN) delivered += drain(i);
  return delivered;
}

int LcmBus::poll(int timeout_ms) {
  if (fds_.empty()) return 0;
  return deliver(::poll(fds_.data(), fds_.size(), timeout_ms));
}

int LcmBus::pollUntil(int64_t deadline_ns) {
  const int64_t left = std::max<int64_t>(0, deadline_ns - monotonicNs());
  const timespec wait{static_cast<time_t>(left / 1000000000LL), static_cast<long>(left % 1000000000LL)};
  if (fds_.empty()) {
    nanosleep(&wait, nullptr);
    return 0;
  }
  return deliver(::ppoll(fds_.data(), fds_.size(), &wait, nullptr));
}

}  // namespace kestrel_nodes
