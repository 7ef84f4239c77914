#include "kestrel_nodes/lcm_bus.hpp"

#include <ros/console.h>
#include <ros/this_node.h>
#include <time.h>

#include <algorithm>
#include <stdexcept>

namespace kestrel_nodes {

LcmBus::LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle,
               std::vector<kestrel_config::LinkLossWindow> injected_loss, bool origins_comparable)
    : links_(links), vehicle_(vehicle), origins_comparable_(origins_comparable), injected_(std::move(injected_loss)) {}

std::string LcmBus::channel(const std::string& link) const {
  return kestrel_config::channelName(vehicle_, links_.at(link));
}

void LcmBus::announceInjectedLoss(const std::string& link) const {
  for (const auto& w : injected_)
    if (w.link == link)
      ROS_WARN("%s: failure injection: drops every '%s' message of sim time [%.3f, %.3f) s",
               ros::this_node::getName().c_str(), link.c_str(), w.from_s, w.from_s + w.duration_s);
}

UdpmSender& LcmBus::sender(const std::string& link) {
  const kestrel_config::Link& l = links_.at(link);
  auto it = senders_.find(l.url);
  if (it != senders_.end()) return *it->second;
  auto s = std::make_unique<UdpmSender>(l.udpm);
  UdpmSender& ref = *s;
  senders_[l.url] = std::move(s);
  return ref;
}

LcmBus::Outlet& LcmBus::outlet(const std::string& link) {
  auto it = outlets_.find(link);
  if (it != outlets_.end()) return *it->second;
  auto o = std::make_unique<Outlet>();
  o->sender_ = &sender(link);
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
  int64_t undecodable = 0, dropped = 0, refused = 0, foreign = 0;
  for (const auto& h : handlers_) {
    undecodable += h->undecodable.load(std::memory_order_relaxed);
    for (int i = 1; i < kRefusalReasons; ++i) {
      const int64_t n = h->refused[i].load(std::memory_order_relaxed);
      refused += n;
      if (n > 0) out.counters.emplace_back("refused_" + h->link + "_" + toString(static_cast<Refusal>(i)), n);
    }
  }
  for (const auto& r : receivers_) {
    undecodable += r->malformed.load(std::memory_order_relaxed);
    dropped += std::max<int64_t>(0, r->socket->dropped());
    foreign += r->foreign.load(std::memory_order_relaxed);
  }
  std::map<std::string, int64_t> in;
  for (const auto& h : handlers_) in[h->link] += h->accepted.load(std::memory_order_relaxed);
  for (const auto& l : in) out.counters.emplace_back("in_" + l.first, l.second);
  for (const auto& o : outlets_) out.counters.emplace_back("out_" + o.first, o.second->sent_.load(std::memory_order_relaxed));
  int64_t send_failures = 0;
  for (const auto& s : senders_) send_failures += s.second->failed();
  out.counters.emplace_back("send_failures", send_failures);
  out.counters.emplace_back("undecodable", undecodable);
  out.counters.emplace_back("socket_drops", dropped);
  out.counters.emplace_back("refused", refused);
  out.counters.emplace_back("foreign", foreign);
}

// Reads one socket dry, handing each message to the handlers of its channel.
int LcmBus::drain(size_t receiver) {
  Receiver& r = *receivers_[receiver];
  UdpmSocket* s = r.socket.get();
  int delivered = 0;
  s->drain([&](const char* channel, const uint8_t* data, int size, int64_t received_ns) {
    received_ns_ = received_ns;
    bool taken = false;
    for (auto& h : handlers_) {
      if (h->socket == s && std::strcmp(h->channel.c_str(), channel) == 0) {
        h->deliver(data, size);
        ++delivered;
        taken = true;
      }
    }
    // Another channel on this port: a link this node does not read, or
    // another vehicle's on a port it should not share (slots, docs/swarm.md).
    if (!taken) LoopTiming::increment(r.foreign);
  });
  r.malformed.store(s->malformed(), std::memory_order_relaxed);
  return delivered;
}

// Waits on the sockets a handler wants woken for (all of them when none
// does), then reads every subscribed socket: one that was not waited on
// costs a read that usually finds nothing, far less than a wake-up of its own.
int LcmBus::waitAndDeliver(const timespec& timeout) {
  nfds_t n = 0;
  for (const auto& r : receivers_) {
    bool wanted = false;
    for (const auto& h : handlers_)
      if (h->socket == r->socket.get() && (!h->wake || h->wake())) wanted = true;
    if (wanted) fds_[n++] = {r->socket->fd(), POLLIN, 0};
  }
  if (n == 0)  // nothing is waited for in particular: any message wakes
    for (const auto& r : receivers_) fds_[n++] = {r->socket->fd(), POLLIN, 0};
  ::ppoll(fds_.data(), n, &timeout, nullptr);  // woken, timed out or interrupted: read all
  int delivered = 0;
  for (size_t i = 0; i < receivers_.size(); ++i) delivered += drain(i);
  return delivered;
}

int LcmBus::poll(int timeout_ms) {
  if (receivers_.empty()) return 0;
  const timespec wait{static_cast<time_t>(timeout_ms / 1000), static_cast<long>(timeout_ms % 1000) * 1000000L};
  return waitAndDeliver(wait);
}

int LcmBus::pollUntil(int64_t deadline_ns) {
  const int64_t left = std::max<int64_t>(0, deadline_ns - monotonicNs());
  const timespec wait{static_cast<time_t>(left / 1000000000LL), static_cast<long>(left % 1000000000LL)};
  if (receivers_.empty()) {
    nanosleep(&wait, nullptr);
    return 0;
  }
  return waitAndDeliver(wait);
}

}  // namespace kestrel_nodes
