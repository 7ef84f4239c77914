// Vehicle identity (kestrel_config/vehicle_identity.hpp): a name apart from
// the type, a slot that moves every LCM port so two chains never share a
// link, a start pose; refusals name the parameter and the limit and change
// nothing.
#include <gtest/gtest.h>

#include <set>

#include "kestrel_config/scenario.hpp"
#include "kestrel_config/vehicle_identity.hpp"

namespace {

const std::string kConfig = KESTREL_CONFIG_DIR;

kestrel_config::Scenario shipped() {
  return kestrel_config::defaultScenario(kConfig + "/vehicles/ardrone.yaml", kConfig + "/controllers/ardrone.yaml",
                                         kConfig + "/links.yaml", 0.001);
}

std::string refusal(const kestrel_config::VehicleIdentity& id, kestrel_config::Scenario& s) {
  try {
    kestrel_config::applyIdentity(id, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(VehicleIdentity, NamesAreRosNamesAndLcmPrefixes) {
  EXPECT_EQ(kestrel_config::checkVehicleName("a"), "");
  EXPECT_EQ(kestrel_config::checkVehicleName("ardrone_2"), "");
  EXPECT_NE(kestrel_config::checkVehicleName(""), "");
  EXPECT_NE(kestrel_config::checkVehicleName("2a"), "") << "a ROS name starts with a letter";
  EXPECT_NE(kestrel_config::checkVehicleName("a/b"), "");
  EXPECT_NE(kestrel_config::checkVehicleName("a-b"), "");
  EXPECT_NE(kestrel_config::checkVehicleName(std::string(kestrel_config::kMaxVehicleNameLength + 1, 'a')), "");
}

TEST(VehicleIdentity, NameIsAppliedApartFromTheType) {
  kestrel_config::Scenario s = shipped();
  const double mass = s.chain.truth.mass;
  kestrel_config::applyIdentity({"b", 1, Eigen::Vector3d(1.0, -2.0, 0.0), 90.0, ""}, s);
  EXPECT_EQ(s.chain.truth.name, "b");
  EXPECT_EQ(s.chain.nominal.name, "b");
  EXPECT_EQ(s.chain.truth.mass, mass) << "the type (its physics) is the vehicle file's";
  EXPECT_EQ(s.chain.sim.initial_position, Eigen::Vector3d(1.0, -2.0, 0.0));
  EXPECT_NEAR(s.chain.sim.initial_yaw, M_PI / 2, 1e-15);
}

TEST(VehicleIdentity, SlotsNeverShareAPort) {
  const kestrel_config::Scenario base = shipped();
  std::set<int> ports;
  std::set<std::string> urls;
  for (int slot = 0; slot < 4; ++slot) {
    kestrel_config::Scenario s = base;
    kestrel_config::applyIdentity({"v" + std::to_string(slot), slot, {}, {}, ""}, s);
    ASSERT_EQ(s.links.links.size(), base.links.links.size());
    for (const auto& l : s.links.links) {
      const kestrel_config::Link& b = base.links.links.at(l.first);
      EXPECT_TRUE(ports.insert(l.second.udpm.port).second)
          << "slot " << slot << " link " << l.first << " port " << l.second.udpm.port << " is taken by another slot";
      urls.insert(l.second.url);
      EXPECT_NE(l.second.url.find(":" + std::to_string(l.second.udpm.port) + "?"), std::string::npos)
          << "the URL must name the moved port: " << l.second.url;
      EXPECT_EQ(l.second.url.substr(l.second.url.find('?')), b.url.substr(b.url.find('?')))
          << "options are kept";
      EXPECT_EQ(l.second.channel, b.channel);
    }
  }
  EXPECT_EQ(ports.size(), 4 * base.links.links.size());
  EXPECT_EQ(urls.size(), ports.size());
}

TEST(VehicleIdentity, RefusalsNameTheParameterAndChangeNothing) {
  const kestrel_config::Scenario base = shipped();
  struct Bad {
    kestrel_config::VehicleIdentity id;
    std::string names;
  };
  const std::vector<Bad> bad = {
      {{"2b", 0, {}, {}, ""}, "kestrel/name"},
      {{"a", -1, {}, {}, ""}, "kestrel/slot"},
      {{"a", 1000, {}, {}, ""}, "[0, 999]"},
      {{"a", 9000, {}, {}, ""}, "kestrel/slot"},
      {{"a", 0, Eigen::Vector3d(0.0, std::nan(""), 0.0), {}, ""}, "kestrel/start_position"},
      {{"a", 0, {}, std::nan(""), ""}, "kestrel/start_yaw_deg"},
      {{"a", 0, {}, {}, "lo"}, "~lcm_interface 'lo': the links are on loopback without it"},
      {{"a", 0, {}, {}, "e/th0"}, "~lcm_interface 'e/th0' must be a network interface name"},
      {{"a", 1, {}, {}, std::string(16, 'e')}, "~lcm_interface"},
  };
  for (const auto& b : bad) {
    kestrel_config::Scenario s = base;
    const std::string why = refusal(b.id, s);
    EXPECT_NE(why.find(b.names), std::string::npos) << "expected a refusal naming '" << b.names << "', got '" << why << "'";
    EXPECT_EQ(s.chain.truth.name, base.chain.truth.name) << why;
    EXPECT_EQ(s.links.links.at("imu").udpm.port, base.links.links.at("imu").udpm.port) << why;
    EXPECT_EQ(s.chain.sim.initial_position, base.chain.sim.initial_position) << why;
    EXPECT_EQ(s.links.links.at("imu").url, base.links.links.at("imu").url) << why;
  }
}

// Two hosts (docs/two_hosts.md): every link on the interface to the other
// host, ttl 1, the rest of each URL as written; in a slot, the moved ports.
TEST(VehicleIdentity, AnInterfacePutsEveryLinkOnItWithTtlOne) {
  const kestrel_config::Scenario base = shipped();
  for (const int slot : {0, 2}) {
    kestrel_config::Scenario s = base;
    kestrel_config::VehicleIdentity id;
    id.slot = slot;
    id.lcm_interface = "veth_on";
    kestrel_config::applyIdentity(id, s);
    kestrel_config::Scenario ports = base;  // the same slot without the interface
    kestrel_config::VehicleIdentity only_slot;
    only_slot.slot = slot;
    kestrel_config::applyIdentity(only_slot, ports);
    ASSERT_EQ(s.links.links.size(), base.links.links.size());
    ASSERT_GE(s.links.links.size(), 7u);
    for (const auto& l : s.links.links) {
      const kestrel_config::Link& b = ports.links.links.at(l.first);
      EXPECT_EQ(b.udpm.iface, "lo") << "the shipped links are on loopback";
      EXPECT_EQ(b.udpm.ttl, 0);
      EXPECT_EQ(l.second.udpm.iface, "veth_on") << l.first;
      EXPECT_EQ(l.second.udpm.ttl, 1) << l.first;
      EXPECT_EQ(l.second.udpm.port, b.udpm.port) << l.first;
      EXPECT_EQ(l.second.udpm.group, b.udpm.group) << l.first;
      EXPECT_EQ(l.second.udpm.recv_buf_size, b.udpm.recv_buf_size) << l.first;
      EXPECT_EQ(l.second.channel, b.channel);
      EXPECT_EQ(l.second.url, "udpm://" + b.udpm.group + ":" + std::to_string(b.udpm.port) +
                                  "?ttl=1&recv_buf_size=" + std::to_string(b.udpm.recv_buf_size) + "&iface=veth_on");
      kestrel_config::UdpmUrl back;
      EXPECT_EQ(kestrel_config::parseUdpmUrl(l.second.url, back), "") << "the URL must read back: " << l.second.url;
    }
  }
  // A link already on another interface is refused, naming it; the links unchanged.
  kestrel_config::LinksConfig links = base.links;
  links.links.at("mocap").udpm.iface = "eth1";
  const kestrel_config::LinksConfig before = links;
  const std::string why = kestrel_config::moveLinksToInterface(links, "veth_on");
  EXPECT_NE(why.find("link 'mocap' is on iface eth1 already"), std::string::npos) << why;
  EXPECT_EQ(links.links.at("imu").url, before.links.at("imu").url);
  EXPECT_EQ(links.links.at("imu").udpm.iface, "lo");
  // Already on the same interface: fine.
  links.links.at("mocap").udpm.iface = "veth_on";
  EXPECT_EQ(kestrel_config::moveLinksToInterface(links, "veth_on"), "");
}

}  // namespace
