// Secondary aerodynamics (rotor drag, body drag, ground effect, axial
// inflow): each effect against its closed form, each switched off exactly,
// the YAML keys, and ground effect in the simulator.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "vehicle_yaml_fixture.hpp"
#include "kestrel/model/aerodynamics.hpp"
#include "kestrel/model/rotor_inflow.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel/model/vehicle_params.hpp"
#include "kestrel_config/config.hpp"

namespace {

using namespace vehicle_yaml;

using kestrel::AeroOutput;
using kestrel::AeroParams;
using kestrel::RigidBodyState;


kestrel::VehicleParams ardrone() { return kestrel_config::loadVehicle(kVehicleFile); }

// Every coefficient set, every effect off.
AeroParams allConfigured() {
  AeroParams a;
  a.rotor_drag.coefficient = 8e-5;
  a.body_drag.coefficient = {0.03, 0.04, 0.02};
  a.ground_effect.rotor_radius = 0.1;
  a.ground_effect.max_gain = 1.5;
  a.axial_inflow.blade_lift_constant = 6.98e-4;
  return a;
}

// Tilted, moving, rotating, near the ground, in wind: nothing trivially zero.
RigidBodyState busyState() {
  RigidBodyState s;
  s.position = {0.3, -0.2, 0.06};
  s.velocity = {1.5, -0.7, 0.4};
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  s.angular_velocity = {0.5, -1.0, 2.0};
  return s;
}

const Eigen::Vector3d kBusyWind(2.0, 1.0, -0.5);

Eigen::VectorXd speeds() {
  Eigen::VectorXd w(4);
  w << 350.0, 380.0, 400.0, 360.0;
  return w;
}

double freeThrust(const kestrel::VehicleParams& v, double w) { return v.thrust_coefficient * w * w; }

TEST(Aerodynamics, AllOffIsExactlyThePrimaryModel) {
  const kestrel::VehicleParams v = ardrone();
  const AeroOutput o = kestrel::computeAerodynamics(allConfigured(), v, busyState(), speeds(), kBusyWind, 0.0);
  ASSERT_EQ(o.rotor_thrust.size(), 4);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_EQ(o.rotor_thrust[i], freeThrust(v, speeds()[i])) << "rotor " << i + 1 << ": k_F w^2 exactly";
    EXPECT_EQ(o.ground_effect_gain[i], 1.0);
  }
  EXPECT_EQ(o.force_body, Eigen::Vector3d::Zero()) << o.force_body.transpose();
  EXPECT_EQ(o.torque_body, Eigen::Vector3d::Zero()) << o.torque_body.transpose();
  // The shipped AR.Drone file: all four configured, all off.
  EXPECT_FALSE(v.aero.anyEnabled());
}

TEST(Aerodynamics, EachEffectOffChangesNothingTheOthersDo) {
  const kestrel::VehicleParams v = ardrone();
  AeroParams all = allConfigured();
  all.rotor_drag.enabled = all.body_drag.enabled = all.ground_effect.enabled = all.axial_inflow.enabled = true;
  const AeroOutput with_all = kestrel::computeAerodynamics(all, v, busyState(), speeds(), kBusyWind, 0.0);
  // Rotor drag off: only the rotor drag force/torque disappear.
  AeroParams a = all;
  a.rotor_drag.enabled = false;
  AeroOutput o = kestrel::computeAerodynamics(a, v, busyState(), speeds(), kBusyWind, 0.0);
  EXPECT_EQ(o.rotor_thrust, with_all.rotor_thrust);
  EXPECT_EQ(o.torque_body, Eigen::Vector3d::Zero()) << "rotor drag is the only torque";
  a.body_drag.enabled = false;
  o = kestrel::computeAerodynamics(a, v, busyState(), speeds(), kBusyWind, 0.0);
  EXPECT_EQ(o.force_body, Eigen::Vector3d::Zero()) << "no drag left";
  // Body drag off: force changes by exactly the body drag.
  a = all;
  a.body_drag.enabled = false;
  o = kestrel::computeAerodynamics(a, v, busyState(), speeds(), kBusyWind, 0.0);
  const Eigen::Vector3d vr = with_all.air_velocity_body;
  const Eigen::Vector3d body = -all.body_drag.coefficient.cwiseProduct(vr.cwiseProduct(vr.cwiseAbs()));
  EXPECT_NEAR((with_all.force_body - o.force_body - body).norm(), 0.0, 1e-15);
  EXPECT_EQ(o.torque_body, with_all.torque_body);
  EXPECT_EQ(o.rotor_thrust, with_all.rotor_thrust);
  // Ground effect off: gains exactly 1, thrust divided by the gain.
  a = all;
  a.ground_effect.enabled = false;
  o = kestrel::computeAerodynamics(a, v, busyState(), speeds(), kBusyWind, 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_EQ(o.ground_effect_gain[i], 1.0);
    EXPECT_GT(with_all.ground_effect_gain[i], 1.0) << "6 cm above the ground the effect is on";
    EXPECT_NEAR(o.rotor_thrust[i] * with_all.ground_effect_gain[i], with_all.rotor_thrust[i], 1e-15);
  }
  EXPECT_EQ(o.force_body, with_all.force_body);
  // Axial inflow off: thrust k_F w^2 times the gain.
  a = all;
  a.axial_inflow.enabled = false;
  o = kestrel::computeAerodynamics(a, v, busyState(), speeds(), kBusyWind, 0.0);
  for (Eigen::Index i = 0; i < 4; ++i)
    EXPECT_EQ(o.rotor_thrust[i], freeThrust(v, speeds()[i]) * with_all.ground_effect_gain[i]) << "rotor " << i + 1;
}

TEST(Aerodynamics, RotorDragIsMinusCOmegaVAndLinearInBoth) {
  const kestrel::VehicleParams v = ardrone();
  AeroParams a;
  a.rotor_drag.enabled = true;
  a.rotor_drag.coefficient = 8e-5;
  RigidBodyState s;
  s.position.z() = 5.0;
  s.velocity = {2.0, -1.0, 0.0};  // pure horizontal, level, not rotating
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(4, 380.0);
  const AeroOutput o = kestrel::computeAerodynamics(a, v, s, w, Eigen::Vector3d::Zero(), 0.0);
  const Eigen::Vector3d expected = -a.rotor_drag.coefficient * 4.0 * 380.0 * Eigen::Vector3d(2.0, -1.0, 0.0);
  EXPECT_NEAR((o.force_body - expected).norm(), 0.0, 1e-15) << "expected " << expected.transpose() << ", got "
                                                            << o.force_body.transpose();
  EXPECT_NEAR(o.torque_body.norm(), 0.0, 1e-15) << "equal rotors, symmetric frame: no moment";
  // Linear in velocity and in rotor speed.
  RigidBodyState s2 = s;
  s2.velocity *= 2.0;
  const AeroOutput v2 = kestrel::computeAerodynamics(a, v, s2, w, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR((v2.force_body - 2.0 * o.force_body).norm(), 0.0, 1e-15) << "doubling the velocity";
  const AeroOutput w2 = kestrel::computeAerodynamics(a, v, s, 2.0 * w, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR((w2.force_body - 2.0 * o.force_body).norm(), 0.0, 1e-15) << "doubling the rotor speeds";
  // Vertical velocity alone: no rotor drag (it is the inflow term's).
  RigidBodyState up = s;
  up.velocity = {0.0, 0.0, 3.0};
  EXPECT_EQ(kestrel::computeAerodynamics(a, v, up, w, Eigen::Vector3d::Zero(), 0.0).force_body, Eigen::Vector3d::Zero());
  // Unequal rotor speeds: moment r_i x F_i. Front rotor faster, flying forward:
  // more drag at the front, F along -x at r = (0.18, 0, 0) gives no moment; flying
  // sideways (+y) with the front rotor faster: F_1 along -y at +x: moment -z.
  Eigen::VectorXd wf = w;
  wf[0] = 450.0;
  RigidBodyState side = s;
  side.velocity = {0.0, 1.0, 0.0};
  const AeroOutput m = kestrel::computeAerodynamics(a, v, side, wf, Eigen::Vector3d::Zero(), 0.0);
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < 4; ++i)
    torque += v.rotors[i].position.cross(Eigen::Vector3d(0.0, -a.rotor_drag.coefficient * wf[static_cast<Eigen::Index>(i)], 0.0));
  EXPECT_NEAR((m.torque_body - torque).norm(), 0.0, 1e-15) << m.torque_body.transpose() << " vs " << torque.transpose();
  EXPECT_LT(m.torque_body.z(), 0.0);
  // Yaw rate alone: the hubs move tangentially, the drag damps the yaw:
  // torque_z = -c_rd sum(w_i) omega_z |r_i|^2.
  RigidBodyState yaw;
  yaw.position.z() = 5.0;
  yaw.angular_velocity = {0.0, 0.0, 2.0};
  const AeroOutput d = kestrel::computeAerodynamics(a, v, yaw, w, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR(d.torque_body.z(), -a.rotor_drag.coefficient * 4.0 * 380.0 * 2.0 * 0.18 * 0.18, 1e-15);
  EXPECT_NEAR(d.force_body.norm(), 0.0, 1e-15);
}

TEST(Aerodynamics, BodyDragIsQuadraticAndOpposesTheAirVelocity) {
  const kestrel::VehicleParams v = ardrone();
  AeroParams a;
  a.body_drag.enabled = true;
  a.body_drag.coefficient = {0.03, 0.04, 0.02};
  RigidBodyState s;
  s.position.z() = 5.0;
  s.velocity = {3.0, -1.0, 0.5};
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(4, 380.0);
  const AeroOutput o = kestrel::computeAerodynamics(a, v, s, w, Eigen::Vector3d::Zero(), 0.0);
  const Eigen::Vector3d expected(-0.03 * 9.0, 0.04 * 1.0, -0.02 * 0.25);
  EXPECT_NEAR((o.force_body - expected).norm(), 0.0, 1e-15) << "expected " << expected.transpose() << ", got "
                                                            << o.force_body.transpose();
  EXPECT_LT(o.force_body.dot(s.velocity), 0.0) << "opposes the motion through the air";
  EXPECT_EQ(o.torque_body, Eigen::Vector3d::Zero()) << "acts at the centre of mass";
  RigidBodyState s2 = s;
  s2.velocity *= 2.0;
  const AeroOutput o2 = kestrel::computeAerodynamics(a, v, s2, w, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR((o2.force_body - 4.0 * o.force_body).norm(), 0.0, 1e-15) << "doubling the airspeed quadruples it";
  // Wind only, vehicle still and yawed by 90 deg: the drag pushes along the wind.
  RigidBodyState still;
  still.position.z() = 5.0;
  still.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d wind(4.0, 0.0, 0.0);
  const AeroOutput g = kestrel::computeAerodynamics(a, v, still, w, wind, 0.0);
  const Eigen::Vector3d world = still.attitude * g.force_body;
  // World +x wind is body -y for this yaw: |F| = c_y 4^2.
  EXPECT_NEAR((world - Eigen::Vector3d(0.04 * 16.0, 0.0, 0.0)).norm(), 0.0, 1e-12) << world.transpose();
  // Moving with the wind: no relative air velocity, no drag.
  still.velocity = wind;
  EXPECT_NEAR(kestrel::computeAerodynamics(a, v, still, w, wind, 0.0).force_body.norm(), 0.0, 1e-15);
}

TEST(Aerodynamics, GroundEffectGainFormulaCapAndFarField) {
  kestrel::GroundEffectParams p;
  p.enabled = true;
  p.rotor_radius = 0.1;
  p.max_gain = 1.5;
  // g = 1 / (1 - (R / 4h)^2)
  EXPECT_NEAR(kestrel::groundEffectGain(p, 0.10), 1.0 / (1.0 - 0.0625), 1e-15) << "h = R: 1.0667";
  EXPECT_NEAR(kestrel::groundEffectGain(p, 0.05), 1.0 / (1.0 - 0.25), 1e-15) << "h = R/2: 1.3333";
  EXPECT_EQ(kestrel::groundEffectGain(p, 0.03), 1.5) << "formula 3.27, capped";
  EXPECT_EQ(kestrel::groundEffectGain(p, 0.025), 1.5) << "at the pole h = R/4";
  EXPECT_EQ(kestrel::groundEffectGain(p, 0.0), 1.5);
  EXPECT_EQ(kestrel::groundEffectGain(p, -1.0), 1.5);
  // The cap engages where the formula reaches 1.5: h = R / (4 sqrt(1 - 1/1.5)) = 0.0433 m.
  const double h_cap = 0.1 / (4.0 * std::sqrt(1.0 - 1.0 / 1.5));
  EXPECT_NEAR(kestrel::groundEffectGain(p, h_cap * 1.0001), 1.5, 1e-3);
  EXPECT_LT(kestrel::groundEffectGain(p, h_cap * 1.0001), 1.5);
  // Far away: -> 1.
  EXPECT_NEAR(kestrel::groundEffectGain(p, 10.0), 1.0, 1e-5);
  EXPECT_NEAR(kestrel::groundEffectGain(p, 1000.0), 1.0, 1e-9);
  EXPECT_GT(kestrel::groundEffectGain(p, 0.2), kestrel::groundEffectGain(p, 0.4)) << "decreases with height";

  // In computeAerodynamics: per rotor, at the hub's own height (pitched 10 deg
  // nose down, the front rotor is lower).
  const kestrel::VehicleParams v = ardrone();
  AeroParams a;
  a.ground_effect = p;
  RigidBodyState s;
  s.position = {0.0, 0.0, 0.1};
  s.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(10.0 * M_PI / 180.0, Eigen::Vector3d::UnitY()));
  const Eigen::VectorXd w = Eigen::VectorXd::Constant(4, 380.0);
  const AeroOutput o = kestrel::computeAerodynamics(a, v, s, w, Eigen::Vector3d::Zero(), 0.0);
  for (size_t i = 0; i < 4; ++i) {
    const double h = 0.1 + (s.attitude * v.rotors[i].position).z();
    const double g = kestrel::groundEffectGain(p, h);
    EXPECT_NEAR(o.ground_effect_gain[static_cast<Eigen::Index>(i)], g, 1e-15) << "rotor " << i + 1 << " at h = " << h;
    EXPECT_NEAR(o.rotor_thrust[static_cast<Eigen::Index>(i)], freeThrust(v, 380.0) * g, 1e-15);
  }
  EXPECT_GT(o.ground_effect_gain[0], o.ground_effect_gain[2]) << "front rotor (lower) gains more";
  // The ground plane height counts: the same vehicle 1 m above a ground at z = -0.9.
  s.attitude.setIdentity();
  const AeroOutput raised = kestrel::computeAerodynamics(a, v, s, w, Eigen::Vector3d::Zero(), -0.9);
  EXPECT_NEAR(raised.ground_effect_gain[0], kestrel::groundEffectGain(p, 1.0), 1e-15);
}

TEST(Aerodynamics, AxialInflowUpdraftRaisesAndClimbLowersThrust) {
  const kestrel::VehicleParams v = ardrone();
  AeroParams a = v.aero;
  a.axial_inflow.enabled = true;
  const kestrel::RotorInflowModel rotor(
      kestrel::inflowParams(a.axial_inflow, v.thrust_coefficient, v.torque_coefficient));
  const double w = 378.89;
  const Eigen::VectorXd ws = Eigen::VectorXd::Constant(4, w);
  RigidBodyState s;
  s.position.z() = 5.0;
  const double t0 = freeThrust(v, w);
  // Still air, hovering: the static thrust k_F w^2.
  AeroOutput o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d::Zero(), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_NEAR(o.rotor_thrust[i], t0, 1e-12 * t0) << "rotor " << i + 1 << ": zero airspeed gives k_F w^2";
    EXPECT_NEAR(o.rotor_inflow_torque[i], 0.0, 1e-15) << "and exactly k_M w^2 of torque";
  }
  // 2 m/s updraft at constant rotor speed: the rotor moves down through the air.
  o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d(0.0, 0.0, 2.0), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) {
    EXPECT_NEAR(o.rotor_thrust[i], rotor.at(w, -2.0).thrust, 1e-15) << "updraft, rotor " << i + 1;
    EXPECT_NEAR(o.rotor_thrust[i] / t0 - 1.0, 0.185, 0.002) << "+18.5 % (ardrone.yaml)";
  }
  // 2 m/s climb in still air.
  s.velocity = {0.0, 0.0, 2.0};
  o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d::Zero(), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(o.rotor_thrust[i], rotor.at(w, 2.0).thrust, 1e-15) << "climb";
  EXPECT_NEAR(1.0 - o.rotor_thrust[0] / t0, 0.24, 0.005) << "-24 % of the hover thrust (ardrone.yaml)";
  // Horizontal motion: no axial component for a level vehicle.
  s.velocity = {3.0, -2.0, 0.0};
  o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d::Zero(), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(o.rotor_thrust[i], t0, 1e-12 * t0);
  // A roll rate moves the side hubs up and down: r_i x omega enters v_ax,i.
  s.velocity.setZero();
  s.angular_velocity = {1.0, 0.0, 0.0};  // left rotor (y = +0.18) goes up at 0.18 m/s
  o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_NEAR(o.rotor_thrust[3], rotor.at(w, 0.18).thrust, 1e-15) << "rotor 4 rising";
  EXPECT_NEAR(o.rotor_thrust[1], rotor.at(w, -0.18).thrust, 1e-15) << "rotor 2 sinking";
  EXPECT_LT(o.rotor_thrust[3], t0);
  EXPECT_GT(o.rotor_thrust[1], t0);
  // Fast climb: clamped at zero, never negative.
  s.angular_velocity.setZero();
  s.velocity = {0.0, 0.0, 50.0};
  o = kestrel::computeAerodynamics(a, v, s, ws, Eigen::Vector3d::Zero(), 0.0);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_EQ(o.rotor_thrust[i], 0.0);
}

// Power balance of axial inflow: the aerodynamic torque beyond k_M w^2 is the
// inflow model's shaft power over w, less the static k_M w^2. It grows in an
// updraft and shrinks climbing, which is what lets an ESC see an updraft in
// the electrical power at constant rotor speed.
TEST(Aerodynamics, AxialInflowTorqueIsTheModelsPowerOverSpeed) {
  kestrel::VehicleParams v = ardrone();
  const Eigen::VectorXd speeds = Eigen::VectorXd::Constant(4, 380.0);
  kestrel::RigidBodyState s;
  s.position = {0, 0, 5};
  s.velocity = {0, 0, 1.5};  // climbing
  kestrel::AeroOutput off = kestrel::computeAerodynamics(v.aero, v, s, speeds, Eigen::Vector3d::Zero(), 0.0);
  EXPECT_EQ(off.rotor_inflow_torque.cwiseAbs().maxCoeff(), 0.0) << "axial inflow off: no extra torque";
  v.aero.axial_inflow.enabled = true;
  const kestrel::RotorInflowModel rotor(
      kestrel::inflowParams(v.aero.axial_inflow, v.thrust_coefficient, v.torque_coefficient));
  for (const double wind_z : {0.0, 3.5}) {  // climb 1.5 m/s in still air; 2 m/s updraft relative
    const kestrel::AeroOutput on = kestrel::computeAerodynamics(v.aero, v, s, speeds, Eigen::Vector3d(0, 0, wind_z), 0.0);
    const double v_ax = 1.5 - wind_z;
    for (int i = 0; i < 4; ++i) {
      EXPECT_NEAR(on.rotor_inflow_torque[i], rotor.at(380.0, v_ax).power / 380.0 - v.torque_coefficient * 380.0 * 380.0,
                  1e-15)
          << "rotor " << i;
      EXPECT_EQ(on.rotor_inflow_torque[i] < 0.0, v_ax > 0.0) << "climb: less torque; updraft: more";
    }
  }
}

TEST(Aerodynamics, UpdraftRaisesElectricalPowerAndEnergyBalances) {
  // Electromechanical motors at a constant command on the rig (translation
  // locked, so the vehicle is held in the updraft). Steady state:
  //   P_elec = i^2 R + b w^2 + P_aero(w, v_ax)   (per rotor).
  kestrel::VehicleParams v = ardrone();
  v.motor.type = kestrel::MotorType::kElectromechanical;
  v.aero.axial_inflow.enabled = true;
  v.syncMotorLoad();
  const kestrel::RotorInflowModel rotor(
      kestrel::inflowParams(v.aero.axial_inflow, v.thrust_coefficient, v.torque_coefficient));
  kestrel::SimulatorOptions o;
  o.constrained_rig = true;
  o.initial_position = {0, 0, 1};
  const Eigen::VectorXd cmd = Eigen::VectorXd::Constant(4, 368.0);  // about hover
  double power_still = 0.0, speed_still = 0.0, thrust_still = 0.0;
  for (const double updraft : {0.0, 2.0}) {
    kestrel::Simulator sim(v, o);
    for (int k = 0; k < 3000; ++k) sim.step(cmd, Eigen::Vector3d(0, 0, updraft));
    const double w = sim.rotorSpeeds()[0], i = sim.rotorCurrent()[0], p = sim.rotorElectricalPower()[0];
    const auto& e = v.motor.electromechanical;
    // The motor sees the inflow torque of the tick before: steady, so equal.
    const double balance = i * i * e.resistance + e.friction * w * w + rotor.at(w, -updraft).power;
    EXPECT_NEAR(p, balance, 1e-6 * p) << "energy balance in a " << updraft << " m/s updraft";
    if (updraft == 0.0) {
      power_still = p;
      speed_still = w;
      thrust_still = sim.rotorThrusts()[0];
    } else {
      // The heavier aerodynamic load slows the rotor at the same command; the
      // thrust still rises, and the ESC sees both in speed and power.
      EXPECT_LT(w, speed_still - 1.0) << "rad/s";
      EXPECT_GT(sim.rotorThrusts()[0], 1.1 * thrust_still) << "N";
      EXPECT_NE(p, power_still);
    }
  }
}

TEST(Aerodynamics, GroundEffectLetsTheVehicleHoverLowerOnLessThrust) {
  // Ideal motors, no controller. Near the ground the gain g(h) decreases with
  // height, so a rotor speed below the free-air hover speed has an
  // equilibrium height h* where k_F w^2 g(h*) = m g / 4.
  kestrel::VehicleParams v = ardrone();
  v.motor.type = kestrel::MotorType::kIdeal;
  v.aero.ground_effect.enabled = true;
  v.aero.ground_effect.rotor_radius = 0.1;
  v.aero.ground_effect.max_gain = 1.5;
  const double h_star = 0.1;
  const double g_star = kestrel::groundEffectGain(v.aero.ground_effect, h_star);  // 1.0667
  const double w_h = v.hoverRotorSpeed();
  const double w_star = w_h / std::sqrt(g_star);
  EXPECT_LT(w_star, w_h * 0.97) << "needs 3 % less rotor speed, 6 % less free-air thrust";
  const double cmd = v.motor.commandForSpeed(w_star);
  const Eigen::VectorXd cmds = Eigen::VectorXd::Constant(4, cmd);

  kestrel::SimulatorOptions o;
  o.initial_position = {0.0, 0.0, h_star};
  kestrel::Simulator sim(v, o);
  double worst = 0.0;
  for (int i = 0; i < 2000; ++i) {
    sim.step(cmds);
    worst = std::max(worst, std::abs(sim.state().position.z() - h_star));
  }
  EXPECT_LT(worst, 1e-6) << "holds h* = 0.1 m for 2 s on " << w_star << " rad/s (free-air hover " << w_h << ")";
  EXPECT_NEAR(sim.rotorThrusts().sum(), v.mass * v.gravity, 1e-9) << "the ground-effect thrust carries the weight";

  // Released 3 cm below h*: it rises above its start (the ground pushes it up)
  // and oscillates about h* without touching down (no damping in this model).
  o.initial_position.z() = h_star - 0.03;
  kestrel::Simulator low(v, o);
  double z_min = 1.0, z_max = 0.0;
  for (int i = 0; i < 3000; ++i) {
    low.step(cmds);
    z_min = std::min(z_min, low.state().position.z());
    z_max = std::max(z_max, low.state().position.z());
    ASSERT_FALSE(low.onGround()) << "tick " << i;
  }
  EXPECT_GT(z_max, h_star) << "rises through h*";
  EXPECT_GT(z_min, h_star - 0.03 - 1e-6) << "never below its release height";

  // The same rotor speed without ground effect cannot hold the vehicle up.
  v.aero.ground_effect.enabled = false;
  o.initial_position.z() = h_star;
  kestrel::Simulator free_air(v, o);
  for (int i = 0; i < 1000 && !free_air.onGround(); ++i) free_air.step(cmds);
  EXPECT_TRUE(free_air.onGround()) << "sinks to the ground within 1 s, z = " << free_air.state().position.z();
}

// ---- the aerodynamics keys of the vehicle YAML ----





TEST(AeroConfig, ShippedCoefficientsLoadAllOff) {
  const kestrel::VehicleParams v = ardrone();
  EXPECT_FALSE(v.aero.rotor_drag.enabled);
  EXPECT_DOUBLE_EQ(v.aero.rotor_drag.coefficient, 8.06428e-5);
  EXPECT_FALSE(v.aero.body_drag.enabled);
  EXPECT_DOUBLE_EQ(v.aero.body_drag.coefficient.x(), 0.031);
  EXPECT_FALSE(v.aero.ground_effect.enabled);
  EXPECT_DOUBLE_EQ(v.aero.ground_effect.rotor_radius, 0.1);
  EXPECT_DOUBLE_EQ(v.aero.ground_effect.max_gain, 1.5);
  EXPECT_FALSE(v.aero.axial_inflow.enabled);
  EXPECT_DOUBLE_EQ(v.aero.axial_inflow.blade_lift_constant, 6.98e-4);
  EXPECT_DOUBLE_EQ(v.aero.axial_inflow.induced_power_factor, 1.15);
}

TEST(AeroConfig, MissingBlockMeansOffAndEnabledSwitchesOn) {
  std::string text = readFile(kVehicleFile);
  text.erase(text.find("aerodynamics:"));
  TempYaml none("none", text);
  const kestrel::VehicleParams v = kestrel_config::loadVehicle(none.path);
  EXPECT_FALSE(v.aero.anyEnabled());
  TempYaml on("on", shippedWith("  ground_effect:\n    enabled: false", "  ground_effect:\n    enabled: true"));
  const kestrel::VehicleParams g = kestrel_config::loadVehicle(on.path);
  EXPECT_TRUE(g.aero.ground_effect.enabled);
  EXPECT_FALSE(g.aero.rotor_drag.enabled);
}

TEST(AeroConfig, BadValuesAreRefusedWithTheField) {
  std::string e = loadError(shippedWith("coefficient: 8.06428e-5", "coefficient: -8e-5"));
  EXPECT_NE(e.find("aerodynamics.rotor_drag.coefficient"), std::string::npos) << e;
  e = loadError(shippedWith("max_gain: 1.5", "max_gain: 0.8"));
  EXPECT_NE(e.find("aerodynamics.ground_effect.max_gain"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 10]"), std::string::npos) << "names the limit: " << e;
  e = loadError(shippedWith("rotor_radius: 0.1", "rotor_radius: 0"));
  EXPECT_NE(e.find("aerodynamics.ground_effect.rotor_radius"), std::string::npos) << e;
  e = loadError(shippedWith("coefficient: [0.031, 0.031, 0.022]", "coefficient: [0.031, -1, 0.022]"));
  EXPECT_NE(e.find("aerodynamics.body_drag.coefficient.y"), std::string::npos) << e;
  e = loadError(shippedWith("coefficient: [0.031, 0.031, 0.022]", "coefficient: 0.03"));
  EXPECT_NE(e.find("aerodynamics.body_drag.coefficient"), std::string::npos) << e;
  e = loadError(shippedWith("blade_lift_constant: 6.98e-4", "blade_lift_constant: .nan"));
  EXPECT_NE(e.find("aerodynamics.axial_inflow.blade_lift_constant"), std::string::npos) << e;
  e = loadError(shippedWith("induced_power_factor: 1.15", "induced_power_factor: 9.0"));
  EXPECT_NE(e.find("aerodynamics.axial_inflow.induced_power_factor"), std::string::npos) << e;
  EXPECT_NE(e.find("[1, 3]"), std::string::npos) << "names the limit: " << e;
  e = loadError(shippedWith("  ground_effect:\n    enabled: false", "  ground_effect:\n    enabled: maybe"));
  EXPECT_NE(e.find("aerodynamics.ground_effect.enabled"), std::string::npos) << e;
  e = loadError(shippedWith("  axial_inflow:", "  axial_infow:"));
  EXPECT_NE(e.find("aerodynamics.axial_infow"), std::string::npos) << "misspelt block: " << e;
  e = loadError(shippedWith("  rotor_drag:\n    enabled: false\n", "  rotor_drag:\n"));
  EXPECT_NE(e.find("aerodynamics.rotor_drag.enabled"), std::string::npos) << "enabled is required: " << e;
}

}  // namespace
