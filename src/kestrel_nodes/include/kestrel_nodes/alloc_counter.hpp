// Counts heap allocations made by a thread while it is armed: the proof that
// a 1 kHz path allocates nothing after start-up (a test arms around the
// ticks and expects the count not to move).
//
// The library (kestrel_alloc_counter, static) defines malloc, calloc,
// realloc, posix_memalign, aligned_alloc, memalign, valloc and pvalloc for
// the whole process, each forwarding to glibc's own (__libc_malloc, ...) and
// counting the call when the calling thread is armed; operator new, Eigen
// and C code (strdup, ...) all end up there. Every call counts, a realloc
// that shrinks in place too: a 1 kHz path has no business calling the
// allocator at all. free is not counted (nor overridden).
// The overrides interpose only when linked into the executable itself (the
// target adds -Wl,--undefined for its anchor symbol, so the linker never
// drops the object even when the executable calls none of the functions).
// Cost when disarmed: one thread-local flag test per allocation.
#pragma once
#include <cstdint>

namespace kestrel_nodes::alloc {

// Counting on or off for the calling thread (other threads are unaffected).
void arm();
void disarm();
bool armed();
// Allocations made by armed threads since the process started.
uint64_t count();

// Arms the calling thread for its lifetime, then restores what was before
// (so scopes nest).
class ArmedScope {
 public:
  ArmedScope() : was_armed_(armed()) { arm(); }
  ~ArmedScope() {
    if (!was_armed_) disarm();
  }
  ArmedScope(const ArmedScope&) = delete;
  ArmedScope& operator=(const ArmedScope&) = delete;

 private:
  bool was_armed_;
};

}  // namespace kestrel_nodes::alloc
