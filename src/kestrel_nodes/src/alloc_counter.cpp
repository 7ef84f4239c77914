#include "kestrel_nodes/alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>

// glibc's own allocator entry points (exported by libc.so.6, not declared in
// its headers). Debian 12's glibc 2.36 has no malloc hooks any more; these
// are what a replacement allocator forwards to.
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void* __libc_valloc(size_t size);
void* __libc_pvalloc(size_t size);
}

namespace {

// Initial-exec TLS: reading the flag is a plain thread-pointer access that
// never calls __tls_get_addr, which could itself allocate (and recurse).
// Constant-initialised, so there is no TLS init function either.
thread_local bool t_armed __attribute__((tls_model("initial-exec"))) = false;
std::atomic<uint64_t> g_count{0};

inline void note() {
  if (t_armed) g_count.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

namespace kestrel_nodes::alloc {

void arm() { t_armed = true; }
void disarm() { t_armed = false; }
bool armed() { return t_armed; }
uint64_t count() { return g_count.load(std::memory_order_relaxed); }

}  // namespace kestrel_nodes::alloc

extern "C" {

// Referenced by the link option of kestrel_alloc_counter (-Wl,--undefined),
// so the object holding the overrides is always linked.
extern const int kestrel_alloc_counter_anchor;
const int kestrel_alloc_counter_anchor = 1;

void* malloc(size_t size) noexcept {
  note();
  return __libc_malloc(size);
}

void* calloc(size_t n, size_t size) noexcept {
  note();
  return __libc_calloc(n, size);
}

void* realloc(void* p, size_t size) noexcept {
  note();
  return __libc_realloc(p, size);
}

// glibc's reallocarray calls its internal realloc, which would bypass the
// count: checked here and sent through realloc above.
void* reallocarray(void* p, size_t n, size_t size) noexcept {
  size_t bytes = 0;
  if (__builtin_mul_overflow(n, size, &bytes)) {
    errno = ENOMEM;
    return nullptr;
  }
  return realloc(p, bytes);
}

void* memalign(size_t alignment, size_t size) noexcept {
  note();
  return __libc_memalign(alignment, size);
}

// glibc 2.36 defines aligned_alloc as memalign.
void* aligned_alloc(size_t alignment, size_t size) noexcept {
  note();
  return __libc_memalign(alignment, size);
}

// As glibc's: EINVAL unless alignment is a power of two multiple of
// sizeof(void*), ENOMEM when there is no memory; errno is left as it was.
int posix_memalign(void** out, size_t alignment, size_t size) noexcept {
  note();
  if (alignment % sizeof(void*) != 0 || alignment == 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  const int saved = errno;
  void* p = __libc_memalign(alignment, size);
  errno = saved;
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}

void* valloc(size_t size) noexcept {
  note();
  return __libc_valloc(size);
}

void* pvalloc(size_t size) noexcept {
  note();
  return __libc_pvalloc(size);
}

}  // extern "C"
