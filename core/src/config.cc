#include "asv/core/config.h"

#include <cmath>
#include <map>
#include <set>
#include <string_view>

#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include "asv/core/io.h"

namespace asv {

namespace internal {
struct ConfigState {
  std::string name;
  YAML::Node root;
  Status first_error;
  struct MapInfo {
    std::shared_ptr<YAML::Node> node;
    std::set<std::string> read;
  };
  std::map<std::string, MapInfo> maps;  // by dotted path

  void Record(int line, const std::string& key_path, const std::string& msg) {
    if (!first_error.ok()) return;
    first_error = Status::InvalidInput(
        line > 0 ? fmt::format("{}:{}: key '{}': {}", name, line, key_path, msg)
                 : fmt::format("{}: key '{}': {}", name, key_path, msg));
  }
};
}  // namespace internal

namespace {
// The largest magnitude of a number in a configuration file (metres, seconds,
// degrees): far beyond any scenario, small enough that products stay finite.
constexpr double kMaxConfigNumber = 1e9;
// The deepest nesting of maps and lists a configuration file may have.
constexpr int kMaxConfigDepth = 32;

int LineOf(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }
std::string Join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

template <typename T>
bool Convert(const YAML::Node& n, T* out, std::string* why);

template <>
bool Convert(const YAML::Node& n, double* out, std::string* why) {
  double v;
  if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
    *why = "expected a number";
    return false;
  }
  if (!std::isfinite(v) || std::abs(v) > kMaxConfigNumber) {
    *why = "expected a finite number of magnitude at most 1e9";
    return false;
  }
  *out = v;
  return true;
}
template <>
bool Convert(const YAML::Node& n, int* out, std::string* why) {
  int v;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
    *why = "expected an integer";
    return false;
  }
  *out = v;
  return true;
}
template <>
bool Convert(const YAML::Node& n, bool* out, std::string* why) {
  bool v;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    *why = "expected true or false";
    return false;
  }
  *out = v;
  return true;
}
template <>
bool Convert(const YAML::Node& n, std::string* out, std::string* why) {
  if (!n.IsScalar()) {
    *why = "expected a string";
    return false;
  }
  *out = n.Scalar();
  return true;
}
template <>
bool Convert(const YAML::Node& n, std::vector<double>* out, std::string* why) {
  if (!n.IsSequence()) {
    *why = "expected a list of numbers";
    return false;
  }
  std::vector<double> v;
  for (const auto& item : n) {
    double d;
    if (!Convert(item, &d, why)) {
      *why = "expected a list of finite numbers of magnitude at most 1e9";
      return false;
    }
    v.push_back(d);
  }
  *out = std::move(v);
  return true;
}
template <>
bool Convert(const YAML::Node& n, std::vector<std::string>* out, std::string* why) {
  std::vector<std::string> v;
  if (n.IsScalar()) {
    v.push_back(n.Scalar());
  } else if (n.IsSequence()) {
    for (const auto& item : n) {
      if (!item.IsScalar()) {
        *why = "expected a value or a list of values";
        return false;
      }
      v.push_back(item.Scalar());
    }
  } else {
    *why = "expected a value or a list of values";
    return false;
  }
  *out = std::move(v);
  return true;
}
template <>
bool Convert(const YAML::Node& n, Eigen::Vector3d* out, std::string* why) {
  std::vector<double> v;
  if (!Convert(n, &v, why)) return false;
  if (v.size() != 3) {
    *why = "expected a list of three numbers [x, y, z]";
    return false;
  }
  *out = Eigen::Vector3d(v[0], v[1], v[2]);
  return true;
}
constexpr char kUnterminatedQuote[] =
    "unterminated quoted string (a quoted string must close on the line where it opens)";

// Whether the quoted scalar whose opening quote is text[pos] ('"' or '\'') closes
// on that line. yaml-cpp lets a quoted scalar run over line breaks, so a missing
// closing quote swallows the rest of the file into one string; configuration
// files therefore keep each quoted string on one line.
bool QuoteClosesOnItsLine(std::string_view text, std::size_t pos) {
  const char quote = text[pos];
  for (std::size_t i = pos + 1; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') return false;
    if (quote == '"' && c == '\\') {
      if (i + 1 < text.size() && (text[i + 1] == '\n' || text[i + 1] == '\r')) return false;
      ++i;  // an escape: the next character is part of the string
    } else if (c == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;  // '' is a quote inside a single-quoted string
      } else {
        return true;
      }
    }
  }
  return false;
}

// A scalar node that opens with a quote which does not close on its line.
bool UnterminatedQuotedScalar(const YAML::Node& n, std::string_view text) {
  if (!n.IsScalar() || n.Mark().pos < 0) return false;
  const auto pos = static_cast<std::size_t>(n.Mark().pos);
  if (pos >= text.size() || (text[pos] != '"' && text[pos] != '\'')) return false;
  return !QuoteClosesOnItsLine(text, pos);
}

// For text yaml-cpp refused: the 1-based line of the first value (a line's first
// item, a sequence item, or what follows "key:") that opens with a quote which
// does not close on its line, else 0. A heuristic (it does not track flow
// context) used only to explain an error yaml-cpp reports at or after that line.
int FirstUnterminatedQuoteLine(std::string_view text) {
  int line = 1;
  for (std::size_t start = 0; start < text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::size_t i = text.find_first_not_of(" \t", start);
    while (i < end && text[i] == '-' && i + 1 < end && text[i + 1] == ' ') i = text.find_first_not_of(" \t", i + 1);
    if (i < end && text[i] != '#' && text[i] != '"' && text[i] != '\'') {
      const std::size_t colon = text.find(": ", i);
      i = colon < end ? text.find_first_not_of(" \t", colon + 1) : end;
    }
    if (i < end && (text[i] == '"' || text[i] == '\'') && !QuoteClosesOnItsLine(text, i)) return line;
    start = end + 1;
  }
  return 0;
}

// The first duplicate map key, too deep a nesting or unterminated quoted string
// under `n`, as a message "<line>: ..." (yaml-cpp keeps the first of two equal
// keys silently). `text` is the document n was parsed from.
std::string CheckStructure(const YAML::Node& n, std::string_view text, const std::string& path, int depth) {
  if (UnterminatedQuotedScalar(n, text)) return fmt::format("{}: {}", LineOf(n), kUnterminatedQuote);
  if (depth > kMaxConfigDepth) {
    return fmt::format("{}: key '{}': nested deeper than {} levels", LineOf(n), path, kMaxConfigDepth);
  }
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
      if (!kv.first.IsScalar()) return fmt::format("{}: a map key must be a plain name", LineOf(kv.first));
      if (UnterminatedQuotedScalar(kv.first, text)) return fmt::format("{}: {}", LineOf(kv.first), kUnterminatedQuote);
      if (!seen.insert(key).second) return fmt::format("{}: duplicate key '{}'", LineOf(kv.first), Join(path, key));
      std::string e = CheckStructure(kv.second, text, Join(path, key), depth + 1);
      if (!e.empty()) return e;
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      std::string e = CheckStructure(n[i], text, fmt::format("{}[{}]", path, i), depth + 1);
      if (!e.empty()) return e;
    }
  }
  return {};
}

}  // namespace

Result<ConfigDocument> ConfigDocument::Parse(const std::string& text, const std::string& name) {
  auto state = std::make_shared<internal::ConfigState>();
  state->name = name;
  try {
    state->root = YAML::Load(text);
  } catch (const YAML::DeepRecursion& e) {
    return Status::InvalidInput(
        fmt::format("{}:{}: malformed YAML: nested deeper than {} levels", name, e.mark.line + 1, e.depth()));
  } catch (const YAML::Exception& e) {
    // A missing closing quote makes yaml-cpp fail somewhere after it: name the cause.
    const int quote_line = FirstUnterminatedQuoteLine(text);
    if (quote_line > 0 && quote_line <= e.mark.line + 1) {
      return Status::InvalidInput(fmt::format("{}:{}: {}", name, quote_line, kUnterminatedQuote));
    }
    return Status::InvalidInput(fmt::format("{}:{}: malformed YAML: {}", name, e.mark.line + 1, e.msg));
  }
  // yaml-cpp's marks count bytes of UTF-8 text after a byte-order mark.
  std::string_view marked = text;
  if (marked.substr(0, 3) == "\xEF\xBB\xBF") marked.remove_prefix(3);
  if (std::string e = CheckStructure(state->root, marked, "", 0); !e.empty()) {
    return Status::InvalidInput(fmt::format("{}:{}", name, e));
  }
  if (!state->root.IsMap()) {
    return Status::InvalidInput(fmt::format("{}: expected a YAML map at the top level", name));
  }
  return ConfigDocument(state);
}

Result<ConfigDocument> ConfigDocument::Load(const std::filesystem::path& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  return Parse(*text, path.string());
}

ConfigReader ConfigDocument::Root() const {
  return ConfigReader(state_, std::make_shared<YAML::Node>(state_->root), "");
}

const std::string& ConfigDocument::name() const { return state_->name; }

Status ConfigDocument::Finish() const {
  if (!state_->first_error.ok()) return state_->first_error;
  for (const auto& [path, info] : state_->maps) {
    for (const auto& kv : *info.node) {
      const std::string key = kv.first.Scalar();
      if (!info.read.count(key)) {
        return Status::InvalidInput(fmt::format("{}:{}: unknown key '{}'", state_->name,
                                                LineOf(kv.first), Join(path, key)));
      }
    }
  }
  return Status::Ok();
}

ConfigReader::ConfigReader(std::shared_ptr<internal::ConfigState> s, std::shared_ptr<YAML::Node> node,
                           std::string path)
    : state_(std::move(s)), node_(std::move(node)), path_(std::move(path)) {
  if (node_->IsMap()) {
    auto& info = state_->maps[path_];
    if (!info.node) info.node = node_;
  }
}

bool ConfigReader::Has(const std::string& key) const {
  return node_->IsMap() && (*node_)[key].IsDefined() && !(*node_)[key].IsNull();
}

int ConfigReader::line() const { return LineOf(*node_); }

void ConfigReader::Error(const std::string& key, const std::string& message) {
  int line = LineOf(*node_);
  if (node_->IsMap() && (*node_)[key].IsDefined()) line = LineOf((*node_)[key]);
  state_->Record(line, Join(path_, key), message);
}

template <typename T>
void ConfigReader::Get(const std::string& key, T* out, bool required) {
  if (node_->IsMap()) state_->maps[path_].read.insert(key);
  if (!Has(key)) {
    if (required) state_->Record(LineOf(*node_), Join(path_, key), "missing required key");
    return;
  }
  const YAML::Node n = (*node_)[key];
  std::string why;
  if (!Convert(n, out, &why)) state_->Record(LineOf(n), Join(path_, key), why);
}

void ConfigReader::Required(const std::string& k, double* o) { Get(k, o, true); }
void ConfigReader::Required(const std::string& k, int* o) { Get(k, o, true); }
void ConfigReader::Required(const std::string& k, bool* o) { Get(k, o, true); }
void ConfigReader::Required(const std::string& k, std::string* o) { Get(k, o, true); }
void ConfigReader::Required(const std::string& k, Eigen::Vector3d* o) { Get(k, o, true); }
void ConfigReader::Required(const std::string& k, std::vector<double>* o) { Get(k, o, true); }
void ConfigReader::Optional(const std::string& k, double* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, int* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, bool* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, std::string* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, Eigen::Vector3d* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, std::vector<double>* o) { Get(k, o, false); }
void ConfigReader::Optional(const std::string& k, std::vector<std::string>* o) { Get(k, o, false); }

ConfigReader ConfigReader::Child(const std::string& key) {
  if (node_->IsMap()) state_->maps[path_].read.insert(key);
  if (!Has(key)) return ConfigReader(state_, std::make_shared<YAML::Node>(YAML::NodeType::Map), Join(path_, key));
  YAML::Node n = (*node_)[key];
  if (!n.IsMap()) {
    state_->Record(LineOf(n), Join(path_, key), "expected a map");
    return ConfigReader(state_, std::make_shared<YAML::Node>(YAML::NodeType::Map), Join(path_, key));
  }
  return ConfigReader(state_, std::make_shared<YAML::Node>(n), Join(path_, key));
}

std::vector<ConfigReader> ConfigReader::Sequence(const std::string& key) {
  std::vector<ConfigReader> out;
  if (node_->IsMap()) state_->maps[path_].read.insert(key);
  if (!Has(key)) return out;
  YAML::Node n = (*node_)[key];
  if (!n.IsSequence()) {
    state_->Record(LineOf(n), Join(path_, key), "expected a list");
    return out;
  }
  for (size_t i = 0; i < n.size(); ++i) {
    YAML::Node item = n[i];
    const std::string p = fmt::format("{}[{}]", Join(path_, key), i);
    if (!item.IsMap()) {
      state_->Record(LineOf(item), p, "expected a map");
      continue;
    }
    out.push_back(ConfigReader(state_, std::make_shared<YAML::Node>(item), p));
  }
  return out;
}

}  // namespace asv
