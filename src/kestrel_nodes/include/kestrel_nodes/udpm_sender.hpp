// The send side of one LCM udpm group:port, on the URL's interface only
// (loopback.hpp): lo unless the URL says iface=NAME. LCM 1.3.1's own sender
// sends by the routing table (out of the LAN interface outside a private
// namespace, ttl 0 keeping it on the host there), and a datagram looped
// back from another interface is not one the receivers joined on the
// link's interface take; so the nodes send through this instead. The
// multicast loop is on: receivers on this host, joined on the same
// interface, take the datagram as the other hosts of the link do.
// The datagram is LCM's short message (udpm_socket.hpp: "LC02", a sequence
// number, the channel and its NUL, the encoded message), so LCM's tools
// read it as LCM's own.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>

#include "kestrel_config/udpm_url.hpp"

namespace kestrel_nodes {

class UdpmSender {
 public:
  // Throws std::runtime_error naming the step that failed and the URL.
  explicit UdpmSender(const kestrel_config::UdpmUrl& url);
  UdpmSender(const UdpmSender&) = delete;
  UdpmSender& operator=(const UdpmSender&) = delete;
  ~UdpmSender();

  // Sends one message on channel. Returns false (and counts it) when the
  // kernel refused it or it is too big for one datagram: no fast link is
  // (the largest is a few hundred bytes), so LCM's fragments are not made.
  bool send(const std::string& channel, const uint8_t* data, int size);
  // Read from any thread (the ROS thread's timing report).
  int64_t failed() const { return failed_.load(std::memory_order_relaxed); }

  // Channel plus message bytes that fit one LCM short message
  // (lcm_udpm.c: LCM_SHORT_MESSAGE_MAX_SIZE).
  static constexpr int kMaxPayloadBytes = 1400;

 private:
  int fd_{-1};
  uint32_t sequence_{0};
  std::atomic<int64_t> failed_{0};
  unsigned char address_[16] = {};  // sockaddr_in of the group and port
};

}  // namespace kestrel_nodes
