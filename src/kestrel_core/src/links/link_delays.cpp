#include "kestrel/links/link_delays.hpp"

namespace kestrel {

FieldTable<LinkDelays> LinkDelays::fields() {
  using P = LinkDelays;
  return FieldTable<P>()
      .number("uplink_delay_s", &P::uplink_delay_s, between(0.0, 1.0))
      .number("uplink_delay_jitter_s", &P::uplink_jitter_s, between(0.0, 1.0), Need::kOptional)
      .number("telemetry_delay_s", &P::telemetry_delay_s, between(0.0, 1.0), Need::kOptional);
}

}  // namespace kestrel
