// The thread that runs a node's ROS callbacks (services, supervisory
// topics: the global callback queue) beside the node's own loop on the main
// thread. It does what roscpp's AsyncSpinner(1) does, with two differences:
//  - it runs with the scheduling roscpp's own threads have (`as`, read
//    before the node's realtime settings were applied: SCHED_OTHER unless
//    the process was started under chrt), not the loop's SCHED_FIFO:
//    callbacks allocate and do I/O;
//  - once ros::shutdown() has disabled the queue it sleeps instead of
//    spinning. AsyncSpinner loops on callAvailable(), which returns at once
//    on a disabled queue, until shutdown() has finished; at SCHED_FIFO that
//    spin (95 % CPU, the RT throttling limit) starves the roscpp threads of
//    the same priority that shutdown() waits for, and the process never
//    ends on SIGINT (docs/realtime.md "Shutdown").
#pragma once
#include <atomic>
#include <thread>

#include "kestrel_nodes/realtime_setup.hpp"

namespace ros {
class CallbackQueue;
}

namespace kestrel_nodes {

class RosCallbackThread {
 public:
  // queue: the callback queue it runs (null: the global one).
  explicit RosCallbackThread(const ThreadScheduling& as, ros::CallbackQueue* queue = nullptr);
  // Stops the thread and waits for it (at most one callback and 0.1 s).
  ~RosCallbackThread();
  RosCallbackThread(const RosCallbackThread&) = delete;
  RosCallbackThread& operator=(const RosCallbackThread&) = delete;

 private:
  void run(const ThreadScheduling& as, ros::CallbackQueue* queue);
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace kestrel_nodes
