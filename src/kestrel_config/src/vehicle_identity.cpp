#include "kestrel_config/vehicle_identity.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "kestrel/common/param_check.hpp"

namespace kestrel_config {

std::string checkVehicleName(const std::string& name) {
  if (name.empty()) return "is empty";
  if (name.size() > kMaxVehicleNameLength)
    return "is " + std::to_string(name.size()) + " characters (at most " + std::to_string(kMaxVehicleNameLength) + ")";
  if (!std::isalpha(static_cast<unsigned char>(name[0]))) return "'" + name + "' must start with a letter";
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
      return "'" + name + "' may hold only letters, digits and '_'";
  return "";
}

std::string moveLinksToSlot(LinksConfig& links, int slot) {
  if (slot < 0 || slot > kMaxSlot)
    return "slot " + std::to_string(slot) + " is outside [0, " + std::to_string(kMaxSlot) + "]";
  if (slot == 0 || links.links.empty()) return "";
  int lowest = 65535, highest = 0;
  for (const auto& l : links.links) {
    lowest = std::min(lowest, l.second.udpm.port);
    highest = std::max(highest, l.second.udpm.port);
  }
  const int shift = slot * (highest - lowest + 1);
  if (highest + shift > 65535)
    return "slot " + std::to_string(slot) + " moves port " + std::to_string(highest) + " to " +
           std::to_string(highest + shift) + " (past 65535; at most slot " +
           std::to_string((65535 - highest) / (highest - lowest + 1)) + " with this links file)";
  LinksConfig moved = links;
  for (auto& l : moved.links) {
    Link& k = l.second;
    k.udpm.port += shift;
    // The URL names the socket a node shares between links (lcm_bus.cpp): it
    // must say the new port too. Options after '?' stay as written.
    const size_t q = k.url.find('?');
    k.url = "udpm://" + k.udpm.group + ":" + std::to_string(k.udpm.port) + (q == std::string::npos ? "" : k.url.substr(q));
  }
  links = std::move(moved);
  return "";
}

std::string moveLinksToInterface(LinksConfig& links, const std::string& iface) {
  const std::string bad = checkInterfaceName(iface);
  if (!bad.empty()) return bad;
  if (iface == "lo")
    return "'lo': the links are on loopback without it (leave it empty); it names the interface to the other host";
  LinksConfig moved = links;
  for (auto& l : moved.links) {
    Link& k = l.second;
    if (k.udpm.iface != "lo" && k.udpm.iface != iface)
      return "'" + iface + "': link '" + l.first + "' is on iface " + k.udpm.iface + " already (" + k.url + ")";
    k.udpm.iface = iface;
    k.udpm.ttl = 1;
    k.url = formatUdpmUrl(k.udpm);
    UdpmUrl check;
    const std::string wrong = parseUdpmUrl(k.url, check);
    if (!wrong.empty()) return "link '" + l.first + "': " + wrong;
  }
  links = std::move(moved);
  return "";
}

void applyIdentity(const VehicleIdentity& id, Scenario& s) {
  Scenario out = s;
  if (!id.name.empty()) {
    const std::string wrong = checkVehicleName(id.name);
    if (!wrong.empty()) throw std::invalid_argument("kestrel/name " + wrong);
    out.chain.truth.name = id.name;
    out.chain.nominal.name = id.name;
  }
  const std::string wrong = moveLinksToSlot(out.links, id.slot);
  if (!wrong.empty()) throw std::invalid_argument("kestrel/slot: " + wrong);
  if (!id.lcm_interface.empty()) {
    const std::string bad = moveLinksToInterface(out.links, id.lcm_interface);
    if (!bad.empty()) throw std::invalid_argument("~lcm_interface " + bad);
  }
  if (id.start_position) {
    if (!id.start_position->allFinite()) throw std::invalid_argument("kestrel/start_position must be three finite numbers [m]");
    out.chain.sim.initial_position = *id.start_position;
  }
  if (id.start_yaw_deg) {
    if (!std::isfinite(*id.start_yaw_deg)) throw std::invalid_argument("kestrel/start_yaw_deg must be finite");
    out.chain.sim.initial_yaw = *id.start_yaw_deg * M_PI / 180.0;
  }
  kestrel::ParamCheck check;
  out.chain.sim.validate(check);
  if (!check.ok()) throw std::invalid_argument("kestrel/start_position: the start is refused: " + check.summary());
  s = std::move(out);
}

}  // namespace kestrel_config
