// Small pieces the benchmark programs share: the `--json OUT` argument and
// JSON numbers that are null when not finite (a diverged or missing run).
#pragma once
#include <cmath>
#include <ostream>
#include <string>

namespace kestrel_runner {

// The value after `--json`, or "" when it is not given.
inline std::string jsonOutputArgument(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--json") return argv[i + 1];
  return "";
}

inline void writeNumberOrNull(std::ostream& o, double v) {
  if (std::isfinite(v)) o << v;
  else o << "null";
}

}  // namespace kestrel_runner
