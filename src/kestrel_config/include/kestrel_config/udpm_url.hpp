// An LCM udpm provider URL, "udpm://GROUP:PORT?option=value&...", read the
// way LCM 1.3.1 reads it (lcm_udpm.c): GROUP defaults to 239.255.76.67 and
// PORT to 7667; the options are ttl and recv_buf_size (transmit_only is
// LCM's own and accepted). The nodes publish through LCM with the URL as
// written and receive on a socket of their own from the parsed form
// (kestrel_nodes/udpm_socket.hpp), so both sides must read it alike.
#pragma once
#include <string>

namespace kestrel_config {

struct UdpmUrl {
  std::string group{"239.255.76.67"};  // IPv4 multicast group, dotted
  int port{7667};
  int ttl{0};            // 0: the datagrams never leave this host
  int recv_buf_size{0};  // bytes asked for the receive socket; 0: the system default
  bool transmit_only{false};
};

// Parses url into out. Returns an empty string on success, otherwise what
// is wrong, naming the part and its limit (out is then unchanged).
std::string parseUdpmUrl(const std::string& url, UdpmUrl& out);

}  // namespace kestrel_config
