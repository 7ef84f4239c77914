// Small pieces the benchmark programs and the batch runner share: the
// `--json OUT` argument and writing a JSON document (nlohmann::json, keys
// in insertion order). nlohmann writes non-finite numbers (a diverged or
// missing run) as null and escapes strings; finiteOrNull says so explicitly.
#pragma once
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

namespace kestrel_runner {

using Json = nlohmann::ordered_json;

// The value after `--json`, or "" when it is not given.
inline std::string jsonOutputArgument(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i)
    if (std::string(argv[i]) == "--json") return argv[i + 1];
  return "";
}

inline Json finiteOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// Writes `j` to `path`, indented by two, with a final newline.
inline void writeJsonFile(const std::string& path, const Json& j) {
  std::ofstream o(path);
  if (!o) throw std::runtime_error("cannot write " + path);
  o << j.dump(2) << "\n";
  if (!o) throw std::runtime_error("error writing " + path);
}

}  // namespace kestrel_runner
