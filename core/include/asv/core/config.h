// The YAML configuration loader (yaml-cpp), used only at the edge (app, scenario
// loading). Every error names the file, the line and the key; a key that nobody
// read is an error ("unknown key"), so typos never pass silently. Also refused
// on Parse: a key given twice in one map (yaml-cpp would keep the first),
// nesting deeper than 32 maps / lists, a quoted string that does not close on
// the line where it opens ("<file>:<line>: unterminated quoted string": yaml-cpp
// would read a missing closing quote as a string running to the end of the
// file); and on reading: numbers that are not finite or larger than 1e9 in
// magnitude. Load reads at most kMaxReadFileBytes (asv/core/io.h).
//
// Usage:
//   auto doc = ConfigDocument::Load(path);          // or Parse(text, name)
//   ConfigReader r = doc->Root();
//   r.Required("name", &name); r.Optional("speed_max", &vmax);
//   for (ConfigReader item : r.Sequence("obstacles")) { ... }
//   Status s = doc->Finish();   // first error, including unknown keys
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"

namespace YAML {
class Node;
}

namespace asv {

namespace internal {
struct ConfigState;
}

class ConfigReader;

class ConfigDocument {
 public:
  static Result<ConfigDocument> Load(const std::filesystem::path& path);
  // `name` stands for the file in messages (for embedded scenarios, "scenario:NAME").
  static Result<ConfigDocument> Parse(const std::string& text, const std::string& name);

  ConfigReader Root() const;
  // The first error met while reading, else an unknown-key error, else Ok.
  Status Finish() const;
  const std::string& name() const;

 private:
  explicit ConfigDocument(std::shared_ptr<internal::ConfigState> s) : state_(std::move(s)) {}
  std::shared_ptr<internal::ConfigState> state_;
};

// A view of one YAML map (or scalar in a sequence). Readers record the first error
// in the document and keep going, so a caller can read all fields and check once.
class ConfigReader {
 public:
  bool Has(const std::string& key) const;
  // Each getter marks the key read. Required records an error when it is absent.
  void Required(const std::string& key, double* out);
  void Required(const std::string& key, int* out);
  void Required(const std::string& key, bool* out);
  void Required(const std::string& key, std::string* out);
  void Required(const std::string& key, Eigen::Vector3d* out);
  void Required(const std::string& key, std::vector<double>* out);
  // Optional keeps *out unchanged when the key is absent.
  void Optional(const std::string& key, double* out);
  void Optional(const std::string& key, int* out);
  void Optional(const std::string& key, bool* out);
  void Optional(const std::string& key, std::string* out);
  void Optional(const std::string& key, Eigen::Vector3d* out);
  void Optional(const std::string& key, std::vector<double>* out);
  // A list of scalars as their text, or one scalar as a list of one
  // (`seeds: 1-3` and `seeds: [1, 2, 5]` alike).
  void Optional(const std::string& key, std::vector<std::string>* out);
  // A nested map; an absent key gives an empty reader (Has() is false for all keys).
  ConfigReader Child(const std::string& key);
  // Items of a sequence of maps; absent key gives none.
  std::vector<ConfigReader> Sequence(const std::string& key);

  // Records an error at this node's line, for checks the caller makes itself
  // (for example a value out of range).
  void Error(const std::string& key, const std::string& message);
  int line() const;  // 1-based, 0 when unknown

 private:
  friend class ConfigDocument;
  ConfigReader(std::shared_ptr<internal::ConfigState> s, std::shared_ptr<YAML::Node> node, std::string path);
  template <typename T>
  void Get(const std::string& key, T* out, bool required);

  std::shared_ptr<internal::ConfigState> state_;
  std::shared_ptr<YAML::Node> node_;
  std::string path_;  // dotted key path of this node, for messages
};

}  // namespace asv
