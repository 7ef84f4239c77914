// LCM udpm URLs (kestrel_config/udpm_url.hpp): read as LCM 1.3.1 reads them
// (its defaults, its options), plus iface, the interface a link is sent and
// joined on; a ttl above 0 only with an interface other than lo, at most 1;
// a bad URL is refused naming the part and its limit, and leaves the output
// as it was. Putting every link on an interface (~lcm_interface):
// test_vehicle_identity.cpp.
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
  EXPECT_EQ(u.iface, "lo") << "no iface: loopback, as always";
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
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=300").find("ttl '300' must be 0 (this host only) or 1"),
            std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=2&iface=eth0").find("ttl '2' must be 0 (this host only) or 1"),
            std::string::npos)
      << "at most 1, with an interface too: multicast TTL 1 never leaves the link";
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=-1&iface=eth0").find("ttl '-1'"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?recv_buf_size=-1").find("recv_buf_size '-1'"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?tll=0").find("unknown option 'tll'"), std::string::npos);
}

TEST(UdpmUrl, AnInterfaceNamesWhereTheLinkGoes) {
  UdpmUrl u;
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?ttl=1&recv_buf_size=2097152&iface=veth_on", u), "");
  EXPECT_EQ(u.iface, "veth_on");
  EXPECT_EQ(u.ttl, 1);
  EXPECT_EQ(u.port, 7611);
  EXPECT_EQ(u.recv_buf_size, 2097152);
  UdpmUrl order;  // the options in any order: ttl 1 is checked against the whole URL
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?iface=enp3s0&ttl=1", order), "");
  EXPECT_EQ(order.iface, "enp3s0");
  UdpmUrl zero;  // on an interface, ttl 0 keeps it on this host: allowed
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?ttl=0&iface=eth0.12", zero), "");
  EXPECT_EQ(zero.iface, "eth0.12");
  EXPECT_EQ(zero.ttl, 0);
  UdpmUrl lo;  // lo named: the default
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?ttl=0&iface=lo", lo), "");
  EXPECT_EQ(lo.iface, "lo");
  UdpmUrl longest;
  ASSERT_EQ(parseUdpmUrl("udpm://239.255.76.67:7611?iface=" + std::string(15, 'e'), longest), "");
}

TEST(UdpmUrl, TtlAboveZeroNeedsAnInterfaceOtherThanLoopback) {
  const std::string needs = "ttl 1 needs iface=NAME, a network interface other than lo";
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=1").find(needs), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ttl=1&iface=lo").find(needs), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface=lo&ttl=1&recv_buf_size=100").find(needs), std::string::npos);
}

TEST(UdpmUrl, BadInterfaceNamesAreRefusedByName) {
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface=").find("iface '' must be a network interface name of 1 to 15"),
            std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface").find("iface '' must be"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface=" + std::string(16, 'e')).find("of 1 to 15 characters"),
            std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface=et/h0").find("iface 'et/h0' must be a network interface name: "
                                                                  "letters, digits"),
            std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?iface=a b").find("iface 'a b'"), std::string::npos);
  EXPECT_NE(refusal("udpm://239.255.76.67:7611?ifce=eth0").find("unknown option 'ifce' (udpm options: ttl, "
                                                                "recv_buf_size, transmit_only, iface)"),
            std::string::npos);
}

TEST(UdpmUrl, FormatReadsBackAsParsed) {
  for (const std::string url : {"udpm://239.255.76.67:7611?ttl=0&recv_buf_size=2097152",
                                "udpm://239.255.76.67:7612?ttl=1&recv_buf_size=0&iface=veth0",
                                "udpm://239.1.2.3:7667?ttl=0&recv_buf_size=5&iface=eth0&transmit_only=true"}) {
    UdpmUrl u, back;
    ASSERT_EQ(parseUdpmUrl(url, u), "") << url;
    EXPECT_EQ(kestrel_config::formatUdpmUrl(u), url);
    ASSERT_EQ(parseUdpmUrl(kestrel_config::formatUdpmUrl(u), back), "");
    EXPECT_EQ(back.group, u.group);
    EXPECT_EQ(back.port, u.port);
    EXPECT_EQ(back.ttl, u.ttl);
    EXPECT_EQ(back.iface, u.iface);
    EXPECT_EQ(back.recv_buf_size, u.recv_buf_size);
    EXPECT_EQ(back.transmit_only, u.transmit_only);
  }
}

}  // namespace
