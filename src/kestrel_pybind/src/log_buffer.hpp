// Rows of doubles appended tick by tick in C++, read from Python as a numpy
// array without a copy: the array is a view of the buffer, and a view keeps
// the storage it was made from alive. When the buffer is full it moves to a
// new one twice the size (the old views stay valid: snapshots of the rows
// they saw), so appending never touches memory a view can see.
#pragma once
#include <cstddef>
#include <memory>
#include <vector>

namespace kestrel_pybind {

class LogBuffer {
 public:
  explicit LogBuffer(size_t columns, size_t reserve_rows = 1024);

  // Room for the next row (columns() values), written by the caller.
  double* append();
  size_t rows() const { return rows_; }
  size_t columns() const { return columns_; }
  // The storage and the first value; valid while the shared pointer is held.
  std::shared_ptr<std::vector<double>> storage() const { return data_; }

 private:
  size_t columns_;
  size_t rows_{0};
  std::shared_ptr<std::vector<double>> data_;
};

}  // namespace kestrel_pybind
