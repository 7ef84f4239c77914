// How a fast-loop message enters a node: LCM link -> decode (lcm_codec.hpp)
// -> the node's input (a tick_scheduler.hpp input, or any sink taking
// tick, t and the content). A refused message is logged (throttled) with
// the link, its tick and the field, and goes no further.
#pragma once
#include <ros/console.h>
#include <ros/this_node.h>

#include <string>
#include <utility>

#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"

namespace kestrel_nodes {

// Lcm: the LCM type of the link; Content: what decode fills; sink(tick, t,
// content) or sink.put(tick, t, content).
template <typename Lcm, typename Content, typename Sink>
void receiveInto(LcmBus& bus, const std::string& link, const LcmCodec& codec, Sink sink) {
  bus.subscribe<Lcm>(link, [&codec, link, sink = std::move(sink), content = Content{}](const Lcm& m) mutable {
    const Decoded d = codec.decode(m, content);
    if (!d.ok()) {
      ROS_ERROR_THROTTLE(1.0, "%s: %s of tick %lld refused: %s", ros::this_node::getName().c_str(), link.c_str(),
                         static_cast<long long>(m.tick), d.what().c_str());
      return;
    }
    sink(m.tick, m.t, content);
  });
}

// Into a scheduler input (Trigger, Join or Stream) of the content type.
template <typename Lcm, template <typename> class Input, typename Content>
void receive(LcmBus& bus, const std::string& link, const LcmCodec& codec, Input<Content>& input) {
  receiveInto<Lcm, Content>(bus, link, codec,
                            [&input](int64_t tick, double t, const Content& c) { input.put(tick, t, c); });
}

}  // namespace kestrel_nodes
