#include "services/robot/strategy/team_api.hpp"

#include <stdexcept>

#include "services/robot/strategy/rule_set.hpp"
#include "services/robot/strategy/team_static.hpp"

namespace qs::strategy {

namespace {
constexpr size_t kMaxTeamPredicates = 32;
}  // namespace

void TeamRegistry::check_name(const std::string& name, const char* what) const {
  const std::string where = "team library '" + name_ + "': " + what + " '" + name + "'";
  if (!is_identifier(name)) throw std::invalid_argument(where + ": must be made of a-z, 0-9 and _");
  if (parse_role(name) || name == "none" || find_role(name))
    throw std::invalid_argument(where + ": is the name of a role already");
  if (parse_predicate(name) || parse_distance(name) || find_predicate(name) >= 0)
    throw std::invalid_argument(where + ": is the name of a predicate already");
}

TeamRegistry& TeamRegistry::add_role(const std::string& name, RoleBehaviour behaviour) {
  check_name(name, "role");
  if (roles_.size() >= static_cast<size_t>(kMaxTeamRoles))
    throw std::invalid_argument("team library '" + name_ + "': role '" + name + "': at most " +
                                std::to_string(kMaxTeamRoles) + " roles");
  if (!behaviour)
    throw std::invalid_argument("team library '" + name_ + "': role '" + name + "': no behaviour");
  roles_.push_back({name, std::move(behaviour)});
  return *this;
}

TeamRegistry& TeamRegistry::add_predicate(const std::string& name, TeamPredicate predicate) {
  check_name(name, "predicate");
  if (predicates_.size() >= kMaxTeamPredicates)
    throw std::invalid_argument("team library '" + name_ + "': predicate '" + name + "': at most " +
                                std::to_string(kMaxTeamPredicates) + " predicates");
  if (!predicate)
    throw std::invalid_argument("team library '" + name_ + "': predicate '" + name +
                                "': no function");
  predicates_.push_back({name, std::move(predicate)});
  return *this;
}

std::optional<Role> TeamRegistry::find_role(const std::string& name) const {
  if (const auto r = parse_role(name)) return r;
  for (size_t i = 0; i < roles_.size(); ++i)
    if (roles_[i].name == name) return team_role(static_cast<int>(i));
  return std::nullopt;
}

std::string TeamRegistry::role_name(Role role) const {
  const int k = static_cast<int>(role) - kRoleCount;
  if (k >= 0 && k < static_cast<int>(roles_.size())) return roles_[k].name;
  return qs::role_name(role);
}

int TeamRegistry::find_predicate(const std::string& name) const {
  for (size_t i = 0; i < predicates_.size(); ++i)
    if (predicates_[i].name == name) return static_cast<int>(i);
  return -1;
}

StrategyOutput TeamRegistry::run(Role role, const TeamContext& context) const {
  return roles_.at(static_cast<size_t>(role) - kRoleCount).behaviour(context);
}

std::vector<bool> TeamRegistry::assess(const TeamContext& context) const {
  std::vector<bool> flags(predicates_.size());
  for (size_t i = 0; i < predicates_.size(); ++i) flags[i] = predicates_[i].predicate(context);
  return flags;
}

std::vector<std::string> TeamRegistry::role_names() const {
  std::vector<std::string> names;
  for (int i = 0; i < kRoleCount + static_cast<int>(roles_.size()); ++i)
    names.push_back(role_name(static_cast<Role>(i)));
  return names;
}

StaticTeam::StaticTeam(const char* name, TeamRegisterFn fn) { static_teams()[name] = fn; }

}  // namespace qs::strategy
