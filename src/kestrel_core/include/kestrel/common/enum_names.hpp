// One name table per enum: parsing a configured name, printing a value, and
// the "one of a, b or c" list an error quotes all come from it, so a new
// value is one line and the three can never disagree.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <utility>

namespace kestrel {

template <class E, size_t N>
class EnumNames {
 public:
  constexpr explicit EnumNames(std::array<std::pair<E, const char*>, N> names) : names_(names) {}

  const char* toString(E e) const {
    for (const auto& [value, name] : names_)
      if (value == e) return name;
    return "?";
  }
  bool parse(const std::string& s, E& out) const {
    for (const auto& [value, name] : names_)
      if (s == name) {
        out = value;
        return true;
      }
    return false;
  }
  // "a, b or c"
  std::string list() const {
    std::string out;
    for (size_t i = 0; i < N; ++i) out += (i == 0 ? "" : (i + 1 == N ? " or " : ", ")) + std::string(names_[i].second);
    return out;
  }
  const std::array<std::pair<E, const char*>, N>& entries() const { return names_; }

 private:
  std::array<std::pair<E, const char*>, N> names_;
};

}  // namespace kestrel
