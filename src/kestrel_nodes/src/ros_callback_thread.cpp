#include "kestrel_nodes/ros_callback_thread.hpp"

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <signal.h>

#include <cerrno>
#include <chrono>
#include <system_error>

namespace kestrel_nodes {

RosCallbackThread::RosCallbackThread(const ThreadScheduling& as, ros::CallbackQueue* queue)
    : thread_([this, as, queue] { run(as, queue ? queue : ros::getGlobalCallbackQueue()); }) {}

RosCallbackThread::~RosCallbackThread() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void RosCallbackThread::run(const ThreadScheduling& as, ros::CallbackQueue* queue) {
  // Signals (SIGINT: roscpp's shutdown request) go to the other threads, as with AsyncSpinner.
  sigset_t all;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, nullptr);
  if (!as.applyToCallingThread())
    ROS_WARN("ROS callback thread: cannot take roscpp's scheduling (%s); it runs as the loop thread",
             std::generic_category().message(errno).c_str());
  while (!stop_ && ros::ok()) {
    if (queue->isEnabled()) queue->callAvailable(ros::WallDuration(0.1));
    else std::this_thread::sleep_for(std::chrono::milliseconds(10));  // ros::shutdown() under way
  }
}

}  // namespace kestrel_nodes
