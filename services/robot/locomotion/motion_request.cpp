#include "services/robot/locomotion/motion_request.hpp"

namespace qs::locomotion {

const char* to_string(GaitKind kind) {
  switch (kind) {
    case GaitKind::kStand:
      return "stand";
    case GaitKind::kForward:
      return "forward";
    case GaitKind::kBackward:
      return "backward";
    case GaitKind::kTurnLeft:
      return "turn-left";
    case GaitKind::kTurnRight:
      return "turn-right";
    case GaitKind::kRotateCcw:
      return "rotate-ccw";
    case GaitKind::kRotateCw:
      return "rotate-cw";
  }
  return "?";
}

const char* to_string(Activity activity) {
  switch (activity) {
    case Activity::kGait:
      return "gait";
    case Activity::kKick:
      return "kick";
    case Activity::kFallen:
      return "fallen";
    case Activity::kStandUp:
      return "stand-up";
  }
  return "?";
}

const char* to_string(FallSide side) {
  switch (side) {
    case FallSide::kNone:
      return "none";
    case FallSide::kLeft:
      return "left";
    case FallSide::kRight:
      return "right";
    case FallSide::kFront:
      return "front";
    case FallSide::kRear:
      return "rear";
    case FallSide::kUpsideDown:
      return "upside-down";
  }
  return "?";
}

const char* to_string(MotionRequest::Motion motion) {
  using M = MotionRequest::Motion;
  switch (motion) {
    case M::kStand:
      return "stand";
    case M::kWalk:
      return "walk";
    case M::kTurnLeft:
      return "turn-left";
    case M::kTurnRight:
      return "turn-right";
    case M::kRotateCcw:
      return "rotate-ccw";
    case M::kRotateCw:
      return "rotate-cw";
    case M::kKick:
      return "kick";
  }
  return "?";
}

const char* to_string(KickDrop drop) {
  switch (drop) {
    case KickDrop::kNone:
      return "none";
    case KickDrop::kFallen:
      return "fallen";
  }
  return "?";
}

}  // namespace qs::locomotion
