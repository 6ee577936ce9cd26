#pragma once
// Strict YAML reading for mocca's file formats: every accessor knows the file and the key path it
// reads, so that any error names file, field and value; unknown keys are errors.

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <filesystem>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

namespace mocca {

class YamlNode {
 public:
  /// Parses a file. @throws InputError if it is missing or malformed (with line and column).
  static YamlNode loadFile(const std::filesystem::path& file);
  /// Parses a string (for tests); `file` is the name used in error messages.
  static YamlNode loadString(const std::string& text, const std::string& file);

  /// `node` is a handle into its document (yaml-cpp nodes share it; YAML::Node has no move).
  YamlNode(const YAML::Node& node, std::string file, std::string path);

  const std::string& file() const { return file_; }
  /// The key path of this node, e.g. "feet[1].half_extents".
  const std::string& path() const { return path_; }
  const YAML::Node& raw() const { return node_; }

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool has(const std::string& key) const;

  /// The value under `key`; @throws InputError if absent or this is not a map.
  YamlNode required(const std::string& key) const;
  std::optional<YamlNode> optional(const std::string& key) const;
  /// @throws InputError naming the first key not in `allowed` (and listing the allowed ones).
  void allowOnly(std::initializer_list<const char*> allowed) const;
  /// The keys of a map, in file order.
  std::vector<std::string> keys() const;
  /// The elements of a sequence; @throws InputError if this is not a sequence.
  std::vector<YamlNode> elements() const;

  double asDouble() const;
  /// A finite number > 0 (≥ 0); @throws InputError naming the value otherwise.
  double asPositive() const;
  double asNonNegative() const;
  int asInt() const;
  bool asBool() const;
  std::string asString() const;
  /// A sequence of exactly `n` numbers (n < 0: any length).
  Eigen::VectorXd asVector(int n = -1) const;

  /// @throws InputError "file: path: message".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::string describeValue() const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace mocca
