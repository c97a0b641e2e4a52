#include "services/robot/strategy/rule_set.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "common/config/yaml_config.hpp"

namespace qs::strategy {

namespace {

using config::ConfigError;
using config::MapReader;

// "file:line: key 'path' = 'value': what", as MapReader words it
[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& path,
                       const std::string& what) {
  std::ostringstream m;
  m << file << ":" << n.Mark().line + 1 << ": key '" << path << "'";
  if (n.IsScalar()) m << " = '" << n.Scalar() << "'";
  m << ": " << what;
  throw ConfigError(m.str());
}

std::string known_names() {
  std::string s;
  for (int i = 0; i < kPredicateCount; ++i)
    s += std::string(i ? ", " : "") + predicate_name(static_cast<Predicate>(i));
  for (int i = 0; i < kDistanceCount; ++i)
    s += std::string(", {") + distance_name(static_cast<DistanceTo>(i)) + ": [lo, hi]}";
  return s + ", {all: [...]}, {any: [...]}, {not: ...}";
}

std::string role_names() {
  std::string s;
  for (int i = 1; i < kRoleCount; ++i)
    s += std::string(i > 1 ? ", " : "") + role_name(static_cast<Role>(i));
  return s;
}

std::string number_text(double v) {
  if (std::isinf(v)) return ".inf";
  std::ostringstream s;
  s << v;
  return s.str();
}

double interval_end(const std::string& file, const YAML::Node& n, const std::string& path) {
  try {
    const double v = n.as<double>();
    if (std::isnan(v)) fail(file, n, path, "must be a number");
    return v;
  } catch (const YAML::Exception&) {
    fail(file, n, path, "must be a number");
  }
}

Condition parse_condition(const std::string& file, const YAML::Node& n, const std::string& path);

std::vector<Condition> parse_list(const std::string& file, const YAML::Node& n,
                                  const std::string& path) {
  if (!n.IsSequence() || n.size() == 0)
    fail(file, n, path, "must be a non-empty list of conditions");
  std::vector<Condition> out;
  for (size_t i = 0; i < n.size(); ++i)
    out.push_back(parse_condition(file, n[i], path + "[" + std::to_string(i) + "]"));
  return out;
}

Condition parse_condition(const std::string& file, const YAML::Node& n, const std::string& path) {
  if (n.IsScalar()) {
    const std::string name = n.Scalar();
    if (const auto p = parse_predicate(name)) return Condition::is(*p);
    if (parse_distance(name)) fail(file, n, path, "needs an interval: {" + name + ": [lo, hi]}");
    fail(file, n, path, "unknown predicate (known: " + known_names() + ")");
  }
  if (n.IsSequence()) return Condition::all(parse_list(file, n, path));
  if (!n.IsMap() || n.size() != 1)
    fail(file, n, path, "must be a predicate name or a map with one key (" + known_names() + ")");
  const auto kv = *n.begin();
  const std::string key = kv.first.as<std::string>();
  const YAML::Node& v = kv.second;
  const std::string sub = path + "." + key;
  if (key == "all") return Condition::all(parse_list(file, v, sub));
  if (key == "any") return Condition::any(parse_list(file, v, sub));
  if (key == "not") return Condition::negation(parse_condition(file, v, sub));
  if (const auto d = parse_distance(key)) {
    if (!v.IsSequence() || v.size() != 2) fail(file, v, sub, "must be an interval [lo, hi] in m");
    const double lo = interval_end(file, v[0], sub + "[0]");
    const double hi = interval_end(file, v[1], sub + "[1]");
    if (!(lo >= 0) || std::isinf(lo)) fail(file, v[0], sub + "[0]", "must be a finite number >= 0");
    if (!(hi >= lo))
      fail(file, v[1], sub + "[1]", "must be >= the interval's start " + number_text(lo));
    return Condition::within(*d, lo, hi);
  }
  fail(file, kv.first, sub, "unknown condition (known: " + known_names() + ")");
}

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

}  // namespace

bool Condition::holds(const Situation& s) const {
  switch (kind) {
    case Kind::kPredicate:
      return s.holds(predicate);
    case Kind::kDistance:
      return s.distance_in(distance, lo, hi);
    case Kind::kAll:
      for (const Condition& c : operands)
        if (!c.holds(s)) return false;
      return true;
    case Kind::kAny:
      for (const Condition& c : operands)
        if (c.holds(s)) return true;
      return false;
    case Kind::kNot:
      return !operands.at(0).holds(s);
  }
  return false;
}

std::string Condition::text() const {
  const auto list = [&](const char* op) {
    std::string t = std::string("{") + op + ": [";
    for (size_t i = 0; i < operands.size(); ++i) t += (i ? ", " : "") + operands[i].text();
    return t + "]}";
  };
  switch (kind) {
    case Kind::kPredicate:
      return predicate_name(predicate);
    case Kind::kDistance:
      return std::string("{") + distance_name(distance) + ": [" + number_text(lo) + ", " +
             number_text(hi) + "]}";
    case Kind::kAll:
      return list("all");
    case Kind::kAny:
      return list("any");
    case Kind::kNot:
      return "{not: " + operands.at(0).text() + "}";
  }
  return "";
}

Condition Condition::is(Predicate p) {
  Condition c;
  c.kind = Kind::kPredicate;
  c.predicate = p;
  return c;
}

Condition Condition::within(DistanceTo d, double lo, double hi) {
  Condition c;
  c.kind = Kind::kDistance;
  c.distance = d;
  c.lo = lo;
  c.hi = hi;
  return c;
}

Condition Condition::all(std::vector<Condition> operands) {
  Condition c;
  c.kind = Kind::kAll;
  c.operands = std::move(operands);
  return c;
}

Condition Condition::any(std::vector<Condition> operands) {
  Condition c;
  c.kind = Kind::kAny;
  c.operands = std::move(operands);
  return c;
}

Condition Condition::negation(Condition operand) {
  Condition c;
  c.kind = Kind::kNot;
  c.operands.push_back(std::move(operand));
  return c;
}

int RuleSet::find(const std::string& name) const {
  for (size_t i = 0; i < rules.size(); ++i)
    if (rules[i].name == name) return static_cast<int>(i);
  return -1;
}

RuleSet load_rule_set(const std::string& path) {
  return parse_rule_set(config::load_file(path), path);
}

RuleSet parse_rule_set(const YAML::Node& root, const std::string& file) {
  const MapReader top(root, file);
  top.allow_only({"initial_weight", "default_role", "fire", "rules"});
  RuleSet set;
  set.file = file;
  set.initial_weight = top.number_in("initial_weight", 500.0, 1e-9, 1e12);
  const std::string default_role = top.text("default_role", "search");
  if (const auto r = parse_role(default_role))
    set.default_role = *r;
  else
    top.fail("default_role", "unknown role (known: " + role_names() + ")");
  const std::string fire = top.text("fire", "selected");
  if (fire == "selected")
    set.fire = FireReading::kSelected;
  else if (fire == "triggered")
    set.fire = FireReading::kTriggered;
  else
    top.fail("fire", "must be selected or triggered");

  const YAML::Node rules = top.node("rules");
  if (!rules.IsDefined()) top.fail("rules", "is required");
  if (!rules.IsSequence() || rules.size() == 0)
    top.fail("rules", "must be a non-empty list of rules");
  if (rules.size() > static_cast<size_t>(kMaxRules))
    top.fail("rules", "holds " + std::to_string(rules.size()) + " rules, at most " +
                          std::to_string(kMaxRules));
  std::set<std::string> names;
  for (size_t i = 0; i < rules.size(); ++i) {
    const std::string path = "rules[" + std::to_string(i) + "]";
    const MapReader r(rules[i], file, path);
    r.allow_only({"name", "if", "then"});
    Rule rule;
    rule.line = rules[i].Mark().line + 1;
    rule.name = r.text("name");
    if (!is_identifier(rule.name)) r.fail("name", "must be made of a-z, 0-9 and _");
    if (!names.insert(rule.name).second) r.fail("name", "is the name of an earlier rule");
    if (!r.has("if")) r.fail("if", "is required");
    rule.condition = parse_condition(file, r.node("if"), path + ".if");
    const std::string role = r.text("then");
    if (const auto k = parse_role(role))
      rule.role = *k;
    else
      r.fail("then", "unknown role (known: " + role_names() + ")");
    set.rules.push_back(std::move(rule));
  }
  return set;
}

}  // namespace qs::strategy
