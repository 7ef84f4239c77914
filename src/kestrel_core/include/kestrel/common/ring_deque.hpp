// A double-ended queue over one ring of storage, for the queues of a 1 kHz
// loop (values in flight on a delayed link, samples waiting to be used):
// std::deque allocates a block and frees one every few elements as they come
// and go, this allocates only when an element is added to a full ring, which
// then doubles. Sized at construction for the most it will hold, it never
// allocates again; sized smaller, it grows to that in its first ticks.
// Unlike RingBuffer (a history that drops its oldest), it never drops: a
// value also goes in anywhere (insert), for queues kept in arrival order.
// Elements are assigned into slots that already exist, so a T that owns
// heap memory (a dynamic Eigen vector) would still allocate on copy.
#pragma once
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace kestrel {

template <typename T>
class RingDeque {
 public:
  explicit RingDeque(size_t capacity = 0) : data_(capacity) {}

  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  size_t capacity() const { return data_.size(); }
  // i = 0 is the front.
  T& operator[](size_t i) { return data_[slot(i)]; }
  const T& operator[](size_t i) const { return data_[slot(i)]; }
  T& front() { return (*this)[0]; }
  const T& front() const { return (*this)[0]; }
  T& back() { return (*this)[size_ - 1]; }
  const T& back() const { return (*this)[size_ - 1]; }

  void push_back(const T& v) { insert(size_, v); }
  // Makes v element i (0 <= i <= size()), moving those from i on back by one.
  void insert(size_t i, const T& v) {
    if (size_ == data_.size()) grow();
    for (size_t j = size_; j > i; --j) data_[slot(j)] = std::move(data_[slot(j - 1)]);
    data_[slot(i)] = v;
    ++size_;
  }
  void pop_front() {
    head_ = slot(1);
    --size_;
  }
  void pop_back() { --size_; }

 private:
  size_t slot(size_t i) const {
    const size_t s = head_ + i;  // head_ < capacity and i <= capacity
    return s >= data_.size() ? s - data_.size() : s;
  }
  void grow() {
    std::vector<T> bigger(std::max<size_t>(4, 2 * data_.size()));
    for (size_t i = 0; i < size_; ++i) bigger[i] = std::move(data_[slot(i)]);
    data_.swap(bigger);
    head_ = 0;
  }

  std::vector<T> data_;
  size_t head_{0};
  size_t size_{0};
};

}  // namespace kestrel
