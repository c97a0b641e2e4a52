// The robot process's conversions from its plain modules to the IDL types of
// idl/perception.idl (the process edge: vision, strategy and locomotion know nothing of
// DDS). Every enum correspondence the casts rely on is checked here at compile time (the
// vocabulary's, Role among them, in common/dds/convert.hpp).
#pragma once

#include <algorithm>
#include <cstdint>

#include "perception.h"
#include "services/robot/strategy/strategy_io.hpp"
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

}  // namespace qs::robot
