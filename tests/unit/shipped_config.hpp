// The shipped AR.Drone chain configuration (vehicle, controllers, links),
// for tests that start from it.
#pragma once
#include <string>

#include "kestrel_config/config.hpp"

namespace shipped {

inline kestrel::ChainConfig ardroneChain() {
  const std::string dir = KESTREL_CONFIG_DIR;
  return kestrel_config::loadChain(dir + "/vehicles/ardrone.yaml", dir + "/controllers/ardrone.yaml", dir + "/links.yaml");
}

}  // namespace shipped
