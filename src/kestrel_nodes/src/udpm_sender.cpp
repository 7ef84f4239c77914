#include "kestrel_nodes/udpm_sender.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "kestrel_nodes/loopback.hpp"

namespace kestrel_nodes {
namespace {
constexpr uint32_t kShortMagic = 0x4c433032;  // "LC02"
}

UdpmSender::UdpmSender(const kestrel_config::UdpmUrl& url) {
  static_assert(sizeof(sockaddr_in) <= sizeof(address_), "room for the address");
  const std::string where = " (udpm://" + url.group + ":" + std::to_string(url.port) + " on " + url.iface + ")";
  auto fail = [&](const std::string& step) {
    const std::string why = std::strerror(errno);
    if (fd_ >= 0) ::close(fd_);
    throw std::runtime_error("LCM send socket" + where + ": " + step + ": " + why);
  };
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<uint16_t>(url.port));
  if (inet_pton(AF_INET, url.group.c_str(), &to.sin_addr) != 1) {
    errno = EINVAL;
    fail("group address");
  }
  std::memcpy(address_, &to, sizeof to);
  fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd_ < 0) fail("socket()");
  // On the link's interface only (loopback.hpp): lo unless the URL names another.
  ip_mreqn on_iface{};
  on_iface.imr_ifindex = interfaceIndex(url.iface);
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &on_iface, sizeof on_iface) < 0)
    fail("IP_MULTICAST_IF " + url.iface);
  const unsigned char ttl = static_cast<unsigned char>(url.ttl);
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof ttl) < 0) fail("IP_MULTICAST_TTL");
  const unsigned char loop = 1;  // receivers on this host take it too (joined on the same interface)
  if (setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof loop) < 0) fail("IP_MULTICAST_LOOP");
}

UdpmSender::~UdpmSender() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpmSender::send(const std::string& channel, const uint8_t* data, int size) {
  if (size < 0 || static_cast<int>(channel.size()) + 1 + size > kMaxPayloadBytes) {
    failed_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  const uint32_t header[2] = {htonl(kShortMagic), htonl(sequence_++)};
  iovec parts[3] = {{const_cast<uint32_t*>(header), sizeof header},
                    {const_cast<char*>(channel.c_str()), channel.size() + 1},
                    {const_cast<uint8_t*>(data), static_cast<size_t>(size)}};
  msghdr m{};
  m.msg_name = address_;
  m.msg_namelen = sizeof(sockaddr_in);
  m.msg_iov = parts;
  m.msg_iovlen = 3;
  for (;;) {
    const ssize_t sent = ::sendmsg(fd_, &m, 0);
    if (sent >= 0) return true;
    if (errno != EINTR) break;
  }
  failed_.fetch_add(1, std::memory_order_relaxed);
  return false;
}

}  // namespace kestrel_nodes
