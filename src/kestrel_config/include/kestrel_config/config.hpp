// Loading of the YAML files under config/ into the core library's parameter
// structs, in one place for every node and tool. Sections are read through
// the structs' field tables (kestrel/common/field_table.hpp), so each
// loader validates what it read and throws ConfigError naming the file, the
// field and the limit.
#pragma once
#include <map>
#include <stdexcept>
#include <string>

#include "kestrel_config/udpm_url.hpp"
#include "kestrel/chain/chain_config.hpp"
#include "kestrel/supervisor/mission.hpp"

namespace kestrel_config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One LCM link: the channel (without the vehicle prefix) and its udpm
// provider URL, as written and parsed. A subscriber's queue is the socket's
// receive buffer (the URL's recv_buf_size), read by the node's own thread.
struct Link {
  std::string channel;
  std::string url;
  UdpmUrl udpm;
};

// The LCM transport of config/links.yaml (its `links:` block). The link
// delays of the same file are part of the chain configuration.
struct LinksConfig {
  std::map<std::string, Link> links;
  const Link& at(const std::string& name) const;
};

kestrel::VehicleParams loadVehicle(const std::string& path);
// The vehicle supplies mass and gravity to the laws that need them.
kestrel::ControllerConfig loadControllers(const std::string& path, const kestrel::VehicleParams& vehicle, double dt);
LinksConfig loadLinks(const std::string& path);
// The `latency:` block of the links file into the chain's mocap timing and link delays.
void loadLatency(const std::string& path, kestrel::ChainConfig& c);
kestrel::MissionParams loadMission(const std::string& path);

// Everything the in-process chain needs, from the three files (the truth
// and the nominal vehicle are the same file here), derived values set.
kestrel::ChainConfig loadChain(const std::string& vehicle_file, const std::string& controllers_file,
                               const std::string& links_file, double dt = 0.001);

// Full LCM channel name: "<vehicle>/<channel>".
std::string channelName(const std::string& vehicle, const Link& link);

}  // namespace kestrel_config
