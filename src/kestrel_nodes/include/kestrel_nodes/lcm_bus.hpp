// The LCM side of a node: typed subscriptions by link name, a poll that
// delivers every message waiting on the sockets it found ready before it
// returns (the tick scheduler then decides what is complete), and outlets
// that keep the last message published on each link, encoded, so it can be
// sent again as it was (the lockstep resend).
//
// Sending and receiving are on each link's interface only, loopback unless
// its URL names another (loopback.hpp): each URL a
// node sends on gets a UdpmSender, each subscribed URL a UdpmSocket that the
// node's own thread reads (udpm_socket.hpp says why: LCM's receive thread
// costs two wake-ups a message). The wire format is LCM's, so LCM tools see
// the same traffic.
// A subscriber's queue is its socket's receive buffer (the URL's
// recv_buf_size); what overflows it is counted (socket_drops).
//
// Nothing allocates per message once the first has been sent and received:
// a link is resolved once into an Outlet, encoding reuses the Outlet's
// buffer, a socket reads into a buffer it keeps, and a subscription decodes
// into a message object it keeps.
#pragma once
#include <poll.h>
#include <time.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <exception>
#include <string>
#include <type_traits>
#include <vector>

#include "kestrel_config/config.hpp"
#include "kestrel_config/link_loss.hpp"
#include "kestrel_nodes/lcm_codec.hpp"
#include "kestrel_nodes/loop_timing.hpp"
#include "kestrel_nodes/udpm_sender.hpp"
#include "kestrel_nodes/udpm_socket.hpp"

namespace kestrel_nodes {

class LcmBus {
 public:
  // injected_loss: failure injection (kestrel_config/link_loss.hpp), none by default.
  // origins_comparable: see setOriginsComparable.
  LcmBus(const kestrel_config::LinksConfig& links, const std::string& vehicle,
         std::vector<kestrel_config::LinkLossWindow> injected_loss = {}, bool origins_comparable = true);
  LcmBus(const LcmBus&) = delete;
  LcmBus& operator=(const LcmBus&) = delete;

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
    void send() {
      sender_->send(channel_, bytes_.data(), static_cast<int>(bytes_.size()));
      LoopTiming::increment(sent_);
    }
    UdpmSender* sender_{nullptr};
    std::atomic<int64_t> sent_{0};  // messages sent (resends too), for the report's out_<link>
    std::string channel_;
    std::vector<uint8_t> bytes_;  // the last message, encoded
  };
  // The outlet of a link (resolved once; the reference stays valid).
  Outlet& outlet(const std::string& link);

  // wake: whether a message of this link should end a poll now (none:
  // always). A poll waits only on the sockets some handler wants woken for,
  // and reads every subscribed socket when it returns, so what is not waited
  // for is delivered with the next message that is (tick_scheduler.hpp,
  // wakesFor: a node wakes once a tick, not once a message).
  // shape: what the raw bytes must look like before LCM decodes them
  // (lcm_codec.hpp, WireShape). The handler returns the codec's verdict
  // (Decoded) or nothing; every refusal, at the door or by the handler, is
  // counted per link and reason (report: refused_<link>_<reason>).
  template <typename Msg, typename F>
  void subscribe(const std::string& link, F handler, std::function<bool()> wake = {}, WireShape shape = {}) {
    std::function<Decoded(const Msg&)> fn;
    if constexpr (std::is_void_v<std::invoke_result_t<F&, const Msg&>>)
      fn = [h = std::move(handler)](const Msg& m) mutable {
        h(m);
        return Decoded{};
      };
    else
      fn = std::move(handler);
    auto h = std::make_unique<Handler<Msg>>(std::move(fn));
    h->link = link;
    h->channel = channel(link);
    h->socket = &socket(link);
    h->wake = std::move(wake);
    h->shape = shape;
    handlers_.push_back(std::move(h));
    announceInjectedLoss(link);
  }

  // Convenience for a one-off send (resolves the link by name).
  template <typename Msg>
  void publish(const std::string& link, const Msg& msg) {
    outlet(link).publish(msg);
  }
  void republish(const std::string& link) { outlet(link).republish(); }

  // Waits up to timeout_ms for a message that wakes (see subscribe), then
  // delivers every message waiting on any subscribed socket. Returns the
  // number of messages delivered.
  int poll(int timeout_ms);
  // The same, waiting until the CLOCK_MONOTONIC time deadline_ns at most
  // (returns at once when it has passed).
  int pollUntil(int64_t deadline_ns);

  // Counters for the node's timing report (read from the ROS thread):
  // in_<link> (messages of each subscribed link that passed the door and the
  // handler) and out_<link> (messages sent on each link, resends included),
  // send_failures (messages the kernel refused or too big for a datagram),
  // undecodable (not an LCM datagram, or a message of the wrong shape or
  // that LCM could not decode), socket_drops (datagrams that overflowed a
  // receive buffer), refused (every message the bus or its handler refused;
  // the scheduler counts refused ticks apart, refused_<link>_tick)
  // and refused_<link>_<reason> for each reason that occurred;
  // foreign: messages on a subscribed socket whose channel no handler takes
  // (links sharing a port that this node does not read, or another
  // vehicle's traffic: 0 when every vehicle has its own slot).
  void report(TimingReport& out) const;

  std::string channel(const std::string& link) const;

  // Failure injection: whether a link's message of sim time t is to be
  // dropped (receive.hpp asks it of every message).
  bool injectedLoss(const std::string& link, double t) const {
    for (const auto& w : injected_)
      if (w.link == link && w.covers(t)) return true;
    return false;
  }

  // The kernel's receive time of the message a handler is being given
  // (CLOCK_MONOTONIC ns; 0 if the kernel stamped none): when the sender's
  // message reached this process, not when the loop got round to it.
  int64_t receivedNs() const { return received_ns_; }

  // Whether the origin stamps of the messages this node receives are on
  // this host's clock (receive.hpp hands them on, or 0: unstamped). Every
  // origin is the simulator's CLOCK_MONOTONIC (each node stamps its output
  // with its trigger's), which on another host counts from that host's
  // boot: a node there cannot compare it with its own clock (a stamp ahead
  // of it by more than 1 ms is refused as from the future), so it treats
  // the messages as unstamped (the scheduler then judges by receive times;
  // docs/two_hosts.md). Set before the loop starts (~simulator_on_this_host).
  void setOriginsComparable(bool comparable) { origins_comparable_ = comparable; }
  bool originsComparable() const { return origins_comparable_; }

 private:
  struct HandlerBase {
    virtual ~HandlerBase() = default;
    virtual void deliver(const uint8_t* data, int size) = 0;
    void refuse(Refusal why) {
      LoopTiming::increment(refused[static_cast<int>(why)]);
      if (why == Refusal::kSize || why == Refusal::kCount || why == Refusal::kDecode) LoopTiming::increment(undecodable);
    }
    std::string link;
    std::string channel;
    UdpmSocket* socket{nullptr};
    std::function<bool()> wake;  // empty: always
    WireShape shape;
    std::atomic<int64_t> undecodable{0};
    std::atomic<int64_t> accepted{0};  // messages the handler took, for the report's in_<link>
    std::atomic<int64_t> refused[kRefusalReasons] = {};
  };
  template <typename Msg>
  struct Handler : HandlerBase {
    explicit Handler(std::function<Decoded(const Msg&)> f) : fn(std::move(f)) {}
    // The door (lcm_codec.hpp, admitAndDecode), then the handler: nothing
    // refused goes further and nothing here throws out of the loop.
    void deliver(const uint8_t* data, int size) override {
      const Decoded door = admitAndDecode(shape, data, size, msg);
      if (!door.ok()) return refuse(door.reason);
      const Decoded d = fn(msg);
      if (!d.ok()) return refuse(d.reason == Refusal::kNone ? Refusal::kOutOfRange : d.reason);
      LoopTiming::increment(accepted);
    }
    std::function<Decoded(const Msg&)> fn;
    Msg msg;  // decoded into, message after message
  };
  struct Receiver {
    std::unique_ptr<UdpmSocket> socket;
    std::atomic<int64_t> malformed{0};  // the socket's count, copied for the ROS thread
    std::atomic<int64_t> foreign{0};    // well-formed messages on a channel no handler takes
  };
  UdpmSender& sender(const std::string& link);
  void announceInjectedLoss(const std::string& link) const;  // a WARN per window on this link  // opened at the first outlet on its URL
  UdpmSocket& socket(const std::string& link);  // opened at the first subscription on its URL
  int drain(size_t receiver);
  int waitAndDeliver(const timespec& timeout);

  kestrel_config::LinksConfig links_;
  std::string vehicle_;
  std::map<std::string, std::unique_ptr<UdpmSender>> senders_;  // by URL
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
  std::map<std::string, std::unique_ptr<Outlet>> outlets_;  // by link
  // One per subscribed URL; fds_ has room for all (sized at subscription:
  // nothing allocates per poll).
  std::vector<std::unique_ptr<Receiver>> receivers_;
  std::vector<std::string> receiver_urls_;
  std::vector<pollfd> fds_;
  int64_t received_ns_{0};
  bool origins_comparable_{true};
  std::vector<kestrel_config::LinkLossWindow> injected_;
};

}  // namespace kestrel_nodes
