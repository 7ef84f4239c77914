// Test helpers for the vehicle and controllers loaders: the shipped AR.Drone
// file with one substring replaced, written to a temporary file, and the
// refusal text.
#pragma once
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "kestrel_config/config.hpp"

namespace vehicle_yaml {

inline const std::string kVehicleFile = std::string(KESTREL_CONFIG_DIR) + "/vehicles/ardrone.yaml";

inline std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Writes `text` to a fresh file under /tmp and removes it on destruction.
struct TempYaml {
  explicit TempYaml(const std::string& tag, const std::string& text)
      : path("/tmp/kestrel_test_" + tag + "_" + std::to_string(::getpid()) + ".yaml") {
    std::ofstream(path) << text;
  }
  ~TempYaml() { std::remove(path.c_str()); }
  std::string path;
};

// The shipped file with one substring replaced (the substring must exist).
inline std::string shippedWith(const std::string& from, const std::string& to) {
  std::string text = readFile(kVehicleFile);
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' not found in " << kVehicleFile;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// The ConfigError text loadVehicle gives for `text`, empty when it loads.
inline std::string loadError(const std::string& text) {
  TempYaml f("err", text);
  try {
    kestrel_config::loadVehicle(f.path);
  } catch (const kestrel_config::ConfigError& e) {
    return e.what();
  }
  return "";
}

// The ConfigError text loadControllers gives for the shipped AR.Drone
// controllers file with `from` replaced by `to`; "accepted" when it loads.
inline std::string controllersRefusal(const std::string& from, const std::string& to) {
  const std::string dir = KESTREL_CONFIG_DIR;
  std::string t = readFile(dir + "/controllers/ardrone.yaml");
  const size_t at = t.find(from);
  if (at == std::string::npos) return std::string("pattern not found: ") + from;
  t.replace(at, from.size(), to);
  TempYaml y("controllers", t);
  const kestrel::VehicleParams v = kestrel_config::loadVehicle(kVehicleFile);
  try {
    kestrel_config::loadControllers(y.path, v, kestrel_config::loadLinks(dir + "/links.yaml", 1e-3), 1e-3);
  } catch (const kestrel_config::ConfigError& e) {
    return std::string(e.what());
  }
  return "accepted";
}

}  // namespace vehicle_yaml
