// Conversion of vision percepts to the IDL types of idl/perception.idl, for the robot
// program's DDS adapter (the vision library itself knows nothing of DDS).
#pragma once

#include <algorithm>
#include <cstdint>

#include "perception.h"
#include "services/robot/vision/identification.hpp"

namespace qs::vision {

static_assert(static_cast<int>(ObjectLabel::kBall) == qs_msg_OBJ_BALL);
static_assert(static_cast<int>(ObjectLabel::kBeacon) == qs_msg_OBJ_BEACON);
static_assert(static_cast<int>(ObjectLabel::kGoalYellow) == qs_msg_OBJ_GOAL_YELLOW);
static_assert(static_cast<int>(ObjectLabel::kGoalBlue) == qs_msg_OBJ_GOAL_BLUE);
static_assert(static_cast<int>(ObjectLabel::kPlayerRed) == qs_msg_OBJ_PLAYER_RED);
static_assert(static_cast<int>(ObjectLabel::kPlayerBlue) == qs_msg_OBJ_PLAYER_BLUE);
static_assert(static_cast<int>(ObjectLabel::kEdge) == qs_msg_OBJ_EDGE);

inline qs_msg_ObjectLabel to_msg(ObjectLabel l) { return static_cast<qs_msg_ObjectLabel>(l); }

inline qs_msg_VisionObject to_msg(const ObjectPercept& p) {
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

}  // namespace qs::vision
