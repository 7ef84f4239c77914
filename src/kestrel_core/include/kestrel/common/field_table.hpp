// A parameter struct's fields, declared once (Crazyflie's parameter tables):
// the key under the struct's own section, the kind, whether a file must give
// it, the limit and the unit the file writes it in. The configuration loader
// reads a section through the table, a scenario override reads through the
// same table, and the struct's validate() checks the limits through it, so
// a field's name, range and error text exist in one place.
//
// Keys are relative to the struct (no file paths here): the loader and the
// ParamCheck prefix put the section path in front.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "kestrel/common/param_check.hpp"

namespace kestrel {

// What a value must satisfy, in the unit the file writes it in.
struct Limit {
  enum class Kind { kFinite, kPositive, kNonNegative, kRange };
  Kind kind{Kind::kFinite};
  double lo{0.0}, hi{0.0};
  bool check(ParamCheck& c, const std::string& name, double v) const;
};
inline Limit finiteOnly() { return {Limit::Kind::kFinite}; }
inline Limit positive() { return {Limit::Kind::kPositive}; }
inline Limit nonNegative() { return {Limit::Kind::kNonNegative}; }
inline Limit between(double lo, double hi) { return {Limit::Kind::kRange, lo, hi}; }

// kRequired: the file must give it. kOptional: the default stands when
// absent. kDerived: never read from a file (filled from other parameters),
// only checked.
enum class Need { kRequired, kOptional, kDerived };

// The unit a file writes a value in: stored = value * mul / div, in that
// order (degrees: v * pi / 180, the rounding the loaders have always had, so
// a loaded value is the same double as before the tables).
struct Unit {
  double mul{1.0};
  double div{1.0};
  double toStored(double v) const { return v * mul / div; }
  double toFile(double s) const { return s * div / mul; }
};
inline constexpr Unit kSi{};
inline constexpr Unit kDegrees{3.14159265358979323846, 180.0};

// How a vector field's components are named in errors: key.x / key.roll ...
enum class Axes { kXyz, kRollPitchYaw };

template <class P>
class FieldTable {
 public:
  enum class Kind { kNumber, kVector, kFlag, kSeed, kChoice, kCount };
  struct Field {
    std::string key{};
    Kind kind{Kind::kNumber};
    Need need{Need::kRequired};
    Limit limit{};
    Unit unit{};  // the file's unit (degrees -> radians)
    Axes axes{Axes::kXyz};
    std::function<double&(P&)> number{};
    std::function<Eigen::Vector3d&(P&)> vector{};
    std::function<bool&(P&)> flag{};
    std::function<uint64_t&(P&)> seed{};
    std::function<int&(P&)> count{};
    // Choices (enums): parse a name into the struct, print the stored one, list them all.
    std::function<bool(P&, const std::string&)> parse{};
    std::function<std::string(const P&)> print{};
    std::string choices{};
  };

  template <class M>
  static std::function<M&(P&)> member(M P::*m) {
    return [m](P& p) -> M& { return p.*m; };
  }

  FieldTable& number(const std::string& key, double P::*m, Limit limit, Need need = Need::kRequired, Unit unit = kSi) {
    return number(key, member(m), limit, need, unit);
  }
  FieldTable& number(const std::string& key, std::function<double&(P&)> get, Limit limit, Need need = Need::kRequired,
                     Unit unit = kSi) {
    Field f{key, Kind::kNumber, need, limit, unit};
    f.number = std::move(get);
    fields_.push_back(std::move(f));
    return *this;
  }
  FieldTable& vector(const std::string& key, Eigen::Vector3d P::*m, Limit limit, Need need = Need::kRequired,
                     Axes axes = Axes::kXyz) {
    return vector(key, member(m), limit, need, axes);
  }
  FieldTable& vector(const std::string& key, std::function<Eigen::Vector3d&(P&)> get, Limit limit,
                     Need need = Need::kRequired, Axes axes = Axes::kXyz) {
    Field f{key, Kind::kVector, need, limit};
    f.axes = axes;
    f.vector = std::move(get);
    fields_.push_back(std::move(f));
    return *this;
  }
  FieldTable& flag(const std::string& key, bool P::*m, Need need = Need::kOptional) {
    return flag(key, member(m), need);
  }
  FieldTable& flag(const std::string& key, std::function<bool&(P&)> get, Need need = Need::kOptional) {
    Field f{key, Kind::kFlag, need};
    f.flag = std::move(get);
    fields_.push_back(std::move(f));
    return *this;
  }
  FieldTable& seed(const std::string& key, uint64_t P::*m, Need need = Need::kOptional) {
    return seed(key, member(m), need);
  }
  FieldTable& seed(const std::string& key, std::function<uint64_t&(P&)> get, Need need = Need::kOptional) {
    Field f{key, Kind::kSeed, need};
    f.seed = std::move(get);
    fields_.push_back(std::move(f));
    return *this;
  }
  // A whole number (a file's 16.0 is accepted, 16.5 refused).
  FieldTable& count(const std::string& key, int P::*m, Limit limit, Need need = Need::kOptional) {
    Field f{key, Kind::kCount, need, limit};
    f.count = member(m);
    fields_.push_back(std::move(f));
    return *this;
  }
  // An enum member with its EnumNames table.
  template <class E, class Names>
  FieldTable& choice(const std::string& key, E P::*m, const Names& names, Need need = Need::kRequired) {
    return choice<E>(key, member(m), names, need);
  }
  template <class E, class Names>
  FieldTable& choice(const std::string& key, std::function<E&(P&)> get, const Names& names, Need need = Need::kRequired) {
    Field f{key, Kind::kChoice, need};
    f.parse = [get, &names](P& p, const std::string& s) { return names.parse(s, get(p)); };
    f.print = [get, &names](const P& p) { return std::string(names.toString(get(const_cast<P&>(p)))); };
    f.choices = names.list();
    fields_.push_back(std::move(f));
    return *this;
  }
  // Every field of a nested struct, its keys prefixed (e.g. "disturbance_").
  template <class S>
  FieldTable& nest(const std::string& prefix, S P::*m, const FieldTable<S>& sub) {
    return nest(prefix, std::function<S&(P&)>([m](P& p) -> S& { return p.*m; }), sub);
  }
  template <class S>
  FieldTable& nest(const std::string& prefix, std::function<S&(P&)> part, const FieldTable<S>& sub) {
    for (const auto& s : sub.fields()) {
      Field f{prefix + s.key, static_cast<Kind>(static_cast<int>(s.kind)), s.need, s.limit, s.unit, s.axes};
      if (s.number) f.number = [part, g = s.number](P& p) -> double& { return g(part(p)); };
      if (s.vector) f.vector = [part, g = s.vector](P& p) -> Eigen::Vector3d& { return g(part(p)); };
      if (s.flag) f.flag = [part, g = s.flag](P& p) -> bool& { return g(part(p)); };
      if (s.seed) f.seed = [part, g = s.seed](P& p) -> uint64_t& { return g(part(p)); };
      if (s.count) f.count = [part, g = s.count](P& p) -> int& { return g(part(p)); };
      if (s.parse) f.parse = [part, g = s.parse](P& p, const std::string& v) { return g(part(p), v); };
      if (s.print) f.print = [part, g = s.print](const P& p) { return g(part(const_cast<P&>(p))); };
      f.choices = s.choices;
      fields_.push_back(std::move(f));
    }
    return *this;
  }

  // The fields with these keys only (a section that takes part of a struct).
  FieldTable subset(const std::vector<std::string>& keys) const {
    FieldTable t;
    for (const Field& f : fields_)
      for (const std::string& k : keys)
        if (f.key == k) t.fields_.push_back(f);
    return t;
  }
  const std::vector<Field>& fields() const { return fields_; }
  const Field* find(const std::string& key) const {
    for (const Field& f : fields_)
      if (f.key == key) return &f;
    return nullptr;
  }
  std::string keys() const {
    std::string out;
    for (const Field& f : fields_)
      if (f.need != Need::kDerived) out += (out.empty() ? "" : ", ") + f.key;
    return out;
  }

  // Every field's limit, named by its key (vectors per axis: key.x, key.y, key.z).
  void check(const P& p, ParamCheck& c) const {
    P& q = const_cast<P&>(p);  // accessors are shared with the loader; nothing is written here
    static const char* kXyz[3] = {"x", "y", "z"};
    static const char* kRpy[3] = {"roll", "pitch", "yaw"};
    for (const Field& f : fields_) {
      if (f.kind == Kind::kNumber) f.limit.check(c, f.key, f.unit.toFile(f.number(q)));
      if (f.kind == Kind::kCount) f.limit.check(c, f.key, static_cast<double>(f.count(q)));
      if (f.kind == Kind::kVector)
        for (int i = 0; i < 3; ++i)
          f.limit.check(c, f.key + "." + (f.axes == Axes::kXyz ? kXyz : kRpy)[i], f.unit.toFile(f.vector(q)[i]));
    }
  }

 private:
  std::vector<Field> fields_;
};

inline bool Limit::check(ParamCheck& c, const std::string& name, double v) const {
  switch (kind) {
    case Kind::kFinite: return c.finite(name, v);
    case Kind::kPositive: return c.positive(name, v);
    case Kind::kNonNegative: return c.nonNegative(name, v);
    case Kind::kRange: return c.inRange(name, v, lo, hi);
  }
  return false;
}

}  // namespace kestrel
