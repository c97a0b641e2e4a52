#include "common/config/yaml_config.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace qs::config {

YAML::Node load_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path + ": cannot be read");
  try {
    YAML::Node n = YAML::Load(in);
    if (!n.IsDefined() || n.IsNull()) throw ConfigError(path + ": file is empty");
    if (!n.IsMap()) throw ConfigError(path + ":1: expected a map of keys at the top level");
    return n;
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) + ": malformed YAML: " + e.msg);
  }
}

MapReader::MapReader(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap()) {
    std::ostringstream m;
    m << file_ << ":" << node_.Mark().line + 1 << ": " << (path_.empty() ? "document" : "'" + path_ + "'")
      << " must be a map";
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
  for (const auto& kv : node_) {
    const std::string k = kv.first.as<std::string>();
    bool ok = false;
    for (const char* kn : known) ok = ok || k == kn;
    if (!ok) {
      std::string list;
      for (const char* kn : known) list += std::string(list.empty() ? "" : ", ") + kn;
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
  if (v < lo || v > hi) fail(key, "must lie in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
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
