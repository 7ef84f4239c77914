// libFuzzer's entry for one target (scripts/fuzz builds one executable per
// name in fuzz_targets.hpp, KESTREL_FUZZ_TARGET_NAME set to it).
#include <cstdlib>

#include "fuzz_targets.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const kestrel_fuzz::Target target = [] {
    const kestrel_fuzz::Target t = kestrel_fuzz::target(KESTREL_FUZZ_TARGET_NAME);
    if (!t) std::abort();  // a build error: no such target
    return t;
  }();
  target(data, size);
  return 0;
}
