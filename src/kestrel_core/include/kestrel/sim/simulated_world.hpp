// The simulated world as the rest of the system sees it: the vehicle
// (Simulator), the wind it flies in, and its sensors (IMU, motion capture,
// rotor speed and electrical power feedback), each with its own seeded
// noise. The simulator node and the in-process chain both use this class,
// so the two see exactly the same measurements tick by tick.
#pragma once
#include <optional>

#include "kestrel/sim/imu_sensor.hpp"
#include "kestrel/sim/motion_capture.hpp"
#include "kestrel/sim/rotor_feedback_sensor.hpp"
#include "kestrel/sim/simulator.hpp"
#include "kestrel/sim/wind.hpp"

namespace kestrel {

struct WorldConfig {
  VehicleParams truth;
  SimulatorOptions sim;
  WindParams wind;
  ImuNoiseParams imu;
  MotionCaptureParams mocap;
  RotorFeedbackParams rotor_feedback;
  void validate(ParamCheck& check) const;
};

// Everything the sensors report for one tick.
struct SensorFrame {
  int64_t tick{-1};
  double t{0.0};
  ImuReading imu;
  std::optional<PoseMeasurement> mocap;
  Eigen::VectorXd rotor_speed;  // measured [rad/s]
  Eigen::VectorXd rotor_power;  // measured electrical power [W]
};

class SimulatedWorld {
 public:
  explicit SimulatedWorld(const WorldConfig& c);

  // The sensor readings of the current tick; sampled once per tick (repeated
  // calls in the same tick return the same frame).
  const SensorFrame& sense();
  // Integrates the current tick to the next one under the given motor
  // commands, in the wind of the current tick.
  void step(const Eigen::VectorXd& motor_commands);

  const Simulator& sim() const { return sim_; }
  const ImuSensor& imuSensor() const { return imu_; }  // its true biases, for comparison
  // Wind of the last step (world air velocity) [m/s].
  const Eigen::Vector3d& wind() const { return wind_; }

 private:
  Simulator sim_;
  WindModel wind_model_;
  ImuSensor imu_;
  MotionCaptureSensor mocap_;
  RotorFeedbackSensor rotor_feedback_;
  SensorFrame frame_;
  Eigen::Vector3d wind_{Eigen::Vector3d::Zero()};
};

}  // namespace kestrel
