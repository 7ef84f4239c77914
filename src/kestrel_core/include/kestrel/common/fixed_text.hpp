// Text held in place, at most N - 1 characters (longer text is cut there):
// a message made inside a 1 kHz loop (a supervisor command's result, issued
// by a mission step mid-flight) without allocating, where a std::string
// longer than its short-string buffer (15 characters) would. It converts to
// std::string wherever one is wanted, which allocates there.
#pragma once
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <ostream>
#include <string>

namespace kestrel {

template <size_t N>
class FixedText {
  static_assert(N > 1, "room for at least one character");

 public:
  FixedText() = default;
  // Implicit, as std::string is from either.
  FixedText(const char* s) { assign(s); }
  FixedText(const std::string& s) { assign(s.c_str()); }

  // printf-style (std::snprintf: a %g is what an ostream prints, a %f what
  // std::to_string gives).
  template <typename... Args>
  static FixedText format(const char* fmt, Args... args) {
    FixedText t;
    const int n = std::snprintf(t.text_, N, fmt, args...);
    t.size_ = n < 0 ? 0 : (static_cast<size_t>(n) < N ? static_cast<size_t>(n) : N - 1);
    t.text_[t.size_] = '\0';
    return t;
  }

  const char* c_str() const { return text_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  std::string str() const { return std::string(text_, size_); }
  operator std::string() const { return str(); }  // implicit: a std::string takes it as it is
  bool operator==(const char* s) const { return std::strcmp(text_, s) == 0; }
  bool operator!=(const char* s) const { return !(*this == s); }

 private:
  void assign(const char* s) {
    size_ = std::strlen(s);
    if (size_ > N - 1) size_ = N - 1;
    std::memcpy(text_, s, size_);
    text_[size_] = '\0';
  }

  char text_[N] = {'\0'};
  size_t size_{0};
};

template <size_t N>
std::ostream& operator<<(std::ostream& o, const FixedText<N>& t) {
  return o << t.c_str();
}

}  // namespace kestrel
