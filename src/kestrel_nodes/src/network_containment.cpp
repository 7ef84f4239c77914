#include "kestrel_nodes/network_containment.hpp"

#include <ifaddrs.h>
#include <net/if.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace kestrel_nodes {

std::string interfacesBeyondLoopback() {
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return "(getifaddrs failed)";
  std::string names;
  for (const ifaddrs* a = list; a; a = a->ifa_next) {
    if (!(a->ifa_flags & IFF_UP) || (a->ifa_flags & IFF_LOOPBACK) || !a->ifa_name) continue;
    const std::string name = a->ifa_name;
    if (("," + names + ",").find("," + name + ",") != std::string::npos) continue;  // one entry per address family
    names += (names.empty() ? "" : ",") + name;
  }
  freeifaddrs(list);
  return names;
}

bool networkAllowed(const char* value, std::string& error) {
  error.clear();
  if (!value || !*value || std::strcmp(value, "0") == 0 || std::strcmp(value, "false") == 0) return false;
  if (std::strcmp(value, "1") == 0 || std::strcmp(value, "true") == 0) return true;
  error = std::string("KESTREL_ALLOW_NETWORK must be 1, true, 0, false or unset (got '") + value + "')";
  return false;
}

void refuseUnlessContained(const char* node_name) {
  std::string error;
  const bool allowed = networkAllowed(std::getenv("KESTREL_ALLOW_NETWORK"), error);
  if (!error.empty()) {
    std::fprintf(stderr, "[FATAL] %s: refusing to start: %s\n", node_name, error.c_str());
    std::exit(2);
  }
  const std::string beyond = interfacesBeyondLoopback();
  if (beyond.empty()) return;
  if (allowed) {
    std::fprintf(stderr,
                 "[WARN] %s: serving ROS on a network (interfaces %s; KESTREL_ALLOW_NETWORK): ROS 1 has no "
                 "authentication, every host there can command or shut down this node\n",
                 node_name, beyond.c_str());
    return;
  }
  std::fprintf(stderr,
               "[FATAL] %s: refusing to start: this network namespace reaches beyond this host (interfaces %s up). "
               "ROS 1 has no authentication: from another host anyone could command the vehicle or shut its "
               "nodes down (docs/safety.md, \"The network\"). Start it with scripts/launch, which runs roslaunch "
               "in a network namespace of its own with only loopback (for any user), or, on a network you trust, "
               "with allow_network:=true (KESTREL_ALLOW_NETWORK=1).\n",
               node_name, beyond.c_str());
  std::exit(2);
}

}  // namespace kestrel_nodes
