// Fixed-capacity FIFO over storage allocated once: for histories kept in a
// 1 kHz loop, where std::deque would allocate and free a block as elements
// come and go (one per element for elements of a few hundred bytes).
#pragma once
#include <cstddef>
#include <vector>

namespace kestrel {

template <typename T>
class RingBuffer {
 public:
  explicit RingBuffer(size_t capacity) : data_(capacity) {}

  size_t size() const { return size_; }
  size_t capacity() const { return data_.size(); }
  bool empty() const { return size_ == 0; }
  // i = 0 is the oldest.
  const T& operator[](size_t i) const { return data_[(head_ + i) % data_.size()]; }
  const T& front() const { return (*this)[0]; }
  // Appends, dropping the oldest when full (capacity 0: keeps nothing).
  void push_back(const T& v) {
    if (data_.empty()) return;
    if (size_ == data_.size()) pop_front();
    data_[(head_ + size_) % data_.size()] = v;
    ++size_;
  }
  void pop_front() {
    head_ = (head_ + 1) % data_.size();
    --size_;
  }
  // Keeps the oldest n elements.
  void truncate(size_t n) {
    if (n < size_) size_ = n;
  }

 private:
  std::vector<T> data_;
  size_t head_{0};
  size_t size_{0};
};

}  // namespace kestrel
