#include "config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

namespace engine {

ConfigNode ConfigNode::load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "", "cannot open config file");
  std::stringstream ss;
  ss << in.rdbuf();
  return load_string(ss.str(), path);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& name) {
  auto shared = std::make_shared<Shared>();
  shared->file = name;
  try {
    YAML::Node root = YAML::Load(text);
    return ConfigNode(root, "", shared);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1), "",
                      "YAML syntax error: " + e.msg);
  }
}

std::string ConfigNode::where() const {
  const auto m = node_.Mark();
  if (m.line < 0) return shared_ ? shared_->file : "<config>";
  return shared_->file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string ConfigNode::child_path(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

bool ConfigNode::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

ConfigNode ConfigNode::operator[](const std::string& key) const {
  if (!node_.IsMap()) {
    if (!node_.IsDefined() || node_.IsNull()) return ConfigNode(YAML::Node(YAML::NodeType::Undefined), child_path(key), shared_);
    fail("expected a map with key '" + key + "'");
  }
  shared_->read_paths.insert(child_path(key));
  const YAML::Node& cn = node_;
  YAML::Node c = cn[key];
  return ConfigNode(c, child_path(key), shared_);
}

ConfigNode ConfigNode::required(const std::string& key) const {
  auto c = (*this)[key];
  if (!c.valid()) fail("missing required key '" + key + "'");
  return c;
}

std::vector<ConfigNode> ConfigNode::elements() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i)
    out.push_back(ConfigNode(node_[i], path_ + "[" + std::to_string(i) + "]", shared_));
  return out;
}

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

void ConfigNode::mark_all_read() const {
  if (node_.IsMap())
    for (const auto& k : keys()) (*this)[k].mark_all_read();
  else if (node_.IsSequence())
    for (const auto& e : elements()) e.mark_all_read();
}

double ConfigNode::as_double() const {
  if (!node_.IsScalar()) fail("expected a number");
  try {
    const double v = node_.as<double>();
    if (!std::isfinite(v)) fail("expected a finite number, got '" + node_.Scalar() + "'");
    return v;
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + node_.Scalar() + "'");
  }
}

long long ConfigNode::as_int() const {
  if (!node_.IsScalar()) fail("expected an integer");
  try {
    return node_.as<long long>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
}

bool ConfigNode::as_bool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string ConfigNode::as_string() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> ConfigNode::as_double_list() const {
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.as_double());
  return out;
}

void ConfigNode::collect_unused(std::vector<std::pair<std::string, std::string>>& out) const {
  if (node_.IsMap()) {
    for (const auto& kv : node_) {
      const std::string key = kv.first.as<std::string>();
      const std::string p = child_path(key);
      if (!shared_->read_paths.count(p)) {
        const auto m = kv.first.Mark();
        out.emplace_back(shared_->file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1), p);
      } else {
        ConfigNode(kv.second, p, shared_).collect_unused(out);
      }
    }
  } else if (node_.IsSequence()) {
    for (const auto& e : elements()) e.collect_unused(out);
  }
}

std::vector<std::string> ConfigNode::unused_keys() const {
  std::vector<std::pair<std::string, std::string>> u;
  collect_unused(u);
  std::vector<std::string> out;
  for (auto& [w, p] : u) out.push_back(w + ": " + p + ": unknown key");
  return out;
}

void ConfigNode::report_unused() const {
  std::vector<std::pair<std::string, std::string>> u;
  collect_unused(u);
  if (u.empty()) return;
  std::string msg = "unknown key";
  if (u.size() > 1) {
    msg += " (and " + std::to_string(u.size() - 1) + " more:";
    for (std::size_t i = 1; i < u.size(); ++i) msg += " " + u[i].second + " at " + u[i].first + (i + 1 < u.size() ? "," : "");
    msg += ")";
  }
  throw ConfigError(u[0].first, u[0].second, msg);
}

}  // namespace engine
