#include "kestrel_nodes/node_setup.hpp"

#include <net/if.h>

#include <cmath>
#include <cstdlib>

#include "kestrel_config/vehicle_identity.hpp"

namespace kestrel_nodes {

namespace {
std::string requiredParam(const std::string& name) {
  std::string v;
  if (!ros::param::get(name, v) || v.empty()) {
    ROS_FATAL("parameter %s is not set (a path to a YAML file under config/)", name.c_str());
    std::exit(2);
  }
  return v;
}
// The vehicle's name, slot and start in its fleet (kestrel_config/vehicle_identity.hpp).
void applyVehicleIdentity(const std::string& node_name, NodeSetup& s) {
  kestrel_config::VehicleIdentity id;
  ros::param::get("kestrel/name", id.name);
  ros::param::get("kestrel/slot", id.slot);
  // The node's own (~lcm_interface), not the chain's: the interface belongs
  // to the host the node runs on, and two hosts' launches share one master.
  ros::param::get("~lcm_interface", id.lcm_interface);
  std::vector<double> start;
  if (ros::param::get("kestrel/start_position", start)) {
    if (start.size() != 3) {
      ROS_FATAL("%s: refusing to start: kestrel/start_position must be [x, y, z] (got %zu numbers)", node_name.c_str(),
                start.size());
      std::exit(2);
    }
    id.start_position = Eigen::Vector3d(start[0], start[1], start[2]);
  }
  double yaw = 0.0;
  if (ros::param::get("kestrel/start_yaw_deg", yaw)) id.start_yaw_deg = yaw;
  try {
    kestrel_config::applyIdentity(id, s.scenario);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: refusing to start: %s", node_name.c_str(), e.what());
    std::exit(2);
  }
}
}  // namespace

std::vector<std::string> loadPeerNames(ros::NodeHandle& pnh, const std::string& node_name) {
  std::vector<std::string> names;
  pnh.param("peers", names, names);
  for (const auto& n : names) {
    const std::string wrong = kestrel_config::checkVehicleName(n);
    if (!wrong.empty()) {
      ROS_FATAL("%s: refusing to start: ~peers: a vehicle name %s", node_name.c_str(), wrong.c_str());
      std::exit(2);
    }
  }
  return names;
}

NodeSetup loadNodeSetup(const std::string& node_name) {
  NodeSetup s;
  std::string mode = "lockstep";
  ros::param::get("kestrel/mode", mode);
  if (mode == "lockstep") s.mode = TimeMode::kLockstep;
  else if (mode == "realtime") s.mode = TimeMode::kRealtime;
  else {
    ROS_FATAL("%s: kestrel/mode must be 'lockstep' or 'realtime' (got '%s')", node_name.c_str(), mode.c_str());
    std::exit(2);
  }
  double from = 0.0;
  if (ros::param::get("kestrel/count_allocations_from_s", from)) {
    if (std::isnan(from)) {
      ROS_FATAL("%s: kestrel/count_allocations_from_s must be a number (negative: never)", node_name.c_str());
      std::exit(2);
    }
    if (from >= 0.0) s.count_allocations_from_s = from;
  }
  double dt = 0.001;  // the tick, when no scenario file gives it
  ros::param::get("kestrel/dt", dt);
  std::string scenario_file;
  ros::param::get("kestrel/scenario_file", scenario_file);
  try {
    if (!scenario_file.empty()) {
      s.scenario = kestrel_config::loadScenario(scenario_file);
    } else {
      s.scenario = kestrel_config::defaultScenario(requiredParam("kestrel/vehicle_file"),
                                                   requiredParam("kestrel/controllers_file"),
                                                   requiredParam("kestrel/links_file"), dt);
    }
  } catch (const std::exception& e) {
    ROS_FATAL("%s: refusing to start: %s", node_name.c_str(), e.what());
    std::exit(2);
  }
  applyVehicleIdentity(node_name, s);
  std::string loss;
  ros::param::get("kestrel/inject_link_loss", loss);
  if (!loss.empty()) {
    std::vector<std::string> links;
    for (const auto& l : s.links().links) links.push_back(l.first);
    std::vector<kestrel_config::LinkLossWindow> all;
    const std::string error = kestrel_config::parseLinkLoss(loss, links, all);
    if (!error.empty()) {
      ROS_FATAL("%s: refusing to start: kestrel/%s", node_name.c_str(), error.c_str());
      std::exit(2);
    }
    for (const auto& w : all)
      if (w.node.empty() || w.node == node_name) s.injected_loss.push_back(w);
  }
  ros::param::get("~simulator_on_this_host", s.simulator_on_this_host);
  ROS_INFO("%s: vehicle '%s', %s mode, dt %.4f s", node_name.c_str(), s.vehicle().c_str(), mode.c_str(), s.dt());
  std::string iface;
  ros::param::get("~lcm_interface", iface);
  if (!iface.empty() && if_nametoindex(iface.c_str()) == 0) {  // (the name itself was checked above)
    ROS_FATAL("%s: refusing to start: ~lcm_interface '%s': this network namespace has no such interface (`ip link` "
              "lists them; docs/two_hosts.md)",
              node_name.c_str(), iface.c_str());
    std::exit(2);
  }
  if (!iface.empty())
    ROS_INFO("%s: every LCM link on interface %s, ttl 1 (~lcm_interface: docs/two_hosts.md)", node_name.c_str(),
             iface.c_str());
  if (!s.simulator_on_this_host)
    ROS_INFO("%s: the simulator runs on another host: its origin stamps are not compared with this host's clock",
             node_name.c_str());
  return s;
}

}  // namespace kestrel_nodes
