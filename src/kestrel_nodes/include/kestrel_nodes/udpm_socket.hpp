// The receive side of one LCM udpm group:port, read by the node's own
// thread. LCM 1.3.1's udpm provider always reads its socket on a receive
// thread of its own and wakes the caller through a pipe: two wake-ups per
// message where one would do, on each of the 3 hops from IMU to motor
// command (the bench's relay measures both ways: docs/benchmarks.md,
// "realtime"). This socket shares the port as the provider
// does (SO_REUSEADDR), joins the group on the URL's interface only
// (loopback.hpp: lo unless the URL says iface=NAME; what arrives on any
// other interface is never taken) and parses LCM's wire format itself, so
// LCM publishers sending on that interface, lcm-logger and lcm-spy see the
// same traffic as before.
//
// LCM's short message (one datagram): the magic "LC02" (big-endian uint32),
// a sequence number (uint32), the channel name and its terminating NUL, then
// the encoded message. A message too big for one datagram (over about 1400
// bytes) is fragmented by LCM ("LC03"); no fast link is that big (the
// largest, state_estimate, is a few hundred bytes), so fragments, and
// datagrams longer than a slot, are counted as not decodable here, never
// pieced together.
//
// The queue is the socket's receive buffer (the URL's recv_buf_size, forced
// past net.core.rmem_max where the process may): a datagram that does not
// fit is dropped by the kernel and counted (the socket's drop count,
// SO_MEMINFO), where LCM's queue of 30 dropped them uncounted.
//
// Each datagram carries the kernel's receive time (SO_TIMESTAMPNS): on
// loopback that is the moment the sender's sendmsg delivered it, whatever
// this process was doing then, so a latency taken from it is the chain's,
// not the reader's wake-up; from another host it is when the datagram came
// off the wire here (two hosts' clocks are never compared).
#pragma once
#include <sys/socket.h>
#include <sys/uio.h>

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
  // on_message(const char* channel, const uint8_t* data, int size,
  // int64_t received_ns) for each LCM short message; received_ns is the
  // kernel's receive time on CLOCK_MONOTONIC (0 if the kernel gave none).
  // Returns the number of datagrams read.
  // One recvmmsg reads up to kBatch datagrams, so the usual wake-up (one
  // message) costs one call, not a read and a second one that finds none.
  template <typename OnMessage>
  int drain(OnMessage&& on_message) {
    int read = 0;
    for (;;) {
      const int n = receiveBatch();
      for (int i = 0; i < n; ++i) {
        const char* channel = nullptr;
        int offset = 0;
        const uint8_t* data = slot(i);
        const int size = static_cast<int>(headers_[i].msg_len);
        if ((headers_[i].msg_hdr.msg_flags & MSG_TRUNC) || !parse(data, size, channel, offset)) {
          ++malformed_;
          continue;
        }
        on_message(channel, data + offset, size - offset, receivedNs(i));
      }
      read += n;
      if (n < kBatch) return read;
    }
  }

  // The largest datagram read whole: LCM sends a message of up to 1400
  // bytes with its channel as one datagram (lcm_udpm.c,
  // LCM_SHORT_MESSAGE_MAX_SIZE), plus its 8-byte header.
  static constexpr int kSlotBytes = 2048;
  static constexpr int kBatch = 8;

  // An LCM short message's framing: true with the channel (NUL-terminated,
  // inside data) and the offset of the message when data[0, size) is one.
  static bool parse(const uint8_t* data, int size, const char*& channel, int& offset);

 private:
  int receiveBatch();  // datagrams now in the slots (0 when none waits)
  // Slot i's kernel stamp (CLOCK_REALTIME) moved to CLOCK_MONOTONIC with the
  // offset read when the batch was received.
  int64_t receivedNs(int i) const;
  const uint8_t* slot(int i) const { return buffer_.data() + static_cast<size_t>(i) * kSlotBytes; }

  int fd_{-1};
  int granted_{0};
  int requested_{0};
  int64_t malformed_{0};
  std::vector<uint8_t> buffer_;       // kBatch slots of kSlotBytes
  std::vector<iovec> iovecs_;         // one per slot
  std::vector<mmsghdr> headers_;      // one per slot
  std::vector<uint8_t> control_;      // one SCM_TIMESTAMPNS per slot
  int64_t realtime_to_monotonic_ns_{0};
};

}  // namespace kestrel_nodes
