// Where Kestrel's LCM traffic may go: this host only. ROS 1 and LCM have no
// authentication (docs/safety.md, "The network"), so the fast links are
// joined and sent on the loopback interface alone, whatever the routes say:
//   send     IP_MULTICAST_IF lo, ttl from the URL (0 by default, and never
//            past lo however large: lo leads nowhere);
//   receive  the group joined on lo only, the socket bound to the group's
//            address (not INADDR_ANY: a unicast datagram to the port is not
//            taken), IP_MULTICAST_ALL off (Linux otherwise hands a socket
//            every group any socket on the host joined, on any interface).
// A datagram that reaches this host from another one arrives on that
// interface, not on lo, and no Kestrel socket takes it (tested with two
// network namespaces: tests/integration/containment.sh).
#pragma once

namespace kestrel_nodes {

// The loopback interface's index (if_nametoindex("lo")); throws
// std::runtime_error when the namespace has none.
int loopbackIndex();

}  // namespace kestrel_nodes
