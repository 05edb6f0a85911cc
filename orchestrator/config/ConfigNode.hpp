#pragma once
// A YAML reader that knows where it is: every value is read through a ConfigNode that
// carries its key path, so every error names the file, line, key path, the value found
// and what was expected (style.md lesson 2). Errors are collected, not thrown one by one,
// so a user sees all of them at once; unknown keys are errors too.
#include <yaml-cpp/yaml.h>

#include <array>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "cfddem/models/Range.hpp"

namespace cfddem::orch {

/// All problems found in a config file, one per line.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::vector<std::string>& problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

struct ConfigContext {
  std::string file;
  /// A case over a base (`base:` key, CaseOverrides.hpp): the file that sets each dotted key
  /// path, so that a problem names the file its line is in; empty: every key is `file`'s.
  std::map<std::string, std::string> origin;
  /// The file of the key path `path` (the longest of `origin` it lies under, else `file`).
  std::string fileFor(const std::string& path) const;
  std::vector<std::string> problems;
  /// Accepted but probably not meant (the run starts; check and run print them).
  std::vector<std::string> warnings;
};

class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string path, std::shared_ptr<ConfigContext> ctx);
  ~ConfigNode();
  ConfigNode(ConfigNode&& other) noexcept;
  ConfigNode(const ConfigNode&) = delete;
  ConfigNode& operator=(const ConfigNode&) = delete;
  ConfigNode& operator=(ConfigNode&&) = delete;

  const std::string& path() const { return path_; }
  bool has(const std::string& key) const;
  /// The keys of this mapping as written (empty when it is not a mapping).
  std::vector<std::string> keys() const;
  /// Accepts `key` as known without reading it (free-form sub-trees, e.g. sweep overrides).
  void markUsed(const std::string& key) { used_.insert(key); }

  double number(const std::string& key, Range r = {});
  double number(const std::string& key, double fallback, Range r);
  int64_t integer(const std::string& key, int64_t lo, int64_t hi);
  int64_t integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::vector<std::string>& allowed);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::array<double, 3> vec3(const std::string& key, Range r = {});
  std::array<double, 3> vec3(const std::string& key, std::array<double, 3> fallback, Range r);
  std::vector<double> numbers(const std::string& key, Range r = {});
  std::vector<std::string> texts(const std::string& key);

  /// Required mapping child.
  ConfigNode child(const std::string& key);
  /// Optional mapping child (an empty node when absent, so defaults apply).
  ConfigNode childOrEmpty(const std::string& key);
  /// Required sequence of mappings.
  std::vector<ConfigNode> list(const std::string& key);

  /// Reports a problem at this node's key `key` (or at the node itself when empty).
  void problem(const std::string& key, const std::string& message) const;
  /// Reports a warning at this node's key `key`, in the same form as a problem.
  void warning(const std::string& key, const std::string& message) const;
  /// The value at `key` is the scalar `value` (e.g. a keyword beside a number).
  bool isWord(const std::string& key, const std::string& value) const;
  /// Reports every key of this mapping that nobody read. Called by the destructor too.
  void finish();

  ConfigContext& context() const { return *ctx_; }

 private:
  YAML::Node lookup(const std::string& key, bool required);
  std::string where(const YAML::Node& n) const;
  /// "FILE:LINE:COL: PATH" for node n at key path `path` (FILE by ConfigContext::fileFor).
  std::string located(const YAML::Node& n, const std::string& path) const;
  std::string whereIn(const YAML::Node& n, const std::string& file) const;
  std::string keyPath(const std::string& key) const;
  std::optional<double> parseNumber(const YAML::Node& n) const;

  YAML::Node node_;
  std::string path_;
  std::shared_ptr<ConfigContext> ctx_;
  std::set<std::string> used_;
  bool finished_ = false;
};

/// The largest configuration or sweep file accepted (README, "Limits"): the shipped ones
/// are under 5 KB; a parser given gigabytes (or /dev/zero) would take that much memory
/// and minutes before it could say anything.
inline constexpr size_t kMaxConfigBytes = 1024 * 1024;

/// Reads a configuration or sweep file: a regular file of at most kMaxConfigBytes, checked
/// before a byte is parsed (and while reading, should it grow); ConfigError naming the file
/// and what was expected otherwise.
std::string readConfigFile(const std::string& file);

/// Parses a YAML file (readConfigFile); syntax errors and duplicate keys become
/// ConfigError naming file and line.
YAML::Node loadYamlFile(const std::string& file);

/// Parses YAML text (`file` names it in messages); syntax errors become ConfigError.
/// Keys given twice in one mapping are refused too (see duplicateKeys), and so are a text
/// longer than kMaxConfigBytes, a control character (a NUL byte included) and a second
/// document (YAML::Load would drop it silently), each naming line and column.
YAML::Node loadYamlText(const std::string& yamlText, const std::string& file);

/// Every key given twice in one mapping of the first document, one message each naming
/// the key path and both places (file:line:col). yaml-cpp keeps the first of two equal
/// keys and drops the other silently, so this is a pre-pass over the parser's events
/// (aliases are not expanded there: linear in the text, whatever the anchors).
std::vector<std::string> duplicateKeys(const std::string& yamlText, const std::string& file);

}  // namespace cfddem::orch
