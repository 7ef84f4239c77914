#include "kestrel_log/tick_log.hpp"

#include <charconv>

namespace kestrel_log {

TickRecord simulatorRecord(const kestrel::Simulator& sim, const Eigen::VectorXd& commands, const Eigen::Vector3d& wind) {
  TickRecord r;
  r.tick = sim.tick();
  r.t = sim.time();
  r.position = sim.state().position;
  r.velocity = sim.state().velocity;
  r.attitude = sim.state().attitude;
  r.angular_velocity = sim.state().angular_velocity;
  r.rotor_speeds = sim.rotorSpeeds();
  r.motor_commands = commands;
  r.wind = wind;
  return r;
}

std::vector<std::string> tickColumns(size_t rotors, bool controller_columns) {
  std::vector<std::string> c = {"tick", "t", "px", "py", "pz", "vx", "vy", "vz", "qw", "qx", "qy", "qz", "wx", "wy", "wz"};
  for (size_t i = 0; i < rotors; ++i) c.push_back("rotor_speed" + std::to_string(i));
  for (size_t i = 0; i < rotors; ++i) c.push_back("motor_command" + std::to_string(i));
  for (const char* n : {"wind_x", "wind_y", "wind_z"}) c.push_back(n);
  if (controller_columns) {
    for (const char* n : {"armed", "est_px", "est_py", "est_pz", "est_vx", "est_vy", "est_vz", "est_ax", "est_ay",
                          "est_az", "est_latency", "ref_px", "ref_py", "ref_pz", "ref_yaw"})
      c.push_back(n);
    for (size_t i = 0; i < rotors; ++i) c.push_back("thrust_sp" + std::to_string(i));
  }
  return c;
}

namespace {

class Row {
 public:
  explicit Row(double* out) : p_(out) {}
  void add(double v) { *p_++ = v; }
  void add(const Eigen::Vector3d& v) {
    add(v.x());
    add(v.y());
    add(v.z());
  }
  void add(const Eigen::VectorXd& v, size_t count) {
    for (size_t i = 0; i < count; ++i) add(static_cast<Eigen::Index>(i) < v.size() ? v[static_cast<Eigen::Index>(i)] : 0.0);
  }

 private:
  double* p_;
};

// Shortest text that reads back to the same double (std::to_chars): exact,
// and several times faster than iostream formatting at 17 digits.
class Line {
 public:
  void add(double v) {
    buf_[n_++] = ',';
    n_ = static_cast<size_t>(std::to_chars(buf_ + n_, buf_ + sizeof(buf_), v).ptr - buf_);
  }
  void add(int64_t v) {
    n_ = static_cast<size_t>(std::to_chars(buf_ + n_, buf_ + sizeof(buf_), v).ptr - buf_);
  }
  void end(std::ofstream& out) {
    buf_[n_++] = '\n';
    out.write(buf_, static_cast<std::streamsize>(n_));
    n_ = 0;
  }

 private:
  char buf_[4096];
  size_t n_{0};
};

}  // namespace

void flattenTick(const TickRecord& r, size_t rotors, bool controller_columns, double* out) {
  Row l(out);
  l.add(static_cast<double>(r.tick));
  l.add(r.t);
  l.add(r.position);
  l.add(r.velocity);
  l.add(r.attitude.w());
  l.add(r.attitude.x());
  l.add(r.attitude.y());
  l.add(r.attitude.z());
  l.add(r.angular_velocity);
  l.add(r.rotor_speeds, rotors);
  l.add(r.motor_commands, rotors);
  l.add(r.wind);
  if (controller_columns) {
    l.add(r.armed ? 1.0 : 0.0);
    l.add(r.estimate_position);
    l.add(r.estimate_velocity);
    l.add(r.estimate_external_acceleration);
    l.add(r.latency_estimate);
    l.add(r.reference_position);
    l.add(r.reference_yaw);
    l.add(r.thrust_setpoints, rotors);
  }
}

TickLog::TickLog(const std::string& path, size_t rotors, bool controller_columns)
    : out_(path), rotors_(rotors), controller_(controller_columns) {
  const std::vector<std::string> columns = tickColumns(rotors, controller_columns);
  row_.resize(columns.size());
  if (!out_) return;
  for (size_t i = 0; i < columns.size(); ++i) out_ << (i ? "," : "") << columns[i];
  out_ << '\n';
}

void TickLog::write(const TickRecord& r) {
  flattenTick(r, rotors_, controller_, row_.data());
  Line l;
  l.add(r.tick);  // the tick as an integer, the rest as the shortest exact text
  for (size_t i = 1; i < row_.size(); ++i) l.add(row_[i]);
  l.end(out_);
}

}  // namespace kestrel_log
