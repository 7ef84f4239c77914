// The blade-element/momentum rotor model: exact static coefficients at zero
// airspeed, both theories satisfied at once, its inverses, and the physics
// of an updraft and a climb.
#include <gtest/gtest.h>

#include <cmath>

#include "kestrel/model/rotor_inflow.hpp"

namespace {

kestrel::RotorInflowParams ardroneRotor() { return kestrel::RotorInflowParams{}; }  // defaults: ardrone.yaml

TEST(RotorInflow, ZeroAirspeedGivesTheStaticCoefficientsAtEverySpeed) {
  const kestrel::RotorInflowParams p = ardroneRotor();
  const kestrel::RotorInflowModel m(p);
  for (const double w : {50.0, 200.0, 378.89, 487.9}) {
    const kestrel::RotorAxialFlow f = m.at(w, 0.0);
    EXPECT_NEAR(f.thrust, p.thrust_coefficient * w * w, 1e-12 * f.thrust) << "w = " << w;
    EXPECT_NEAR(f.power, p.torque_coefficient * w * w * w, 1e-12 * f.power) << "w = " << w;
    EXPECT_NEAR(f.torque, p.torque_coefficient * w * w, 1e-12 * f.torque) << "w = " << w;
  }
  // Hover: v_i = sqrt(T / (2 rho A)) = 3.2672 m/s.
  const double t = p.thrust_coefficient * 378.89 * 378.89;
  EXPECT_NEAR(m.at(378.89, 0.0).induced_velocity, std::sqrt(t / (2.0 * 1.225 * M_PI * 0.01)), 1e-12);
  EXPECT_EQ(m.at(0.0, 0.0).thrust, 0.0);
  EXPECT_EQ(m.at(0.0, 0.0).torque, 0.0);
}

TEST(RotorInflow, BladeElementAndMomentumHoldTogetherAtEveryInflow) {
  const kestrel::RotorInflowParams p = ardroneRotor();
  const kestrel::RotorInflowModel m(p);
  const double rho_a = p.air_density * M_PI * p.rotor_radius * p.rotor_radius;
  for (const double w : {200.0, 378.89, 480.0}) {
    for (const double vc : {-6.0, -4.0, -2.0, -0.5, 0.5, 2.0}) {
      const kestrel::RotorAxialFlow f = m.at(w, vc);
      ASSERT_GT(f.thrust, 0.0) << w << " " << vc;
      const double u = f.induced_velocity + vc;
      EXPECT_NEAR(f.thrust, m.bladeThrustConstant() * w * w - p.blade_lift_constant * w * u, 1e-12) << "blade element";
      EXPECT_NEAR(f.thrust, 2.0 * rho_a * f.induced_velocity * u, 1e-12) << "momentum, w " << w << " v_c " << vc;
      EXPECT_NEAR(f.power,
                  m.profilePowerConstant() * w * w * w + f.thrust * (p.induced_power_factor * f.induced_velocity + vc),
                  1e-12)
          << "power balance";
    }
  }
}

TEST(RotorInflow, UpdraftRaisesThrustAndPowerClimbLowersThem) {
  const kestrel::RotorInflowModel m(ardroneRotor());
  double last_t = 1e9, last_p = 1e9;
  for (double vc = -8.0; vc <= 8.0; vc += 0.5) {
    const kestrel::RotorAxialFlow f = m.at(378.89, vc);
    EXPECT_LE(f.thrust, last_t) << "thrust falls with v_c, at " << vc;
    if (f.thrust > 0.0) {
      EXPECT_LT(f.power, last_p) << "power falls with v_c, at " << vc;
    } else {
      EXPECT_LE(f.power, last_p) << "no thrust: profile power only, at " << vc;
    }
    EXPECT_GE(f.thrust, 0.0);
    last_t = f.thrust;
    last_p = f.power;
  }
  EXPECT_NEAR(m.at(378.89, -2.0).thrust / m.at(378.89, 0.0).thrust, 1.185, 0.001);
  EXPECT_NEAR(m.at(378.89, -4.0).thrust / m.at(378.89, 0.0).thrust, 1.3245, 0.001);
}

TEST(RotorInflow, PowerSlopeIsTheDerivativeOfThePower) {
  // The closed-form dP/dv_c against a central difference of the power
  // (error h^2 P''' / 6: below 1e-7 W per m/s at h = 1e-3 m/s).
  const kestrel::RotorInflowModel m(ardroneRotor());
  for (const double w : {150.0, 378.89, 480.0}) {
    for (const double vc : {-6.0, -2.0, -0.3, 0.0, 0.4, 2.0, 5.0}) {
      double slope = 1.0;
      const kestrel::RotorAxialFlow f = m.at(w, vc, slope);
      const kestrel::RotorAxialFlow plain = m.at(w, vc);
      EXPECT_EQ(f.power, plain.power) << "the slope changes nothing else, w " << w << " v_c " << vc;
      EXPECT_EQ(f.thrust, plain.thrust);
      const double h = 1e-3;
      const double numeric = (m.at(w, vc + h).power - m.at(w, vc - h).power) / (2.0 * h);
      EXPECT_NEAR(slope, numeric, 1e-7) << "dP/dv_c at w " << w << " rad/s, v_c " << vc << " m/s";
      if (f.thrust > 0.0) {
        EXPECT_LT(slope, 0.0) << "power falls as the rotor climbs, w " << w << " v_c " << vc;
      }
    }
  }
  double slope = 1.0;
  EXPECT_EQ(m.at(150.0, 40.0, slope).thrust, 0.0) << "climbing faster than the blades push";
  EXPECT_EQ(slope, 0.0) << "no thrust: the power is the profile power alone, flat in v_c";
}

TEST(RotorInflow, InversesRecoverSpeedAndAxialVelocity) {
  const kestrel::RotorInflowModel m(ardroneRotor());
  for (const double w : {150.0, 300.0, 378.89, 470.0}) {
    for (const double vc : {-5.0, -2.0, 0.0, 1.0, 3.0}) {
      const kestrel::RotorAxialFlow f = m.at(w, vc);
      if (f.thrust <= 0.0) continue;  // 150 rad/s climbing at 3 m/s: no thrust left, nothing to invert
      EXPECT_NEAR(m.speedForThrust(f.thrust, vc), w, 1e-9 * w) << "w " << w << " v_c " << vc;
      EXPECT_NEAR(m.axialVelocityForPower(w, f.power, 10.0), vc, 1e-9) << "w " << w << " v_c " << vc;
    }
  }
  EXPECT_EQ(m.speedForThrust(0.0, -2.0), 0.0);
  EXPECT_EQ(m.axialVelocityForPower(378.89, 1e6, 10.0), -10.0) << "outside the bracket: its end";
  EXPECT_EQ(m.axialVelocityForPower(378.89, 0.0, 10.0), 10.0);
}

TEST(RotorInflow, ValidationNamesTheFieldAndTheLimit) {
  kestrel::RotorInflowParams p = ardroneRotor();
  p.induced_power_factor = 0.5;
  p.rotor_radius = std::nan("");
  kestrel::ParamCheck c;
  p.validate(c, "esc.thrust_model", "esc.thrust_coefficient", "esc.thrust_model.torque_coefficient");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.summary().find("esc.thrust_model.induced_power_factor"), std::string::npos) << c.summary();
  EXPECT_NE(c.summary().find("esc.thrust_model.rotor_radius"), std::string::npos) << c.summary();
  // A static power too small for the induced power of momentum theory.
  p = ardroneRotor();
  p.torque_coefficient = 3e-8;
  kestrel::ParamCheck d;
  p.validate(d, "esc.thrust_model", "esc.thrust_coefficient", "esc.thrust_model.torque_coefficient");
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.summary().find("esc.thrust_model.torque_coefficient"), std::string::npos) << d.summary();
  EXPECT_NE(d.summary().find("needs k_M >"), std::string::npos) << d.summary();
}

}  // namespace
