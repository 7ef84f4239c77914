// LCM udpm URLs (kestrel_config/udpm_url.hpp): read as LCM 1.3.1 reads them,
// since the nodes publish through LCM with the URL as written and receive on
// their own socket from the parsed form; a bad URL is refused naming the
// part and its limit, and leaves the output as it was.
#include <gtest/gtest.h>

#include "kestrel_config/udpm_url.hpp"

namespace {

using kestrel_config::parseUdpmUrl;
using kestrel_config::UdpmUrl;

TEST(UdpmUrl, TheShippedFormAndLcmsDefaults) {
  UdpmUrl u;
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?ttl=0&recv_buf_size=2097152", u), "");
  EXPECT_EQ(u.group, "239.255.76.67");
  EXPECT_EQ(u.port, 7611);
  EXPECT_EQ(u.ttl, 0);
  EXPECT_EQ(u.recv_buf_size, 2097152);
  UdpmUrl d;
  ASSERT_EQ(parseUdpmUrl("udpm://", d), "");
  EXPECT_EQ(d.group, "239.255.76.67") << "LCM's default group";
  EXPECT_EQ(d.port, 7667) << "LCM's default port";
  EXPECT_EQ(d.recv_buf_size, 0) << "the system default buffer";
  ASSERT_EQ(parseUdpmUrl("udpm://239.1.2.3?transmit_only=true", d), "");
  EXPECT_EQ(d.port, 7667);
  EXPECT_TRUE(d.transmit_only);
}

std::string refusal(const std::string& url) {
  UdpmUrl u;
  u.port = 1234;
  const std::string why = parseUdpmUrl(url, u);
  EXPECT_EQ(u.port, 1234) << "a refused URL changes nothing: " << url;
  return why;
}

TEST(UdpmUrl, BadPartsAreRefusedByName) {
  EXPECT_NE(refusal("memq://").find("must start with udpm://"), std::string::npos);
  EXPECT_NE(refusal("udpm://10.0.0.1:7611").find("not a multicast address"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76:7611").find("not a dotted IPv4 address"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:0").find("port '0' must be a whole number in [1, 65535]"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611x").find("port '7611x'"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=300").find("ttl '300' must be a whole number in [0, 255]"),
            std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?recv_buf_size=-1").find("recv_buf_size '-1'"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?tll=0").find("unknown option 'tll'"), std::string::npos);
}

}  // namespace
