#include "kestrel_nodes/lcm_bus.hpp"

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

LcmBus::Sent& LcmBus::sent(const std::string& link) {
  auto it = sent_.find(link);
  if (it != sent_.end()) return it->second;
  Sent& s = sent_[link];
  s.lcm = &instance(link);
  s.channel = channel(link);
  return s;
}

void LcmBus::republish(const std::string& link) {
  auto it = sent_.find(link);
  if (it == sent_.end() || it->second.bytes.empty()) return;
  Sent& s = it->second;
  s.lcm->publish(s.channel, s.bytes.data(), static_cast<unsigned>(s.bytes.size()));
}

void LcmBus::pollOn(lcm::LCM& l) {
  for (const lcm::LCM* p : polled_)
    if (p == &l) return;
  polled_.push_back(&l);
  fds_.push_back({l.getFileno(), POLLIN, 0});
}

int LcmBus::poll(int timeout_ms) {
  if (fds_.empty()) return 0;
  int delivered = 0;
  int ready = ::poll(fds_.data(), fds_.size(), timeout_ms);
  // Drain every instance until none has anything left.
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

}  // namespace kestrel_nodes
