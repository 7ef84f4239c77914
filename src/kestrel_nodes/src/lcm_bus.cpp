#include "kestrel_nodes/lcm_bus.hpp"

#include <time.h>

#include <algorithm>

#include "kestrel_nodes/loop_timing.hpp"

namespace kestrel_nodes {

LcmBus::LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle)
    : links_(links), vehicle_(vehicle) {}

LcmBus::~LcmBus() {
  for (auto& h : handlers_) lcm_unsubscribe(h->lcm, h->subscription);
}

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

void LcmBus::pollOn(lcm::LCM& l) {
  for (const lcm::LCM* p : polled_)
    if (p == &l) return;
  polled_.push_back(&l);
  fds_.push_back({l.getFileno(), POLLIN, 0});
}

int64_t LcmBus::undecodable() const {
  int64_t n = 0;
  for (const auto& h : handlers_) n += h->undecodable.load(std::memory_order_relaxed);
  return n;
}

// Drains every instance until none has anything left.
int LcmBus::deliver(int ready) {
  int delivered = 0;
  while (ready > 0) {
    for (size_t i = 0; i < fds_.size(); ++i) {
      if (fds_[i].revents & POLLIN) {
        polled_[i]->handle();
        ++delivered;
      }
    }
    ready = ::poll(fds_.data(), fds_.size(), 0);
  }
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
