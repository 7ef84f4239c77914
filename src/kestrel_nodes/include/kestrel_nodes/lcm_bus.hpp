// The LCM side of a node: one lcm::LCM per provider URL (each hot link has
// its own multicast port), typed subscriptions by link name, and a poll that
// first delivers every pending message and only then returns, so that a
// node sees all inputs that have arrived before it computes. The last
// message published on each link is kept, encoded, so it can be sent again
// as it was (the lockstep resend).
//
// Only the instances a node subscribes on are polled: LCM 1.3.1 starts an
// instance's receive thread at its first getFileno(), so polling a link the
// node only publishes on would wake a thread for every message on it (about
// 19k extra context switches a second over the chain). Each subscription's
// queue holds the link's queue_capacity messages (links file), not LCM's
// default 30, so a stall of the node's thread up to that long loses nothing.
#pragma once
#include <lcm/lcm-cpp.hpp>
#include <poll.h>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <cstdint>
#include <string>
#include <vector>

#include "kestrel_config/config.hpp"

namespace kestrel_nodes {

class LcmBus {
 public:
  LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle);

  template <typename Msg>
  void subscribe(const std::string& link, std::function<void(const Msg&)> handler) {
    auto h = std::make_unique<Handler<Msg>>(std::move(handler));
    lcm::LCM& l = instance(link);
    lcm::Subscription* s = l.subscribe(channel(link), &Handler<Msg>::handle, h.get());
    if (!s || s->setQueueCapacity(links_.at(link).queue_capacity) != 0)
      throw std::runtime_error("LCM: cannot subscribe to link '" + link + "'");
    handlers_.push_back(std::move(h));
    pollOn(l);
  }

  template <typename Msg>
  void publish(const std::string& link, const Msg& msg) {
    Sent& s = sent(link);
    const int size = msg.getEncodedSize();
    s.bytes.resize(static_cast<size_t>(size));
    msg.encode(s.bytes.data(), 0, size);
    s.lcm->publish(s.channel, s.bytes.data(), static_cast<unsigned>(size));
  }
  // Sends the last message published on the link again (nothing before the first).
  void republish(const std::string& link);

  // Waits up to timeout_ms for traffic, then delivers everything pending.
  // Returns the number of messages delivered.
  int poll(int timeout_ms);

  std::string channel(const std::string& link) const;

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
  };
  template <typename Msg>
  struct Handler : HandlerBase {
    explicit Handler(std::function<void(const Msg&)> f) : fn(std::move(f)) {}
    void handle(const lcm::ReceiveBuffer*, const std::string&, const Msg* m) { fn(*m); }
    std::function<void(const Msg&)> fn;
  };
  struct Sent {
    lcm::LCM* lcm{nullptr};
    std::string channel;
    std::vector<uint8_t> bytes;  // the last message, encoded
  };
  lcm::LCM& instance(const std::string& link);
  Sent& sent(const std::string& link);
  void pollOn(lcm::LCM& l);  // adds a subscribed instance to the poll set, once

  kestrel_config::LinksConfig links_;
  std::string vehicle_;
  std::map<std::string, std::unique_ptr<lcm::LCM>> by_url_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, Sent> sent_;  // by link
  // The poll set, built at subscription (nothing allocates per poll).
  std::vector<pollfd> fds_;
  std::vector<lcm::LCM*> polled_;
};

}  // namespace kestrel_nodes
