#include "kestrel_nodes/udpm_socket.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <linux/sock_diag.h>
#include <netinet/in.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <stdexcept>

#include "kestrel_nodes/loopback.hpp"

namespace kestrel_nodes {
namespace {

constexpr uint32_t kShortMagic = 0x4c433032;  // "LC02"
constexpr int kHeaderBytes = 8;               // magic, sequence number
constexpr int kMaxChannelBytes = 63;          // LCM_MAX_CHANNEL_NAME_LENGTH
constexpr size_t kControlBytes = CMSG_SPACE(sizeof(timespec));

int64_t nanoseconds(clockid_t clock) {
  timespec ts{};
  clock_gettime(clock, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

}  // namespace

UdpmSocket::UdpmSocket(const kestrel_config::UdpmUrl& url)
    : requested_(url.recv_buf_size),
      buffer_(static_cast<size_t>(kBatch) * kSlotBytes),
      iovecs_(kBatch),
      headers_(kBatch),
      control_(static_cast<size_t>(kBatch) * kControlBytes) {
  for (int i = 0; i < kBatch; ++i) {
    iovecs_[i] = {buffer_.data() + static_cast<size_t>(i) * kSlotBytes, kSlotBytes};
    headers_[i] = {};
    headers_[i].msg_hdr.msg_iov = &iovecs_[i];
    headers_[i].msg_hdr.msg_iovlen = 1;
  }
  const std::string where = " (udpm://" + url.group + ":" + std::to_string(url.port) + " on " + url.iface + ")";
  auto fail = [&](const std::string& step) {
    const std::string why = std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error("LCM receive socket" + where + ": " + step + ": " + why);
  };
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) fail("socket()");
  const int on = 1;
  // Every process on the host binds the same port, as LCM's own sockets do.
  if (setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on) < 0) fail("SO_REUSEADDR");
  if (setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on) < 0) fail("SO_TIMESTAMPNS");
  if (requested_ > 0 && setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &requested_, sizeof requested_) < 0 &&
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &requested_, sizeof requested_) < 0)
    fail("SO_RCVBUF " + std::to_string(requested_));
  socklen_t len = sizeof granted_;
  getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted_, &len);
  // On the link's interface only (loopback.hpp; lo unless the URL names
  // another): bound to the group's address, the group joined on that
  // interface, no other group's traffic handed over.
  ip_mreqn group{};
  if (inet_pton(AF_INET, url.group.c_str(), &group.imr_multiaddr) != 1) {
    errno = EINVAL;
    fail("group address");
  }
  group.imr_ifindex = interfaceIndex(url.iface);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr = group.imr_multiaddr;
  addr.sin_port = htons(static_cast<uint16_t>(url.port));
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) < 0) fail("bind");
  const int off = 0;
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_ALL, &off, sizeof off) < 0) fail("IP_MULTICAST_ALL 0");
  if (setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &group, sizeof group) < 0) fail("IP_ADD_MEMBERSHIP on " + url.iface);
  const int flags = fcntl(fd_, F_GETFL, 0);
  if (flags < 0 || fcntl(fd_, F_SETFL, flags | O_NONBLOCK) < 0) fail("O_NONBLOCK");
}

UdpmSocket::~UdpmSocket() {
  if (fd_ >= 0) ::close(fd_);
}

int UdpmSocket::receiveBatch() {
  for (int i = 0; i < kBatch; ++i) {
    msghdr& h = headers_[i].msg_hdr;
    h.msg_flags = 0;
    h.msg_control = control_.data() + static_cast<size_t>(i) * kControlBytes;
    h.msg_controllen = kControlBytes;  // the kernel shortens it to what it wrote
  }
  for (;;) {
    const int n = ::recvmmsg(fd_, headers_.data(), kBatch, 0, nullptr);
    if (n < 0 && errno == EINTR) continue;
    if (n > 0) realtime_to_monotonic_ns_ = nanoseconds(CLOCK_MONOTONIC) - nanoseconds(CLOCK_REALTIME);
    return n < 0 ? 0 : n;  // EAGAIN: nothing waits (any other error reads as nothing too)
  }
}

int64_t UdpmSocket::receivedNs(int i) const {
  msghdr h = headers_[i].msg_hdr;
  for (cmsghdr* c = CMSG_FIRSTHDR(&h); c; c = CMSG_NXTHDR(&h, c)) {
    if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
    timespec ts{};
    std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
    return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec + realtime_to_monotonic_ns_;
  }
  return 0;
}

int64_t UdpmSocket::dropped() const {
  // SO_MEMINFO reads the socket's drop count now (SO_RXQ_OVFL would carry
  // it only on the next datagram that fits, after the drops).
  uint32_t info[SK_MEMINFO_VARS] = {};
  socklen_t len = sizeof info;
  if (getsockopt(fd_, SOL_SOCKET, SO_MEMINFO, info, &len) < 0 || len <= SK_MEMINFO_DROPS * sizeof(uint32_t)) return -1;
  return info[SK_MEMINFO_DROPS];
}

bool UdpmSocket::parse(const uint8_t* data, int size, const char*& channel, int& offset) {
  if (size < kHeaderBytes + 1) return false;
  uint32_t magic = 0;
  std::memcpy(&magic, data, sizeof magic);
  if (ntohl(magic) != kShortMagic) return false;
  const char* name = reinterpret_cast<const char*>(data + kHeaderBytes);
  const int room = std::min(size - kHeaderBytes, kMaxChannelBytes + 1);
  const void* nul = std::memchr(name, '\0', static_cast<size_t>(room));
  if (!nul) return false;
  channel = name;
  offset = kHeaderBytes + static_cast<int>(static_cast<const char*>(nul) - name) + 1;
  return true;
}

}  // namespace kestrel_nodes
