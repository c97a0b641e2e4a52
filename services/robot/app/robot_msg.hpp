// The robot process's conversions from its plain modules to the IDL types of
// idl/perception.idl, the vision objects and the belief of the world model (the process edge:
// vision, strategy and locomotion know nothing of DDS). Every enum correspondence the casts rely on
// is checked here at compile time (the vocabulary's, Role among them, in common/dds/convert.hpp).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "perception.h"
#include "services/robot/strategy/strategy_io.hpp"
#include "services/robot/strategy/world_model.hpp"
#include "services/robot/vision/identification.hpp"

namespace qs::robot {

using vision::ObjectLabel;
static_assert(static_cast<int>(ObjectLabel::kBall) == qs_msg_OBJ_BALL);
static_assert(static_cast<int>(ObjectLabel::kBeacon) == qs_msg_OBJ_BEACON);
static_assert(static_cast<int>(ObjectLabel::kGoalYellow) == qs_msg_OBJ_GOAL_YELLOW);
static_assert(static_cast<int>(ObjectLabel::kGoalBlue) == qs_msg_OBJ_GOAL_BLUE);
static_assert(static_cast<int>(ObjectLabel::kPlayerRed) == qs_msg_OBJ_PLAYER_RED);
static_assert(static_cast<int>(ObjectLabel::kPlayerBlue) == qs_msg_OBJ_PLAYER_BLUE);
static_assert(static_cast<int>(ObjectLabel::kEdge) == qs_msg_OBJ_EDGE);

// vision's labels and strategy's percept labels (both plain, joined only here)
using strategy::PerceptLabel;
static_assert(static_cast<int>(ObjectLabel::kBall) == static_cast<int>(PerceptLabel::kBall));
static_assert(static_cast<int>(ObjectLabel::kBeacon) == static_cast<int>(PerceptLabel::kBeacon));
static_assert(static_cast<int>(ObjectLabel::kGoalYellow) ==
              static_cast<int>(PerceptLabel::kGoalYellow));
static_assert(static_cast<int>(ObjectLabel::kGoalBlue) ==
              static_cast<int>(PerceptLabel::kGoalBlue));
static_assert(static_cast<int>(ObjectLabel::kPlayerRed) ==
              static_cast<int>(PerceptLabel::kPlayerRed));
static_assert(static_cast<int>(ObjectLabel::kPlayerBlue) ==
              static_cast<int>(PerceptLabel::kPlayerBlue));
static_assert(static_cast<int>(ObjectLabel::kEdge) == static_cast<int>(PerceptLabel::kEdge));

inline qs_msg_ObjectLabel to_msg(ObjectLabel l) { return static_cast<qs_msg_ObjectLabel>(l); }
inline PerceptLabel to_percept_label(ObjectLabel l) {
  return static_cast<PerceptLabel>(static_cast<int>(l));
}

inline qs_msg_VisionObject to_msg(const vision::ObjectPercept& p) {
  auto u16 = [](int v) { return static_cast<uint16_t>(std::clamp(v, 0, 0xFFFF)); };
  qs_msg_VisionObject m{};
  m.label = to_msg(p.label);
  m.beacon_id = static_cast<uint8_t>(std::clamp(p.beacon_id, 0, 255));
  m.azimuth = p.azimuth;
  m.elevation = p.elevation;
  m.distance = p.distance;
  m.area = p.area;
  m.bbox = qs_msg_BoundingBox{u16(p.bbox.x0), u16(p.bbox.y0), u16(p.bbox.x1), u16(p.bbox.y1)};
  m.too_close = p.too_close;
  return m;
}

// A belief sample that owns its players: msg() points the sequence at them (call it after
// every copy or move).
struct BeliefSample {
  qs_msg_RobotBelief belief{};
  std::vector<qs_msg_PerceivedPlayer> players;
  const qs_msg_RobotBelief& msg() {
    qs_borrow(belief.players, players.data(), static_cast<uint32_t>(players.size()));
    return belief;
  }
};

// What the world model believes at sensor time `now` (s), for robot `key` at `tick`. Field
// positions are the body-frame ones through the pose estimate; ages count from `now`.
inline BeliefSample to_belief(const RobotKey& key, uint32_t tick, double now,
                              const strategy::WorldModel& w) {
  auto age = [&](const strategy::ObjectModel& o) {
    return static_cast<float>(
        std::max(0.0, now - o.last_seen));  // sensor and frame clocks round apart
  };
  BeliefSample b;
  b.belief.robot = dds::to_msg(key);
  b.belief.tick = tick;
  const Pose2& pose = w.self.X_FieldBody;
  b.belief.pose_estimate = {pose.x, pose.y, pose.theta};
  b.belief.pose_sigma = static_cast<float>(w.self.sigma);
  b.belief.heading_sigma = static_cast<float>(w.self.heading_sigma);
  if (w.ball.known) {
    const Eigen::Vector2d p = w.to_field(w.ball.p_Body);
    b.belief.ball = {true,
                     w.ball.seen,
                     p.x(),
                     p.y(),
                     static_cast<float>(w.field_sigma(w.ball)),
                     age(w.ball),
                     static_cast<float>(w.ball.certainty)};
  }
  auto add = [&](const std::vector<strategy::PlayerModel>& players, qs_msg_PlayerSide side) {
    for (const auto& m : players) {
      if (!m.known || b.players.size() >= 16) continue;
      const Eigen::Vector2d p = w.to_field(m.p_Body);
      b.players.push_back(
          {side, p.x(), p.y(), age(m), static_cast<float>(m.certainty), m.seen, m.too_close});
    }
  };
  add(w.partners, qs_msg_PLAYER_PARTNER);
  add(w.opponents, qs_msg_PLAYER_OPPONENT);
  return b;
}

}  // namespace qs::robot
