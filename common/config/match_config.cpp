#include "common/config/match_config.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "common/config/yaml_config.hpp"
#include "common/util/domain_id.hpp"

namespace qs::config {

namespace {

TeamConfig load_team(const MapReader& m) {
  m.allow_only({"numbers", "program", "rules"});
  TeamConfig t;
  YAML::Node nums = m.node("numbers");
  if (nums.IsDefined()) {
    if (!nums.IsSequence()) m.fail("numbers", "must be a list of robot numbers");
    std::set<int> seen;
    for (const auto& n : nums) {
      int v = 0;
      try {
        v = n.as<int>();
      } catch (const YAML::Exception&) {
        m.fail("numbers", "must hold integers");
      }
      if (v < 1 || v > kMaxRobotNumber)
        m.fail("numbers", "robot number " + std::to_string(v) + " is out of range (1.." +
                              std::to_string(kMaxRobotNumber) + ")");
      if (!seen.insert(v).second) m.fail("numbers", "duplicate robot number " + std::to_string(v));
      t.numbers.push_back(v);
    }
  }
  t.program = m.text("program", t.program);
  if (t.program != "learning" && t.program != "fixed" && t.program != "stand" && t.program != "default")
    m.fail("program", "must be learning, fixed, stand or default");
  t.rules = m.text("rules", t.rules);
  return t;
}

}  // namespace

std::vector<int> numbers_1_to(int n) {
  std::vector<int> v;
  for (int i = 1; i <= n; ++i) v.push_back(i);
  return v;
}

const char* clock_mode_name(ClockMode m) { return m == ClockMode::kLockstep ? "lockstep" : "realtime"; }

ClockMode parse_clock_mode(const std::string& text) {
  if (text == "lockstep") return ClockMode::kLockstep;
  if (text == "realtime") return ClockMode::kRealtime;
  throw ConfigError("unknown clock mode '" + text + "' (expected lockstep or realtime)");
}

std::vector<RobotKey> MatchConfig::robots() const {
  std::vector<RobotKey> r;
  for (int n : red.numbers) r.push_back({Team::kRed, n});
  for (int n : blue.numbers) r.push_back({Team::kBlue, n});
  return r;
}

void MatchConfig::validate() const {
  auto bad = [&](const std::string& field, const std::string& what) {
    throw ConfigError((file.empty() ? std::string("match") : file) + ": " + field + ": " + what);
  };
  if (!(duration > 0 && duration <= 24 * 3600)) bad("duration", std::to_string(duration) + " must lie in (0, 86400] s");
  if (halves < 1 || halves > 4) bad("halves", std::to_string(halves) + " must lie in [1, 4]");
  if (domain > kMaxDomainId) bad("domain", "domain id " + std::to_string(domain) + " is out of range (0.." + std::to_string(kMaxDomainId) + ")");
  if (red.numbers.size() + blue.numbers.size() == 0) bad("teams", "no robot in the match");
  for (const auto* t : {&red, &blue}) {
    std::set<int> seen;
    for (int n : t->numbers) {
      if (n < 1 || n > kMaxRobotNumber) bad("numbers", "robot number " + std::to_string(n) + " is out of range (1.." + std::to_string(kMaxRobotNumber) + ")");
      if (!seen.insert(n).second) bad("numbers", "duplicate robot " + std::string(t == &red ? "red/" : "blue/") + std::to_string(n));
    }
  }
  if (!(physics_step > 0 && physics_step <= 0.01)) bad("physics_step", std::to_string(physics_step) + " must lie in (0, 0.01] s");
  if (!(tick >= physics_step && tick <= 0.05)) bad("tick", std::to_string(tick) + " must lie in [physics_step, 0.05] s");
  const double ratio = tick / physics_step;
  if (std::abs(ratio - std::round(ratio)) > 1e-6) bad("tick", "must be a whole number of physics steps");
  if (!(camera_rate > 0 && camera_rate <= 1.0 / tick)) bad("camera_rate", "must lie in (0, 1/tick]");
  if (camera_width < 16 || camera_width > 640 || camera_height < 16 || camera_height > 480)
    bad("camera", "size " + std::to_string(camera_width) + "x" + std::to_string(camera_height) + " must lie within 16x16..640x480");
  if (!(tick_deadline > 0 && tick_deadline <= 60)) bad("tick_deadline", "must lie in (0, 60] s");
  if (!(lost_after_s > 0)) bad("lost_after_s", "must be positive");
  if (camera_every < 1 || camera_every > 100000)
    bad("camera_every",
        std::to_string(camera_every) + " must lie in [1, 100000] (1 = every frame)");
  if (seed > kMaxSeed)
    bad("seed", std::to_string(seed) + " must lie in [0, " + std::to_string(kMaxSeed) + "]");
  if (!(join_timeout >= 1 && join_timeout <= 3600)) bad("join_timeout", "must lie in [1, 3600] s");
  if (!(start_timeout >= 1 && start_timeout <= 3600))
    bad("start_timeout_s", "must lie in [1, 3600] s");
  if (!(learning.epsilon >= 0 && learning.epsilon < 1)) bad("learning.epsilon", "must lie in [0, 1)");
  if (!(learning.C >= 0 && learning.C <= 1e6)) bad("learning.C", "must lie in [0, 1e6]");
  if (!(learning.B >= 0 && learning.B <= 1e7)) bad("learning.B", "must lie in [0, 1e7]");
}

std::string calibration_for_field(const std::string& field_path) {
  std::string kind = "overhead";
  try {
    const YAML::Node lighting = YAML::LoadFile(field_path)["lighting"];
    if (lighting.IsMap() && lighting["kind"].IsScalar()) kind = lighting["kind"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "deploy/calibration/" + kind + ".yaml";
}

MatchConfig load_match_config(const std::string& path) {
  const YAML::Node root = load_file(path);
  MapReader m(root, path);
  m.allow_only({"name", "duration", "halves", "seed", "mode", "domain", "log", "field", "robot_model",
                "calibration", "teams", "timing", "camera", "referee", "monitor", "learning"});
  MatchConfig c;
  c.file = path;
  c.name = m.text("name", c.name);
  c.duration = m.number_in("duration", c.duration, 1e-3, 86400);
  c.halves = m.integer_in("halves", c.halves, 1, 4);
  c.seed = static_cast<uint64_t>(
      m.number_in("seed", static_cast<double>(c.seed), 0, static_cast<double>(kMaxSeed)));
  if (static_cast<double>(c.seed) != m.number("seed", static_cast<double>(c.seed)))
    m.fail("seed", "must be a whole number");
  const std::string mode = m.text("mode", clock_mode_name(c.mode));
  if (mode != "lockstep" && mode != "realtime") m.fail("mode", "must be lockstep or realtime");
  c.mode = parse_clock_mode(mode);
  c.domain = static_cast<uint32_t>(m.integer_in("domain", static_cast<int>(c.domain), 0, static_cast<int>(kMaxDomainId)));
  c.log = m.text("log", c.log);
  c.field = m.text("field", c.field);
  c.robot_model = m.text("robot_model", c.robot_model);
  const std::string calibration = m.text("calibration", "auto");
  c.calibration = calibration == "auto" ? calibration_for_field(c.field) : calibration;
  if (m.has("teams")) {
    MapReader teams = m.map("teams");
    teams.allow_only({"red", "blue"});
    if (teams.has("red")) c.red = load_team(teams.map("red"));
    if (teams.has("blue")) c.blue = load_team(teams.map("blue"));
  }
  if (m.has("timing")) {
    MapReader t = m.map("timing");
    t.allow_only({"tick", "physics_step", "tick_deadline", "join_timeout", "start_timeout_s"});
    c.tick = t.number_in("tick", c.tick, 1e-4, 0.05);
    c.physics_step = t.number_in("physics_step", c.physics_step, 1e-4, 0.01);
    c.tick_deadline = t.number_in("tick_deadline", c.tick_deadline, 1e-3, 60);
    c.join_timeout = t.number_in("join_timeout", c.join_timeout, 1, 3600);
    c.start_timeout = t.number_in("start_timeout_s", c.start_timeout, 1, 3600);
  }
  if (m.has("camera")) {
    MapReader t = m.map("camera");
    t.allow_only({"rate", "width", "height"});
    c.camera_rate = t.number_in("rate", c.camera_rate, 0.1, 100);
    c.camera_width = t.integer_in("width", c.camera_width, 16, 640);
    c.camera_height = t.integer_in("height", c.camera_height, 16, 480);
  }
  if (m.has("referee")) {
    MapReader t = m.map("referee");
    t.allow_only({"ball_stuck_s", "fallen_reset_s", "lost_after_s"});
    c.ball_stuck_s = t.number_in("ball_stuck_s", c.ball_stuck_s, 0.1, 3600);
    c.fallen_reset_s = t.number_in("fallen_reset_s", c.fallen_reset_s, 0, 3600);
    c.lost_after_s = t.number_in("lost_after_s", c.lost_after_s, 0.1, 3600);
  }
  if (m.has("monitor")) {
    MapReader t = m.map("monitor");
    t.allow_only({"camera_every"});
    c.camera_every = t.integer_in("camera_every", c.camera_every, 1, 100000);
  }
  if (m.has("learning")) {
    MapReader t = m.map("learning");
    t.allow_only({"C", "B", "epsilon", "weights_dir"});
    c.learning.C = t.number_in("C", c.learning.C, 0, 1e6);
    c.learning.B = t.number_in("B", c.learning.B, 0, 1e7);
    c.learning.epsilon = t.number_in("epsilon", c.learning.epsilon, 0, 0.999);
    c.learning.weights_dir = t.text("weights_dir", c.learning.weights_dir);
  }
  c.validate();
  return c;
}

}  // namespace qs::config
