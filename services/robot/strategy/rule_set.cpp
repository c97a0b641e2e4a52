#include "services/robot/strategy/rule_set.hpp"

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "common/config/yaml_config.hpp"
#include "services/robot/strategy/team_api.hpp"

namespace qs::strategy {

namespace {

using config::ConfigError;
using config::MapReader;

// The team library of the rule file being read (parse_rule_set), for the schema's loaders.
thread_local const TeamRegistry* reading_team = nullptr;

// "file:line: key 'path' = 'value': what", as MapReader words it
[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& path,
                       const std::string& what) {
  std::ostringstream m;
  m << file << ":" << n.Mark().line + 1 << ": key '" << path << "'";
  if (n.IsScalar()) m << " = '" << n.Scalar() << "'";
  m << ": " << what;
  throw ConfigError(m.str());
}

std::string any_role_name(Role r) {
  return reading_team ? reading_team->role_name(r) : std::string(role_name(r));
}

std::optional<Role> any_role(const std::string& name) {
  return reading_team ? reading_team->find_role(name) : parse_role(name);
}

std::string known_names() {
  std::string s;
  for (int i = 0; i < kPredicateCount; ++i)
    s += std::string(i ? ", " : "") + predicate_name(static_cast<Predicate>(i));
  for (int i = 0; i < kDistanceCount; ++i)
    s += std::string(", {") + distance_name(static_cast<DistanceTo>(i)) + ": [lo, hi]}";
  if (reading_team)
    for (size_t i = 0; i < reading_team->predicate_count(); ++i)
      s += ", " + reading_team->predicate_name(static_cast<int>(i));
  return s + ", {all: [...]}, {any: [...]}, {not: ...}";
}

std::string role_names() {
  std::string s;
  const int n = kRoleCount + (reading_team ? static_cast<int>(reading_team->role_count()) : 0);
  for (int i = 1; i < n; ++i) s += std::string(i > 1 ? ", " : "") + any_role_name(Role(i));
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
    if (const int t = reading_team ? reading_team->find_predicate(name) : -1; t >= 0)
      return Condition::team(t, name);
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

}  // namespace

bool is_identifier(const std::string& s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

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
    case Kind::kTeam:
      return team_predicate >= 0 && static_cast<size_t>(team_predicate) < s.team_flags.size() &&
             s.team_flags[team_predicate];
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
    case Kind::kTeam:
      return team_name;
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

Condition Condition::team(int index, std::string name) {
  Condition c;
  c.kind = Kind::kTeam;
  c.team_predicate = index;
  c.team_name = std::move(name);
  return c;
}

int RuleSet::find(const std::string& name) const {
  for (size_t i = 0; i < rules.size(); ++i)
    if (rules[i].name == name) return static_cast<int>(i);
  return -1;
}

RuleSet load_rule_set(const std::string& path, const TeamRegistry* team) {
  return parse_rule_set(config::load_file(path), path, team);
}

namespace {

// A role key, by name (Role::kNone is not a role a file may name).
template <class T>
void role_key(config::Schema<T>& s, const char* key, Role T::*m, const char* doc) {
  s.custom(
      key, "role", "", [m](const T& t) { return any_role_name(t.*m); }, role_names(), doc,
      [key, m](const MapReader& r, T& t) {
        if (!r.has(key)) return;
        const auto k = any_role(r.text(key));
        if (!k || *k == Role::kNone) r.fail(key, "unknown role (known: " + role_names() + ")");
        t.*m = *k;
      },
      [m](YAML::Emitter& out, const T& t) { out << any_role_name(t.*m); });
}

const config::Schema<Rule>& rule_schema() {
  static const config::Schema<Rule> s = [] {
    config::Schema<Rule> r("one weighted rule: if the condition holds, the role is a candidate");
    r.custom(
        "name", "identifier", "", [](const Rule& x) { return x.name; }, "a-z, 0-9 and _, unique",
        "the rule's name in weights files, logs and reports",
        [](const MapReader& m, Rule& x) {
          x.name = m.text("name");
          if (!is_identifier(x.name)) m.fail("name", "must be made of a-z, 0-9 and _");
        },
        [](YAML::Emitter& out, const Rule& x) { out << x.name; });
    r.custom(
        "if", "condition", "", [](const Rule& x) { return x.condition.text(); }, known_names(),
        "a predicate, a distance interval, or all/any/not of conditions",
        [](const MapReader& m, Rule& x) {
          if (!m.has("if")) m.fail("if", "is required");
          x.condition = parse_condition(m.file(), m.node("if"), m.key_path("if"));
        },
        [](YAML::Emitter& out, const Rule& x) { out << YAML::Load(x.condition.text()); });
    role_key(r, "then", &Rule::role, "the role this rule proposes");
    r.after_load([](const MapReader& m, Rule&) {
      if (!m.has("then")) m.fail("then", "is required");
    });
    return r;
  }();
  return s;
}

// Rules: at most kMaxRules, names unique, each with its line for messages.
void check_rules(const MapReader& top, RuleSet& set) {
  const YAML::Node rules = top.node("rules");
  if (!rules.IsDefined()) top.fail("rules", "is required");
  if (rules.size() > static_cast<size_t>(kMaxRules))
    top.fail("rules", "holds " + std::to_string(rules.size()) + " rules, at most " +
                          std::to_string(kMaxRules));
  std::set<std::string> names;
  for (size_t i = 0; i < set.rules.size(); ++i) {
    set.rules[i].line = rules[i].Mark().line + 1;
    if (!names.insert(set.rules[i].name).second)
      MapReader(rules[i], top.file(), "rules[" + std::to_string(i) + "]")
          .fail("name", "is the name of an earlier rule");
  }
}

}  // namespace

const config::Schema<RuleSet>& rule_set_schema() {
  static const config::Schema<RuleSet> schema = [] {
    config::Schema<RuleSet> s("a rule file (deploy/rules/*.yaml)");
    s.number("initial_weight", &RuleSet::initial_weight, "", 1e-9, 1e12,
             "every rule's weight before any learning");
    role_key(s, "default_role", &RuleSet::default_role, "the role when no rule holds");
    s.choice("fire", &RuleSet::fire,
             {{FireReading::kSelected, "selected"}, {FireReading::kTriggered, "triggered"}},
             "which rules count as fired and escape the cycle's decay: the one selected, or "
             "every one that held")
        .choice("selection", &RuleSet::selection,
                {{SelectionPolicy::kHighest, "highest"},
                 {SelectionPolicy::kProportional, "proportional"}},
                "how a rule is chosen among those that hold: the highest weight, or a draw "
                "with probability proportional to weight whenever the set that holds changes")
        .list<Rule>(
            "rules", &RuleSet::rules, rule_schema(), 1, [](size_t) { return Rule{}; },
            "the rules, in order (at most 64)");
    s.after_load(check_rules);
    return s;
  }();
  return schema;
}

RuleSet parse_rule_set(const YAML::Node& root, const std::string& file, const TeamRegistry* team) {
  const config::Schema<RuleSet>& schema = rule_set_schema();  // its docs: the built-in names
  struct Reading {  // the team library for this file only, also when it throws
    explicit Reading(const TeamRegistry* t) : saved(reading_team) { reading_team = t; }
    ~Reading() { reading_team = saved; }
    const TeamRegistry* saved;
  } reading(team);
  const MapReader top(root, file);
  RuleSet set;
  if (top.has("rules") && top.node("rules").IsSequence() && top.node("rules").size() == 0)
    top.fail("rules", "must be a non-empty list of rules");
  schema.load(top, set);
  set.file = file;
  return set;
}

}  // namespace qs::strategy
