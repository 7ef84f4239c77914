// kestrel/inject_link_loss (kestrel_config/link_loss.hpp): what it accepts,
// and that every refusal names the entry and the limit and changes nothing.
#include <gtest/gtest.h>

#include "kestrel_config/link_loss.hpp"

using kestrel_config::LinkLossWindow;
using kestrel_config::parseLinkLoss;

namespace {
const std::vector<std::string> kLinks{"imu", "attitude_setpoint", "motor_command"};
}

TEST(LinkLoss, ParsesLinksNodesAndWindows) {
  std::vector<LinkLossWindow> w;
  ASSERT_EQ(parseLinkLoss("motor_command:8:1,attitude_setpoint@attitude_controller:6.5:0.25", kLinks, w), "");
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0].link, "motor_command");
  EXPECT_EQ(w[0].node, "");
  EXPECT_TRUE(w[0].covers(8.0));
  EXPECT_TRUE(w[0].covers(8.999));
  EXPECT_FALSE(w[0].covers(9.0)) << "the window is [from, from + duration)";
  EXPECT_EQ(w[1].node, "attitude_controller");
  EXPECT_DOUBLE_EQ(w[1].from_s, 6.5);
  EXPECT_DOUBLE_EQ(w[1].duration_s, 0.25);
}

TEST(LinkLoss, RefusalsNameTheEntryAndTheLimitAndChangeNothing) {
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"motor_command:8", "LINK[@NODE]:FROM_S:DURATION_S"},
      {"gps:8:1", "no link 'gps' (links: imu, attitude_setpoint, motor_command)"},
      {"imu@:8:1", "empty node name"},
      {"imu:-1:1", "FROM_S must be a number >= 0"},
      {"imu:nan:1", "FROM_S must be a number >= 0"},
      {"imu:1:0", "DURATION_S must be in (0, 3600]"},
      {"imu:1:1e9", "DURATION_S must be in (0, 3600]"},
      {"imu:1:1,imu:2", "entry 'imu:2'"},
  };
  for (const auto& [text, says] : bad) {
    std::vector<LinkLossWindow> w{LinkLossWindow{"imu", "", 1.0, 1.0}};
    const std::string error = parseLinkLoss(text, kLinks, w);
    EXPECT_NE(error.find(says), std::string::npos) << "'" << text << "' -> '" << error << "', expected it to say '" << says << "'";
    EXPECT_EQ(w.size(), 1u) << text << ": out changed";
  }
}
