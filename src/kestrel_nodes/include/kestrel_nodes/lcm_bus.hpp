// The LCM side of a node: one lcm::LCM per provider URL (each hot link has
// its own multicast port), typed subscriptions by link name, and a poll that
// first delivers every pending message and only then returns, so that a
// node sees all inputs that have arrived before it computes.
#pragma once
#include <lcm/lcm-cpp.hpp>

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

  template <typename Msg>
  void subscribe(const std::string& link, std::function<void(const Msg&)> handler) {
    auto h = std::make_unique<Handler<Msg>>(std::move(handler));
    lcm::LCM& l = instance(link);
    l.subscribe(channel(link), &Handler<Msg>::handle, h.get());
    handlers_.push_back(std::move(h));
  }

  template <typename Msg>
  void publish(const std::string& link, const Msg& msg) {
    instance(link).publish(channel(link), &msg);
  }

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
  lcm::LCM& instance(const std::string& link);

  kestrel_config::LinksConfig links_;
  std::string vehicle_;
  std::map<std::string, std::unique_ptr<lcm::LCM>> by_url_;
  std::vector<std::unique_ptr<HandlerBase>> handlers_;
};

}  // namespace kestrel_nodes
