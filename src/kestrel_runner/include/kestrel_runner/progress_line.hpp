// The progress line of a long run (kestrel_batch and the kestrel_*_bench
// programs): what runs, sim time done / total, wall time and speed, on
// stderr and only when stderr is a terminal, redrawn at most 5 times a
// second and erased when the run ends. Piped or redirected it writes
// nothing at all, so a run's output in a file or a pipe is the same as
// without it (tests/integration/batch_progress.sh).
#pragma once
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <utility>

namespace kestrel_runner {

class ProgressLine {
 public:
  explicit ProgressLine(FILE* out = stderr) : out_(out), on_(::isatty(::fileno(out)) == 1) {}
  ~ProgressLine() { clear(); }
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  bool enabled() const { return on_; }
  // What runs now (e.g. "helix_wind, sliding_mode (3 of 21)").
  void label(std::string what) { label_ = std::move(what); }
  // A run of total_s of sim time starts; its wall time and speed count from here.
  void beginRun(double total_s) {
    total_s_ = total_s;
    run_start_ = Clock::now();
    calls_ = 0;
  }
  // Sim time done [s]. Cheap enough to call every tick: the clock is read
  // once in kCallsPerLook calls, and nothing is done when disabled.
  void update(double done_s) {
    if (!on_ || (calls_++ % kCallsPerLook) != 0) return;
    draw(done_s);
  }
  // The same for a program that learns its progress only between runs
  // (the clock is read at every call; still at most 5 redraws a second).
  void show(double done_s) {
    if (on_) draw(done_s);
  }
  // Erases the line (before the program prints its results, and at exit).
  void clear() {
    if (!drawn_) return;
    std::fputs("\r\033[K", out_);
    std::fflush(out_);
    drawn_ = false;
  }

 private:
  using Clock = std::chrono::steady_clock;
  static constexpr int64_t kCallsPerLook = 64;
  static constexpr std::chrono::milliseconds kRedraw{200};  // at most 5 redraws a second

  void draw(double done_s) {
    const Clock::time_point now = Clock::now();
    if (drawn_ && now - last_draw_ < kRedraw) return;
    last_draw_ = now;
    const double wall = std::chrono::duration<double>(now - run_start_).count();
    std::fprintf(out_, "\r\033[K%s: %.1f / %.1f s sim, %.1f s wall, %.0fx real time", label_.c_str(), done_s, total_s_,
                 wall, wall > 0.0 ? done_s / wall : 0.0);
    std::fflush(out_);
    drawn_ = true;
  }

  FILE* out_;
  bool on_;
  bool drawn_{false};
  std::string label_{"running"};
  double total_s_{0.0};
  int64_t calls_{0};
  Clock::time_point run_start_{Clock::now()}, last_draw_{};
};

}  // namespace kestrel_runner
