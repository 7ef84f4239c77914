// How a fast-loop message enters a node: LCM link -> decode (lcm_codec.hpp)
// -> the node's input (a tick_scheduler.hpp input, or any sink taking
// tick, t, the content and the origin stamp). A refused message is logged
// (throttled) with the link, its tick and the field, and goes no further.
#pragma once
#include <ros/console.h>
#include <ros/this_node.h>

#include <functional>
#include <string>
#include <utility>

#include "kestrel_nodes/lcm_bus.hpp"
#include "kestrel_nodes/lcm_codec.hpp"

namespace kestrel_nodes {

// Lcm: the LCM type of the link; Content: what decode fills; sink(tick, t,
// content, origin_ns); origin_ns is 0 where the bus says the stamps are
// another host's clock (LcmBus::originsComparable).
// wake: whether the node should wake for this link now (LcmBus::subscribe;
// none: always).
template <typename Lcm, typename Content, typename Sink>
void receiveInto(LcmBus& bus, const std::string& link, const LcmCodec& codec, Sink sink,
                 std::function<bool()> wake = {}) {
  bus.subscribe<Lcm>(
      link,
      [&bus, &codec, link, sink = std::move(sink), content = Content{}](const Lcm& m) mutable {
        const Decoded d = codec.decode(m, content);
        if (!d.ok()) {
          ROS_ERROR_THROTTLE(1.0, "%s: %s of tick %lld refused: %s", ros::this_node::getName().c_str(), link.c_str(),
                             static_cast<long long>(m.tick), d.what().c_str());
          return d;
        }
        // (0: unstamped, when the stamp is another host's clock: LcmBus::originsComparable)
        sink(m.tick, m.t, content, bus.originsComparable() ? m.origin_ns : 0);
        return d;
      },
      std::move(wake), codec.shape<Lcm>());
}

// Into a scheduler input (Trigger, Join or Stream) of the content type,
// which is then named after the link in the timing report; the node wakes
// for it when its scheduler waits on it (TickScheduler::wakesFor). A
// message failure injection drops (LcmBus::injectedLoss) goes to the input
// as dropped (its tick does not wait for it).
template <typename Lcm, template <typename> class Input, typename Content>
void receive(LcmBus& bus, const std::string& link, const LcmCodec& codec, Input<Content>& input) {
  input.setName(link);
  receiveInto<Lcm, Content>(
      bus, link, codec,
      [&input, &bus, link](int64_t tick, double t, const Content& c, int64_t origin_ns) {
        if (bus.injectedLoss(link, t)) input.drop(tick, t, origin_ns);
        else input.put(tick, t, c, origin_ns);
      },
      [&input] { return input.wakesNode(); });
}

}  // namespace kestrel_nodes
