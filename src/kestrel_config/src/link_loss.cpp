#include "kestrel_config/link_loss.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace kestrel_config {
namespace {

bool number(const std::string& s, double& v) {
  if (s.empty()) return false;
  char* end = nullptr;
  v = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size() && std::isfinite(v);
}

}  // namespace

std::string parseLinkLoss(const std::string& text, const std::vector<std::string>& links,
                          std::vector<LinkLossWindow>& out) {
  std::vector<LinkLossWindow> windows;
  std::stringstream entries(text);
  std::string entry;
  while (std::getline(entries, entry, ',')) {
    const std::string where = "inject_link_loss entry '" + entry + "'";
    std::vector<std::string> parts;
    std::stringstream fields(entry);
    for (std::string f; std::getline(fields, f, ':');) parts.push_back(f);
    if (parts.size() != 3) return where + ": expected LINK[@NODE]:FROM_S:DURATION_S";
    LinkLossWindow w;
    const size_t at = parts[0].find('@');
    w.link = parts[0].substr(0, at);
    if (at != std::string::npos) w.node = parts[0].substr(at + 1);
    if (std::find(links.begin(), links.end(), w.link) == links.end()) {
      std::string known;
      for (const auto& l : links) known += (known.empty() ? "" : ", ") + l;
      return where + ": no link '" + w.link + "' (links: " + known + ")";
    }
    if (at != std::string::npos && w.node.empty()) return where + ": empty node name after '@'";
    if (!number(parts[1], w.from_s) || w.from_s < 0.0) return where + ": FROM_S must be a number >= 0 [s]";
    if (!number(parts[2], w.duration_s) || w.duration_s <= 0.0 || w.duration_s > 3600.0)
      return where + ": DURATION_S must be in (0, 3600] [s]";
    windows.push_back(w);
  }
  out = windows;
  return "";
}

}  // namespace kestrel_config
