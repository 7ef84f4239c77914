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
//
// Nothing allocates per message once the first has been sent and received:
// a link is resolved once into an Outlet, encoding reuses the Outlet's
// buffer, and a subscription decodes into a message object it keeps (LCM's
// C++ typed and untyped handlers would build a message, and a std::string
// of the channel, for every message; the C API is used instead).
#pragma once
#include <lcm/lcm-cpp.hpp>
#include <poll.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "kestrel_config/config.hpp"

namespace kestrel_nodes {

class LcmBus {
 public:
  LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle);
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;
  ~LcmBus();

  // Where a node sends one link's messages.
  class Outlet {
   public:
    template <typename Msg>
    void publish(const Msg& msg) {
      const int size = msg.getEncodedSize();
      if (bytes_.size() != static_cast<size_t>(size)) bytes_.resize(static_cast<size_t>(size));
      msg.encode(bytes_.data(), 0, size);
      send();
    }
    // Sends the last message again as it was (nothing before the first).
    void republish() {
      if (!bytes_.empty()) send();
    }

   private:
    friend class LcmBus;
    void send() { lcm_->publish(channel_, bytes_.data(), static_cast<unsigned>(bytes_.size())); }
    lcm::LCM* lcm_{nullptr};
    std::string channel_;
    std::vector<uint8_t> bytes_;  // the last message, encoded
  };
  // The outlet of a link (resolved once; the reference stays valid).
  Outlet& outlet(const std::string& link);

  template <typename Msg>
  void subscribe(const std::string& link, std::function<void(const Msg&)> handler) {
    auto h = std::make_unique<Handler<Msg>>(std::move(handler));
    lcm::LCM& l = instance(link);
    lcm_subscription_t* s = lcm_subscribe(l.getUnderlyingLCM(), channel(link).c_str(), &Handler<Msg>::handle, h.get());
    if (!s || lcm_subscription_set_queue_capacity(s, links_.at(link).queue_capacity) != 0)
      throw std::runtime_error("LCM: cannot subscribe to link '" + link + "'");
    h->lcm = l.getUnderlyingLCM();
    h->subscription = s;
    handlers_.push_back(std::move(h));
    pollOn(l);
  }

  // Convenience for a one-off send (resolves the link by name).
  template <typename Msg>
  void publish(const std::string& link, const Msg& msg) {
    outlet(link).publish(msg);
  }
  void republish(const std::string& link) { outlet(link).republish(); }

  // Waits up to timeout_ms for traffic, then delivers everything pending.
  // Returns the number of messages delivered.
  int poll(int timeout_ms);
  // The same, waiting until the CLOCK_MONOTONIC time deadline_ns at most
  // (returns at once when it has passed).
  int pollUntil(int64_t deadline_ns);
  // Messages an LCM handler could not decode (a broken or foreign message).
  int64_t undecodable() const;

  std::string channel(const std::string& link) const;

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
    lcm_t* lcm{nullptr};
    lcm_subscription_t* subscription{nullptr};
    std::atomic<int64_t> undecodable{0};  // read by the ROS thread (timing report)
  };
  template <typename Msg>
  struct Handler : HandlerBase {
    explicit Handler(std::function<void(const Msg&)> f) : fn(std::move(f)) {}
    static void handle(const lcm_recv_buf_t* rbuf, const char*, void* self) {
      auto* h = static_cast<Handler*>(self);
      if (h->msg.decode(rbuf->data, 0, static_cast<int>(rbuf->data_size)) < 0) {
        h->undecodable.store(h->undecodable.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
        return;
      }
      h->fn(h->msg);
    }
    std::function<void(const Msg&)> fn;
    Msg msg;  // decoded into, message after message
  };
  lcm::LCM& instance(const std::string& link);
  void pollOn(lcm::LCM& l);  // adds a subscribed instance to the poll set, once
  int deliver(int ready);

  kestrel_config::LinksConfig links_;
  std::string vehicle_;
  std::map<std::string, std::unique_ptr<lcm::LCM>> by_url_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, std::unique_ptr<Outlet>> outlets_;  // by link
  // The poll set, built at subscription (nothing allocates per poll).
  std::vector<pollfd> fds_;
  std::vector<lcm::LCM*> polled_;
};

}  // namespace kestrel_nodes
