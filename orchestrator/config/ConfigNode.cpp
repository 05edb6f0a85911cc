#include "ConfigNode.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

#include "cfddem/common/Strings.hpp"

namespace cfddem::orch {
namespace {

std::string joinProblems(const std::vector<std::string>& p) {
  std::string s = p.size() == 1 ? "invalid configuration:\n" : strformat("invalid configuration (%zu problems):\n", p.size());
  for (const auto& x : p) s += "  " + x + "\n";
  return s;
}

std::string scalarText(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "?";
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

}  // namespace

ConfigError::ConfigError(const std::vector<std::string>& problems)
    : std::runtime_error(joinProblems(problems)), problems_(problems) {}


ConfigNode::ConfigNode(YAML::Node node, std::string path, std::shared_ptr<ConfigContext> ctx)
    : node_(std::move(node)), path_(std::move(path)), ctx_(std::move(ctx)) {
  if (node_.IsDefined() && !node_.IsNull() && !node_.IsMap())
    ctx_->problems.push_back(located(node_, path_.empty() ? "(top level)" : path_) + ": expected a mapping of keys, got " +
                             scalarText(node_));
}

ConfigNode::ConfigNode(ConfigNode&& o) noexcept
    : node_(std::move(o.node_)), path_(std::move(o.path_)), ctx_(std::move(o.ctx_)), used_(std::move(o.used_)),
      finished_(o.finished_) {
  o.finished_ = true;
}

ConfigNode::~ConfigNode() {
  if (!finished_) finish();
}

std::string ConfigNode::where(const YAML::Node& n) const { return whereIn(n, ctx_->file); }

std::string ConfigNode::whereIn(const YAML::Node& n, const std::string& file) const {
  const auto m = n.Mark();
  if (m.is_null()) return file + ": ";
  return strformat("%s:%d:%d: ", file.c_str(), m.line + 1, m.column + 1);
}

std::string ConfigNode::located(const YAML::Node& n, const std::string& path) const {
  return whereIn(n, ctx_->fileFor(path)) + path;
}

std::string ConfigContext::fileFor(const std::string& path) const {
  // The longest key path of `origin` that is `path` or a prefix of it at a '.' or '['.
  std::string best = file;
  size_t bestLen = 0;
  for (const auto& [key, from] : origin) {
    if (key.size() <= bestLen || path.compare(0, key.size(), key) != 0) continue;
    if (path.size() == key.size() || path[key.size()] == '.' || path[key.size()] == '[') {
      best = from;
      bestLen = key.size();
    }
  }
  return best;
}

std::string ConfigNode::keyPath(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(top level)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

void ConfigNode::problem(const std::string& key, const std::string& message) const {
  YAML::Node n = (!key.empty() && node_.IsMap() && node_[key]) ? node_[key] : node_;
  ctx_->problems.push_back(located(n, keyPath(key)) + ": " + message);
}

void ConfigNode::warning(const std::string& key, const std::string& message) const {
  YAML::Node n = (!key.empty() && node_.IsMap() && node_[key]) ? node_[key] : node_;
  ctx_->warnings.push_back(located(n, keyPath(key)) + ": " + message);
}

bool ConfigNode::isWord(const std::string& key, const std::string& value) const {
  if (!node_.IsMap()) return false;
  const YAML::Node n = node_[key];
  return n.IsDefined() && n.IsScalar() && n.Scalar() == value;
}

bool ConfigNode::has(const std::string& key) const { return node_.IsMap() && node_[key].IsDefined(); }

std::vector<std::string> ConfigNode::keys() const {
  std::vector<std::string> out;
  if (!node_.IsMap()) return out;
  for (const auto& kv : node_) out.push_back(kv.first.IsScalar() ? kv.first.Scalar() : std::string());
  return out;
}

YAML::Node ConfigNode::lookup(const std::string& key, bool required) {
  used_.insert(key);
  if (!node_.IsMap()) {
    if (required) ctx_->problems.push_back(located(node_, keyPath(key)) + ": missing (required)");
    return YAML::Node();
  }
  YAML::Node n = node_[key];
  if (!n.IsDefined()) {
    if (required) ctx_->problems.push_back(located(node_, keyPath(key)) + ": missing (required)");
    return YAML::Node();
  }
  return n;
}

std::optional<double> ConfigNode::parseNumber(const YAML::Node& n) const {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

double ConfigNode::number(const std::string& key, Range r) {
  YAML::Node n = lookup(key, true);
  if (!n.IsDefined()) return 0.0;
  auto v = parseNumber(n);
  if (!v) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected " + r.describe());
    return 0.0;
  }
  if (!r.contains(*v)) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": " + formatDouble(*v) + " is out of range; expected " +
                             r.describe());
  }
  return *v;
}

double ConfigNode::number(const std::string& key, double fallback, Range r) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return number(key, r);
}

int64_t ConfigNode::integer(const std::string& key, int64_t lo, int64_t hi) {
  YAML::Node n = lookup(key, true);
  if (!n.IsDefined()) return lo;
  auto v = parseNumber(n);
  const std::string expected = strformat("an integer in [%lld, %lld]", static_cast<long long>(lo), static_cast<long long>(hi));
  if (!v || std::floor(*v) != *v || std::fabs(*v) > 9.0e15) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected " + expected);
    return lo;
  }
  const auto i = static_cast<int64_t>(*v);
  if (i < lo || i > hi) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": " + std::to_string(i) + " is out of range; expected " + expected);
    return lo;
  }
  return i;
}

int64_t ConfigNode::integer(const std::string& key, int64_t fallback, int64_t lo, int64_t hi) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return integer(key, lo, hi);
}

bool ConfigNode::boolean(const std::string& key, bool fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  YAML::Node n = lookup(key, true);
  if (n.IsScalar()) {
    const std::string s = n.Scalar();
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
  }
  ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected true or false");
  return fallback;
}

std::string ConfigNode::text(const std::string& key) {
  YAML::Node n = lookup(key, true);
  if (!n.IsDefined()) return {};
  if (!n.IsScalar()) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected a string");
    return {};
  }
  return n.Scalar();
}

std::string ConfigNode::text(const std::string& key, const std::string& fallback) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return text(key);
}

std::string ConfigNode::choice(const std::string& key, const std::vector<std::string>& allowed) {
  YAML::Node n = lookup(key, true);
  if (!n.IsDefined()) return allowed.front();
  const std::string v = n.IsScalar() ? n.Scalar() : std::string();
  for (const auto& a : allowed)
    if (a == v) return v;
  ctx_->problems.push_back(located(n, keyPath(key)) + ": unknown " + scalarText(n) + "; expected " + join(allowed, "|"));
  return allowed.front();
}

std::string ConfigNode::choice(const std::string& key, const std::string& fallback,
                               const std::vector<std::string>& allowed) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return choice(key, allowed);
}

std::vector<double> ConfigNode::numbers(const std::string& key, Range r) {
  YAML::Node n = lookup(key, true);
  std::vector<double> out;
  if (!n.IsDefined()) return out;
  if (!n.IsSequence()) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected a list of numbers");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    auto v = parseNumber(n[i]);
    const std::string p = keyPath(key) + strformat("[%zu]", i);
    if (!v) {
      ctx_->problems.push_back(located(n[i], p) + ": got " + scalarText(n[i]) + "; expected " + r.describe());
      out.push_back(0.0);
    } else {
      if (!r.contains(*v))
        ctx_->problems.push_back(located(n[i], p) + ": " + formatDouble(*v) + " is out of range; expected " + r.describe());
      out.push_back(*v);
    }
  }
  return out;
}

std::array<double, 3> ConfigNode::vec3(const std::string& key, Range r) {
  auto v = numbers(key, r);
  if (v.size() != 3) {
    if (has(key) && node_[key].IsSequence())
      ctx_->problems.push_back(located(node_[key], keyPath(key)) + strformat(": has %zu entries; expected [x, y, z]", v.size()));
    return {0, 0, 0};
  }
  return {v[0], v[1], v[2]};
}

std::array<double, 3> ConfigNode::vec3(const std::string& key, std::array<double, 3> fallback, Range r) {
  if (!has(key)) {
    used_.insert(key);
    return fallback;
  }
  return vec3(key, r);
}

std::vector<std::string> ConfigNode::texts(const std::string& key) {
  YAML::Node n = lookup(key, true);
  std::vector<std::string> out;
  if (!n.IsDefined()) return out;
  if (!n.IsSequence()) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected a list of strings");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    if (!n[i].IsScalar()) {
      ctx_->problems.push_back(located(n[i], keyPath(key)) + strformat("[%zu]", i) + ": expected a string");
      continue;
    }
    out.push_back(n[i].Scalar());
  }
  return out;
}

ConfigNode ConfigNode::child(const std::string& key) {
  YAML::Node n = lookup(key, true);
  return ConfigNode(n, keyPath(key), ctx_);
}

ConfigNode ConfigNode::childOrEmpty(const std::string& key) {
  YAML::Node n = lookup(key, false);
  return ConfigNode(n, keyPath(key), ctx_);
}

std::vector<ConfigNode> ConfigNode::list(const std::string& key) {
  YAML::Node n = lookup(key, true);
  std::vector<ConfigNode> out;
  if (!n.IsDefined()) return out;
  if (!n.IsSequence()) {
    ctx_->problems.push_back(located(n, keyPath(key)) + ": got " + scalarText(n) + "; expected a list");
    return out;
  }
  out.reserve(n.size());
  for (size_t i = 0; i < n.size(); ++i) out.emplace_back(n[i], keyPath(key) + strformat("[%zu]", i), ctx_);
  return out;
}

void ConfigNode::finish() {
  finished_ = true;
  if (!node_.IsMap()) return;
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string k = it->first.IsScalar() ? it->first.Scalar() : std::string("?");
    if (used_.count(k)) continue;
    std::string hint;
    size_t best = 3;
    for (const auto& u : used_) {
      const size_t d = editDistance(k, u);
      if (d < best) {
        best = d;
        hint = "; did you mean '" + u + "'?";
      }
    }
    std::string known = join(std::vector<std::string>(used_.begin(), used_.end()), ", ");
    ctx_->problems.push_back(located(it->first, keyPath(k)) + ": unknown key" +
                             (hint.empty() ? "; known keys here: " + known : hint));
  }
}

namespace {

/// Follows the parser's events with a stack of open collections; in a mapping, events
/// alternate key, value, and each scalar key is remembered with its mark.
class DuplicateKeyFinder : public YAML::EventHandler {
 public:
  explicit DuplicateKeyFinder(std::string file) : file_(std::move(file)) {}
  std::vector<std::string> problems;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { leaf(m, "~", true); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { leaf(m, "", false); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string& value) override {
    leaf(m, value, true);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    bool isKey = false;     // this collection is itself a (complex) key of its parent
    bool atKey = true;      // in a mapping: the next node is a key
    size_t index = 0;       // in a sequence: the next item's index
    std::string path;       // of this collection
    std::string key;        // in a mapping: the key whose value comes next
    std::map<std::string, YAML::Mark> seen;
  };

  std::string where(const YAML::Mark& m) const {
    return strformat("%s:%d:%d", file_.c_str(), m.line + 1, m.column + 1);
  }
  std::string childPath() const {
    const Frame& f = stack_.back();
    if (!f.map) return f.path + strformat("[%zu]", f.index);
    return f.path.empty() ? f.key : f.path + "." + f.key;
  }
  /// The node just ended was a value (or a sequence item): the parent moves on.
  void valueDone() {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (f.map) f.atKey = true;
    else ++f.index;
  }
  void leaf(const YAML::Mark& m, const std::string& text, bool comparable) {
    if (stack_.empty()) return;
    Frame& f = stack_.back();
    if (!(f.map && f.atKey)) {
      valueDone();
      return;
    }
    f.atKey = false;
    f.key = comparable ? text : std::string("*alias");
    if (!comparable) return;
    const auto [it, fresh] = f.seen.emplace(text, m);
    if (!fresh)
      problems.push_back(strformat("%s: %s: duplicate key '%s'; it is first given at %s (a key may appear once in a "
                                   "mapping; remove one of the two)",
                                   where(m).c_str(), childPath().c_str(), text.c_str(), where(it->second).c_str()));
  }
  void open(bool map) {
    Frame f;
    f.map = map;
    if (!stack_.empty()) {
      Frame& parent = stack_.back();
      if (parent.map && parent.atKey) {
        parent.atKey = false;
        parent.key = "(complex key)";
        f.isKey = true;
      }
      f.path = f.isKey ? (parent.path.empty() ? parent.key : parent.path + "." + parent.key) : childPath();
    }
    stack_.push_back(std::move(f));
  }
  void close() {
    if (stack_.empty()) return;
    const bool wasKey = stack_.back().isKey;
    stack_.pop_back();
    if (!wasKey) valueDone();
  }

  std::string file_;
  std::vector<Frame> stack_;
};

ConfigError syntaxError(const std::string& file, const YAML::ParserException& e) {
  return ConfigError({strformat("%s:%d:%d: YAML syntax error: %s", file.c_str(), e.mark.line + 1, e.mark.column + 1,
                                e.msg.c_str())});
}

}  // namespace

std::vector<std::string> duplicateKeys(const std::string& yamlText, const std::string& file) {
  std::istringstream in(yamlText);
  DuplicateKeyFinder finder(file);
  YAML::Parser parser(in);
  parser.HandleNextDocument(finder);  // YAML::Load reads the first document only
  return std::move(finder.problems);
}

namespace {
std::string tooLong(const std::string& file, const std::string& size) {
  return strformat("%s: %s; a configuration or sweep file holds at most %zu bytes (1 MiB)", file.c_str(), size.c_str(),
                   kMaxConfigBytes);
}
}  // namespace

std::string readConfigFile(const std::string& file) {
  struct stat st {};
  if (::stat(file.c_str(), &st) != 0)
    throw ConfigError({file + ": cannot open the file: " + std::strerror(errno)});
  if (!S_ISREG(st.st_mode)) {
    const char* what = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    throw ConfigError({file + ": is " + what + "; expected a YAML file (a regular file)"});
  }
  if (static_cast<uint64_t>(st.st_size) > kMaxConfigBytes)
    throw ConfigError({tooLong(file, std::to_string(st.st_size) + " bytes")});
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) throw ConfigError({file + ": cannot open the file: " + std::strerror(errno)});
  std::string text;
  char buf[65536];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int err = errno;
      ::close(fd);
      throw ConfigError({file + ": cannot read the file: " + std::strerror(err)});
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > kMaxConfigBytes) {
      ::close(fd);
      throw ConfigError({tooLong(file, "more than that while it was read")});
    }
  }
  ::close(fd);
  return text;
}

namespace {

/// The first byte that YAML does not allow in a text (its printable set: tab, line feed,
/// carriage return and no other control character), as a problem naming line and column.
/// yaml-cpp would take a NUL as the end of a scalar: 'seed: 2024\0 0601' read as 2024.
std::string controlCharacterProblem(const std::string& text, const std::string& file) {
  int line = 1, column = 1;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f)
      return strformat("%s:%d:%d: %s in the text; YAML allows no control character but tab, line feed and carriage "
                       "return (a NUL would cut the value there short)",
                       file.c_str(), line, column, c == 0 ? "a NUL byte (\\0)" : strformat("the control byte 0x%02x", c).c_str());
    if (c == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {};
}

/// Notes where a document starts; nothing else.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::optional<YAML::Mark> start;
  void OnDocumentStart(const YAML::Mark& m) override {
    if (!start) start = m;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

/// A second YAML document ('---' after the first), which YAML::Load would drop silently.
std::string secondDocumentProblem(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentStarts first, second;
  if (!parser.HandleNextDocument(first) || !parser.HandleNextDocument(second)) return {};
  const YAML::Mark m = second.start.value_or(YAML::Mark());
  return strformat("%s:%d:%d: a second YAML document begins here ('---'); a configuration holds one document, and "
                   "nothing after the first would be read",
                   file.c_str(), m.line + 1, m.column + 1);
}

}  // namespace

YAML::Node loadYamlText(const std::string& yamlText, const std::string& file) {
  if (yamlText.size() > kMaxConfigBytes) throw ConfigError({tooLong(file, std::to_string(yamlText.size()) + " bytes")});
  if (const std::string p = controlCharacterProblem(yamlText, file); !p.empty()) throw ConfigError({p});
  YAML::Node root;
  try {
    root = YAML::Load(yamlText);
    auto dups = duplicateKeys(yamlText, file);
    if (!dups.empty()) throw ConfigError(dups);
    if (const std::string p = secondDocumentProblem(yamlText, file); !p.empty()) throw ConfigError({p});
  } catch (const YAML::ParserException& e) {
    throw syntaxError(file, e);
  }
  return root;
}

YAML::Node loadYamlFile(const std::string& file) { return loadYamlText(readConfigFile(file), file); }

}  // namespace cfddem::orch
