// The viewer's wire-to-page conversions: each recorded or live sample becomes the JSON the
// page draws (docs/viewer.md lists every field). A process edge: reads the IDL types
// (idl/*.idl) and the field model, writes nlohmann::json and PNG bytes; allocates per call,
// costs microseconds (a camera image: one YUYV -> RGB conversion and a PNG encoding, ~1 ms).
//
// Frames and units: field frame (x toward the blue goal, y left seen from red), m and rad;
// camera boxes in image pixels.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "common/dds/types.hpp"
#include "common/model/field_model.hpp"
#include "common/util/robot_id.hpp"
#include "services/viewer/match_context.hpp"

namespace qs::viewer {

using nlohmann::json;

// The field to draw: carpet, walls, goals, the six beacons with their band colours (CSS).
json field_json(const model::FieldModel& field);
// "red/2" of a wire id.
std::string robot_name(const qs_msg_RobotId& id);
// Heading (rad, counter-clockwise from +x) of a body-to-field quaternion.
double yaw_of(const qs_msg_Quaternion& q);
// Ball and every robot's true pose: {tick, time, ball{x,y,z}, robots[{robot, team, number,
// x, y, theta, fallen, lost}]}.
json truth_json(const qs_msg_GroundTruth& truth);
// Score, half, clock, phase: {tick, time, duration, half, score{red, blue}, phase, clock, ...}.
json game_json(const qs_msg_GameState& game);
// One referee event: {seq, tick, time, kind, team, robot ("" if none), detail}.
json event_json(const qs_msg_RefereeEvent& event);
// What a robot believes and does: {robot, tick, role, belief{x, y, theta, sigma}
// (null while not localised), ball (null: the believed ball is not on the wire yet),
// players ([]: the perceived players likewise), rules[{name, weight}], selected_rule,
// falls, touches, goals, fallen, gait}. The match context names rule_weights by index
// (its team's rules) and the role (its team library's roles, else the built-in names).
json status_json(const qs_msg_RobotStatus& status, const MatchContext& context);
// Puts what a robot believes (its RobotBelief) into its status JSON: "ball" (null when it
// knows of none) with x, y, sigma, age, certainty, seen; "players" it perceives; the
// heading sigma beside the believed pose.
void add_belief(json& status, const qs_msg_RobotBelief& belief);
// A vision report's objects: [{label, beacon, box[x0, y0, x1, y1], distance (null if not
// estimated), azimuth, too_close}].
json vision_objects_json(const qs_msg_VisionReport& report);
// The frame as a 24-bit BMP (YUYV or YUV444 shown as RGB), which costs no compression and
// no image library; empty if the frame is malformed.
std::vector<uint8_t> camera_bmp(const qs_msg_CameraFrame& frame);
// Base64 of bytes (for an image inside a JSON answer).
std::string base64(const std::vector<uint8_t>& bytes);

}  // namespace qs::viewer
