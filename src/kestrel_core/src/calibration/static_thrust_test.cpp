#include "kestrel/calibration/static_thrust_test.hpp"

#include <cmath>

#include "kestrel/common/random.hpp"
#include "kestrel/sim/rotor_test_stand.hpp"

namespace kestrel {

void applyStaticThrustResult(const StaticThrustResult& r, EscSpeedParams& speed, EscThrustParams& thrust) {
  speed.thrust_coefficient = r.thrust_coefficient;
  speed.command_map.speed_per_command = r.speed_per_command;
  speed.command_map.speed_at_zero_command = r.speed_at_zero_command;
  speed.motor_time_constant = r.motor_time_constant;
  thrust.estimator.rotor.thrust_coefficient = r.thrust_coefficient;
  thrust.estimator.rotor.torque_coefficient = r.torque_coefficient;
}

StaticThrustResult runStaticThrustTest(const VehicleParams& truth, const EscPowerModelParams& motor,
                                       const RotorFeedbackParams& feedback, const StaticThrustTestParams& p) {
  RotorTestStand stand(truth);
  stand.setAxialVelocity(0.0);
  RotorFeedbackSensor sensor(feedback);
  GaussianSource load_cell(p.seed);
  const double command_min = truth.motor.command_min;
  Eigen::VectorXd w(1), pw(1), w_meas(1), p_meas(1);
  std::vector<double> speeds, thrusts, powers, commands;
  const long settle = std::lround(p.settle_s / p.dt), average = std::lround(p.average_s / p.dt);
  StaticThrustResult r;
  double best = 1e300;
  for (const double cmd : p.commands) {
    // Step from the previous point: record the speed response.
    std::vector<double> response;
    const double w_before = stand.speed();
    for (long k = 0; k < settle; ++k) {
      stand.step(cmd, p.dt);
      w[0] = stand.speed();
      pw[0] = stand.electricalPower();
      sensor.measure(w, pw, w_meas, p_meas);
      response.push_back(w_meas[0]);
    }
    double sw = 0.0, st = 0.0, sp = 0.0;
    for (long k = 0; k < average; ++k) {
      stand.step(cmd, p.dt);
      w[0] = stand.speed();
      pw[0] = stand.electricalPower();
      sensor.measure(w, pw, w_meas, p_meas);
      sw += w_meas[0];
      sp += p_meas[0];
      st += stand.thrust() + p.load_cell_noise_sigma * load_cell.gaussian();
    }
    const double n = static_cast<double>(average);
    const double speed = sw / n, pe = sp / n, v = motor.voltage(cmd, command_min);
    if (w_before > 0.0 && std::abs(cmd - p.hover_command) < best && speed != w_before) {
      // Area method, robust to reading noise: for a first-order response
      // tau = integral of (w_final - w(t)) dt / (w_final - w_0).
      best = std::abs(cmd - p.hover_command);
      double area = 0.0;
      for (const double wk : response) area += (speed - wk) * p.dt;
      r.motor_time_constant = area / (speed - w_before);
    }
    if (!(v > 0.0) || !(speed > 0.0)) continue;
    const double i = pe / v;
    speeds.push_back(speed);
    commands.push_back(cmd);
    thrusts.push_back(st / n);
    powers.push_back(pe - i * i * motor.resistance - motor.friction * speed * speed);
  }
  r.points = static_cast<int>(speeds.size());
  double tw2 = 0, w4 = 0, pw3 = 0, w6 = 0;
  for (size_t k = 0; k < speeds.size(); ++k) {
    const double s2 = speeds[k] * speeds[k];
    tw2 += thrusts[k] * s2;
    w4 += s2 * s2;
    pw3 += powers[k] * s2 * speeds[k];
    w6 += s2 * s2 * s2;
  }
  if (r.points == 0) return r;
  r.thrust_coefficient = tw2 / w4;
  double sn = 0, sw = 0, snn = 0, snw = 0;
  for (size_t k = 0; k < speeds.size(); ++k) {
    sn += commands[k];
    sw += speeds[k];
    snn += commands[k] * commands[k];
    snw += commands[k] * speeds[k];
  }
  const double np = static_cast<double>(r.points);
  const double den = np * snn - sn * sn;
  r.speed_per_command = den > 0.0 ? (np * snw - sn * sw) / den : 0.0;
  r.speed_at_zero_command = (sw - r.speed_per_command * sn) / np;
  r.torque_coefficient = pw3 / w6;
  double et = 0, ep = 0, mt = 0, mp = 0;
  for (size_t k = 0; k < speeds.size(); ++k) {
    const double s = speeds[k];
    et += std::pow(thrusts[k] - r.thrust_coefficient * s * s, 2);
    ep += std::pow(powers[k] - r.torque_coefficient * s * s * s, 2);
    mt += thrusts[k];
    mp += powers[k];
  }
  const double n = static_cast<double>(r.points);
  r.thrust_fit_rms = std::sqrt(et / n) / (mt / n);
  r.power_fit_rms = std::sqrt(ep / n) / (mp / n);
  return r;
}

void calibrateEscOnStand(const VehicleParams& truth, const RotorFeedbackParams& feedback, bool has_thrust_model,
                         EscSpeedParams& speed, EscThrustParams& thrust, ParamCheck& check) {
  if (truth.motor.type != MotorType::kElectromechanical)
    return check.fail("esc_calibration", "static_thrust_test needs motor_type electromechanical (the test reads the "
                                         "electrical power)");
  if (!has_thrust_model)
    return check.fail("esc_calibration", "static_thrust_test needs esc.thrust_model in the controllers file (its motor "
                                         "constants convert the electrical power)");
  applyStaticThrustResult(runStaticThrustTest(truth, thrust.estimator.motor, feedback, {}), speed, thrust);
  ParamCheck result("esc (as the static thrust test identified it)");
  speed.validate(result);
  thrust.validate(result);
  check.merge(result);
}

}  // namespace kestrel
