// Predictor: latency compensation by replaying issued commands through the
// documented response model (uplink delay, first-order thrust and attitude
// lags, the attitude target advanced by the rate feed-forward times the
// attitude time constant, m a = R e3 T - m g e3, semi-implicit Euler at dt)
// and an alpha-beta-gamma filter on delayed pose measurements.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <deque>
#include <iterator>
#include <tuple>
#include <vector>

#include "kestrel/predictor/predictor.hpp"

namespace {

using Eigen::AngleAxisd;
using Eigen::Quaterniond;
using Eigen::Vector3d;
using kestrel::IssuedCommand;
using kestrel::PoseMeasurement;
using kestrel::PredictedState;
using kestrel::Predictor;
using kestrel::PredictorParams;
using kestrel::PredictorStatus;

constexpr double kDt = 1e-3;

PredictorParams params(double uplink) {
  PredictorParams p;
  p.dt = kDt;
  p.uplink_delay_s = uplink;
  p.mass = 0.335;
  p.gravity = 9.81;
  return p;
}

double tickTime(long k) { return static_cast<double>(k) * kDt; }

// Reference integration of the predictor's documented vehicle model, written
// out independently: thrust and attitude lags towards the acting command
// (its attitude advanced by omega_ff tau, body frame), then v += a dt,
// p += v dt (semi-implicit Euler).
struct ReferenceModel {
  PredictorParams p;
  Vector3d position{Vector3d::Zero()};
  Vector3d velocity{Vector3d::Zero()};
  Quaterniond attitude{Quaterniond::Identity()};
  double thrust{0.0};
  void step(const IssuedCommand& acting) {
    thrust += (1.0 - std::exp(-p.dt / p.thrust_time_constant)) * (acting.thrust - thrust);
    // First-order attitude lag as the predictor documents it: a normalised
    // linear step towards the command, on the same hemisphere.
    const double k_att = 1.0 - std::exp(-p.dt / p.attitude_time_constant);
    const Vector3d lead = acting.angular_velocity * p.attitude_time_constant;
    const Quaterniond advanced =
        lead.norm() > 0.0 ? Quaterniond(acting.attitude * AngleAxisd(lead.norm(), lead.normalized())) : acting.attitude;
    Eigen::Vector4d target = advanced.coeffs();
    if (attitude.coeffs().dot(target) < 0.0) target = -target;
    attitude.coeffs() += k_att * (target - attitude.coeffs());
    attitude.normalize();
    const Vector3d a = attitude * Vector3d(0.0, 0.0, thrust / p.mass) - Vector3d(0.0, 0.0, p.gravity);
    velocity += a * p.dt;
    position += velocity * p.dt;
  }
};

// The command acting at time t: the newest one issued at or before t - uplink.
const IssuedCommand& actingAt(const std::vector<IssuedCommand>& issued, double t, double uplink) {
  const IssuedCommand* c = &issued.front();
  for (const IssuedCommand& i : issued)
    if (i.stamp + uplink <= t + 1e-9) c = &i;
  return *c;
}

TEST(Predictor, NoUplinkDelayMatchesReferenceIntegration) {
  const PredictorParams p = params(0.0);
  Predictor pred(p);
  ReferenceModel truth{p};
  truth.position = {0.5, -1.0, 3.0};
  // Varying commands at 100 Hz: thrust around the weight, a slowly swinging tilt.
  auto command = [&p](long k) {
    const double t = tickTime(k);
    IssuedCommand c;
    c.stamp = t;
    c.thrust = p.mass * p.gravity * (1.0 + 0.2 * std::sin(2.0 * M_PI * 0.5 * t));
    c.attitude = Quaterniond(AngleAxisd(0.2 * std::sin(2.0 * M_PI * 0.3 * t), Vector3d::UnitX())) *
                 Quaterniond(AngleAxisd(0.15 * std::cos(2.0 * M_PI * 0.4 * t), Vector3d::UnitY()));
    c.angular_velocity = Vector3d(0.4 * std::cos(2.0 * M_PI * 0.3 * t), -0.3 * std::sin(2.0 * M_PI * 0.4 * t), 0.1);
    return c;
  };
  std::vector<IssuedCommand> issued{command(0)};
  truth.thrust = issued.front().thrust;  // consistent with the predictor's initialisation
  std::vector<ReferenceModel> history;
  const long meas_delay = 30;  // ticks; measurements at 100 Hz
  double worst_p = 0.0, worst_v = 0.0;
  int compared = 0;
  for (long k = 0; k <= 3000; ++k) {
    history.push_back(truth);  // truth at tick k
    if (k % 10 == 0) {
      if (k > 0) issued.push_back(command(k));
      pred.addCommand(issued.back());
    }
    if (k >= meas_delay && (k - meas_delay) % 10 == 0) {
      const ReferenceModel& s = history[static_cast<size_t>(k - meas_delay)];
      pred.addMeasurement({tickTime(k - meas_delay), s.position, s.attitude});
    }
    PredictedState out;
    const PredictorStatus st = pred.predict(tickTime(k), out);
    if (k >= meas_delay) {
      ASSERT_EQ(st, PredictorStatus::kOk) << "tick " << k;
      worst_p = std::max(worst_p, (out.position - truth.position).norm());
      worst_v = std::max(worst_v, (out.velocity - truth.velocity).norm());
      ++compared;
    }
    truth.step(actingAt(issued, tickTime(k), p.uplink_delay_s));
  }
  EXPECT_LT(worst_p, 1e-6) << "m";
  EXPECT_LT(worst_v, 1e-6) << "m/s";
  EXPECT_EQ(compared, 2971);
  EXPECT_GT((history.back().position - history.front().position).norm(), 0.5) << "the truth moved";
}

// Constant command: 10 deg roll, 5 % more than the thrust that holds height.
// a = (T / m) R e3 - g e3 with R e3 = (0, -sin phi, cos phi):
// a = (0, -1.05 g tan phi, 0.05 g) = (0, -1.8163, 0.4905) m/s^2. The vehicle
// has flown this command long enough for both lags to have settled; it is at
// rest at p0 at t_s = 0.1 s (the first measurement). Truth = closed form of
// the model's semi-implicit Euler recursion from rest, v_n = n a dt,
// p_n = p0 + a dt^2 n (n + 1) / 2 (it differs from the continuous
// p0 + a t^2 / 2 by a dt t / 2, which is not what is tested).
struct ConstantAccelerationFlight {
  explicit ConstantAccelerationFlight(double uplink) : p(params(uplink)) {
    const double phi = 10.0 * M_PI / 180.0;
    cmd.thrust = 1.05 * p.mass * p.gravity / std::cos(phi);
    cmd.attitude = Quaterniond(AngleAxisd(phi, Vector3d::UnitX()));
    a = Vector3d(0.0, -cmd.thrust / p.mass * std::sin(phi), cmd.thrust / p.mass * std::cos(phi) - p.gravity);
  }
  Vector3d truthAt(long k) const {
    const double n = static_cast<double>(k - ks);
    return p0 + a * kDt * kDt * n * (n + 1.0) / 2.0;
  }
  PredictorParams p;
  IssuedCommand cmd;
  Vector3d a;
  Vector3d p0{1.0, 2.0, 1.5};
  long ks{100};
};

TEST(Predictor, PredictsToNowPlusUplinkUnderConstantAcceleration) {
  const double uplink = 0.020;
  const long meas_delay = 30;  // 30 ms
  ConstantAccelerationFlight f(uplink);
  Predictor pred(f.p);
  IssuedCommand& cmd = f.cmd;
  const Vector3d a = f.a, p0 = f.p0;
  const long ks = f.ks;
  auto truthAt = [&](long k) { return f.truthAt(k); };
  double worst = 0.0;
  for (long k = 0; k <= ks + 2000; ++k) {
    if (k % 10 == 0) {
      cmd.stamp = tickTime(k);
      pred.addCommand(cmd);
    }
    const long sample = k - meas_delay;
    if (sample >= ks && sample % 10 == 0) pred.addMeasurement({tickTime(sample), truthAt(sample), cmd.attitude});
    if (k >= ks + 1000) {  // long after the start
      PredictedState out;
      ASSERT_EQ(pred.predict(tickTime(k), out), PredictorStatus::kOk);
      EXPECT_NEAR(out.stamp, tickTime(k) + uplink, 1e-12);
      const long since = (k - meas_delay) % 10;  // age of the newest measurement beyond 30 ms
      EXPECT_NEAR(out.horizon, uplink + tickTime(meas_delay + since), 1e-9) << "tick " << k;
      worst = std::max(worst, (out.position - truthAt(k + 20)).norm());
      // Not the present position: 20 ms ahead of it.
      ASSERT_GT((out.position - truthAt(k)).norm(), 0.03) << "tick " << k;
    }
  }
  EXPECT_LT(worst, 1e-6) << "m, predicted position vs truth at now + 20 ms";
  // The same against the continuous closed form, to the Euler bias a dt t / 2 (t = 2.02 s).
  PredictedState out;
  ASSERT_EQ(pred.predict(tickTime(ks + 2000), out), PredictorStatus::kOk);
  const double t = 2.02;
  EXPECT_NEAR((out.position - (p0 + 0.5 * a * t * t)).norm(), 0.5 * a.norm() * kDt * t, 1e-5);
}

TEST(Predictor, FilterConvergesFromWrongInitialVelocity) {
  const PredictorParams p = params(0.005);
  Predictor pred(p);
  // Level hover thrust: the model predicts no acceleration; the vehicle
  // actually drifts at v = (1, -0.5, 0.2) m/s. The first measurement
  // initialises the filter with velocity 0.
  IssuedCommand cmd;
  cmd.thrust = p.mass * p.gravity;
  const Vector3d v(1.0, -0.5, 0.2), p0(0.0, 0.0, 1.0);
  auto truthAt = [&](double t) -> Vector3d { return p0 + v * t; };
  const long meas_delay = 10;
  PredictedState out;
  for (long k = 0; k <= 1000 + meas_delay; ++k) {
    if (k % 10 == 0) {
      cmd.stamp = tickTime(k);
      pred.addCommand(cmd);
    }
    const long sample = k - meas_delay;
    if (sample >= 0 && sample % 10 == 0) pred.addMeasurement({tickTime(sample), truthAt(tickTime(sample)), cmd.attitude});
    if (sample == 100) {  // after the first 10 measurements the error is still visible
      ASSERT_EQ(pred.predict(tickTime(k), out), PredictorStatus::kOk);
      EXPECT_GT((out.position - truthAt(tickTime(k) + 0.005)).norm(), 1e-6);
    }
  }
  // 101 measurements (1 s at 100 Hz) fused. The alpha-beta error map per
  // 10 ms has |eigenvalues| = sqrt(det [[0.4, 0.4], [-0.3, 0.7]]) = 0.632.
  ASSERT_EQ(pred.predict(tickTime(1000 + meas_delay), out), PredictorStatus::kOk);
  const Vector3d truth = truthAt(tickTime(1000 + meas_delay) + 0.005);
  EXPECT_LT((out.position - truth).norm(), 1e-3) << out.position.transpose() << " vs " << truth.transpose();
  EXPECT_LT((out.velocity - v).norm(), 1e-3) << out.velocity.transpose();
}

// A climbing, swinging flight measured at 200 Hz; `order` permutes the
// arrival of the measurements within each window of `window` samples after
// the first (the first measurement initialises the filter: nothing is
// older than it).
PredictedState flownWithArrivalOrder(const std::vector<int>& order, Predictor& pred) {
  const PredictorParams p = params(0.005);
  const int window = static_cast<int>(order.size());
  std::vector<PoseMeasurement> pending;
  for (long k = 0; k <= 400; ++k) {
    const double t = tickTime(k);
    if (k % 10 == 0) {
      IssuedCommand cmd;
      cmd.stamp = t;
      cmd.thrust = p.mass * p.gravity * (1.0 + 0.1 * std::sin(3.0 * t));
      cmd.attitude = Quaterniond(AngleAxisd(0.2 * std::sin(4.0 * t), Vector3d::UnitX()));
      pred.addCommand(cmd);
    }
    if (k % 5 == 0) {
      const double x = 0.3 * std::sin(2.0 * t);
      pending.push_back({t, Vector3d(x, 0.1 * t, 1.0 + 0.2 * t * t), Quaterniond(AngleAxisd(x, Vector3d::UnitY()))});
    }
    if (static_cast<int>(pending.size()) == window) {
      for (int i = 0; i < window; ++i)
        pred.addMeasurement(pending[static_cast<size_t>(k < 5 * window ? i : order[static_cast<size_t>(i)])]);
      pending.clear();
    }
  }
  PredictedState out;
  EXPECT_EQ(pred.predict(0.4, out), PredictorStatus::kOk);
  return out;
}

TEST(Predictor, OutOfOrderMeasurementsGiveTheSameStateAsInOrder) {
  // Measurements arriving shuffled within windows of four (a link whose
  // jitter exceeds the sample interval) are slotted in at their time stamps:
  // the result is the in-order one.
  Predictor in_order(params(0.005)), shuffled(params(0.005));
  const PredictedState a = flownWithArrivalOrder({0, 1, 2, 3}, in_order);
  const PredictedState b = flownWithArrivalOrder({2, 0, 3, 1}, shuffled);
  EXPECT_EQ(in_order.reorderedMeasurements(), 0);
  EXPECT_EQ(shuffled.reorderedMeasurements(), 38) << "two late arrivals in each of the 19 shuffled windows";
  EXPECT_EQ(shuffled.droppedMeasurements(), 0);
  EXPECT_NEAR((a.position - b.position).norm(), 0.0, 1e-12) << a.position.transpose() << " vs " << b.position.transpose();
  EXPECT_NEAR((a.velocity - b.velocity).norm(), 0.0, 1e-12);
  EXPECT_NEAR(a.attitude.angularDistance(b.attitude), 0.0, 1e-12);
  EXPECT_NEAR((in_order.accelerationBias() - shuffled.accelerationBias()).norm(), 0.0, 1e-12);
}

TEST(Predictor, MeasurementOlderThanTheReorderDepthOrRepeatedIsDroppedAndCounted) {
  PredictorParams p = params(0.005);
  p.reorder_depth = 4;
  Predictor pred(p);
  IssuedCommand cmd;
  cmd.thrust = p.mass * p.gravity;
  for (long k = 0; k <= 100; k += 10) {
    cmd.stamp = tickTime(k);
    pred.addCommand(cmd);
    pred.addMeasurement({tickTime(k), Vector3d(0.01 * k, 0.0, 1.0), Quaterniond::Identity()});
  }
  PredictedState before;
  ASSERT_EQ(pred.predict(0.105, before), PredictorStatus::kOk);
  EXPECT_EQ(pred.droppedMeasurements(), 0);
  // 0.045 s is before the oldest of the last four fusions (0.07 s), and far off.
  pred.addMeasurement({0.045, Vector3d(50.0, -50.0, 9.0), Quaterniond(AngleAxisd(1.0, Vector3d::UnitX()))});
  EXPECT_EQ(pred.droppedMeasurements(), 1);
  // A repeat of a fused time stamp.
  pred.addMeasurement({0.09, Vector3d(50.0, -50.0, 9.0), Quaterniond::Identity()});
  EXPECT_EQ(pred.droppedMeasurements(), 2);
  EXPECT_EQ(pred.reorderedMeasurements(), 0);
  PredictedState after;
  ASSERT_EQ(pred.predict(0.105, after), PredictorStatus::kOk);
  EXPECT_EQ(after.position, before.position);
  EXPECT_EQ(after.velocity, before.velocity);
  EXPECT_EQ(after.attitude.coeffs(), before.attitude.coeffs());
  EXPECT_EQ(after.horizon, before.horizon);
}

TEST(Predictor, MissingMeasurementsAreBridgedByTheReplay) {
  // The constant-acceleration flight above with the motion capture gone for
  // 0.2 s (40 samples): the replay carries the prediction through the gap,
  // the horizon grows by the gap and shrinks back when measurements return,
  // and with a perfect model the prediction stays on the truth.
  const double uplink = 0.020;
  const long meas_delay = 30;
  ConstantAccelerationFlight f(uplink);
  Predictor pred(f.p);
  IssuedCommand& cmd = f.cmd;
  const long ks = f.ks;
  auto truthAt = [&](long k) { return f.truthAt(k); };
  double worst = 0.0, longest = 0.0, last_horizon = 0.0;
  for (long k = 0; k <= ks + 1500; ++k) {
    if (k % 10 == 0) {
      cmd.stamp = tickTime(k);
      pred.addCommand(cmd);
    }
    const long sample = k - meas_delay;
    const bool gap = sample >= ks + 700 && sample < ks + 900;
    if (sample >= ks && sample % 5 == 0 && !gap) pred.addMeasurement({tickTime(sample), truthAt(sample), cmd.attitude});
    if (k >= ks + 500) {
      PredictedState out;
      ASSERT_EQ(pred.predict(tickTime(k), out), PredictorStatus::kOk) << "tick " << k;
      worst = std::max(worst, (out.position - truthAt(k + 20)).norm());
      longest = std::max(longest, out.horizon);
      last_horizon = out.horizon;
    }
  }
  EXPECT_LT(worst, 1e-6) << "m, predicted position vs truth at now + 20 ms, through the gap";
  EXPECT_GT(longest, 0.2 + uplink) << "the horizon grew over the gap";
  EXPECT_LT(last_horizon, uplink + 0.036) << "and is back to delay + uplink + one sample interval";
}

TEST(Predictor, HorizonLimit) {
  const PredictorParams p = params(0.005);  // max_horizon_s = 0.5
  ASSERT_DOUBLE_EQ(p.max_horizon_s, 0.5);
  Predictor pred(p);
  IssuedCommand cmd;
  cmd.thrust = p.mass * p.gravity;
  pred.addCommand(cmd);
  const Vector3d at(1.0, 2.0, 3.0);
  pred.addMeasurement({1.0, at, Quaterniond::Identity()});
  PredictedState out;
  EXPECT_EQ(pred.predict(1.49, out), PredictorStatus::kOk);  // horizon 0.495 s
  EXPECT_NEAR(out.horizon, 0.495, 1e-12);
  EXPECT_EQ(pred.predict(1.5, out), PredictorStatus::kHorizonExceeded);  // 0.505 s
  EXPECT_NEAR(out.horizon, 0.505, 1e-12);
  EXPECT_EQ(out.position, at) << "the last fused state is reported";
  EXPECT_EQ(pred.predict(10.0, out), PredictorStatus::kHorizonExceeded);
  EXPECT_STRNE(kestrel::toString(PredictorStatus::kHorizonExceeded), kestrel::toString(PredictorStatus::kOk));
}

TEST(Predictor, NoMeasurementYet) {
  Predictor pred(params(0.005));
  PredictedState out;
  EXPECT_EQ(pred.predict(0.0, out), PredictorStatus::kNoMeasurement);
  IssuedCommand cmd;
  cmd.thrust = 3.0;
  pred.addCommand(cmd);
  EXPECT_EQ(pred.predict(1.0, out), PredictorStatus::kNoMeasurement) << "commands alone are not enough";
  EXPECT_FALSE(pred.initialised());
  pred.addMeasurement({0.9, Vector3d(0, 0, 1), Quaterniond::Identity()});
  EXPECT_TRUE(pred.initialised());
  EXPECT_EQ(pred.predict(1.0, out), PredictorStatus::kOk);
}

}  // namespace

namespace {

TEST(Predictor, GammaLearnsTheModelErrorWithoutItThePredictionLags) {
  // The vehicle is 10 % heavier than the model thinks: at the model's hover
  // thrust it sinks at g/11 = 0.89 m/s^2 while the model predicts no
  // acceleration. With gamma the bias is learnt and the 40 ms prediction is
  // right; without it the prediction is off by about a tau^2 / 2 plus the
  // filter's lag.
  double error[2] = {0.0, 0.0};
  for (int variant = 0; variant < 2; ++variant) {
    PredictorParams p = params(0.02);
    p.gamma = variant == 1 ? 0.05 : 0.0;
    Predictor pred(p);
    IssuedCommand cmd;
    cmd.thrust = p.mass * p.gravity;
    const Vector3d p0(0.0, 0.0, 50.0), a(0.0, 0.0, -p.gravity / 11.0);
    auto truthAt = [&](double t) -> Vector3d { return p0 + 0.5 * a * t * t; };
    const long meas_delay = 20;
    for (long k = 0; k <= 3000 + meas_delay; ++k) {
      if (k % 10 == 0) {
        cmd.stamp = tickTime(k);
        pred.addCommand(cmd);
      }
      const long sample = k - meas_delay;
      if (sample >= 0 && sample % 5 == 0) pred.addMeasurement({tickTime(sample), truthAt(tickTime(sample)), cmd.attitude});
    }
    PredictedState out;
    ASSERT_EQ(pred.predict(tickTime(3000 + meas_delay), out), PredictorStatus::kOk);
    error[variant] = (out.position - truthAt(tickTime(3000 + meas_delay) + 0.02)).norm();
    if (variant == 1) {
      EXPECT_NEAR(pred.accelerationBias().z(), a.z(), 0.01) << "learnt model error [m/s^2]";
    }
  }
  EXPECT_LT(error[1], 1e-3) << "with gamma [m]";
  EXPECT_GT(error[0], 10.0 * error[1]) << "without gamma the model error shows: " << error[0] << " m";
}

}  // namespace

#include "kestrel/common/delay_line.hpp"
#include "kestrel/links/telemetry_delay.hpp"
#include "kestrel/predictor/latency_estimator.hpp"

namespace {

// The links of the chain around the latency estimator, in ticks: the
// position controller issues a setpoint at every tick k (stamp: its issue
// time; with `restamp_every` > 1 the held command keeps the stamp of the
// last position update, as without a valid estimate), the uplink delivers it
// `uplink` ticks later (plus jitter), the vehicle echoes the stamp it flies
// in its telemetry, `telemetry` ticks on its way down; the pose true at tick
// j (sampled every 5 ticks) arrives `measurement` ticks later (plus its own
// jitter, seeded). Returns the estimator after `ticks` ticks; `lose_echo_from`
// >= 0 drops every echo from that tick on.
struct Links {
  int uplink{5};
  int measurement{10};
  int telemetry{10};
  int restamp_every{1};
  int uplink_jitter{0};
  int measurement_jitter{0};
  long lose_echo_from{-1};
};

kestrel::LatencyEstimator flown(const Links& l, long ticks, std::vector<double>* estimates = nullptr) {
  kestrel::LatencyEstimator est(kestrel::LatencyEstimatorParams{kDt, 1.0});
  kestrel::DelayLine<kestrel::AttitudeSetpoint> uplink(static_cast<size_t>(l.uplink), kestrel::AttitudeSetpoint{},
                                                       static_cast<size_t>(l.uplink_jitter), 7);
  kestrel::TelemetryDelay<kestrel::UplinkEcho> down(l.telemetry * kDt, kDt);
  std::deque<std::pair<long, double>> mocap;  // arrival tick, stamp (kept in arrival order)
  uint64_t seed = 12345;
  auto draw = [&seed](int width) {  // uniform whole number in [0, width]
    seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
    return width > 0 ? static_cast<int>((seed >> 33) % static_cast<uint64_t>(width + 1)) : 0;
  };
  double stamp = 0.0;
  for (long k = 0; k <= ticks; ++k) {
    const double t = k * kDt;
    // The sensor: a pose every 5 ticks, on its way.
    if (k % 5 == 0) {
      const long arrival = k + l.measurement + draw(l.measurement_jitter);
      auto at = mocap.end();
      while (at != mocap.begin() && std::prev(at)->first > arrival) --at;
      mocap.insert(at, {arrival, t});
    }
    // Predictor, tick k: the telemetry due, the measurements arriving.
    down.deliver(k, [&est](const kestrel::UplinkEcho& e) { est.addEcho(e); });
    while (!mocap.empty() && mocap.front().first <= k) {
      est.addMeasurement(t, mocap.front().second);
      mocap.pop_front();
    }
    if (estimates) {
      double d = std::nan("");
      estimates->push_back(est.estimate(d) ? d : std::nan(""));
    }
    // Position loop, uplink, the vehicle's echo of what it flies.
    if (k % l.restamp_every == 0) stamp = t;
    kestrel::AttitudeSetpoint sp;
    sp.stamp = stamp;
    const kestrel::AttitudeSetpoint& held = uplink.push(sp);
    if (l.lose_echo_from < 0 || k < l.lose_echo_from) down.send(k, kestrel::UplinkEcho{t, uplink.holdsArrival(), held.stamp});
  }
  return est;
}

TEST(LatencyEstimator, ExactInLockstepWithFixedDelays) {
  for (const auto& [up, meas] : {std::pair{5, 10}, std::pair{0, 0}, std::pair{25, 25}, std::pair{30, 30}, std::pair{1, 87}}) {
    Links l;
    l.uplink = up;
    l.measurement = meas;
    const kestrel::LatencyEstimator est = flown(l, 3000);
    double d = 0.0, u = 0.0, m = 0.0;
    ASSERT_TRUE(est.estimate(d)) << "no estimate at " << up << " + " << meas << " ms";
    ASSERT_TRUE(est.uplinkDelay(u));
    ASSERT_TRUE(est.measurementDelay(m));
    EXPECT_NEAR(u, up * kDt, 1e-9) << "uplink: expected " << up << " ms, got " << u * 1e3 << " ms";
    EXPECT_NEAR(m, meas * kDt, 1e-9) << "measurement: expected " << meas << " ms, got " << m * 1e3 << " ms";
    EXPECT_NEAR(d, (up + meas) * kDt, 1e-9) << "total: expected " << up + meas << " ms, got " << d * 1e3 << " ms";
  }
}

TEST(LatencyEstimator, ExactWhenThePositionLoopRunsAt100HzAndItsHeldCommandAges) {
  // Between position updates the vehicle flies a command up to 9 ticks
  // older than the uplink delay: the window's minimum is the one flown the
  // tick it arrived.
  Links l;
  l.uplink = 25;
  l.measurement = 25;
  l.restamp_every = 10;
  std::vector<double> estimates;
  const kestrel::LatencyEstimator est = flown(l, 5000, &estimates);
  double u = 0.0;
  ASSERT_TRUE(est.uplinkDelay(u));
  EXPECT_NEAR(u, 0.025, 1e-9) << "expected 25 ms, got " << u * 1e3 << " ms";
  // Exact at every tick once the first echo and pose are in.
  for (size_t k = 100; k < estimates.size(); ++k)
    ASSERT_NEAR(estimates[k], 0.050, 1e-9) << "tick " << k << ": expected 50 ms, got " << estimates[k] * 1e3 << " ms";
}

TEST(LatencyEstimator, NoneBeforeTheFirstEchoAndTheLastGoodValueWhenTheEchoIsLost) {
  Links l;
  l.uplink = 20;
  l.measurement = 15;
  l.telemetry = 10;
  l.lose_echo_from = 2000;  // the telemetry goes silent at 2 s
  std::vector<double> estimates;
  const kestrel::LatencyEstimator est = flown(l, 6000, &estimates);
  // Before the first setpoint arrived the vehicle echoes nothing valid (it
  // flies the disarmed default nobody issued): no estimate, never a guess.
  // The first valid echo is flown at tick 20 and comes down at tick 30.
  for (size_t k = 0; k < 30; ++k) EXPECT_TRUE(std::isnan(estimates[k])) << "tick " << k << ": got " << estimates[k] * 1e3 << " ms";
  for (size_t k = 30; k < estimates.size(); ++k)
    ASSERT_NEAR(estimates[k], 0.035, 1e-9) << "tick " << k << ": expected the last good 35 ms, got " << estimates[k] * 1e3 << " ms";
  double d = 0.0;
  EXPECT_TRUE(est.estimate(d));

  // Echoes that cannot be: not valid, from the future, not finite.
  kestrel::LatencyEstimator bad(kestrel::LatencyEstimatorParams{kDt, 1.0});
  bad.addMeasurement(1.0, 0.99);
  bad.addEcho({1.0, false, 0.5});
  bad.addEcho({1.0, true, 1.5});
  bad.addEcho({1.0, true, std::nan("")});
  bad.addEcho({std::nan(""), true, 0.5});
  EXPECT_FALSE(bad.estimate(d)) << "estimated " << d * 1e3 << " ms from echoes that cannot be";
  bad.addEcho({1.001, true, 0.996});
  ASSERT_TRUE(bad.estimate(d));
  EXPECT_NEAR(d, 0.015, 1e-9) << "expected 5 + 10 ms, got " << d * 1e3 << " ms";
}

TEST(LatencyEstimator, MotionCaptureJitterIsAveragedUplinkJitterReadsTheSetpointsFlown) {
  // Motion-capture jitter: every sample arrives, the mean over the window
  // is the mean delay (20 + 5 ms here) to a fraction of a millisecond.
  Links l;
  l.uplink = 20;
  l.measurement = 20;
  l.measurement_jitter = 10;
  double m = 0.0, u = 0.0;
  const kestrel::LatencyEstimator a = flown(l, 20000);
  ASSERT_TRUE(a.measurementDelay(m));
  EXPECT_NEAR(m, 0.025, 0.001) << "mean motion-capture delay: expected 25 ms, got " << m * 1e3 << " ms";
  // Uplink jitter: the vehicle flies the newest setpoint that arrived and
  // never one a newer one overtook, so the setpoints that act are the
  // faster ones: their mean transit, read here off the same link alone
  // (first tick each is held), lies between the floor (20 ms) and the mean
  // over every packet (25 ms).
  l.uplink_jitter = 10;
  const kestrel::LatencyEstimator b = flown(l, 20000);
  ASSERT_TRUE(b.uplinkDelay(u));
  kestrel::DelayLine<kestrel::AttitudeSetpoint> line(20, kestrel::AttitudeSetpoint{}, 10, 7);
  double last = -1.0, sum = 0.0;
  int n = 0;
  for (long k = 0; k <= 20000; ++k) {
    kestrel::AttitudeSetpoint sp;
    sp.stamp = k * kDt;
    const kestrel::AttitudeSetpoint& held = line.push(sp);
    if (!line.holdsArrival() || held.stamp == last) continue;
    last = held.stamp;
    if (k >= 20000 - 1000 - 10) {  // first flown in the window the estimator saw (telemetry 10 ticks late)
      sum += k * kDt - held.stamp;
      ++n;
    }
  }
  ASSERT_GT(n, 0);
  const double expected = sum / n;
  EXPECT_GT(expected, 0.0205);
  EXPECT_LT(expected, 0.0245);
  EXPECT_NEAR(u, expected, 0.0005) << "uplink with 0-10 ms of jitter: expected the flown setpoints' "
                                   << expected * 1e3 << " ms, got " << u * 1e3 << " ms";
}

}  // namespace

namespace {

// A hovering point mass whose thrust is 10 % above the command, hit by an
// unmodelled 2 m/s^2 sideways push at t = 1 s; motion capture 30 ms late at
// 200 Hz, uplink 5 ms, IMU telemetry 5 ms late at 1 kHz. Returns the mean
// prediction error [m] over the 0.3 s after the push.
double predictionErrorAfterPush(bool imu_telemetry) {
  PredictorParams p = params(0.005);
  p.gamma = 0.05;
  p.imu_telemetry = imu_telemetry;
  Predictor pred(p);
  const double hover = p.mass * p.gravity;
  const long mocap_delay = 30, imu_delay = 5, uplink = 5;
  std::vector<Vector3d> position, accel;
  Vector3d x(0.0, 0.0, 1.0), v = Vector3d::Zero();
  double sum = 0.0;
  int n = 0;
  for (long k = 0; k <= 1400; ++k) {
    const double t = tickTime(k);
    // The truth of tick k and the acceleration acting over (t, t + dt].
    const Vector3d push = t >= 1.0 ? Vector3d(2.0, 0.0, 0.0) : Vector3d::Zero();
    const Vector3d a = Vector3d(0.0, 0.0, 1.1 * hover / p.mass - p.gravity) + push;
    position.push_back(x);
    accel.push_back(a);
    if (k % 10 == 0) {
      IssuedCommand c;
      c.stamp = t;
      c.thrust = hover;  // the controller holds hover (the error is the model's)
      pred.addCommand(c);
    }
    if (k >= imu_delay) {
      const long m = k - imu_delay;
      pred.addImu({tickTime(m), Vector3d::Zero(), accel[static_cast<size_t>(m)] + Vector3d(0.0, 0.0, p.gravity)});
    }
    if (k >= mocap_delay && (k - mocap_delay) % 5 == 0) {
      const long m = k - mocap_delay;
      pred.addMeasurement({tickTime(m), position[static_cast<size_t>(m)], Quaterniond::Identity()});
    }
    PredictedState out;
    if (pred.predict(t, out) == PredictorStatus::kOk && t >= 1.0 && t < 1.3) {
      // Compare with the truth at the time it is for (integrated ahead).
      Vector3d xf = x, vf = v;
      for (long j = 0; j < uplink; ++j) {
        vf += a * kDt;
        xf += vf * kDt;
      }
      sum += (out.position - xf).norm();
      ++n;
    }
    v += a * kDt;
    x += v * kDt;
  }
  return sum / n;
}

TEST(Predictor, ImuTelemetryPredictsThroughWhatTheModelMisses) {
  // The model misses the 10 % thrust error (learnt either way) and the push
  // (seen by the IMU 5 ms later, by motion capture 30 ms later). Replaying
  // the measured acceleration over the telemetered span, the prediction
  // error after the push is a fraction of the model-only one.
  const double with = predictionErrorAfterPush(true), without = predictionErrorAfterPush(false);
  EXPECT_LT(with, 0.25 * without) << "mean prediction error after the push: with the IMU " << with << " m, without "
                                  << without << " m";
  EXPECT_LT(with, 2e-4) << "m";
  std::cout << "mean prediction error over 0.3 s after the push: with the IMU " << with * 1e3 << " mm, without "
            << without * 1e3 << " mm" << std::endl;
}

}  // namespace

#include "kestrel_config/config.hpp"
#include "vehicle_yaml_fixture.hpp"

namespace {

TEST(PredictorConfig, RefusesBadFieldsNamingFieldAndLimit) {
  const auto error = vehicle_yaml::controllersRefusal;
  std::string e = error("  reorder_depth: 16", "  reorder_depth: 2.5");
  EXPECT_NE(e.find("predictor.reorder_depth"), std::string::npos) << e;
  e = error("  reorder_depth: 16", "  reorder_depth: -3");
  EXPECT_NE(e.find("predictor.reorder_depth"), std::string::npos) << e;
  e = error("  attitude_feedforward_lag: 0.013", "  attitude_feedforward_lag: 0.5");
  EXPECT_NE(e.find("predictor.attitude_feedforward_lag"), std::string::npos) << e;
  EXPECT_NE(e.find("0.06"), std::string::npos) << "names the limit (the attitude time constant): " << e;
  e = error("  imu_bias_time_constant: 0.01", "  imu_bias_time_constant: 0");
  EXPECT_NE(e.find("predictor.imu_bias_time_constant"), std::string::npos) << e;
  e = error("  imu_telemetry: false", "  imu_telemetry: perhaps");
  EXPECT_NE(e.find("predictor.imu_telemetry"), std::string::npos) << e;
}

}  // namespace
