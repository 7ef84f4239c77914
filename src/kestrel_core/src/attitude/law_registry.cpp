#include "kestrel/attitude/law_registry.hpp"

namespace kestrel {

void AttitudeLawParams::validate(ParamCheck& check) const {
  ParamCheck q("quaternion_pd"), e("euler_pid"), b("backstepping"), s("sliding_mode"), g("geometric"),
      r("reduced_attitude"), n("indi"), l("setpoint_loss");
  quaternion_pd.validate(q);
  euler_pid.validate(e);
  backstepping.validate(b);
  sliding_mode.validate(s);
  geometric.validate(g);
  reduced_attitude.validate(r);
  indi.validate(n);
  setpoint_loss.validate(l);
  for (const ParamCheck* c : {&q, &e, &b, &s, &g, &r, &n, &l}) check.merge(*c);
}

FieldTable<AttitudeLawParams> AttitudeLawParams::tunableFields() {
  using P = AttitudeLawParams;
  return FieldTable<P>()
      .nest("quaternion_pd_", &P::quaternion_pd, QuaternionPdParams::fields())
      .nest("euler_pid_", &P::euler_pid, EulerPidParams::fields())
      .nest("backstepping_", &P::backstepping, BacksteppingParams::fields())
      .nest("sliding_mode_", &P::sliding_mode, SlidingModeParams::fields())
      .nest("geometric_", &P::geometric, GeometricParams::fields())
      .nest("reduced_attitude_", &P::reduced_attitude, ReducedAttitudeParams::fields())
      .nest("indi_", &P::indi, IndiParams::fields().subset({"natural_frequency", "damping", "max_rate"}));
}

std::unique_ptr<AttitudeLaw> makeAttitudeLaw(AttitudeLawType type, const AttitudeLawParams& p,
                                             const Eigen::Matrix3d& inertia) {
  switch (type) {
    case AttitudeLawType::kQuaternionPd:
      return std::make_unique<QuaternionPdLaw>(p.quaternion_pd, inertia);
    case AttitudeLawType::kEulerPid:
      return std::make_unique<EulerPidLaw>(p.euler_pid, inertia);
    case AttitudeLawType::kBackstepping:
      return std::make_unique<BacksteppingLaw>(p.backstepping, inertia);
    case AttitudeLawType::kSlidingMode:
      return std::make_unique<SlidingModeLaw>(p.sliding_mode, inertia);
    case AttitudeLawType::kGeometric:
      return std::make_unique<GeometricLaw>(p.geometric, inertia);
    case AttitudeLawType::kReducedAttitude:
      return std::make_unique<ReducedAttitudeLaw>(p.reduced_attitude, inertia);
    case AttitudeLawType::kIndi:
      return std::make_unique<IndiLaw>(p.indi, inertia);
  }
  return nullptr;
}

}  // namespace kestrel
