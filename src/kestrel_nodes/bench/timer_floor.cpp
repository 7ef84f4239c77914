// The host's timing floor for the realtime key (scripts/bench): a bare
// 1 kHz loop, nothing of the project's in it, woken on an absolute
// CLOCK_MONOTONIC schedule (clock_nanosleep TIMER_ABSTIME, cyclictest's
// method) with the scheduling the simulator gets from the realtime file.
// Its period jitter is the same figure the attitude controller reports for
// the IMU (|interval between two wake-ups - 1 ms|): what the chain shows
// above it is the chain's, what it shows at all is the machine's (on a
// virtual machine, mostly the host descheduling the virtual CPU).
//
//   kestrel_timer_floor --seconds S [--priority P] [--cpu N] [--lock]
//
// Prints one JSON object: period_jitter_us and lateness_us (how late each
// wake-up came against its schedule), each p50 / p99 / p999 / max, the
// tick count and what the kernel granted; a setting it refuses is named in
// "refused" and the loop runs with what it got.
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace {

constexpr int64_t kPeriodNs = 1000000;

int64_t nowNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

timespec toTimespec(int64_t ns) {
  return {static_cast<time_t>(ns / 1000000000LL), static_cast<long>(ns % 1000000000LL)};
}

// p50 / p99 / p999 / max of xs (sorted in place), in us, as JSON.
std::string percentiles(std::vector<double>& xs) {
  if (xs.empty()) return "null";
  std::sort(xs.begin(), xs.end());
  auto at = [&](double q) { return xs[std::min(xs.size() - 1, static_cast<size_t>(q * static_cast<double>(xs.size())))]; };
  char buf[160];
  std::snprintf(buf, sizeof buf, "{\"p50\": %.1f, \"p99\": %.1f, \"p999\": %.1f, \"max\": %.1f}", at(0.5), at(0.99),
                at(0.999), xs.back());
  return buf;
}

[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr, "kestrel_timer_floor: %s\nusage: kestrel_timer_floor --seconds S [--priority P] [--cpu N] [--lock]\n",
               why);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  double seconds = 0.0;
  int priority = 0, cpu = -1;
  bool lock = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) usage(("missing value after " + a).c_str());
      return argv[++i];
    };
    if (a == "--seconds") seconds = std::atof(value());
    else if (a == "--priority") priority = std::atoi(value());
    else if (a == "--cpu") cpu = std::atoi(value());
    else if (a == "--lock") lock = true;
    else usage(("unknown argument " + a).c_str());
  }
  if (!(seconds > 0.0 && seconds <= 3600.0)) usage("--seconds must be in (0, 3600]");
  if (priority < 0 || priority > 99) usage("--priority must be in [0, 99] (0: plain scheduling)");

  std::vector<std::string> refused;
  auto refuse = [&](const std::string& what) { refused.push_back(what + ": " + std::strerror(errno)); };
  bool locked = false;
  if (lock) {
    locked = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
    if (!locked) refuse("mlockall");
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) refuse("cpu " + std::to_string(cpu));
  }
  if (priority > 0) {
    if (prctl(PR_SET_TIMERSLACK, 1UL) != 0) refuse("timer slack");  // 1 ns: 0 would mean the default
    sched_param p{};
    p.sched_priority = priority;
    if (sched_setscheduler(0, SCHED_FIFO, &p) != 0) refuse("fifo " + std::to_string(priority));
  }

  const size_t ticks = static_cast<size_t>(seconds * 1000.0);
  std::vector<double> jitter, lateness;
  jitter.reserve(ticks);
  lateness.reserve(ticks);
  int64_t due = nowNs() + kPeriodNs, previous = 0;
  for (size_t k = 0; k < ticks; ++k, due += kPeriodNs) {
    const timespec t = toTimespec(due);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &t, nullptr) == EINTR) {
    }
    const int64_t now = nowNs();
    lateness.push_back(static_cast<double>(now - due) * 1e-3);
    if (previous > 0) jitter.push_back(static_cast<double>(std::llabs(now - previous - kPeriodNs)) * 1e-3);
    previous = now;
  }

  const int policy = sched_getscheduler(0);
  std::string refused_json = "[";
  for (size_t i = 0; i < refused.size(); ++i) refused_json += (i ? ", \"" : "\"") + refused[i] + "\"";
  refused_json += "]";
  std::printf("{\"ticks\": %zu, \"period_jitter_us\": %s, \"lateness_us\": %s, \"policy\": \"%s\", \"priority\": %d, "
              "\"cpu\": %d, \"memory_locked\": %s, \"refused\": %s}\n",
              ticks, percentiles(jitter).c_str(), percentiles(lateness).c_str(), policy == SCHED_FIFO ? "fifo" : "other",
              priority, cpu, locked ? "true" : "false", refused_json.c_str());
  return 0;
}
