// [ardrone_backstepping]'s experiment on the constrained rig: the vehicle held at its
// centre of mass (translation locked, rotation free), released from a pitch
// disturbance, the attitude law bringing it back to level. The chain
// configuration says how (config/scenarios/ardrone_rig.yaml: rig, 23 deg of
// initial pitch, minimum-total-thrust allocation of [ardrone_backstepping] eq. 20-23, the
// stock open-loop ESC map of eq. 24, the seed's gains). The settling time is
// the time after the release from which |pitch| stays within band_fraction
// of the initial disturbance (2 %: 0.46 deg for 23 deg).
#pragma once
#include <vector>

#include "kestrel/chain/in_process_chain.hpp"

namespace kestrel {

struct RigExperimentParams {
  double duration{10.0};  // [s]
  double band_fraction{0.02};
};

struct RigExperimentResult {
  double settling_time{-1.0};  // [s]; -1: not settled within the run
  double overshoot_deg{0.0};   // largest pitch beyond level on the other side [deg]
  double peak_command{0.0};    // largest motor command (the seed compares them, its figure 9)
  std::vector<double> t, pitch_deg;  // every 10 ms
};

// c.sim must have constrained_rig set and a non-zero initial pitch.
RigExperimentResult runRigExperiment(const ChainConfig& c, AttitudeLawType law, const RigExperimentParams& p);

}  // namespace kestrel
