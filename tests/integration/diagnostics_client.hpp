// The nodes' /diagnostics as a test reads them (timing_output.hpp publishes
// every counter of each node's timing report at 1 Hz, hardware_id = node).
#pragma once
#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/ros.h>

#include <cstdint>
#include <cstdlib>
#include <map>
#include <mutex>
#include <string>

// The latest diagnostics of each node: counter name -> value (the whole
// numbers), every value as text, and the level.
class Diagnostics {
 public:
  explicit Diagnostics(ros::NodeHandle& nh) : sub_(nh.subscribe("/diagnostics", 100, &Diagnostics::on, this)) {}
  ~Diagnostics() { sub_.shutdown(); }
  int64_t value(const std::string& node, const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    auto n = latest_.find(node);
    if (n == latest_.end()) return -1;
    auto k = n->second.find(key);
    return k == n->second.end() ? 0 : k->second;
  }
  // The value as published ("" when absent).
  std::string text(const std::string& node, const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    auto n = text_.find(node);
    if (n == text_.end()) return "";
    auto k = n->second.find(key);
    return k == n->second.end() ? "" : k->second;
  }
  // The latest level (diagnostic_msgs::DiagnosticStatus::OK, WARN, ERROR), -1 before any.
  int level(const std::string& node) {
    std::lock_guard<std::mutex> l(m_);
    auto n = level_.find(node);
    return n == level_.end() ? -1 : n->second;
  }
  int64_t updates(const std::string& node) {
    std::lock_guard<std::mutex> l(m_);
    return count_[node];
  }

 private:
  void on(const diagnostic_msgs::DiagnosticArray& a) {
    std::lock_guard<std::mutex> l(m_);
    for (const auto& st : a.status) {
      auto& kv = latest_[st.hardware_id];
      auto& text = text_[st.hardware_id];
      level_[st.hardware_id] = st.level;
      for (const auto& v : st.values) {
        text[v.key] = v.value;
        char* end = nullptr;
        const long long x = std::strtoll(v.value.c_str(), &end, 10);
        if (end && *end == '\0') kv[v.key] = x;
      }
      ++count_[st.hardware_id];
    }
  }
  ros::Subscriber sub_;
  std::mutex m_;
  std::map<std::string, std::map<std::string, int64_t>> latest_;
  std::map<std::string, int64_t> count_;
  std::map<std::string, std::map<std::string, std::string>> text_;
  std::map<std::string, int> level_;
};

