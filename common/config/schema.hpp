// One declarative table per configuration struct: each key's C++ member, type, unit, default,
// range (or allowed values) and a one-line doc. The table drives loading (MapReader, with its
// "file:line: key 'a.b' = 'v': what" messages), validation of a struct built in code (the
// same ranges), the defaults (those of a default-constructed struct), writing a struct back
// as YAML (load(write(x)) == x) and the rows of the reference page docs/config.md.
// Reads and writes nothing itself; costs a few std::function calls per key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "common/config/yaml_config.hpp"

namespace qs::config {

// One row of the reference page.
struct KeyDoc {
  std::string key;  // full path, e.g. "timing.tick"
  std::string type, unit, default_value, range, doc;
};

// Formats a number the way the reference page and the messages show it (%g).
inline std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

template <class T>
class Schema {
 public:
  // One key of the table: a value, or a nested map with a schema of its own.
  struct Entry {
    std::string key;
    KeyDoc doc;  // key is relative here; type "map" for a section
    std::function<void(const MapReader&, T&)> load;
    std::function<void(YAML::Emitter&, const T&)> emit_value;
    // Throws ConfigError "where: path: what" when the value is outside its range.
    std::function<void(const T&, const std::string& where, const std::string& path)> check;
    std::function<std::string(const T&)> show;  // the value as the reference page shows it
    std::function<void(const std::string& prefix, const T&, std::vector<KeyDoc>&)>
        rows;  // sections
  };

  explicit Schema(std::string doc = "") : doc_(std::move(doc)) {}

  // A number in [lo, hi] (unit e.g. "s", "" for none).
  Schema& number(std::string key, double T::*m, std::string unit, double lo, double hi,
                 std::string doc) {
    Entry e = leaf(
        key, "number", unit, [=](const T& t) { return number_text(t.*m); }, range_text(lo, hi),
        doc);
    e.load = [=](const MapReader& r, T& t) { t.*m = r.number_in(key, t.*m, lo, hi); };
    e.emit_value = [=](YAML::Emitter& out, const T& t) { out << t.*m; };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      if (!(t.*m >= lo && t.*m <= hi))
        fail(where, path, number_text(t.*m) + " must lie in " + e_range(lo, hi, unit));
    };
    return add(std::move(e));
  }

  // An integer in [lo, hi].
  template <class I>
  Schema& integer(std::string key, I T::*m, std::string unit, long long lo, long long hi,
                  std::string doc) {
    Entry e = leaf(
        key, "integer", unit, [=](const T& t) { return std::to_string(t.*m); },
        int_range_text(lo, hi), doc);
    e.load = [=](const MapReader& r, T& t) {
      t.*m = static_cast<I>(
          r.integer_in(key, static_cast<int>(t.*m), static_cast<int>(lo), static_cast<int>(hi)));
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) { out << t.*m; };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      const long long v = static_cast<long long>(t.*m);
      if (v < lo || v > hi)
        fail(where, path, std::to_string(v) + " must lie in " + int_range_text(lo, hi));
    };
    return add(std::move(e));
  }

  // Free text (a name, a path); `allowed` non-empty: one of those values.
  Schema& text(std::string key, std::string T::*m, std::string doc,
               std::vector<std::string> allowed = {}) {
    Entry e = leaf(
        key, "text", "", [=](const T& t) { return quoted(t.*m); }, one_of(allowed, ", "), doc);
    e.load = [=](const MapReader& r, T& t) {
      t.*m = r.text(key, t.*m);
      if (!allowed_value(allowed, t.*m)) r.fail(key, "must be " + one_of(allowed, " or "));
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) { out << t.*m; };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      if (!allowed_value(allowed, t.*m))
        fail(where, path, "'" + t.*m + "' must be " + one_of(allowed, " or "));
    };
    return add(std::move(e));
  }

  // An enumeration written by name: `names` pairs each value with its name.
  template <class E>
  Schema& choice(std::string key, E T::*m, std::vector<std::pair<E, std::string>> names,
                 std::string doc) {
    std::vector<std::string> allowed;
    for (const auto& vn : names) allowed.push_back(vn.second);
    auto name_of = [=](const T& t) {
      for (const auto& [v, n] : names)
        if (v == t.*m) return n;
      return std::string("?");
    };
    Entry e = leaf(key, "choice", "", name_of, one_of(allowed, ", "), doc);
    e.load = [=](const MapReader& r, T& t) {
      const std::string value = r.text(key, name_of(t));
      for (const auto& [v, n] : names)
        if (n == value) {
          t.*m = v;
          return;
        }
      r.fail(key, "must be " + one_of(allowed, " or "));
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) { out << name_of(t); };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      if (name_of(t) == "?") fail(where, path, "must be " + one_of(allowed, " or "));
    };
    return add(std::move(e));
  }

  // A fixed-length list `[a, b, c]` of numbers in [lo, hi], held by the member `m` (an
  // Eigen vector or a std::array of n doubles).
  template <class V>
  Schema& numbers(std::string key, V T::*m, size_t n, std::string unit, double lo, double hi,
                  std::string doc) {
    Entry e = leaf(
        key, "list of " + std::to_string(n) + " numbers", unit,
        [=](const T& t) { return list_text(t.*m, n); }, range_text(lo, hi) + " each", doc);
    e.load = [=](const MapReader& r, T& t) {
      if (!r.has(key)) return;
      const std::vector<double> v = r.numbers_in(key, n, lo, hi);
      for (size_t i = 0; i < n; ++i) (t.*m)[static_cast<int>(i)] = v[i];
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) {
      out << YAML::Flow << YAML::BeginSeq;
      for (size_t i = 0; i < n; ++i) out << (t.*m)[static_cast<int>(i)];
      out << YAML::EndSeq;
    };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      for (size_t i = 0; i < n; ++i) {
        const double v = (t.*m)[static_cast<int>(i)];
        if (!(v >= lo && v <= hi))
          fail(where, path + "[" + std::to_string(i) + "]",
               number_text(v) + " must lie in " + e_range(lo, hi, unit));
      }
    };
    return add(std::move(e));
  }

  // A list of maps `key: [{...}, {...}]`, each read with `element` into one entry of the
  // container member `m` (a std::vector, resized to the list, or a std::array, whose size
  // the list must have). `fresh(i)` gives element i's value before its keys are read.
  template <class U, class C>
  Schema& list(std::string key, C T::*m, const Schema<U>& element, size_t min_size,
               std::function<U(size_t)> fresh, std::string doc) {
    Entry e = leaf(
        key, "list of maps", "",
        [=](const T& t) { return std::to_string((t.*m).size()) + " entries"; },
        "at least " + std::to_string(min_size) + " entries", doc);
    e.load = [=](const MapReader& r, T& t) {
      if (!r.has(key)) return;
      const YAML::Node node = r.node(key);
      C& c = t.*m;
      const bool fixed = !resizable(c);
      if (!node.IsSequence() || node.size() < min_size || (fixed && node.size() != c.size()))
        r.fail(key, fixed ? "must be a list of " + std::to_string(c.size()) + " maps"
                          : "must be a list of at least " + std::to_string(min_size) + " maps");
      resize(c, node.size());
      for (size_t i = 0; i < node.size(); ++i) {
        U u = fresh(i);
        element.load(MapReader(node[i], r.file(), r.key_path(key) + "[" + std::to_string(i) + "]"),
                     u);
        c[i] = std::move(u);
      }
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) {
      out << YAML::BeginSeq;
      for (const U& u : t.*m) {
        out << YAML::Flow << YAML::BeginMap;
        element.emit(out, u);
        out << YAML::EndMap;
      }
      out << YAML::EndSeq;
    };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      const C& c = t.*m;
      for (size_t i = 0; i < c.size(); ++i)
        element.check(c[i], where, path + "[" + std::to_string(i) + "]");
    };
    e.rows = [=](const std::string& prefix, const T& t, std::vector<KeyDoc>& out) {
      KeyDoc d = e_doc(prefix, "list of maps", std::to_string((t.*m).size()) + " entries",
                       "at least " + std::to_string(min_size), doc);
      out.push_back(std::move(d));
      element.rows(prefix + "[i]", (t.*m).empty() ? fresh(0) : U((t.*m)[0]), out);
    };
    return add(std::move(e));
  }

  // A check of several keys together (e.g. lower < upper), run after the keys of a map were
  // read; it reports with r.fail(key, what).
  Schema& after_load(std::function<void(const MapReader&, T&)> fn) {
    after_.push_back(std::move(fn));
    return *this;
  }

  // A key whose loading and writing are the struct's own (lists, derived values): `load`
  // reads it from the map (keeping the value when the key is absent), `emit` writes the value,
  // `show` the value for the reference page.
  Schema& custom(std::string key, std::string type, std::string unit,
                 std::function<std::string(const T&)> show, std::string range, std::string doc,
                 std::function<void(const MapReader&, T&)> load,
                 std::function<void(YAML::Emitter&, const T&)> emit) {
    Entry e = leaf(key, type, unit, std::move(show), range, doc);
    e.load = std::move(load);
    e.emit_value = std::move(emit);
    e.check = [](const T&, const std::string&, const std::string&) {};
    return add(std::move(e));
  }

  // A nested map `key:` held by the member `m` and read with `sub`.
  template <class U>
  Schema& section(std::string key, U T::*m, const Schema<U>& sub) {
    return add(section_entry<U>(
        key, sub, [m](T& t) -> U& { return t.*m; }, [m](const T& t) -> const U& { return t.*m; }));
  }
  // A nested map `key:` held by the part of T that `get` returns (e.g. an array element).
  template <class U>
  Schema& section(std::string key, std::function<U&(T&)> get, const Schema<U>& sub) {
    return add(section_entry<U>(key, sub, get,
                                [get](const T& t) -> const U& { return get(const_cast<T&>(t)); }));
  }
  // A nested map `key:` whose keys are members of T itself (a group such as timing:).
  Schema& section(std::string key, const Schema<T>& sub) {
    return add(section_entry<T>(
        key, sub, [](T& t) -> T& { return t; }, [](const T& t) -> const T& { return t; }));
  }

  // Reads the keys of `r` into `t` (absent keys keep t's values); unknown keys are errors.
  void load(const MapReader& r, T& t) const {
    r.allow_only(keys());
    for (const auto& e : entries_) e.load(r, t);
    for (const auto& fn : after_) fn(r, t);
  }
  // Writes every key of `t` as the body of an open YAML map.
  void emit(YAML::Emitter& out, const T& t) const {
    for (const auto& e : entries_) {
      out << YAML::Key << e.key << YAML::Value;
      e.emit_value(out, t);
    }
  }
  // The whole struct as a YAML map, which load() reads back to the same values.
  std::string yaml(const T& t) const {
    YAML::Emitter out;
    out << YAML::BeginMap;
    emit(out, t);
    out << YAML::EndMap;
    return std::string(out.c_str()) + "\n";
  }
  // Throws ConfigError "where: path.key: what" for the first value outside its range.
  void check(const T& t, const std::string& where, const std::string& prefix = "") const {
    for (const auto& e : entries_) e.check(t, where, join(prefix, e.key));
  }
  // The reference rows of every key, sections expanded, in table order; the defaults are
  // the values of `defaults`.
  void rows(const std::string& prefix, const T& defaults, std::vector<KeyDoc>& out) const {
    for (const auto& e : entries_) {
      if (e.rows) {
        e.rows(join(prefix, e.key), defaults, out);
        continue;
      }
      KeyDoc d = e.doc;
      d.key = join(prefix, e.key);
      d.default_value = e.show(defaults);
      out.push_back(std::move(d));
    }
  }
  std::vector<std::string> keys() const {
    std::vector<std::string> k;
    for (const auto& e : entries_) k.push_back(e.key);
    return k;
  }
  const std::string& doc() const { return doc_; }

 private:
  template <class U>
  Entry section_entry(const std::string& key, const Schema<U>& sub, std::function<U&(T&)> get,
                      std::function<const U&(const T&)> cget) {
    Entry e = leaf(key, "map", "", nullptr, "", sub.doc());
    e.load = [=](const MapReader& r, T& t) {
      if (r.has(key)) sub.load(r.map(key), get(t));
    };
    e.emit_value = [=](YAML::Emitter& out, const T& t) {
      out << YAML::BeginMap;
      sub.emit(out, cget(t));
      out << YAML::EndMap;
    };
    e.check = [=](const T& t, const std::string& where, const std::string& path) {
      sub.check(cget(t), where, path);
    };
    e.rows = [=](const std::string& prefix, const T& t, std::vector<KeyDoc>& out) {
      sub.rows(prefix, cget(t), out);
    };
    return e;
  }

  static Entry leaf(const std::string& key, std::string type, std::string unit,
                    std::function<std::string(const T&)> show, std::string range, std::string doc) {
    Entry e;
    e.key = key;
    e.doc = KeyDoc{key, std::move(type), std::move(unit), "", std::move(range), std::move(doc)};
    e.show = std::move(show);
    return e;
  }
  Schema& add(Entry e) {
    entries_.push_back(std::move(e));
    return *this;
  }
  static std::string join(const std::string& prefix, const std::string& key) {
    return prefix.empty() ? key : prefix + "." + key;
  }
  static std::string quoted(const std::string& s) { return "\"" + s + "\""; }
  // "[lo, hi]", built by appending (GCC 12 warns falsely, -Wrestrict, on "[" + string&&).
  static std::string range_text(double lo, double hi) {
    std::string r = "[";
    r += number_text(lo);
    r += ", ";
    r += number_text(hi);
    r += "]";
    return r;
  }
  static std::string int_range_text(long long lo, long long hi) {
    std::string r = "[";
    r += std::to_string(lo);
    r += ", ";
    r += std::to_string(hi);
    r += "]";
    return r;
  }
  static std::string e_range(double lo, double hi, const std::string& unit) {
    std::string r = range_text(lo, hi);
    if (!unit.empty()) r += " " + unit;
    return r;
  }
  static bool allowed_value(const std::vector<std::string>& allowed, const std::string& v) {
    if (allowed.empty()) return true;
    for (const auto& a : allowed)
      if (a == v) return true;
    return false;
  }
  // "a, b or c" (last separator `last`) for the messages, "a, b, c" for the page.
  static std::string one_of(const std::vector<std::string>& v, const std::string& last) {
    std::string s;
    for (size_t i = 0; i < v.size(); ++i)
      s += (i == 0 ? "" : i + 1 == v.size() ? last : ", ") + v[i];
    return s;
  }
  [[noreturn]] static void fail(const std::string& where, const std::string& path,
                                const std::string& what) {
    throw ConfigError(where + ": " + path + ": " + what);
  }

  template <class V>
  static std::string list_text(const V& v, size_t n) {
    std::string s = "[";
    for (size_t i = 0; i < n; ++i) {
      if (i) s += ", ";
      s += number_text(v[static_cast<int>(i)]);
    }
    return s + "]";
  }
  static KeyDoc e_doc(std::string key, std::string type, std::string shown, std::string range,
                      std::string doc) {
    return KeyDoc{std::move(key),   std::move(type),  "",
                  std::move(shown), std::move(range), std::move(doc)};
  }
  template <class C>
  static constexpr bool resizable(const C&) {
    return requires(C c) { c.resize(size_t{1}); };
  }
  template <class C>
  static void resize(C& c, size_t n) {
    if constexpr (requires { c.resize(n); }) c.resize(n);
  }

  std::string doc_;
  std::vector<Entry> entries_;
  std::vector<std::function<void(const MapReader&, T&)>> after_;
};

}  // namespace qs::config
