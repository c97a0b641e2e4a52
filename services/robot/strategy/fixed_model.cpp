#include "services/robot/strategy/fixed_model.hpp"

namespace qs::strategy {

const char* fixed_case_name(FixedCase c) {
  switch (c) {
    case FixedCase::kDefend:
      return "defend";
    case FixedCase::kAttack:
      return "attack";
    case FixedCase::kSearch:
      return "search";
    case FixedCase::kWait:
      return "wait";
  }
  return "?";
}

Wing wing_of(int number) {
  if (number == 1) return Wing::kCentre;
  return number % 2 == 0 ? Wing::kLeft : Wing::kRight;
}

const char* wing_name(Wing w) {
  switch (w) {
    case Wing::kCentre:
      return "centre";
    case Wing::kLeft:
      return "left";
    case Wing::kRight:
      return "right";
  }
  return "?";
}

FixedCase choose_fixed_case(const WorldModel& world, Wing wing, const FixedModelParams& params,
                            std::optional<FixedCase> previous) {
  if (!world.ball.known || world.ball.certainty < params.min_certainty) return FixedCase::kSearch;
  const Eigen::Vector2d p_TeamBall =
      TeamFrame(world.team).to_team(world.to_field(world.ball.p_Body));
  if (wing == Wing::kLeft && p_TeamBall.y() < -params.wing_dead_band) return FixedCase::kWait;
  if (wing == Wing::kRight && p_TeamBall.y() > params.wing_dead_band) return FixedCase::kWait;
  if (previous == FixedCase::kDefend && p_TeamBall.x() < params.half_hysteresis)
    return FixedCase::kDefend;
  if (previous == FixedCase::kAttack && p_TeamBall.x() > -params.half_hysteresis)
    return FixedCase::kAttack;
  return p_TeamBall.x() < 0 ? FixedCase::kDefend : FixedCase::kAttack;
}

Role role_of(FixedCase c) {
  switch (c) {
    case FixedCase::kDefend:
      return Role::kDefender;
    case FixedCase::kAttack:
      return Role::kKicker;
    case FixedCase::kSearch:
      return Role::kSearch;
    case FixedCase::kWait:
      return Role::kNone;
  }
  return Role::kNone;
}

}  // namespace qs::strategy
