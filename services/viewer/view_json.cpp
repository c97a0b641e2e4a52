#include "services/viewer/view_json.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/dds/convert.hpp"
#include "common/util/game.hpp"

namespace qs::viewer {

namespace {

std::string css(const model::Rgb& c) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", static_cast<int>(c.r), static_cast<int>(c.g),
                static_cast<int>(c.b));
  return buf;
}

const char* phase_text(qs_msg_GamePhase p) {
  static const char* names[] = {"initial", "kickoff", "playing", "halftime", "finished"};
  return dds::valid_phase(p) ? names[p] : "?";
}

const char* event_text(qs_msg_RefereeEventKind k) {
  static const char* names[] = {"goal",       "ball_touched", "robot_fallen",    "robot_reset",
                                "robot_lost", "robot_joined", "ball_reset",      "kickoff",
                                "halftime",   "match_end",    "command_rejected"};
  return dds::valid_kind(k) ? names[k] : "?";
}

const char* label_text(qs_msg_ObjectLabel l) {
  static const char* names[] = {"ball",       "beacon",      "goal_yellow", "goal_blue",
                                "player_red", "player_blue", "edge"};
  return l >= qs_msg_OBJ_BALL && l <= qs_msg_OBJ_EDGE ? names[l] : "?";
}

const char* gait_text(qs_msg_GaitMode g) {
  static const char* names[] = {"stand",     "forward",    "backward", "turn_left", "turn_right",
                                "rotate_cw", "rotate_ccw", "kick",     "recovery"};
  return g >= qs_msg_GAIT_STAND && g <= qs_msg_GAIT_RECOVERY ? names[g] : "?";
}

// A float for JSON: finite values as they are, anything else as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

}  // namespace

json field_json(const model::FieldModel& f) {
  json beacons = json::array();
  for (const auto& b : f.beacons)
    beacons.push_back({{"id", b.id},
                       {"name", b.name},
                       {"x", b.position.x()},
                       {"y", b.position.y()},
                       {"top", css(f.colour(b.top))},
                       {"bottom", css(f.colour(b.bottom))}});
  json goals = json::array();
  for (const auto& g : f.goals) goals.push_back({{"colour", css(f.colour(g.colour))}, {"x", g.x}});
  return {{"name", f.name},
          {"length", f.length},
          {"width", f.width},
          {"wall_thickness", f.wall_thickness},
          {"goal_width", f.goal_width},
          {"goal_depth", f.goal_depth},
          {"beacon_radius", f.beacon_radius},
          {"ball_radius", f.ball.radius},
          {"carpet", css(f.colour("carpet"))},
          {"wall", css(f.colour("wall"))},
          {"ball", css(f.colour("orange"))},
          {"red", css(f.colour("red"))},
          {"blue", css(f.colour("dark-blue"))},
          {"beacons", beacons},
          {"goals", goals}};
}

std::string robot_name(const qs_msg_RobotId& id) { return dds::from_msg(id).name(); }

double yaw_of(const qs_msg_Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

json truth_json(const qs_msg_GroundTruth& t) {
  json robots = json::array();
  for (uint32_t i = 0; i < t.robots._length; ++i) {
    const qs_msg_RobotTruth& r = t.robots._buffer[i];
    robots.push_back({{"robot", robot_name(r.robot)},
                      {"team", team_name(dds::from_msg(r.robot.team))},
                      {"number", r.robot.number},
                      {"x", r.trunk.position.x},
                      {"y", r.trunk.position.y},
                      {"theta", yaw_of(r.trunk.orientation)},
                      {"fallen", r.fallen},
                      {"lost", r.lost}});
  }
  return {{"tick", t.tick},
          {"time", t.match_time},
          {"ball", {{"x", t.ball.position.x}, {"y", t.ball.position.y}, {"z", t.ball.position.z}}},
          {"robots", robots}};
}

json game_json(const qs_msg_GameState& g) {
  return {{"tick", g.tick},
          {"time", g.match_time},
          {"duration", g.duration},
          {"half", g.half},
          {"score", {{"red", g.score_red}, {"blue", g.score_blue}}},
          {"phase", phase_text(g.phase)},
          {"clock", g.clock == qs_msg_CLOCK_MODE_LOCKSTEP ? "lockstep" : "realtime"},
          {"kickoff", team_name(dds::from_msg(g.kickoff))},
          {"robots_alive", g.robots_alive},
          {"robots_total", g.robots_total},
          {"real_time_factor", number(g.real_time_factor)},
          {"seed", g.seed}};
}

json event_json(const qs_msg_RefereeEvent& e) {
  return {{"seq", e.seq},
          {"tick", e.tick},
          {"time", e.match_time},
          {"kind", event_text(e.kind)},
          {"team", team_name(dds::from_msg(e.team))},
          {"robot", e.has_robot ? robot_name(e.robot) : ""},
          {"detail", std::string(e.detail)}};
}

json status_json(const qs_msg_RobotStatus& s, const MatchContext& context) {
  const std::string team = team_name(dds::from_msg(s.robot.team));
  static const std::vector<std::string> none;
  const auto rule_list = context.rules.find(team);
  const auto role_list = context.roles.find(team);
  const std::vector<std::string>& rule_names =
      rule_list == context.rules.end() ? none : rule_list->second;
  const std::vector<std::string>& role_names =
      role_list == context.roles.end() ? none : role_list->second;
  json rules = json::array();
  for (uint32_t i = 0; i < s.rule_weights._length; ++i)
    rules.push_back({{"name", i < rule_names.size() ? rule_names[i] : "rule " + std::to_string(i)},
                     {"weight", number(s.rule_weights._buffer[i])}});
  json belief = nullptr;
  if (s.pose_sigma >= 0)
    belief = {{"x", s.pose_estimate.x},
              {"y", s.pose_estimate.y},
              {"theta", s.pose_estimate.theta},
              {"sigma", number(s.pose_sigma)}};
  const bool role_ok = dds::valid_role(s.role);
  const auto role = static_cast<size_t>(s.role);
  return {{"robot", robot_name(s.robot)},
          {"tick", s.tick},
          {"role", !role_ok                   ? std::string("?")
                   : role < role_names.size() ? role_names[role]
                                              : std::string(role_name(dds::from_msg(s.role)))},
          {"belief", belief},
          {"ball", nullptr},
          {"players", json::array()},
          {"rules", rules},
          {"selected_rule", s.selected_rule},
          {"falls", s.falls},
          {"touches", s.touches},
          {"goals", s.goals},
          {"fallen", s.fallen},
          {"gait", gait_text(s.gait)}};
}

void add_belief(json& status, const qs_msg_RobotBelief& b) {
  status["ball"] = b.ball.known ? json{{"x", number(b.ball.x)},
                                       {"y", number(b.ball.y)},
                                       {"sigma", number(b.ball.sigma)},
                                       {"age", number(b.ball.age)},
                                       {"certainty", number(b.ball.certainty)},
                                       {"seen", static_cast<bool>(b.ball.seen)}}
                                : json(nullptr);
  json players = json::array();
  for (uint32_t i = 0; i < b.players._length; ++i) {
    const qs_msg_PerceivedPlayer& p = b.players._buffer[i];
    players.push_back({{"side", p.side == qs_msg_PLAYER_PARTNER ? "partner" : "opponent"},
                       {"x", number(p.x)},
                       {"y", number(p.y)},
                       {"age", number(p.age)},
                       {"seen", static_cast<bool>(p.seen)},
                       {"too_close", static_cast<bool>(p.too_close)}});
  }
  status["players"] = players;
  if (status.contains("belief") && status["belief"].is_object())
    status["belief"]["heading_sigma"] = number(b.heading_sigma);
}

json vision_objects_json(const qs_msg_VisionReport& r) {
  json out = json::array();
  for (uint32_t i = 0; i < r.objects._length; ++i) {
    const qs_msg_VisionObject& o = r.objects._buffer[i];
    out.push_back({{"label", label_text(o.label)},
                   {"beacon", o.beacon_id},
                   {"box", {o.bbox.x0, o.bbox.y0, o.bbox.x1, o.bbox.y1}},
                   {"distance", o.distance >= 0 ? number(o.distance) : json(nullptr)},
                   {"azimuth", number(o.azimuth)},
                   {"too_close", o.too_close}});
  }
  return out;
}

namespace {

void put_le(std::vector<uint8_t>& out, size_t at, uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[at + i] = static_cast<uint8_t>(v >> (8 * i));
}

uint8_t clip_byte(double v) { return static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

}  // namespace

std::vector<uint8_t> camera_bmp(const qs_msg_CameraFrame& f) {
  const int w = f.width, h = f.height;
  const bool yuyv = f.layout == qs_msg_PIXEL_YUYV;
  const size_t need = static_cast<size_t>(w) * h * (yuyv ? 2 : 3);
  if (w <= 0 || h <= 0 || (yuyv && w % 2) || f.data._length < need) return {};
  // a 24-bit BMP: 54 bytes of headers, then bottom-up rows of BGR padded to 4 bytes
  const size_t row = (3 * static_cast<size_t>(w) + 3) & ~size_t{3}, size = 54 + row * h;
  std::vector<uint8_t> out(size, 0);
  out[0] = 'B';
  out[1] = 'M';
  put_le(out, 2, static_cast<uint32_t>(size), 4);
  put_le(out, 10, 54, 4);  // where the pixels start
  put_le(out, 14, 40, 4);  // BITMAPINFOHEADER
  put_le(out, 18, static_cast<uint32_t>(w), 4);
  put_le(out, 22, static_cast<uint32_t>(h), 4);
  put_le(out, 26, 1, 2);   // planes
  put_le(out, 28, 24, 2);  // bits per pixel
  put_le(out, 34, static_cast<uint32_t>(row * h), 4);
  const uint8_t* d = f.data._buffer;
  for (int r = 0; r < h; ++r) {
    uint8_t* px = out.data() + 54 + row * (h - 1 - r);
    for (int c = 0; c < w; ++c, px += 3) {
      const size_t i = static_cast<size_t>(r) * w + c;
      const uint8_t* pair = d + 2 * (i & ~size_t{1});
      const double y = yuyv ? ((i & 1) ? pair[2] : pair[0]) : d[3 * i];
      const double u = (yuyv ? pair[1] : d[3 * i + 1]) - 128.0;
      const double v = (yuyv ? pair[3] : d[3 * i + 2]) - 128.0;
      // the inverse of the renderer's Y = 0.299 R + 0.587 G + 0.114 B, U = 128 + 0.492 (B - Y),
      // V = 128 + 0.877 (R - Y) (OpenCV's COLOR_BGR2YUV)
      const double red = y + v / 0.877, blue = y + u / 0.492;
      const double green = (y - 0.299 * red - 0.114 * blue) / 0.587;
      px[0] = clip_byte(blue);
      px[1] = clip_byte(green);
      px[2] = clip_byte(red);
    }
  }
  return out;
}

std::string base64(const std::vector<uint8_t>& bytes) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const uint32_t n = (uint32_t{bytes[i]} << 16) |
                       (i + 1 < bytes.size() ? uint32_t{bytes[i + 1]} << 8 : 0) |
                       (i + 2 < bytes.size() ? uint32_t{bytes[i + 2]} : 0);
    out += a[(n >> 18) & 63];
    out += a[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? a[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? a[n & 63] : '=';
  }
  return out;
}

}  // namespace qs::viewer
