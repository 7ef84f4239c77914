// Sampling a flat output stored as polynomial pieces between knots: the
// minimum-snap trajectory and the Hermite trajectory through timed points
// keep their segments this way, and read them back alike.
#pragma once
#include <vector>

#include "kestrel/common/polynomial.hpp"
#include "kestrel/trajectory/trajectory.hpp"

namespace kestrel {

// The reference at time t of position pieces (per axis, per segment, each in
// its segment's local time) and yaw pieces between `knots` (knots[i] the
// start of segment i, knots.back() the end; at least two). Before 0 the start
// is held; after the end the end position and yaw, at rest (no velocity and
// higher derivatives). The yaw is wrapped to (-pi, pi].
FlatReference samplePieces(const std::vector<double>& knots, const std::vector<Polynomial> (&pieces)[3],
                           const std::vector<Polynomial>& yaw, double t);

}  // namespace kestrel
