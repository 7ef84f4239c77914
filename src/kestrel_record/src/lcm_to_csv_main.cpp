// kestrel_lcm_to_csv LOG --out DIR [--vehicle NAME] [--strict]: an LCM event
// log of the fast path into DIR/<link>.csv and DIR/summary.json
// (log_to_csv.hpp; docs/recording.md).
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "kestrel_record/log_to_csv.hpp"

namespace {

void usage(FILE* to) {
  std::fprintf(to,
               "Usage: kestrel_lcm_to_csv LOG --out DIR [--vehicle NAME] [--strict]\n"
               "\n"
               "Converts an LCM event log of Kestrel's fast links (lcm_recorder's lcm.log, or\n"
               "lcm-logger's) into one CSV per link, DIR/<link>.csv (link = the channel without\n"
               "its vehicle prefix), and DIR/summary.json: per link the message count, first and\n"
               "last tick, lost, duplicated and out-of-order ticks, undecodable events.\n"
               "Columns: log_utime, then every field of the message in kestrel_lcm.lcm's order,\n"
               "arrays as name_0, name_1, ... (docs/recording.md).\n"
               "\n"
               "Options:\n"
               "  --out DIR       where the CSV files and summary.json go (created if missing)\n"
               "  --vehicle NAME  convert the channels NAME/... only (needed when the log holds\n"
               "                  several vehicles)\n"
               "  --strict        exit 1 when a link lost, duplicated or reordered a tick, an\n"
               "                  event did not decode or the log was cut short\n"
               "  -h, --help      show this help\n"
               "\n"
               "Exit status: 0 converted (with --strict: and clean), 1 not clean (--strict),\n"
               "2 usage error or a log that cannot be read.\n");
}

std::string pad(const std::string& s, size_t n) { return s.size() >= n ? s : s + std::string(n - s.size(), ' '); }

}  // namespace

int main(int argc, char** argv) {
  std::string log, out, vehicle;
  bool strict = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* option) -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "kestrel_lcm_to_csv: option %s needs a value\n", option);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      usage(stdout);
      return 0;
    } else if (a == "--out") {
      out = value("--out");
    } else if (a.rfind("--out=", 0) == 0) {
      out = a.substr(6);
    } else if (a == "--vehicle") {
      vehicle = value("--vehicle");
    } else if (a.rfind("--vehicle=", 0) == 0) {
      vehicle = a.substr(10);
    } else if (a == "--strict") {
      strict = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "kestrel_lcm_to_csv: unknown option '%s'\n", a.c_str());
      usage(stderr);
      return 2;
    } else if (log.empty()) {
      log = a;
    } else {
      std::fprintf(stderr, "kestrel_lcm_to_csv: one LOG only (got '%s' and '%s')\n", log.c_str(), a.c_str());
      return 2;
    }
  }
  if (log.empty() || out.empty()) {
    std::fprintf(stderr, "kestrel_lcm_to_csv: %s\n", log.empty() ? "LOG is missing" : "--out DIR is missing");
    usage(stderr);
    return 2;
  }
  kestrel_record::ConversionSummary s;
  try {
    s = kestrel_record::convertLog(log, out, vehicle);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "kestrel_lcm_to_csv: %s\n", e.what());
    return 2;
  }
  std::printf("%s: %lld events, %lld bytes, vehicle '%s'\n", log.c_str(), static_cast<long long>(s.events),
              static_cast<long long>(s.file_bytes), s.vehicle.c_str());
  std::printf("%s %9s %9s %9s %6s %10s %12s %12s\n", pad("link", 22).c_str(), "messages", "first", "last", "lost",
              "duplicated", "out_of_order", "undecodable");
  for (const auto& [name, l] : s.links)
    std::printf("%s %9lld %9lld %9lld %6lld %10lld %12lld %12lld\n", pad(name, 22).c_str(),
                static_cast<long long>(l.ticks.messages()), static_cast<long long>(l.ticks.firstTick()),
                static_cast<long long>(l.ticks.lastTick()), static_cast<long long>(l.ticks.lost()),
                static_cast<long long>(l.ticks.duplicated()), static_cast<long long>(l.ticks.outOfOrder()),
                static_cast<long long>(l.undecodable));
  for (const auto& [name, l] : s.links)
    if (!l.first_problem.empty()) std::printf("%s: first undecodable event: %s\n", name.c_str(), l.first_problem.c_str());
  if (!s.stopped_because.empty()) std::printf("reading stopped early: %s\n", s.stopped_because.c_str());
  if (s.skipped_bytes > 0) std::printf("%lld bytes between events were not an event (skipped)\n", static_cast<long long>(s.skipped_bytes));
  std::printf("wrote %s/<link>.csv and %s/summary.json (%s)\n", out.c_str(), out.c_str(), s.clean() ? "clean" : "NOT clean");
  return strict && !s.clean() ? 1 : 0;
}
