#pragma once
// Strict YAML intake (STYLE habit 2, after pbrt's ReportUnused): every key a reader consumes is marked,
// and after intake any key nobody read is an error carrying its file:line:column and key path.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace engine {

// A user error in a config, with its location. what() reads "file:line:col: key.path: message".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(const std::string& where, const std::string& path, const std::string& msg)
      : std::runtime_error(where + ": " + (path.empty() ? "" : path + ": ") + msg) {}
};

// A view on one YAML node that remembers which map keys were read. Copies share the bookkeeping.
class ConfigNode {
 public:
  ConfigNode() = default;
  // Parses a file; throws ConfigError on a syntax error (with its position) or a missing file.
  static ConfigNode load_file(const std::string& path);
  static ConfigNode load_string(const std::string& text, const std::string& name = "<string>");

  bool valid() const { return node_.IsDefined() && !node_.IsNull(); }
  bool is_map() const { return node_.IsMap(); }
  bool is_list() const { return node_.IsSequence(); }
  bool is_scalar() const { return node_.IsScalar(); }
  const std::string& path() const { return path_; }
  // "file:line:col" of this node (1-based).
  std::string where() const;
  [[noreturn]] void fail(const std::string& msg) const { throw ConfigError(where(), path_, msg); }

  bool has(const std::string& key) const;
  // The child at key, marked as read. Missing → an invalid node (check valid()).
  ConfigNode operator[](const std::string& key) const;
  // The child at key; a ConfigError naming the parent when it is missing.
  ConfigNode required(const std::string& key) const;
  // Elements of a list (each with path "parent[i]").
  std::vector<ConfigNode> elements() const;
  // Keys of a map in file order (not marked as read).
  std::vector<std::string> keys() const;
  // Marks every key of this map (and below) as read, for nodes that are consumed wholesale.
  void mark_all_read() const;

  // Typed scalar reads; a ConfigError with the location when the value has the wrong type.
  double as_double() const;
  long long as_int() const;
  bool as_bool() const;
  std::string as_string() const;
  std::vector<double> as_double_list() const;

  template <class T>
  T get(const std::string& key, T fallback) const;

  // Every map key under this node that was never read, as ConfigErrors' messages in file order.
  std::vector<std::string> unused_keys() const;
  // Throws a ConfigError listing all unread keys (the first one's location leads).
  void report_unused() const;

  const YAML::Node& yaml() const { return node_; }

 private:
  struct Shared {
    std::string file;
    std::set<std::string> read_paths;
  };
  ConfigNode(YAML::Node n, std::string path, std::shared_ptr<Shared> s)
      : node_(std::move(n)), path_(std::move(path)), shared_(std::move(s)) {}
  std::string child_path(const std::string& key) const;
  void collect_unused(std::vector<std::pair<std::string, std::string>>& out) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<Shared> shared_;
};

template <>
inline double ConfigNode::get<double>(const std::string& key, double fallback) const {
  auto c = (*this)[key];
  return c.valid() ? c.as_double() : fallback;
}
template <>
inline long long ConfigNode::get<long long>(const std::string& key, long long fallback) const {
  auto c = (*this)[key];
  return c.valid() ? c.as_int() : fallback;
}
template <>
inline int ConfigNode::get<int>(const std::string& key, int fallback) const {
  auto c = (*this)[key];
  return c.valid() ? static_cast<int>(c.as_int()) : fallback;
}
template <>
inline bool ConfigNode::get<bool>(const std::string& key, bool fallback) const {
  auto c = (*this)[key];
  return c.valid() ? c.as_bool() : fallback;
}
template <>
inline std::string ConfigNode::get<std::string>(const std::string& key, std::string fallback) const {
  auto c = (*this)[key];
  return c.valid() ? c.as_string() : fallback;
}

}  // namespace engine
