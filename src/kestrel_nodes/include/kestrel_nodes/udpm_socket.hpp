// The receive side of one LCM udpm group:port, read by the node's own
// thread. LCM 1.3.1's udpm provider always reads its socket on a receive
// thread of its own and wakes the caller through a pipe: two wake-ups per
// message, about 25 us a hop on this machine, 3 hops from IMU to motor
// command (docs/realtime.md). This socket joins the group as the provider
// does (SO_REUSEADDR, INADDR_ANY, IP_ADD_MEMBERSHIP on the default
// interface) and parses LCM's wire format itself, so LCM publishers,
// lcm-logger and lcm-spy see the same traffic as before.
//
// LCM's short message (one datagram): the magic "LC02" (big-endian uint32),
// a sequence number (uint32), the channel name and its terminating NUL, then
// the encoded message. A message too big for one datagram (over about 1400
// bytes) is fragmented by LCM ("LC03"); no fast link is that big (the
// largest, state_estimate, is a few hundred bytes), so fragments are counted
// as not decodable here, never pieced together.
//
// The queue is the socket's receive buffer (the URL's recv_buf_size, forced
// past net.core.rmem_max where the process may): a datagram that does not
// fit is dropped by the kernel and counted (the socket's drop count,
// SO_MEMINFO), where LCM's queue of 30 dropped them uncounted.
#pragma once
#include <sys/socket.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "kestrel_config/udpm_url.hpp"

namespace kestrel_nodes {

class UdpmSocket {
 public:
  // Throws std::runtime_error naming the step that failed and the URL.
  explicit UdpmSocket(const kestrel_config::UdpmUrl& url);
  UdpmSocket(const UdpmSocket&) = delete;
  UdpmSocket& operator=(const UdpmSocket&) = delete;
  ~UdpmSocket();

  int fd() const { return fd_; }
  // The receive buffer the kernel granted (what getsockopt reports: twice
  // the payload bytes it holds, for the kernel's bookkeeping) and what the
  // URL asked for (0: the system default).
  int grantedBufferBytes() const { return granted_; }
  int requestedBufferBytes() const { return requested_; }
  // Datagrams the kernel dropped because the buffer was full (asks the
  // kernel: any thread may call it; -1 if it cannot tell), and those that
  // were not an LCM short message (the reading thread's count).
  int64_t dropped() const;
  int64_t malformed() const { return malformed_; }

  // Reads every datagram waiting, without blocking, and calls
  // on_message(const char* channel, const uint8_t* data, int size) for each
  // LCM short message. Returns the number of datagrams read.
  template <typename OnMessage>
  int drain(OnMessage&& on_message) {
    int read = 0;
    for (;;) {
      const long n = receiveOne();
      if (n < 0) return read;
      ++read;
      const char* channel = nullptr;
      int offset = 0;
      if (!parse(static_cast<int>(n), channel, offset)) {
        ++malformed_;
        continue;
      }
      on_message(channel, buffer_.data() + offset, static_cast<int>(n) - offset);
    }
  }

 private:
  long receiveOne();  // bytes of the next datagram in buffer_, or -1 when none waits
  bool parse(int size, const char*& channel, int& offset) const;

  int fd_{-1};
  int granted_{0};
  int requested_{0};
  int64_t malformed_{0};
  std::vector<uint8_t> buffer_;  // one datagram, the largest UDP allows
};

}  // namespace kestrel_nodes
