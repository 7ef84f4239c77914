// Where Kestrel's LCM traffic may go: the interface each link's URL names,
// loopback (this host only) unless it says otherwise. ROS 1 and LCM have no
// authentication (docs/safety.md, "The network"), so a link is joined and
// sent on that one interface alone, whatever the routes say:
//   send     IP_MULTICAST_IF the URL's iface (lo without one), ttl from the
//            URL: 0 on lo (kestrel_config/udpm_url.hpp refuses more there),
//            0 or 1 on another interface (1: the hosts on its link, never
//            past a router; docs/two_hosts.md);
//   receive  the group joined on that interface only, the socket bound to
//            the group's address (not INADDR_ANY: a unicast datagram to the
//            port is not taken), IP_MULTICAST_ALL off (Linux otherwise hands
//            a socket every group any socket on the host joined, on any
//            interface).
// A datagram that reaches this host on another interface than the link's
// is taken by no Kestrel socket: with the shipped links (all on lo) nothing
// from another host is (tested with two network namespaces:
// tests/integration/containment.sh); a link put on an interface
// (iface=NAME, ~lcm_interface) takes what the hosts of that link send
// to its group and port, and nothing from elsewhere
// (tests/integration/two_hosts.sh).
#pragma once
#include <string>

namespace kestrel_nodes {

// The loopback interface's index (if_nametoindex("lo")); throws
// std::runtime_error when the namespace has none.
int loopbackIndex();

// The index of the interface named name ("lo": loopbackIndex()); throws
// std::runtime_error naming it when this network namespace has none.
int interfaceIndex(const std::string& name);

}  // namespace kestrel_nodes
