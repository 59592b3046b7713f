#include "params.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace engine {

std::string format_number(double x) {
  if (x == 0) return "0";  // also folds -0
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", x);
  return buf;
}

std::string format_value(const Value& v) {
  struct V {
    std::string operator()(double d) const { return format_number(d); }
    std::string operator()(long long i) const { return std::to_string(i); }
    std::string operator()(bool b) const { return b ? "true" : "false"; }
    std::string operator()(const std::string& s) const { return s; }
    std::string operator()(const std::vector<double>& l) const {
      std::string s = "[";
      for (std::size_t i = 0; i < l.size(); ++i) s += (i ? " " : "") + format_number(l[i]);
      return s + "]";
    }
  };
  return std::visit(V{}, v);
}

const Value& ParamSet::at(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw std::logic_error("parameter '" + name + "' is not available here (not declared by this node?)");
  return it->second;
}
double ParamSet::number(const std::string& name) const {
  const auto& v = at(name);
  if (auto* d = std::get_if<double>(&v)) return *d;
  if (auto* i = std::get_if<long long>(&v)) return static_cast<double>(*i);
  throw std::logic_error("parameter '" + name + "' is not a number");
}
long long ParamSet::integer(const std::string& name) const {
  const auto& v = at(name);
  if (auto* i = std::get_if<long long>(&v)) return *i;
  throw std::logic_error("parameter '" + name + "' is not an integer");
}
bool ParamSet::boolean(const std::string& name) const {
  const auto& v = at(name);
  if (auto* b = std::get_if<bool>(&v)) return *b;
  throw std::logic_error("parameter '" + name + "' is not a boolean");
}
const std::string& ParamSet::string(const std::string& name) const {
  const auto& v = at(name);
  if (auto* s = std::get_if<std::string>(&v)) return *s;
  throw std::logic_error("parameter '" + name + "' is not a string");
}
const std::vector<double>& ParamSet::list(const std::string& name) const {
  const auto& v = at(name);
  if (auto* l = std::get_if<std::vector<double>>(&v)) return *l;
  throw std::logic_error("parameter '" + name + "' is not a list");
}

ParamSet ParamSet::subset(const std::vector<std::string>& names) const {
  ParamSet out;
  for (const auto& [k, v] : values_)
    for (const auto& n : names)
      if (k == n || (!n.empty() && n.back() == '.' && k.compare(0, n.size(), n) == 0)) {
        out.values_[k] = v;
        break;
      }
  return out;
}

std::string ParamSet::identity() const {
  std::string s;
  for (const auto& [k, v] : values_) s += (s.empty() ? "" : "|") + k + "=" + format_value(v);
  return s;
}

std::string check_value(const Value& v, const ParamSpec& spec) {
  auto range = [&](double x) -> std::string {
    if (spec.min && x < *spec.min) return "must be >= " + format_number(*spec.min) + ", got " + format_number(x);
    if (spec.max && x > *spec.max) return "must be <= " + format_number(*spec.max) + ", got " + format_number(x);
    return "";
  };
  switch (spec.kind) {
    case Kind::number:
      if (auto* d = std::get_if<double>(&v)) return range(*d);
      return "expected a number";
    case Kind::integer:
      if (auto* i = std::get_if<long long>(&v)) return range(static_cast<double>(*i));
      return "expected an integer";
    case Kind::boolean:
      return std::holds_alternative<bool>(v) ? "" : "expected true or false";
    case Kind::string:
      if (auto* s = std::get_if<std::string>(&v)) {
        if (spec.choices.empty()) return "";
        for (const auto& c : spec.choices)
          if (c == *s) return "";
        std::string m = "must be one of";
        for (const auto& c : spec.choices) m += " " + c;
        return m + ", got '" + *s + "'";
      }
      return "expected a string";
    case Kind::number_list:
      if (auto* l = std::get_if<std::vector<double>>(&v)) {
        if (l->empty()) return "expected a non-empty list";
        for (double x : *l)
          if (auto m = range(x); !m.empty()) return m;
        return "";
      }
      return "expected a list of numbers";
  }
  return "";
}

Value read_value(const ConfigNode& n, const ParamSpec& spec) {
  Value v;
  switch (spec.kind) {
    case Kind::number: v = n.as_double(); break;
    case Kind::integer: v = n.as_int(); break;
    case Kind::boolean: v = n.as_bool(); break;
    case Kind::string: v = n.as_string(); break;
    case Kind::number_list: v = n.as_double_list(); break;
  }
  if (auto m = check_value(v, spec); !m.empty()) n.fail(m);
  return v;
}

std::vector<Value> read_sweep(const ConfigNode& n, const ParamSpec& spec) {
  std::vector<Value> out;
  if (n.is_map()) {
    if (n.has("values")) {
      for (const auto& e : n["values"].elements()) out.push_back(read_value(e, spec));
    } else if (n.has("from")) {
      if (spec.kind != Kind::number && spec.kind != Kind::integer) n.fail("a {from, to, steps} range needs a numeric parameter");
      const double a = n.required("from").as_double(), b = n.required("to").as_double();
      const long long steps = n.required("steps").as_int();
      if (steps < 1) n["steps"].fail("steps must be >= 1");
      for (long long i = 0; i < steps; ++i) {
        const double x = steps == 1 ? a : a + (b - a) * static_cast<double>(i) / static_cast<double>(steps - 1);
        Value v = spec.kind == Kind::integer ? Value(static_cast<long long>(std::llround(x))) : Value(x);
        if (auto m = check_value(v, spec); !m.empty()) n.fail(m);
        out.push_back(v);
      }
    } else {
      n.fail("expected a value, a list, {values: [...]} or {from: a, to: b, steps: n}");
    }
    n.report_unused();
  } else if (n.is_list() && spec.kind != Kind::number_list) {
    for (const auto& e : n.elements()) out.push_back(read_value(e, spec));
  } else {
    out.push_back(read_value(n, spec));
  }
  if (out.empty()) n.fail("an empty sweep has no values");
  return out;
}

Value parse_value(const std::string& text, const ParamSpec& spec) {
  auto node = ConfigNode::load_string(text, "--set " + spec.name);
  return read_value(node, spec);
}

}  // namespace engine
