// kestrel_lcm_relay: the bare LCM ring that scripts/bench's `realtime` key
// measures the lockstep chain against (relay_rtf). Five processes pass one
// message of about the flight messages' size round a ring per 1 kHz tick,
// with nothing else to do (no ROS, no codec, no control law): the rate LCM
// and the scheduler alone allow for a lockstep hand-off of that shape.
//
// Started once per stage with --stage I --stages S --ticks N. Stage 0 is the
// clock: it publishes tick k on relay channel 0 and waits for tick k to come
// back on channel S-1 before it publishes k + 1, as the lockstep simulator
// waits for the motor command of its tick. Stage i > 0 forwards channel i-1
// to channel i. LCM is used as the nodes use it (src/lcm_bus.cpp): lcm-cpp
// publishes, one udpm provider per channel with ttl=0 and
// recv_buf_size=2097152 like config/links.yaml, on ports of its own (default
// 7631..) so that it never meets a flight; the stage's thread reads its
// input on a UdpmSocket (udpm_socket.hpp) as the nodes do (--receive socket,
// the default), or through LCM's own receive thread (--receive lcm: lcm-cpp
// subscribe, poll() on getFileno(), handle()), which the nodes used before.
//
// Stage 0 prints one JSON line when done: {"ticks": N, "warmup_ticks": W,
// "wall_s": ..., "rtf": N * 0.001 / wall_s, "resends": R}, timing only the N
// ticks after the W warm-up ticks. A tick that has not come back after
// --resend-ms is published again (a stage that was not subscribed yet at
// start-up, or a lost datagram); R counts those.
#include <lcm/lcm-cpp.hpp>
#include <poll.h>
#include <time.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "kestrel_nodes/udpm_socket.hpp"

namespace {

constexpr double kTickS = 0.001;  // the flight stack's tick

double now() {
  timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct Options {
  long stage{-1};
  long stages{5};
  long ticks{0};
  long warmup{1000};
  long port_base{7631};
  long payload{200};
  long resend_ms{200};
  bool lcm_receive{false};  // --receive lcm
  double idle_timeout_s{30.0};
  double linger_s{1.0};
};

void usage() {
  std::fputs(
      R"(Usage: kestrel_lcm_relay --stage I --ticks N [--stages S] [--warmup W] [--port-base P]
                         [--payload BYTES] [--resend-ms MS] [--idle-timeout-s S] [--linger-s S]
                         [--receive socket|lcm]

Start it S times (I = S-1 .. 0): stage 0 publishes ticks 0 .. W+N-1 on
channel 0 (udpm port P) and waits for each on channel S-1 before the next;
stage I > 0 forwards channel I-1 (port P+I-1) to channel I (port P+I).
Stage 0 prints {"ticks", "warmup_ticks", "wall_s", "rtf", "resends"} over the
N ticks after the W warm-up ticks (rtf: simulated s at 1 ms a tick per wall s).
Defaults: S 5, W 1000, P 7631, payload 200 bytes, resend after 200 ms, a
stage gives up after 30 s without traffic, forwarders stay 1 s after the
last tick to pass on resends. --receive: read the input on the stage's own
thread (socket, as the nodes do; the default) or through LCM's receive
thread (lcm).
)",
      stdout);
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "kestrel_lcm_relay: %s\n", what.c_str());
  std::exit(2);
}

// A whole number in [lo, hi] for option name, or exit naming both.
long integer(const char* name, const char* text, long lo, long hi) {
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(text, &end, 10);
  if (end == text || *end != '\0' || errno != 0 || v < lo || v > hi)
    fail(std::string(name) + " must be a whole number in [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "] (got '" + text + "')");
  return v;
}

double seconds(const char* name, const char* text, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(text, &end);
  if (end == text || *end != '\0' || !(v >= lo && v <= hi))
    fail(std::string(name) + " must be a number in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got '" +
         text + "')");
  return v;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage();
      std::exit(0);
    }
    if (i + 1 >= argc) fail(a + " needs a value (see --help)");
    const char* v = argv[++i];
    if (a == "--stage") o.stage = integer("--stage", v, 0, 63);
    else if (a == "--stages") o.stages = integer("--stages", v, 2, 64);
    else if (a == "--ticks") o.ticks = integer("--ticks", v, 1, 1000000000L);
    else if (a == "--warmup") o.warmup = integer("--warmup", v, 0, 1000000000L);
    else if (a == "--port-base") o.port_base = integer("--port-base", v, 1024, 65535);
    else if (a == "--payload") o.payload = integer("--payload", v, 8, 60000);
    else if (a == "--resend-ms") o.resend_ms = integer("--resend-ms", v, 1, 60000);
    else if (a == "--idle-timeout-s") o.idle_timeout_s = seconds("--idle-timeout-s", v, 0.1, 3600.0);
    else if (a == "--linger-s") o.linger_s = seconds("--linger-s", v, 0.0, 60.0);
    else if (a == "--receive") {
      if (std::strcmp(v, "socket") != 0 && std::strcmp(v, "lcm") != 0)
        fail(std::string("--receive must be socket or lcm (got '") + v + "')");
      o.lcm_receive = std::strcmp(v, "lcm") == 0;
    }
    else fail("unknown argument '" + a + "' (see --help)");
  }
  if (o.stage < 0) fail("--stage is required (see --help)");
  if (o.ticks <= 0) fail("--ticks is required (see --help)");
  if (o.stage >= o.stages)
    fail("--stage must be < --stages (" + std::to_string(o.stages) + "; got " + std::to_string(o.stage) + ")");
  if (o.port_base + o.stages - 1 > 65535)
    fail("--port-base + --stages - 1 must be <= 65535 (got " + std::to_string(o.port_base + o.stages - 1) + ")");
  return o;
}

std::string url(const Options& o, long channel) {
  return "udpm://239.255.76.67:" + std::to_string(o.port_base + channel) + "?ttl=0&recv_buf_size=2097152";
}

std::string channelName(long channel) { return "kestrel_relay" + std::to_string(channel); }

std::unique_ptr<lcm::LCM> open(const Options& o, long channel) {
  auto l = std::make_unique<lcm::LCM>(url(o, channel));
  if (!l->good()) fail("cannot open LCM provider " + url(o, channel));
  return l;
}

kestrel_config::UdpmUrl udpm(const Options& o, long channel) {
  kestrel_config::UdpmUrl u;  // the group of url()
  u.port = static_cast<int>(o.port_base + channel);
  u.recv_buf_size = 2097152;
  return u;
}

// One stage of the ring: receives on `in` (channel stage-1, or S-1 for the
// clock) and publishes on `out` (channel stage).
class Stage {
 public:
  explicit Stage(const Options& o)
      : o_(o),
        in_ch_(o.stage == 0 ? o.stages - 1 : o.stage - 1),
        in_(open(o, in_ch_)),
        out_(open(o, o.stage)),
        out_name_(channelName(o.stage)),
        bytes_(static_cast<size_t>(o.payload), 0) {
    // Bytes after the tick: a fixed pattern, so a message is the same size
    // and content as the clock sent it.
    for (size_t i = sizeof(int64_t); i < bytes_.size(); ++i) bytes_[i] = static_cast<uint8_t>(i);
    if (o.lcm_receive) {
      lcm::Subscription* s = in_->subscribe(channelName(in_ch_), &Stage::onLcmMessage, this);
      if (!s || s->setQueueCapacity(1000) != 0) fail("cannot subscribe to " + channelName(in_ch_));
      fd_ = {in_->getFileno(), POLLIN, 0};
    } else {
      try {
        socket_ = std::make_unique<kestrel_nodes::UdpmSocket>(udpm(o, in_ch_));
      } catch (const std::exception& e) {
        fail(e.what());
      }
      fd_ = {socket_->fd(), POLLIN, 0};
    }
  }

  int runClock() {
    const int64_t total = o_.warmup + o_.ticks;
    double start = now();
    long resends = 0;
    for (int64_t k = 0; k < total; ++k) {
      if (k == o_.warmup) start = now();
      publish(k);
      double waiting_since = now();
      while (back_ != k) {
        if (waitAndHandle(static_cast<int>(o_.resend_ms)) > 0) continue;
        if (back_ == k) break;
        if (now() - waiting_since > o_.idle_timeout_s) {
          std::fprintf(stderr, "kestrel_lcm_relay: stage 0: tick %ld did not come back on %s within %.1f s\n",
                       static_cast<long>(k), channelName(in_ch_).c_str(), o_.idle_timeout_s);
          return 1;
        }
        publish(k);
        ++resends;
      }
    }
    const double wall = now() - start;
    std::printf("{\"ticks\": %ld, \"warmup_ticks\": %ld, \"wall_s\": %.6f, \"rtf\": %.4f, \"resends\": %ld}\n", o_.ticks,
                o_.warmup, wall, static_cast<double>(o_.ticks) * kTickS / wall, resends);
    return bad_size_ ? 1 : 0;
  }

  int runForwarder() {
    const int64_t last = o_.warmup + o_.ticks - 1;
    double last_traffic = now(), done_at = -1.0;
    for (;;) {
      if (waitAndHandle(100) > 0) last_traffic = now();
      if (done_at < 0.0 && forwarded_ >= last) done_at = now();
      if (done_at >= 0.0 && now() - done_at >= o_.linger_s) return bad_size_ ? 1 : 0;
      if (done_at < 0.0 && now() - last_traffic > o_.idle_timeout_s) {
        std::fprintf(stderr, "kestrel_lcm_relay: stage %ld: nothing on %s for %.1f s (last tick forwarded %ld of %ld)\n",
                     o_.stage, channelName(in_ch_).c_str(), o_.idle_timeout_s, static_cast<long>(forwarded_),
                     static_cast<long>(last));
        return 1;
      }
    }
  }

 private:
  void publish(int64_t k) {
    std::memcpy(bytes_.data(), &k, sizeof k);
    out_->publish(out_name_, bytes_.data(), static_cast<unsigned>(bytes_.size()));
  }

  void onLcmMessage(const lcm::ReceiveBuffer* rbuf, const std::string&) {
    onMessage(static_cast<const uint8_t*>(rbuf->data), rbuf->data_size);
  }

  void onMessage(const uint8_t* data, size_t size) {
    if (size != bytes_.size()) {
      if (!bad_size_)
        std::fprintf(stderr, "kestrel_lcm_relay: stage %ld: a message of %zu bytes on %s, expected %zu\n", o_.stage,
                     size, channelName(in_ch_).c_str(), bytes_.size());
      bad_size_ = true;
      return;
    }
    int64_t k;
    std::memcpy(&k, data, sizeof k);
    if (o_.stage == 0) {
      if (k > back_) back_ = k;  // a late copy of an earlier tick (a resend) changes nothing
      return;
    }
    // Forwarded as it came (a resent tick too: the clock is waiting for it).
    std::memcpy(bytes_.data(), data, bytes_.size());
    out_->publish(out_name_, bytes_.data(), static_cast<unsigned>(bytes_.size()));
    if (k > forwarded_) forwarded_ = k;
  }

  // Waits up to timeout_ms, then handles every message waiting (as
  // LcmBus::poll: the socket drained once; LCM's queue until it is empty).
  // Returns the number handled.
  int waitAndHandle(int timeout_ms) {
    int handled = 0;
    if (::poll(&fd_, 1, timeout_ms) <= 0) return 0;
    if (socket_) {
      socket_->drain([&](const char* channel, const uint8_t* data, int size, int64_t) {
        if (in_name_ != channel) return;
        onMessage(data, static_cast<size_t>(size));
        ++handled;
      });
      return handled;
    }
    do {
      if (in_->handle() != 0) fail("lcm handle() failed on " + channelName(in_ch_));
      ++handled;
    } while (::poll(&fd_, 1, 0) > 0);
    return handled;
  }

  Options o_;
  long in_ch_;
  std::unique_ptr<lcm::LCM> in_, out_;
  std::string out_name_, in_name_{channelName(in_ch_)};
  std::unique_ptr<kestrel_nodes::UdpmSocket> socket_;  // --receive socket
  std::vector<uint8_t> bytes_;
  pollfd fd_{};
  int64_t back_{-1};       // clock: the last tick that came back
  int64_t forwarded_{-1};  // forwarder: the highest tick passed on
  bool bad_size_{false};
};

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  Stage stage(o);
  return o.stage == 0 ? stage.runClock() : stage.runForwarder();
}
