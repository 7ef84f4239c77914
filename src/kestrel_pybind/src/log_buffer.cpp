#include "log_buffer.hpp"

#include <algorithm>
#include <cstring>

namespace kestrel_pybind {

LogBuffer::LogBuffer(size_t columns, size_t reserve_rows)
    : columns_(columns), data_(std::make_shared<std::vector<double>>(std::max<size_t>(reserve_rows, 1) * columns)) {}

double* LogBuffer::append() {
  if ((rows_ + 1) * columns_ > data_->size()) {
    auto bigger = std::make_shared<std::vector<double>>(2 * data_->size());
    std::memcpy(bigger->data(), data_->data(), rows_ * columns_ * sizeof(double));
    data_ = std::move(bigger);  // views of the old storage keep it alive
  }
  return data_->data() + rows_++ * columns_;
}

}  // namespace kestrel_pybind
