// An LCM udpm provider URL, "udpm://GROUP:PORT?option=value&...", read the
// way LCM 1.3.1 reads it (lcm_udpm.c): GROUP defaults to 239.255.76.67 and
// PORT to 7667; the options are ttl, recv_buf_size and transmit_only
// (LCM's own, accepted) and iface, Kestrel's: the network interface the
// link is sent and joined on (kestrel_nodes/loopback.hpp). The nodes send
// and receive on sockets of their own from the parsed form
// (kestrel_nodes/udpm_sender.hpp, udpm_socket.hpp); LCM's own tools read
// the same URL without iface (LCM 1.3.1 warns of an option it does not
// know and goes on by its routing table).
//
// Where the traffic may go (docs/safety.md, "The network"; docs/two_hosts.md):
//   no iface (or iface=lo)  this host only: ttl must be 0;
//   iface=NAME, not lo      the link of NAME: ttl 0 (this host only, the
//                           datagrams never leave it) or 1 (the hosts on
//                           NAME's link; a router never forwards TTL 1).
// A ttl above 1 is refused: nothing of Kestrel's is meant to be routed.
#pragma once
#include <string>

namespace kestrel_config {

struct UdpmUrl {
  std::string group{"239.255.76.67"};  // IPv4 multicast group, dotted
  int port{7667};
  int ttl{0};            // 0: the datagrams never leave this host; 1: nor the link of iface
  std::string iface{"lo"};  // the interface sent and joined on (Linux name, at most 15 characters)
  int recv_buf_size{0};  // bytes asked for the receive socket; 0: the system default
  bool transmit_only{false};
};

// Parses url into out. Returns an empty string on success, otherwise what
// is wrong, naming the part and its limit (out is then unchanged).
std::string parseUdpmUrl(const std::string& url, UdpmUrl& out);

// "udpm://GROUP:PORT?ttl=T&recv_buf_size=N[&iface=NAME][&transmit_only=true]":
// a URL that parseUdpmUrl reads back as u (iface left out when lo).
std::string formatUdpmUrl(const UdpmUrl& u);

// "" when name can be the iface of a URL (1 to 15 characters, IFNAMSIZ - 1:
// letters, digits, '_', '-', '.', '@'), otherwise what is wrong.
std::string checkInterfaceName(const std::string& name);

inline constexpr int kMaxTtl = 1;

}  // namespace kestrel_config
