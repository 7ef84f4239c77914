// Which vehicle of a fleet a chain flies (docs/swarm.md): its name, apart
// from its type (two AR.Drones `a` and `b`), and its slot, which moves every
// LCM port of the links file so that two chains never share a link. The
// launch sets both per vehicle (kestrel/name, kestrel/slot in the vehicle's
// namespace), with its start pose; every node of the chain applies the same
// identity to the same scenario, so they agree on names, ports and start.
#pragma once
#include <Eigen/Core>
#include <optional>
#include <string>

#include "kestrel_config/config.hpp"
#include "kestrel_config/scenario.hpp"

namespace kestrel_config {

struct VehicleIdentity {
  std::string name;                 // empty: the vehicle file's name
  int slot{0};                      // 0: the links file's ports as written
  std::optional<Eigen::Vector3d> start_position;  // world [m]; none: the scenario's
  std::optional<double> start_yaw_deg;
  // The network interface every LCM link is sent and joined on, with ttl 1
  // (the onboard and offboard halves on two hosts: docs/two_hosts.md);
  // empty: each link's URL as written (loopback for the shipped links).
  std::string lcm_interface;
};

inline constexpr size_t kMaxVehicleNameLength = 32;
inline constexpr int kMaxSlot = 999;

// "" when name can be a vehicle's name (a ROS namespace, tf prefix and LCM
// channel prefix at once: a letter, then letters, digits or '_', at most
// kMaxVehicleNameLength), otherwise what is wrong.
std::string checkVehicleName(const std::string& name);

// The ports a slot takes: every link's port moved by slot * span, span the
// links file's port range (highest - lowest + 1), so slots never overlap
// and each keeps the file's layout. Returns "" or what is wrong (slot out
// of [0, kMaxSlot], a port past 65535); links is unchanged then.
std::string moveLinksToSlot(LinksConfig& links, int slot);

// Puts every link on the network interface iface (udpm_url.hpp): its URL
// gets iface=NAME and ttl=1 (multicast TTL 1: the hosts on that interface's
// link, never past a router), all else as written. Returns "" or what is
// wrong (not an interface name; lo, where ttl 1 is refused: leave it empty
// for loopback; a link whose URL names another interface); links is
// unchanged then.
std::string moveLinksToInterface(LinksConfig& links, const std::string& iface);

// Applies identity to s (name, links, start); throws std::invalid_argument
// naming the field ("kestrel/name", "kestrel/slot", "~lcm_interface",
// "kestrel/start_position") and its limit, s unchanged.
void applyIdentity(const VehicleIdentity& identity, Scenario& s);

}  // namespace kestrel_config
