#include "mocca/common/yaml.hpp"

#include <cmath>
#include <sstream>

#include "mocca/common/error.hpp"

namespace mocca {

YamlNode YamlNode::loadFile(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw InputError(file.string(), "", "no such file");
  }
  try {
    return YamlNode(YAML::LoadFile(file.string()), file.string(), "");
  } catch (const YAML::Exception& e) {
    std::ostringstream msg;
    msg << "malformed YAML at line " << e.mark.line + 1 << ", column " << e.mark.column + 1 << ": "
        << e.msg;
    throw InputError(file.string(), "", msg.str());
  }
}

YamlNode YamlNode::loadString(const std::string& text, const std::string& file) {
  try {
    return YamlNode(YAML::Load(text), file, "");
  } catch (const YAML::Exception& e) {
    throw InputError(file, "", "malformed YAML: " + e.msg);
  }
}

YamlNode::YamlNode(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {}

bool YamlNode::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YamlNode YamlNode::required(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map with key '" + key + "', got " + describeValue());
  YAML::Node child = node_[key];
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  if (!child) throw InputError(file_, child_path, "missing required field");
  return YamlNode(child, file_, child_path);
}

std::optional<YamlNode> YamlNode::optional(const std::string& key) const {
  if (!has(key)) return std::nullopt;
  return required(key);
}

void YamlNode::allowOnly(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("expected a map, got " + describeValue());
  for (const auto& kv : node_) {
    const std::string key = kv.first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok = ok || key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      const std::string child_path = path_.empty() ? key : path_ + "." + key;
      throw InputError(file_, child_path, "unknown key '" + key + "' (allowed: " + list + ")");
    }
  }
}

std::vector<std::string> YamlNode::keys() const {
  if (!node_.IsMap()) fail("expected a map, got " + describeValue());
  std::vector<std::string> out;
  for (const auto& kv : node_) out.push_back(kv.first.as<std::string>());
  return out;
}

std::vector<YamlNode> YamlNode::elements() const {
  if (!node_.IsSequence()) fail("expected a list, got " + describeValue());
  std::vector<YamlNode> out;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

double YamlNode::asDouble() const {
  if (!node_.IsScalar()) fail("expected a number, got " + describeValue());
  const std::string s = node_.Scalar();
  // yaml-cpp accepts .inf/.nan; we accept them and plain inf/-inf too.
  if (s == "inf" || s == ".inf" || s == "+inf") return INFINITY;
  if (s == "-inf" || s == "-.inf") return -INFINITY;
  try {
    std::size_t used = 0;
    const double v = std::stod(s, &used);
    if (used != s.size()) fail("expected a number, got '" + s + "'");
    return v;
  } catch (const std::logic_error&) {
    fail("expected a number, got '" + s + "'");
  }
}

double YamlNode::asPositive() const {
  const double v = asDouble();
  if (!(v > 0.0) || !std::isfinite(v)) fail("must be positive and finite, got " + node_.Scalar());
  return v;
}

double YamlNode::asNonNegative() const {
  const double v = asDouble();
  if (!(v >= 0.0) || !std::isfinite(v)) {
    fail("must be non-negative and finite, got " + node_.Scalar());
  }
  return v;
}

int YamlNode::asInt() const {
  const double v = asDouble();
  if (!std::isfinite(v) || v != std::floor(v) || std::abs(v) > 2e9) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
  return static_cast<int>(v);
}

bool YamlNode::asBool() const {
  if (node_.IsScalar()) {
    const std::string s = node_.Scalar();
    if (s == "true" || s == "True") return true;
    if (s == "false" || s == "False") return false;
  }
  fail("expected true or false, got " + describeValue());
}

std::string YamlNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string, got " + describeValue());
  return node_.Scalar();
}

Eigen::VectorXd YamlNode::asVector(int n) const {
  if (!node_.IsSequence()) fail("expected a list of numbers, got " + describeValue());
  if (n >= 0 && static_cast<int>(node_.size()) != n) {
    fail("expected " + std::to_string(n) + " numbers, got " + std::to_string(node_.size()));
  }
  Eigen::VectorXd out(node_.size());
  const auto items = elements();
  for (std::size_t i = 0; i < items.size(); ++i) out[i] = items[i].asDouble();
  return out;
}

void YamlNode::fail(const std::string& message) const { throw InputError(file_, path_, message); }

std::string YamlNode::describeValue() const {
  if (!node_ || node_.IsNull()) return "nothing";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  if (node_.IsSequence()) return "a list";
  if (node_.IsMap()) return "a map";
  return "an unknown value";
}

}  // namespace mocca
