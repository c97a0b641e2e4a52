// The rogue samples of the bounded-input and security tests: a camera frame and a joint
// command numbered far in the future (1000000), as an attacker on the domain would write
// them, and a regex capture to read the counts the processes print. Header only; costs
// nothing until called.
#pragma once

#include <cstring>
#include <regex>
#include <string>
#include <vector>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/util/robot_id.hpp"

namespace qs::itest {

inline constexpr uint32_t kFarFuture = 1000000;

// The first group of `pattern` in `text`, "" when it does not match.
inline std::string capture(const std::string& text, const std::string& pattern) {
  std::smatch m;
  return std::regex_search(text, m, std::regex(pattern)) ? m[1].str() : "";
}

// A 176 x 144 YUYV frame for `robot` numbered kFarFuture, borrowing `pixels` (kept alive by
// the caller, 176 * 144 * 2 bytes).
inline qs_msg_CameraFrame far_future_frame(RobotKey robot, std::vector<uint8_t>& pixels) {
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.robot = dds::to_msg(robot);
  f.frame = kFarFuture;
  f.tick = kFarFuture;
  f.layout = qs_msg_PIXEL_YUYV;
  f.width = 176;
  f.height = 144;
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  return f;
}

// A joint command for `robot` (every joint at 0) for tick kFarFuture.
inline qs_msg_JointCommand far_future_command(RobotKey robot) {
  qs_msg_JointCommand c;
  std::memset(&c, 0, sizeof c);
  c.robot = dds::to_msg(robot);
  c.tick = kFarFuture;
  return c;
}

}  // namespace qs::itest
