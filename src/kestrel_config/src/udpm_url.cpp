#include "kestrel_config/udpm_url.hpp"

#include <arpa/inet.h>

#include <cctype>
#include <cerrno>
#include <cstdlib>

namespace kestrel_config {
namespace {

// A whole number in [lo, hi], or false.
bool wholeNumber(const std::string& text, long lo, long hi, long& v) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  v = std::strtol(text.c_str(), &end, 10);
  return *end == '\0' && errno == 0 && v >= lo && v <= hi;
}

}  // namespace

std::string checkInterfaceName(const std::string& name) {
  if (name.empty() || name.size() > 15)
    return "'" + name + "' must be a network interface name of 1 to 15 characters (e.g. eth0, enp3s0, veth0)";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.' && c != '@')
      return "'" + name + "' must be a network interface name: letters, digits, '_', '-', '.', '@' only";
  return {};
}

std::string formatUdpmUrl(const UdpmUrl& u) {
  std::string url = "udpm://" + u.group + ":" + std::to_string(u.port) + "?ttl=" + std::to_string(u.ttl) +
                    "&recv_buf_size=" + std::to_string(u.recv_buf_size);
  if (u.iface != "lo") url += "&iface=" + u.iface;
  if (u.transmit_only) url += "&transmit_only=true";
  return url;
}

std::string parseUdpmUrl(const std::string& url, UdpmUrl& out) {
  const std::string scheme = "udpm://";
  if (url.rfind(scheme, 0) != 0) return "must start with " + scheme + " (got '" + url + "')";
  UdpmUrl u;
  const size_t query = url.find('?', scheme.size());
  const std::string target = url.substr(scheme.size(), query == std::string::npos ? std::string::npos : query - scheme.size());
  if (!target.empty()) {
    const size_t colon = target.find(':');
    u.group = target.substr(0, colon);
    in_addr a{};
    if (inet_pton(AF_INET, u.group.c_str(), &a) != 1) return "group '" + u.group + "' is not a dotted IPv4 address";
    const uint32_t first = ntohl(a.s_addr) >> 24;
    if (first < 224 || first > 239) return "group '" + u.group + "' is not a multicast address (224.0.0.0 to 239.255.255.255)";
    if (colon != std::string::npos) {
      long port = 0;
      if (!wholeNumber(target.substr(colon + 1), 1, 65535, port))
        return "port '" + target.substr(colon + 1) + "' must be a whole number in [1, 65535]";
      u.port = static_cast<int>(port);
    }
  }
  if (query != std::string::npos) {
    size_t at = query + 1;
    while (at <= url.size()) {
      const size_t amp = url.find('&', at);
      const std::string pair = url.substr(at, amp == std::string::npos ? std::string::npos : amp - at);
      const size_t eq = pair.find('=');
      const std::string key = pair.substr(0, eq), value = eq == std::string::npos ? "" : pair.substr(eq + 1);
      long v = 0;
      if (key == "ttl") {
        if (!wholeNumber(value, 0, kMaxTtl, v))
          return "ttl '" + value + "' must be 0 (this host only) or 1 (the link of iface; at most 1: " +
                 "multicast TTL 1 never leaves the link, nothing of Kestrel's is routed)";
        u.ttl = static_cast<int>(v);
      } else if (key == "iface") {
        const std::string wrong = checkInterfaceName(value);
        if (!wrong.empty()) return "iface " + wrong;
        u.iface = value;
      } else if (key == "recv_buf_size") {
        if (!wholeNumber(value, 0, 1L << 30, v))
          return "recv_buf_size '" + value + "' must be a whole number of bytes in [0, 2^30]";
        u.recv_buf_size = static_cast<int>(v);
      } else if (key == "transmit_only") {
        if (value != "true" && value != "false") return "transmit_only '" + value + "' must be true or false";
        u.transmit_only = value == "true";
      } else {
        return "unknown option '" + key + "' (udpm options: ttl, recv_buf_size, transmit_only, iface)";
      }
      if (amp == std::string::npos) break;
      at = amp + 1;
    }
  }
  if (u.ttl > 0 && u.iface == "lo")
    return "ttl " + std::to_string(u.ttl) +
           " needs iface=NAME, a network interface other than lo (on loopback the links stay on this host: ttl=0)";
  out = u;
  return {};
}

}  // namespace kestrel_config
