// The paper's rules, "IF condition THEN role", as read from a rule file
// (deploy/rules/*.yaml). Weights are not part of a rule: they start at initial_weight
// and live in RuleLearner (rule_learning.hpp).
//
// File format (strict: unknown keys, names and shapes are errors naming file:line and key):
//   initial_weight: 500      # optional, > 0; the paper: every weight starts at 500
//   default_role: search     # optional: the role when no rule's condition holds
//   fire: selected           # optional: selected | triggered, which rules count as fired
//                            # and so escape the decay (see docs/strategy.md)
//   selection: highest       # optional: highest | proportional (a weighted draw)
//   rules:                   # 1..64 rules, in priority order for ties
//     - name: kick_to_goal   # unique, [a-z0-9_]+, the key of the rule's learned weight
//       if: {all: [see_ball, {ball_distance: [0, 0.35]}, see_opponent_goal]}
//       then: kicker         # a role name (role_name in common/util/game.hpp)
// A condition is one of:
//   a predicate name         see_ball, in_own_half, closest_to_ball, ... (predicates.hpp)
//   {ball_distance: [lo, hi]}, {partner_distance: [lo, hi]}, {opponent_distance: [lo, hi]}
//                            m, 0 <= lo <= hi; hi may be .inf
//   {all: [c, ...]}          conjunction; a plain list [c, ...] means the same
//   {any: [c, ...]}          disjunction
//   {not: c}                 negation
//   a team library's predicate, by its name (team_api.hpp), when the rule file is read
//                            with that library
// `then:` and `default_role:` name a built-in role or, read with a team library, one of its
// roles.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

#include "common/config/schema.hpp"
#include "common/util/game.hpp"
#include "services/robot/strategy/predicates.hpp"

namespace qs::strategy {

struct Condition {
  enum class Kind { kPredicate, kDistance, kAll, kAny, kNot, kTeam };
  Kind kind = Kind::kAll;                     // an empty kAll holds
  Predicate predicate = Predicate::kSeeBall;  // kPredicate
  DistanceTo distance = DistanceTo::kBall;    // kDistance
  double lo = 0, hi = 0;                      // m, kDistance
  std::vector<Condition> operands;            // kAll, kAny: any number; kNot: one
  int team_predicate = -1;                    // kTeam: index in the team library
  std::string team_name;                      // kTeam: its name

  bool holds(const Situation& s) const;
  // The condition in the file's notation, e.g. "{all: [see_ball, {ball_distance: [0, 0.4]}]}".
  std::string text() const;

  static Condition is(Predicate p);
  static Condition within(DistanceTo d, double lo, double hi);
  static Condition all(std::vector<Condition> c);
  static Condition any(std::vector<Condition> c);
  static Condition negation(Condition c);
  static Condition team(int index, std::string name);
};

// Which rules escape the decay of a cycle (the paper: "each rule that did not fire decays").
enum class FireReading {
  kSelected,   // only the rule selected this cycle fired (the production-system meaning)
  kTriggered,  // every rule whose condition held fired
};

// How the rule is chosen among the triggered ones (docs/strategy.md, "Selection policy").
enum class SelectionPolicy {
  kHighest,       // the highest weight; equal weights go to the rule earlier in the file
  kProportional,  // drawn with probability proportional to weight, when the triggered set changes
};

struct Rule {
  std::string name;
  Condition condition;
  Role role = Role::kSearch;
  int line = 0;  // in the rule file, for messages
};

constexpr int kMaxRules = 64;  // RobotStatus.rule_weights holds 64

struct RuleSet {
  std::string file;  // where it was read from
  double initial_weight = 500;
  Role default_role = Role::kSearch;
  FireReading fire = FireReading::kSelected;
  SelectionPolicy selection = SelectionPolicy::kHighest;
  std::vector<Rule> rules;

  // The index of a rule by name, -1 if none.
  int find(const std::string& name) const;
};

class TeamRegistry;  // team_api.hpp

// [a-z0-9_]+: the names of rules and of a team library's roles and predicates.
bool is_identifier(const std::string& s);

// Reads a rule file; throws config::ConfigError naming the file, line, key and value. With
// a team library its roles and predicates are names the file may use.
RuleSet load_rule_set(const std::string& path, const TeamRegistry* team = nullptr);
// The same from a parsed document; `file` names it in messages.
RuleSet parse_rule_set(const YAML::Node& root, const std::string& file,
                       const TeamRegistry* team = nullptr);
// The keys of a rule file (load, docs/config.md).
const config::Schema<RuleSet>& rule_set_schema();

}  // namespace qs::strategy
