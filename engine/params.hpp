#pragma once
// Typed parameters declared by pipelines and attacks, read strictly from the config, swept as lists or ranges.
#include "config.hpp"

#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace engine {

enum class Kind { number, integer, boolean, string, number_list };
using Value = std::variant<double, long long, bool, std::string, std::vector<double>>;

// Canonical text of a value: numbers with up to 10 significant digits ("0.25", "130"), lists "[a b c]".
// Used in identities, seeds and CSV cells, so it must not depend on locale or platform.
std::string format_value(const Value& v);
std::string format_number(double x);  // "%.10g"

// One declared parameter: name (dotted, e.g. "umbilics.match"), type, default, and what it means.
struct ParamSpec {
  std::string name;
  Kind kind = Kind::number;
  Value fallback = 0.0;
  std::string doc;                     // meaning and unit, shown by `umbibatch validate --params`
  std::optional<double> min, max;      // inclusive bounds for numbers / integers / list elements
  std::vector<std::string> choices;    // allowed strings (empty = any)
};

// A set of named values. Ordered, so iteration (and every identity built from it) is deterministic.
class ParamSet {
 public:
  void set(const std::string& name, Value v) { values_[name] = std::move(v); }
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const Value& at(const std::string& name) const;
  double number(const std::string& name) const;      // number or integer
  long long integer(const std::string& name) const;
  bool boolean(const std::string& name) const;
  const std::string& string(const std::string& name) const;
  const std::vector<double>& list(const std::string& name) const;
  const std::map<std::string, Value>& values() const { return values_; }
  // Only the entries whose name equals one of `names` or starts with "<name>." for a name ending in '.'.
  ParamSet subset(const std::vector<std::string>& names) const;
  // "a=1|b=x" in name order.
  std::string identity() const;

 private:
  std::map<std::string, Value> values_;
};

// Reads one value of the spec's kind from a node, with type and range checks (ConfigError on failure).
Value read_value(const ConfigNode& n, const ParamSpec& spec);
// Reads a value or a sweep: a scalar; a list (for scalar kinds: the sweep values); {values: [...]};
// or {from: a, to: b, steps: n} (n evenly spaced values, both ends included; integers rounded).
std::vector<Value> read_sweep(const ConfigNode& n, const ParamSpec& spec);
// Validates a value against its spec (type, range, choices); returns an error message or "".
std::string check_value(const Value& v, const ParamSpec& spec);
// Parses "text" as a value of the spec's kind (for --set key=value); throws std::invalid_argument.
Value parse_value(const std::string& text, const ParamSpec& spec);

}  // namespace engine
