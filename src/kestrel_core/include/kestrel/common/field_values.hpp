// A parameter struct's fields as flat named values, through its FieldTable
// (field_table.hpp): what live tuning (the nodes' dynamic_reconfigure
// servers) reads and writes. Names are the table's keys; a vector field is
// three values, key_x / key_y / key_z (or key_roll / key_pitch / key_yaw, by
// the table's axes); numbers are in the file's unit (degrees for _deg keys),
// so a value means what it means in the YAML. Nothing here checks a limit:
// writing values into a copy and then calling the struct's validate() is
// the one check, the same as a YAML file's.
#pragma once
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "kestrel/common/field_table.hpp"

namespace kestrel {

struct FieldValue {
  enum class Kind { kNumber, kFlag, kText };
  std::string name;
  Kind kind{Kind::kNumber};
  double number{0.0};
  bool flag{false};
  std::string text;  // a choice's name
  static FieldValue ofNumber(std::string n, double v) { return {std::move(n), Kind::kNumber, v, false, {}}; }
  static FieldValue ofFlag(std::string n, bool v) { return {std::move(n), Kind::kFlag, 0.0, v, {}}; }
  static FieldValue ofText(std::string n, std::string v) { return {std::move(n), Kind::kText, 0.0, false, std::move(v)}; }
};

namespace field_values_detail {
inline const char* axisName(Axes axes, int i) {
  static const char* kXyz[3] = {"x", "y", "z"};
  static const char* kRpy[3] = {"roll", "pitch", "yaw"};
  return (axes == Axes::kXyz ? kXyz : kRpy)[i];
}
inline std::string show(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}
}  // namespace field_values_detail

// Every number, vector component, flag and choice of the table (seeds and
// whole numbers are not tunable and are left out), in table order.
template <class P>
std::vector<FieldValue> fieldValues(const FieldTable<P>& table, const P& p) {
  using F = typename FieldTable<P>::Field;
  using K = typename FieldTable<P>::Kind;
  P& q = const_cast<P&>(p);  // the accessors are the loader's; nothing is written here
  std::vector<FieldValue> out;
  for (const F& f : table.fields()) {
    if (f.kind == K::kNumber) out.push_back(FieldValue::ofNumber(f.key, f.unit.toFile(f.number(q))));
    if (f.kind == K::kVector)
      for (int i = 0; i < 3; ++i)
        out.push_back(FieldValue::ofNumber(f.key + "_" + field_values_detail::axisName(f.axes, i), f.unit.toFile(f.vector(q)[i])));
    if (f.kind == K::kFlag) out.push_back(FieldValue::ofFlag(f.key, f.flag(q)));
    if (f.kind == K::kChoice) out.push_back(FieldValue::ofText(f.key, f.print(p)));
  }
  return out;
}

// The lower and upper limit of a value named as fieldValues() names it, in
// the file's unit (a positive limit: lo 0, excluded; finite: +-inf).
template <class P>
bool fieldLimits(const FieldTable<P>& table, const std::string& name, double& lo, double& hi) {
  for (const auto& f : table.fields()) {
    bool match = f.key == name && f.kind == FieldTable<P>::Kind::kNumber;
    if (f.kind == FieldTable<P>::Kind::kVector)
      for (int i = 0; i < 3; ++i) match = match || name == f.key + "_" + field_values_detail::axisName(f.axes, i);
    if (!match) continue;
    lo = -INFINITY;
    hi = INFINITY;
    if (f.limit.kind == Limit::Kind::kRange) lo = f.limit.lo, hi = f.limit.hi;
    if (f.limit.kind == Limit::Kind::kPositive || f.limit.kind == Limit::Kind::kNonNegative) lo = 0.0;
    return true;
  }
  return false;
}

// Writes the values into p (a copy the caller validates afterwards). A name
// the table does not know, a value of the wrong kind, or a choice that is
// not one of its names is an error in `check` (naming the value and what
// was expected) and leaves that field as it was.
template <class P>
void setFieldValues(const FieldTable<P>& table, const std::vector<FieldValue>& values, P& p, ParamCheck& check) {
  using K = typename FieldTable<P>::Kind;
  for (const FieldValue& v : values) {
    bool found = false;
    for (const auto& f : table.fields()) {
      if (f.kind == K::kVector) {
        for (int i = 0; i < 3 && !found; ++i) {
          if (v.name != f.key + "_" + field_values_detail::axisName(f.axes, i)) continue;
          found = true;
          if (v.kind != FieldValue::Kind::kNumber) check.fail(v.name, "must be a number");
          else f.vector(p)[i] = f.unit.toStored(v.number);
        }
      } else if (f.key == v.name && (f.kind == K::kNumber || f.kind == K::kFlag || f.kind == K::kChoice)) {
        found = true;
        if (f.kind == K::kNumber) {
          if (v.kind != FieldValue::Kind::kNumber) check.fail(v.name, "must be a number");
          else f.number(p) = f.unit.toStored(v.number);
        } else if (f.kind == K::kFlag) {
          if (v.kind != FieldValue::Kind::kFlag) check.fail(v.name, "must be true or false");
          else f.flag(p) = v.flag;
        } else if (v.kind != FieldValue::Kind::kText || !f.parse(p, v.text)) {
          check.fail(v.name, "'" + v.text + "' is not one of " + f.choices);
        }
      }
      if (found) break;
    }
    if (!found) check.fail(v.name, "is not a tunable field (expected one of " + table.keys() + ")");
  }
}

// The copy of `current` a tuning request makes: its values written through
// the table, then the struct's own checks (validate: the YAML's, with any
// derivation it needs). False, with every error in `check` (each naming the
// field and its limit), when anything is refused; `out` is then not to be used.
template <class P, class Validate>
bool tunedCopy(const FieldTable<P>& table, const P& current, const std::vector<FieldValue>& values, Validate&& validate,
               P& out, ParamCheck& check) {
  out = current;
  setFieldValues(table, values, out, check);
  if (check.ok()) validate(out, check);
  return check.ok();
}

// "key old -> new, ..." for every value that differs between a and b
// (empty: none). A NaN compares as a change.
template <class P>
std::string describeChanges(const FieldTable<P>& table, const P& a, const P& b) {
  const std::vector<FieldValue> va = fieldValues(table, a), vb = fieldValues(table, b);
  std::string out;
  for (size_t i = 0; i < va.size() && i < vb.size(); ++i) {
    const FieldValue &x = va[i], &y = vb[i];
    std::string from, to;
    if (x.kind == FieldValue::Kind::kNumber && !(x.number == y.number)) {
      from = field_values_detail::show(x.number);
      to = field_values_detail::show(y.number);
    } else if (x.kind == FieldValue::Kind::kFlag && x.flag != y.flag) {
      from = x.flag ? "true" : "false";
      to = y.flag ? "true" : "false";
    } else if (x.kind == FieldValue::Kind::kText && x.text != y.text) {
      from = x.text;
      to = y.text;
    } else {
      continue;
    }
    out += (out.empty() ? "" : ", ") + x.name + " " + from + " -> " + to;
  }
  return out;
}

}  // namespace kestrel
