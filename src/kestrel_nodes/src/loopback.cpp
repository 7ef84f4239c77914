#include "kestrel_nodes/loopback.hpp"

#include <net/if.h>

#include <stdexcept>

namespace kestrel_nodes {

int loopbackIndex() {
  const unsigned index = if_nametoindex("lo");
  if (index == 0) throw std::runtime_error("LCM: this network namespace has no loopback interface 'lo'");
  return static_cast<int>(index);
}

}  // namespace kestrel_nodes
