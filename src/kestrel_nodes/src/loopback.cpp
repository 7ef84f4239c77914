#include "kestrel_nodes/loopback.hpp"

#include <net/if.h>

#include <stdexcept>

namespace kestrel_nodes {

int loopbackIndex() {
  const unsigned index = if_nametoindex("lo");
  if (index == 0) throw std::runtime_error("LCM: this network namespace has no loopback interface 'lo'");
  return static_cast<int>(index);
}

int interfaceIndex(const std::string& name) {
  if (name == "lo") return loopbackIndex();
  const unsigned index = if_nametoindex(name.c_str());
  if (index == 0)
    throw std::runtime_error("LCM: this network namespace has no interface '" + name +
                             "' (the link's iface, ~lcm_interface; `ip link` lists them)");
  return static_cast<int>(index);
}

}  // namespace kestrel_nodes
