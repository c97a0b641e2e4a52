// Strict YAML loading for configuration structs: every error names the file, the line,
// the key and the value. Unknown keys are errors.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace qs::config {

// A configuration mistake; what() is a one-line message fit for the user.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Loads a YAML file; throws ConfigError with the file and line on a syntax error, a key
// repeated in one map ("file:line: duplicate key 'x'"), an unreadable file, a directory,
// binary data or a file over 1 MB (refused before parsing). A relative path missing from the
// working folder is looked up in the data folder (util::resolve_data_path).
YAML::Node load_file(const std::string& path);
// The same checks on a text already read; `path` names it in messages.
YAML::Node parse_text(const std::string& text, const std::string& path);

// Reads keys of one YAML map, remembering the file for messages.
class MapReader {
 public:
  MapReader(const YAML::Node& node, std::string file, std::string path = "");
  // Throws ConfigError if the map holds a key not in `known`.
  void allow_only(std::initializer_list<const char*> known) const;
  void allow_only(const std::vector<std::string>& known) const;
  bool has(const std::string& key) const;

  double number(const std::string& key, double fallback) const;
  double number(const std::string& key) const;  // required
  // number in [lo, hi]
  double number_in(const std::string& key, double fallback, double lo, double hi) const;
  int integer_in(const std::string& key, int fallback, int lo, int hi) const;
  // A list of exactly n numbers, each in [lo, hi] (required when present: check has()).
  std::vector<double> numbers_in(const std::string& key, size_t n, double lo, double hi) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  std::string text(const std::string& key) const;  // required
  MapReader map(const std::string& key) const;     // required nested map
  YAML::Node node(const std::string& key) const;   // raw node (may be undefined)

  // A one-line message "file:line: key 'path.key' ... : what".
  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  const std::string& file() const { return file_; }
  std::string key_path(const std::string& key) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace qs::config
