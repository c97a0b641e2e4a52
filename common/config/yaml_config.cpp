#include "common/config/yaml_config.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>

#include "common/util/data_dir.hpp"

namespace qs::config {

namespace {

// A configuration file larger than this is refused before it is parsed (the project's own
// files are a few KB).
constexpr std::uintmax_t kMaxConfigBytes = 1 << 20;

// yaml-cpp keeps both entries of a map that repeats a key (and node[key] returns the
// first), so every map of the tree is checked here.
void check_duplicate_keys(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    std::map<std::string, int> seen;  // key -> line of its first use
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = seen.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
        if (!fresh)
          throw ConfigError(path + ":" + std::to_string(kv.first.Mark().line + 1) +
                            ": duplicate key '" + kv.first.Scalar() + "' (first at line " +
                            std::to_string(it->second) + ")");
      }
      check_duplicate_keys(kv.second, path);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) check_duplicate_keys(item, path);
  }
}

}  // namespace

YAML::Node load_file(const std::string& given) {
  const std::string path = util::resolve_data_path(given);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw ConfigError(path + ": is a directory, not a YAML file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot be read");
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > kMaxConfigBytes)
    throw ConfigError(path + ": " + std::to_string(bytes) +
                      " bytes is too large for a configuration file (at most " +
                      std::to_string(kMaxConfigBytes) + ")");
  std::string text(std::istreambuf_iterator<char>(in), {});
  if (text.find('\0') != std::string::npos)
    throw ConfigError(path + ": binary data, not a YAML file");
  return parse_text(text, path);
}

YAML::Node parse_text(const std::string& text, const std::string& path) {
  try {
    YAML::Node n = YAML::Load(text);
    if (!n.IsDefined() || n.IsNull()) throw ConfigError(path + ": file is empty");
    if (!n.IsMap()) throw ConfigError(path + ":1: expected a map of keys at the top level");
    check_duplicate_keys(n, path);
    return n;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

MapReader::MapReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    std::ostringstream m;
    m << file_ << ":" << node_.Mark().line + 1 << ": "
      << (path_.empty() ? "document" : "'" + path_ + "'") << " must be a map";
    throw ConfigError(m.str());
  }
}

std::string MapReader::key_path(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

void MapReader::fail(const std::string& key, const std::string& what) const {
  YAML::Node n = node_[key];
  const int line = (n.IsDefined() ? n.Mark().line : node_.Mark().line) + 1;
  std::ostringstream m;
  m << file_ << ":" << line << ": key '" << key_path(key) << "'";
  if (n.IsDefined() && n.IsScalar()) m << " = '" << n.Scalar() << "'";
  m << ": " << what;
  throw ConfigError(m.str());
}

void MapReader::allow_only(std::initializer_list<const char*> known) const {
  allow_only(std::vector<std::string>(known.begin(), known.end()));
}

void MapReader::allow_only(const std::vector<std::string>& known) const {
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const auto& kn : known) ok = ok || k == kn;
    if (!ok) {
      std::string list;
      for (const auto& kn : known) list += (list.empty() ? "" : ", ") + kn;
      std::ostringstream m;
      m << file_ << ":" << kv.first.Mark().line + 1 << ": unknown key '" << key_path(k)
        << "' (known: " << list << ")";
      throw ConfigError(m.str());
    }
  }
}

bool MapReader::has(const std::string& key) const { return node_[key].IsDefined(); }

YAML::Node MapReader::node(const std::string& key) const { return node_[key]; }

double MapReader::number(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  return number(key, 0.0);
}

double MapReader::number(const std::string& key, double fallback) const {
  YAML::Node n = node_[key];
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar()) fail(key, "must be a number");
  try {
    const double v = n.as<double>();
    if (!std::isfinite(v)) fail(key, "must be finite");
    return v;
  } catch (const YAML::Exception&) {
    fail(key, "must be a number");
  }
}

double MapReader::number_in(const std::string& key, double fallback, double lo, double hi) const {
  const double v = number(key, fallback);
  if (v < lo || v > hi) {
    std::ostringstream m;
    m << "must lie in [" << lo << ", " << hi << "]";
    fail(key, m.str());
  }
  return v;
}

int MapReader::integer_in(const std::string& key, int fallback, int lo, int hi) const {
  YAML::Node n = node_[key];
  int v = fallback;
  if (n.IsDefined()) {
    try {
      v = n.as<int>();
    } catch (const YAML::Exception&) {
      fail(key, "must be an integer");
    }
  }
  if (v < lo || v > hi)
    fail(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

std::vector<double> MapReader::numbers_in(const std::string& key, size_t n, double lo,
                                          double hi) const {
  const YAML::Node list = node_[key];
  const std::string shape = "must be a list of " + std::to_string(n) + " numbers";
  if (!list.IsSequence() || list.size() != n) fail(key, shape);
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) {
    try {
      v[i] = list[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, shape);
    }
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi) {
      std::ostringstream m;
      m << "element " << i << " = " << list[i].Scalar() << " must lie in [" << lo << ", " << hi
        << "]";
      fail(key, m.str());
    }
  }
  return v;
}

bool MapReader::boolean(const std::string& key, bool fallback) const {
  YAML::Node n = node_[key];
  if (!n.IsDefined()) return fallback;
  try {
    return n.as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "must be true or false");
  }
}

std::string MapReader::text(const std::string& key, const std::string& fallback) const {
  YAML::Node n = node_[key];
  if (!n.IsDefined()) return fallback;
  if (!n.IsScalar()) fail(key, "must be a text value");
  return n.Scalar();
}

std::string MapReader::text(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  return text(key, "");
}

MapReader MapReader::map(const std::string& key) const {
  if (!has(key)) fail(key, "is required");
  return MapReader(node_[key], file_, key_path(key));
}

}  // namespace qs::config
