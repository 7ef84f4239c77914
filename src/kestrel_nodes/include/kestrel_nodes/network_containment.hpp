// Whether a node may start where it is: ROS 1 has no authentication (any
// host that reaches a node's XML-RPC port can call shutdown() on it or
// publish on its topics) and roscpp serves XML-RPC on every interface
// whatever ROS_HOSTNAME says. So a node refuses to start in a network
// namespace that has an interface other than loopback up, unless the user
// has said the network is trusted (KESTREL_ALLOW_NETWORK=1, the launch
// files' allow_network:=true). scripts/launch and every other script run
// roslaunch in a namespace of its own with only loopback, for root and for
// other users (a user namespace), so by default nothing the nodes serve is
// reachable from another host. LCM is on loopback in any case (loopback.hpp).
#pragma once
#include <string>

namespace kestrel_nodes {

// The interfaces of this network namespace that are up and not loopback,
// comma-separated ("" when loopback is all there is).
std::string interfacesBeyondLoopback();

// What KESTREL_ALLOW_NETWORK says: "1" or "true" allow, unset, "", "0" or
// "false" do not; anything else is an error (returned in `error`).
bool networkAllowed(const char* value, std::string& error);

// Before ros::init: exits with status 2 and a message saying what to do when
// the namespace reaches beyond this host and the network was not allowed;
// warns once when it was allowed.
void refuseUnlessContained(const char* node_name);

}  // namespace kestrel_nodes
