// The extension point of the strategy: a team library adds roles (a behaviour each) and
// predicates to the ones built in, by name, without changes to the project's sources. A
// match names the library per team (`teams.red.library: my_team`); the robot and the
// launcher load it (team_loader.hpp), and the team's rule file may then use the new names
// in `if:` and `then:` like the built-in ones (docs/your-team.md).
//
// A library is one C++ file built against these headers:
//
//   #include "services/robot/strategy/team_api.hpp"
//   using namespace qs::strategy;
//   void register_my_team(TeamRegistry& team) {
//     team.add_predicate("ball_ahead", [](const TeamContext& c) {
//       return c.world.ball.known && c.world.ball.p_Body.x() > 0; });
//     team.add_role("striker", [](const TeamContext& c) {
//       return c.behaviours.kicker(c.world); });
//   }
//   QS_TEAM_LIBRARY(register_my_team)
//
// Reads:    nothing itself; the registered functions read the robot's own WorldModel and
//           Situation (the predicates of the latest decision).
// Provides: TeamRegistry (names -> roles and predicates), TeamContext.
// Cost:     a role's behaviour runs on every strategy call (each 10 ms tick), a predicate
//           once per decision (200 ms), on the robot's locomotion thread: keep them to tens
//           of microseconds.
// Roles take the Role values after the built-in ones (common/util/game.hpp: team_role(k)),
// at most kMaxTeamRoles; they travel in RobotStatus.role and role_seconds like the others.
// Determinism: a role or predicate must depend on its arguments only (no clocks, no global
// random numbers) so that a seeded lockstep match stays reproducible.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/util/game.hpp"
#include "common/util/robot_id.hpp"
#include "services/robot/strategy/behaviours.hpp"
#include "services/robot/strategy/predicates.hpp"
#include "services/robot/strategy/strategy_io.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {

// Raised whenever what a library sees of the strategy changes incompatibly.
inline constexpr uint32_t kTeamApiVersion = 1;

// The version and the layouts a library was compiled with; a library whose fingerprint
// differs from the program's is refused (one line, exit 2) instead of crashing later.
constexpr uint64_t team_abi_fingerprint() {
  uint64_t h = 0xcbf29ce484222325ULL ^ kTeamApiVersion;
  for (uint64_t v :
       {sizeof(WorldModel), sizeof(Situation), sizeof(StrategyOutput), sizeof(Behaviours),
        sizeof(BehaviourParams), sizeof(std::string), sizeof(std::function<void()>)})
    h = (h ^ v) * 0x100000001b3ULL;
  return h;
}

// What a role's behaviour (each call) and a predicate (each decision) get.
struct TeamContext {
  const WorldModel& world;     // the robot's beliefs: body-frame objects, field-frame pose
  const Situation& situation;  // the built-in predicates of the decision (the latest one)
  Behaviours& behaviours;      // the built-in roles and primitives to build on
  const RobotKey& robot;
  double field_length, field_width;  // m (TeamFrame(robot.team) turns field into team frame)
  double role_time;                  // s of simulated time since the current role was chosen
};

using RoleBehaviour = std::function<StrategyOutput(const TeamContext&)>;
using TeamPredicate = std::function<bool(const TeamContext&)>;

class TeamRegistry {
 public:
  explicit TeamRegistry(std::string name = "") : name_(std::move(name)) {}

  // Adds a role; `name` is [a-z0-9_]+ and no built-in role's or earlier role's name.
  // Throws std::invalid_argument otherwise or past kMaxTeamRoles roles.
  TeamRegistry& add_role(const std::string& name, RoleBehaviour behaviour);
  // Adds a yes/no predicate for rule conditions; the same naming rules, no built-in
  // predicate's name; at most 32.
  TeamRegistry& add_predicate(const std::string& name, TeamPredicate predicate);

  const std::string& name() const { return name_; }  // the library, e.g. "my_team"
  // A role by its rule-file name: built-in or this library's.
  std::optional<Role> find_role(const std::string& name) const;
  // The name of any role value: the library's for its roles, role_name() otherwise.
  std::string role_name(Role role) const;
  int find_predicate(const std::string& name) const;  // index, -1 if none
  const std::string& predicate_name(int index) const { return predicates_.at(index).name; }
  size_t role_count() const { return roles_.size(); }
  size_t predicate_count() const { return predicates_.size(); }
  // The behaviour of one of this library's roles (is_team_role(role)).
  StrategyOutput run(Role role, const TeamContext& context) const;
  // Evaluates every predicate (by index) for a decision.
  std::vector<bool> assess(const TeamContext& context) const;
  // Every role name in value order, the built-in ones first: for summaries and reports.
  std::vector<std::string> role_names() const;

 private:
  struct NamedRole {
    std::string name;
    RoleBehaviour behaviour;
  };
  struct NamedPredicate {
    std::string name;
    TeamPredicate predicate;
  };
  void check_name(const std::string& name, const char* what) const;

  std::string name_;
  std::vector<NamedRole> roles_;
  std::vector<NamedPredicate> predicates_;
};

using TeamRegisterFn = void (*)(TeamRegistry&);

// A team compiled into the program instead of loaded from a file: found by name before
// the search path (team_loader.hpp). Use QS_STATIC_TEAM at namespace scope.
struct StaticTeam {
  StaticTeam(const char* name, TeamRegisterFn fn);
};

}  // namespace qs::strategy

// The two C entry points the loader looks up in lib<name>.so.
#define QS_TEAM_LIBRARY(register_fn)                                                   \
  extern "C" uint64_t qs_team_abi() { return ::qs::strategy::team_abi_fingerprint(); } \
  extern "C" void qs_team_register(::qs::strategy::TeamRegistry& registry) {           \
    register_fn(registry);                                                             \
  }

#define QS_STATIC_TEAM(name, register_fn) \
  static const ::qs::strategy::StaticTeam qs_static_team_##register_fn(name, register_fn);
