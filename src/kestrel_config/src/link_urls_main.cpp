// kestrel_link_urls: the LCM links a chain uses, after its vehicle identity moved
// them (slot), one "NAME CHANNEL URL" line per link, for the tools that join
// a chain's links from outside (scripts/lcm-spy). It runs the nodes' own code
// (loadLinks, moveLinksToSlot), so a tool and the nodes never disagree on a port.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "kestrel_config/config.hpp"
#include "kestrel_config/vehicle_identity.hpp"

namespace {

void usage() {
  std::cout << R"(Usage: kestrel_link_urls --links FILE [--slot N] [--link NAME]

Prints the LCM links of the links file FILE (config/links.yaml), one line per
link:  NAME CHANNEL URL  (CHANNEL without the vehicle prefix), with every port
moved for vehicle slot N (0..)" << kestrel_config::kMaxSlot << R"(, default 0) as the nodes move it
(launch argument slot:=N, docs/swarm.md). --link NAME prints that link only.
Exit status 0, or 2 (with the reason on stderr) for a bad option, file, slot or link.
)";
}

int fail(const std::string& why) {
  std::cerr << "kestrel_link_urls: " << why << "\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, only;
  int slot = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage();
      return 0;
    }
    if (a != "--links" && a != "--slot" && a != "--link") return fail("unknown option '" + a + "' (see --help)");
    if (i + 1 >= argc) return fail(a + " needs a value");
    const std::string v = argv[++i];
    if (a == "--links") file = v;
    else if (a == "--link") only = v;
    else {
      char* end = nullptr;
      const long n = std::strtol(v.c_str(), &end, 10);
      if (v.empty() || *end != '\0' || n < 0 || n > kestrel_config::kMaxSlot)
        return fail("--slot must be a whole number in [0, " + std::to_string(kestrel_config::kMaxSlot) + "] (got '" +
                    v + "')");
      slot = static_cast<int>(n);
    }
  }
  if (file.empty()) return fail("--links FILE is required (see --help)");
  kestrel_config::LinksConfig links;
  try {
    links = kestrel_config::loadLinks(file);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const std::string wrong = kestrel_config::moveLinksToSlot(links, slot);
  if (!wrong.empty()) return fail("--slot: " + wrong);
  if (!only.empty() && links.links.count(only) == 0) {
    std::string names;
    for (const auto& l : links.links) names += (names.empty() ? "" : ", ") + l.first;
    return fail("--link '" + only + "': " + file + " has no such link (it has " + names + ")");
  }
  for (const auto& l : links.links)
    if (only.empty() || l.first == only) std::cout << l.first << " " << l.second.channel << " " << l.second.url << "\n";
  return 0;
}
