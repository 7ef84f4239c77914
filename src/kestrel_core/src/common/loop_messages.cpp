#include "kestrel/common/loop_messages.hpp"

namespace kestrel {

}  // namespace kestrel
