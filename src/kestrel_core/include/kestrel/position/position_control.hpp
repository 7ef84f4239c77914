// Position controller: PD (optionally PID) with gravity compensation and
// acceleration feed-forward ([schoellig2021] sec. 4, [me425_hw2]), turned into a thrust
// vector, then into collective thrust and an attitude with the desired yaw
// ([multicopter_tutorial]: u1 = m |mu + g e3|). Limits keep vertical control first:
// horizontal acceleration is cut to respect the maximum tilt before the
// vertical demand is touched.
//
// Integral action: a += Ki int(e dt), clamped per axis, and frozen on an
// axis while the command is held at a limit in the error's direction.
// Flatness feed-forward ([multicopter_tutorial], differential flatness): the body rate
// and angular acceleration of the planned attitude R^p(t) (the attitude map
// of the reference's acceleration and yaw, expanded to second order in time
// with its jerk, snap and yaw derivatives) go to the attitude loop.
// Rotor drag (drag_feed_forward; Faessler, Franchi, Scaramuzza, RA-L 2018,
// rotor_drag_model.hpp): with m a = T z_B - m g e3 - m d (v - (z_B . v) z_B)
// the thrust axis is z_B ~ a + g e3 + d v and the collective
// T = m (|a + g e3 + d v| - d z_B . v), v the reference velocity; the planned
// attitude and its rates carry the same term.
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>

#include "kestrel/common/field_table.hpp"
#include "kestrel/common/enum_names.hpp"
#include "kestrel/position/disturbance_filter.hpp"
#include "kestrel/common/param_check.hpp"
#include "kestrel/common/rotor_drag_model.hpp"
#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

// Which position law flies (position.law): `nonlinear`, the thrust-vector
// law above ([me425_hw2], [multicopter_tutorial]); `linear_hover`, [schoellig2021]'s and [mishra2017]'s
// hover-linearised PD (phi_c, theta_c from the commanded accelerations at
// small angles, u1 = m (g + z_ddot_c), [mishra2017] eq. 3.4-3.5).
enum class PositionLawType { kNonlinear, kLinearHover };
inline constexpr EnumNames<PositionLawType, 2> kPositionLawNames{{{{PositionLawType::kNonlinear, "nonlinear"}, {PositionLawType::kLinearHover, "linear_hover"}}}};
inline const char* toString(PositionLawType t) { return kPositionLawNames.toString(t); }

struct PdPositionParams {
  PositionLawType law{PositionLawType::kNonlinear};
  Eigen::Vector3d natural_frequency{2.2, 2.2, 3.0};  // [rad/s] x, y, z
  Eigen::Vector3d damping{0.9, 0.9, 0.9};
  double max_horizontal_accel{6.0};  // [m/s^2]
  double max_up_accel{6.0};          // [m/s^2]
  double max_down_accel{5.0};        // [m/s^2]
  double max_tilt{0.6};              // [rad]
  Eigen::Vector3d integral_gain{Eigen::Vector3d::Zero()};   // Ki [1/s^3]; 0: PD
  Eigen::Vector3d integral_limit{0.5, 0.5, 0.5};            // |int e| <= [m s]
  bool flatness_feed_forward{false};                         // body rate / angular acceleration of the plan
  bool drag_feed_forward{false};  // compensate the vehicle's rotor drag along the plan (needs its rotor_drag on)
  // Cancel the estimate's external acceleration (a disturbance observer:
  // the predictor learns it from the innovations of its replay model).
  bool disturbance_compensation{false};
  DisturbanceFilterParams disturbance;  // how the position loop conditions that estimate
  void validate(ParamCheck& check) const;
  static FieldTable<PdPositionParams> fields();  // names, limits, units (field_table.hpp)
  // The fields live tuning may change (PdPositionCore::retune applies them):
  // fields()'s declarations, limits included, of those keys.
  static FieldTable<PdPositionParams> tunableFields();
};

struct ThrustCommand {
  double thrust{0.0};  // collective [N]
  Eigen::Quaterniond attitude{Eigen::Quaterniond::Identity()};
  Eigen::Vector3d acceleration_cmd{Eigen::Vector3d::Zero()};  // world, after limits [m/s^2]
  Eigen::Vector3d angular_velocity{Eigen::Vector3d::Zero()};      // flatness feed-forward, body [rad/s]
  Eigen::Vector3d angular_acceleration{Eigen::Vector3d::Zero()};  // flatness feed-forward, body [rad/s^2]
};

// Body rate and angular acceleration of the attitude that the flat outputs
// (acceleration, jerk, snap, yaw and its rates) call for (central
// differences of the attitude map over +/- 10 ms of the Taylor expansion).
// linear_drag: d of rotor_drag_model.hpp [1/s] (the thrust axis is then
// along a + g e3 + d v); 0 without drag.
void flatnessFeedForward(const PositionReference& ref, double gravity, Eigen::Vector3d& angular_velocity,
                         Eigen::Vector3d& angular_acceleration, double linear_drag = 0.0);

// The position laws' interface: estimate and reference in, thrust command out.
class PositionLaw {
 public:
  virtual ~PositionLaw() = default;
  // dt: time since the last update (integral) [s].
  virtual ThrustCommand update(const PositionEstimate& x, const PositionReference& ref, double dt = 0.0) = 0;
  virtual void reset() {}
  // New gains from the next update (live tuning): see PdPositionCore::retune.
  virtual void retune(const PdPositionParams& p) = 0;
};

// What both PD laws share: gains kp = wn^2, kd = 2 zeta wn per axis, the
// integral state, and the commanded acceleration before any limit,
// a = kp e + kd e_dot + a_ref + Ki int(e) (- the estimated disturbance).
class PdPositionCore : public PositionLaw {
 public:
  void reset() override { integral_.setZero(); }
  const Eigen::Vector3d& integral() const { return integral_; }
  const PdPositionParams& params() const { return p_; }
  // The tunable gains from the next update (live tuning): natural frequency,
  // damping, integral gain and limit, the feed-forward and disturbance
  // compensation switches. The integral is kept, bumpless: on an axis whose
  // integral gain changes from one non-zero value to another it is scaled by
  // old / new, so Ki int(e) does not jump (then clamped to the new limit).
  // The law (p.law) and the acceleration and tilt limits are not changed
  // (the supervisor's flight envelope was built from them). No allocation.
  void retune(const PdPositionParams& p) override;

 protected:
  PdPositionCore(const PdPositionParams& p, double mass, double gravity, double min_thrust, double max_thrust,
                 const RotorDragModel& drag);
  Eigen::Vector3d demand(const PositionEstimate& x, const PositionReference& ref) const;
  // d of the rotor drag at the thrust that acceleration a calls for [1/s]
  // (0 unless drag_feed_forward with a drag model).
  double linearDrag(const Eigen::Vector3d& a) const;
  // Integral of the error on the axes with a gain, clamped to the limit,
  // except where `held` (anti-windup).
  void integrate(const Eigen::Vector3d& e, double dt, const bool held[3]);

  PdPositionParams p_;
  double mass_;
  double gravity_;
  double min_thrust_;
  double max_thrust_;
  Eigen::Vector3d kp_;
  Eigen::Vector3d kd_;
  Eigen::Vector3d integral_{Eigen::Vector3d::Zero()};
  RotorDragModel drag_;
};

class PdPositionController : public PdPositionCore {
 public:
  PdPositionController(const PdPositionParams& p, double mass, double gravity, double min_thrust, double max_thrust,
                       const RotorDragModel& drag = {})
      : PdPositionCore(p, mass, gravity, min_thrust, max_thrust, drag) {}
  ThrustCommand update(const PositionEstimate& x, const PositionReference& ref, double dt = 0.0) override;
};

// [schoellig2021] / [mishra2017]'s linearised hover law: the same PD (and integral)
// on the position error, then roll and pitch from the horizontal command at
// small angles and the collective from the vertical one, tilt clamped.
class LinearHoverPositionController : public PdPositionCore {
 public:
  LinearHoverPositionController(const PdPositionParams& p, double mass, double gravity, double min_thrust,
                                double max_thrust, const RotorDragModel& drag = {})
      : PdPositionCore(p, mass, gravity, min_thrust, max_thrust, drag) {}
  ThrustCommand update(const PositionEstimate& x, const PositionReference& ref, double dt = 0.0) override;
};

std::unique_ptr<PositionLaw> makePositionLaw(const PdPositionParams& p, double mass, double gravity, double min_thrust,
                                             double max_thrust, const RotorDragModel& drag = {});

}  // namespace kestrel
