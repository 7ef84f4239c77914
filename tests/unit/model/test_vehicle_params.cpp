// VehicleParams / MotorParams: the shipped AR.Drone file, the validation of
// every field that can make a vehicle impossible, the motor command map and
// the derived rotor thrusts, and the YAML loader's error reporting.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "vehicle_yaml_fixture.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_config/config.hpp"

namespace {

using namespace vehicle_yaml;

const std::string kConfigDir = KESTREL_CONFIG_DIR;

kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kVehicleFile); }

// Succeeds when one error starts with "<field>:" and contains every word.
::testing::AssertionResult refusedWith(const kestrel::ParamCheck& c, const std::string& field,
                                       const std::vector<std::string>& words = {}) {
  if (c.ok()) return ::testing::AssertionFailure() << "validate() accepted it; expected an error naming '" << field << "'";
  for (const std::string& e : c.errors()) {
    if (e.rfind(field + ":", 0) != 0) continue;
    bool all = true;
    for (const std::string& w : words) all = all && e.find(w) != std::string::npos;
    if (all) return ::testing::AssertionSuccess();
  }
  std::ostringstream os;
  for (const std::string& w : words) os << " '" << w << "'";
  return ::testing::AssertionFailure() << "no error names '" << field << "' with" << os.str()
                                       << "; errors were: " << c.summary();
}




TEST(VehicleParams, ShippedArDroneLoadsAndValidates) {
  const kestrel::VehicleParams v = ardrone();
  const kestrel::ParamCheck c = v.validate();
  EXPECT_TRUE(c.ok()) << c.summary();
  EXPECT_EQ(v.name, "ardrone");
  EXPECT_DOUBLE_EQ(v.mass, 0.335);
  EXPECT_DOUBLE_EQ(v.gravity, 9.81);
  EXPECT_DOUBLE_EQ(v.inertia_diag.x(), 1.8e-3);
  EXPECT_DOUBLE_EQ(v.inertia_diag.y(), 1.8e-3);
  EXPECT_DOUBLE_EQ(v.inertia_diag.z(), 3.2e-3);
  EXPECT_DOUBLE_EQ(v.thrust_coefficient, 5.7231e-6);
  EXPECT_DOUBLE_EQ(v.torque_coefficient, 1.7169e-7);
  ASSERT_EQ(v.rotorCount(), 4u);
  // "+" frame in body FLU: 1 front, 2 right, 3 back, 4 left; 1 and 3 clockwise.
  const double x[4] = {0.18, 0.0, -0.18, 0.0};
  const double y[4] = {0.0, -0.18, 0.0, 0.18};
  const int spin[4] = {-1, 1, -1, 1};
  for (size_t i = 0; i < 4; ++i) {
    EXPECT_DOUBLE_EQ(v.rotors[i].position.x(), x[i]) << "rotor " << i + 1;
    EXPECT_DOUBLE_EQ(v.rotors[i].position.y(), y[i]) << "rotor " << i + 1;
    EXPECT_DOUBLE_EQ(v.rotors[i].position.z(), 0.0) << "rotor " << i + 1;
    EXPECT_EQ(v.rotors[i].spin, spin[i]) << "rotor " << i + 1;
  }
  EXPECT_DOUBLE_EQ(v.motor.command_min, 5.0);
  EXPECT_DOUBLE_EQ(v.motor.command_max, 500.0);
}

TEST(VehicleParams, SeedIzzBreaksTheInertiaTriangleInequality) {
  kestrel::VehicleParams v = ardrone();
  v.inertia_diag = {1.8e-3, 1.8e-3, 4.7e-3};  // [ardrone_backstepping]: Izz > Ixx + Iyy = 3.6e-3
  const kestrel::ParamCheck c = v.validate();
  EXPECT_TRUE(refusedWith(c, "inertia.zz", {"triangle"}));
  EXPECT_EQ(c.errors().size(), 1u) << "only inertia.zz is wrong; errors: " << c.summary();

  // A perfectly flat body (Izz = Ixx + Iyy) is the limit and is accepted.
  v.inertia_diag = {1.8e-3, 1.8e-3, 3.6e-3};
  EXPECT_TRUE(v.validate().ok()) << v.validate().summary();
  // The inequality binds on every axis, not only z.
  v.inertia_diag = {5.1e-3, 1.8e-3, 3.2e-3};  // 5.1e-3 > 1.8e-3 + 3.2e-3
  EXPECT_TRUE(refusedWith(v.validate(), "inertia.xx", {"triangle"}));
}

TEST(VehicleParams, EachImpossibleFieldIsRefusedByName) {
  const kestrel::VehicleParams base = ardrone();
  ASSERT_TRUE(base.validate().ok()) << base.validate().summary();

  kestrel::VehicleParams v = base;
  v.mass = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(refusedWith(v.validate(), "mass", {"finite"}));

  v = base;
  v.thrust_coefficient = -5.7231e-6;
  EXPECT_TRUE(refusedWith(v.validate(), "thrust_coefficient", {"> 0"}));

  v = base;
  v.rotors.pop_back();
  EXPECT_TRUE(refusedWith(v.validate(), "rotors", {"at least 4", "got 3"}));

  v = base;
  v.rotors[2].spin = 0;
  EXPECT_TRUE(refusedWith(v.validate(), "rotors[2].spin"));

  v = base;
  v.motor.command_max = v.motor.command_min;  // equal: no usable range
  EXPECT_TRUE(refusedWith(v.validate(), "motor.command_max", {"command_min"}));
  v.motor.command_max = v.motor.command_min - 1.0;
  EXPECT_TRUE(refusedWith(v.validate(), "motor.command_max", {"command_min"}));
}

TEST(MotorParams, SteadySpeedMap) {
  const kestrel::MotorParams m = ardrone().motor;
  // Below command_min (and NaN) the motor is stopped.
  EXPECT_EQ(m.steadySpeed(0.0), 0.0);
  EXPECT_EQ(m.steadySpeed(4.999), 0.0);
  EXPECT_EQ(m.steadySpeed(-10.0), 0.0);
  EXPECT_EQ(m.steadySpeed(std::numeric_limits<double>::quiet_NaN()), 0.0);
  // In range: w = 0.724 n + 125.9 ([ardrone_backstepping] eq. 3).
  EXPECT_NEAR(m.steadySpeed(5.0), 0.724 * 5.0 + 125.9, 1e-12);      // 129.52
  EXPECT_NEAR(m.steadySpeed(100.0), 198.3, 1e-12);                  // 72.4 + 125.9
  EXPECT_NEAR(m.steadySpeed(349.5), 0.724 * 349.5 + 125.9, 1e-12);
  EXPECT_NEAR(m.steadySpeed(500.0), 487.9, 1e-12);                  // 362 + 125.9
  // Saturates at command_max.
  EXPECT_NEAR(m.steadySpeed(600.0), 487.9, 1e-12);
  EXPECT_NEAR(m.steadySpeed(1e9), 487.9, 1e-12);
  EXPECT_NEAR(m.maxSpeed(), 487.9, 1e-12);
  EXPECT_NEAR(m.minSpeed(), 129.52, 1e-12);
  // commandForSpeed inverts the map in range.
  EXPECT_NEAR(m.commandForSpeed(198.3), 100.0, 1e-9);
}

TEST(VehicleParams, MinimumRotorThrustMatchesArDroneBackstepping) {
  const kestrel::VehicleParams v = ardrone();
  // n = 5: w = 129.52 rad/s, T = 5.7231e-6 * 129.52^2 = 0.09601 N.
  EXPECT_NEAR(v.minRotorThrust(), 0.096, 1e-3);
  EXPECT_NEAR(v.minRotorThrust(), 5.7231e-6 * 129.52 * 129.52, 1e-12);
  // n = 500: w = 487.9 rad/s, T = 5.7231e-6 * 487.9^2 = 1.36236 N.
  EXPECT_NEAR(v.maxRotorThrust(), 5.7231e-6 * 487.9 * 487.9, 1e-12);
}

TEST(VehicleParams, HoverRotorSpeed) {
  const kestrel::VehicleParams v = ardrone();
  // sqrt(0.335 * 9.81 / (4 * 5.7231e-6)) = sqrt(143556.9) = 378.889 rad/s.
  const double expected = std::sqrt(0.335 * 9.81 / (4.0 * 5.7231e-6));
  EXPECT_NEAR(v.hoverRotorSpeed(), expected, 1e-9);
  EXPECT_NEAR(v.hoverRotorSpeed(), 378.889, 1e-3);
  const double w = v.hoverRotorSpeed();
  EXPECT_NEAR(4.0 * v.thrust_coefficient * w * w, v.mass * v.gravity, 1e-12) << "four rotors carry the weight";
  // Hover is inside the command range.
  EXPECT_GT(w, v.motor.minSpeed());
  EXPECT_LT(w, v.motor.maxSpeed());
}

TEST(LoadVehicle, BadInertiaFileThrowsConfigErrorNamingTheField) {
  const TempYaml f("izz", shippedWith("zz: 3.2e-3", "zz: 4.7e-3"));
  try {
    kestrel_config::loadVehicle(f.path);
    ADD_FAILURE() << "loadVehicle accepted Izz = 4.7e-3 from " << f.path;
  } catch (const kestrel_config::ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("inertia.zz"), std::string::npos) << what;
    EXPECT_NE(what.find("triangle"), std::string::npos) << what;
    EXPECT_NE(what.find(f.path), std::string::npos) << "message names the file: " << what;
  }
}

TEST(LoadVehicle, OtherBadFilesNameTheirField) {
  {
    const TempYaml f("spin", shippedWith("{position: [0.0, -0.18, 0.0], spin: 1}", "{position: [0.0, -0.18, 0.0], spin: 0}"));
    try {
      kestrel_config::loadVehicle(f.path);
      ADD_FAILURE() << "loadVehicle accepted spin 0";
    } catch (const kestrel_config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("rotors[1].spin"), std::string::npos) << e.what();
    }
  }
  {
    const TempYaml f("mass", shippedWith("mass: 0.335", "mass: -0.335"));
    try {
      kestrel_config::loadVehicle(f.path);
      ADD_FAILURE() << "loadVehicle accepted a negative mass";
    } catch (const kestrel_config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("mass: must be > 0"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
