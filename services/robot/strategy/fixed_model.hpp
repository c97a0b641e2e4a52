// The blue team's fixed four-point model of the paper, the opponent of the learning
// experiments. Every decision (200 ms) picks one case, in this order:
//   (3) ball lost (certainty below min_certainty):            search;
//   (4) ball on the other wing's side while I play a wing:    wait, facing the ball
//       (left wing and ball right of the team-frame axis by more than wing_dead_band,
//        or the mirror case);
//   (1) ball in my half (team frame x < 0):                   stand between ball and my goal;
//       (between defend and attack the half changes only when the ball lies half_hysteresis
//        beyond the halfway line: a ball on the line otherwise flipped the case with every
//        bit of noise, and the robot rotated one way and back for 15 s, the ball untouched)
//   (2) ball in the other half: place myself behind the ball so that I see it in front of
//       me toward the opponent goal, then kick (the kicker behaviour).
// "Left" and "right" are the team's own, looking at the goal it attacks. The wing comes
// from the robot number: 1 plays in the centre (never waits), even numbers the left wing,
// odd numbers from 3 the right wing.
//
// Reads: WorldModel (the robot's own perception, as for the learning team).
// Provides: the case; Behaviours turns it into motion.
#pragma once

#include <optional>

#include "common/util/game.hpp"
#include "services/robot/strategy/world_model.hpp"

namespace qs::strategy {

enum class FixedCase {
  kDefend,  // (1) between ball and own goal
  kAttack,  // (2) behind the ball toward the opponent goal, kick
  kSearch,  // (3)
  kWait,    // (4)
};
const char* fixed_case_name(FixedCase c);  // "defend", "attack", "search", "wait"

enum class Wing { kCentre, kLeft, kRight };
Wing wing_of(int number);
const char* wing_name(Wing w);

struct FixedModelParams {
  double min_certainty = 0.3;    // below this the ball is lost
  double wing_dead_band = 0.15;  // m, |y| of the ball (team frame) within which nobody waits
  double half_hysteresis = 0.1;  // m, see (1) above
};

// `previous`: the case chosen last (for the hysteresis between defend and attack).
FixedCase choose_fixed_case(const WorldModel& world, Wing wing, const FixedModelParams& params,
                            std::optional<FixedCase> previous = std::nullopt);
// The role reported for a case: defend -> defender, attack -> kicker, search -> search,
// wait -> none.
Role role_of(FixedCase c);

}  // namespace qs::strategy
