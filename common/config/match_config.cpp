#include "common/config/match_config.hpp"

#include <cmath>
#include <set>
#include <sstream>

#include "common/config/yaml_config.hpp"
#include "common/util/data_dir.hpp"
#include "common/util/domain_id.hpp"

namespace qs::config {

namespace {

// numbers: [1, 2, 3]: integers in 1..kMaxRobotNumber, each once.
void load_numbers(const MapReader& m, TeamConfig& t) {
  YAML::Node nums = m.node("numbers");
  if (!nums.IsDefined()) return;
  if (!nums.IsSequence()) m.fail("numbers", "must be a list of robot numbers");
  std::set<int> seen;
  t.numbers.clear();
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

std::string list_text(const std::vector<int>& v) {
  std::string s;
  for (int n : v) s += (s.empty() ? "" : ", ") + std::to_string(n);
  return "[" + s + "]";
}

const Schema<TeamConfig>& team_schema() {
  using T = TeamConfig;
  static const Schema<T> schema = [] {
    Schema<T> s("one team");
    s.custom(
         "numbers", "list of integers", "", [](const T& t) { return list_text(t.numbers); },
         "1.." + std::to_string(kMaxRobotNumber) + ", each once", "the team's robot numbers",
         load_numbers, [](YAML::Emitter& out, const T& t) { out << YAML::Flow << t.numbers; })
        .text("program", &T::program,
              "learning (weighted rules), fixed (four-point model), stand; default: red learning, "
              "blue fixed",
              {"learning", "fixed", "stand", "default"})
        .text("rules", &T::rules, "rule file of the learning program")
        .text("library", &T::library,
              "team library adding roles and predicates the rule file may name: lib<NAME>.so "
              "in $QS_TEAM_PATH or <prefix>/lib/quadsoccer/teams, or a path to the .so; \"\" "
              "for none (docs/your-team.md)");
    return s;
  }();
  return schema;
}

// seed: a whole number in [0, kMaxSeed] (exact as a YAML number).
void load_seed(const MapReader& m, MatchConfig& c) {
  c.seed = static_cast<uint64_t>(
      m.number_in("seed", static_cast<double>(c.seed), 0, static_cast<double>(kMaxSeed)));
  if (static_cast<double>(c.seed) != m.number("seed", static_cast<double>(c.seed)))
    m.fail("seed", "must be a whole number");
}

// calibration: a file, or auto (also when the key is absent): the field's own.
void load_calibration(const MapReader& m, MatchConfig& c) {
  const std::string calibration = m.text("calibration", "auto");
  c.calibration = calibration == "auto" ? calibration_for_field(c.field) : calibration;
}

using M = MatchConfig;

// timing:, camera: and monitor:, whose keys are MatchConfig's own members.
Schema<M> timing_schema() {
  Schema<M> timing("the simulator's clock and the start's bounds");
  timing.number("tick", &M::tick, "s", 1e-4, 0.05, "control period: sensors out, commands in")
      .number("physics_step", &M::physics_step, "s", 1e-4, 0.01,
              "physics integration step; tick is a whole number of them")
      .integer("physics_threads", &M::physics_threads, "", 1, 16,
               "threads that step robots not in contact (separate islands) side by side, the "
               "same result bit for bit; only for idle cores (on a loaded machine the extra "
               "thread waits for a core and each step takes longer)")
      .number("tick_deadline", &M::tick_deadline, "s", 1e-3, 60,
              "wall time a lockstep tick waits for a live robot's command")
      .number("join_timeout", &M::join_timeout, "s", 1, 3600,
              "wall time the simulator waits for every robot (run alone)")
      .number("start_timeout_s", &M::start_timeout, "s", 1, 3600,
              "wall time the launcher gives every process to be ready before kick-off");
  return timing;
}

Schema<M> camera_schema() {
  Schema<M> camera("the robots' camera");
  camera.number("rate", &M::camera_rate, "frames/s", 0.1, 100, "camera frames per robot")
      .integer("width", &M::camera_width, "px", 16, 640, "image width")
      .integer("height", &M::camera_height, "px", 16, 480, "image height");
  return camera;
}

Schema<M> monitor_schema() {
  Schema<M> monitor("the recording");
  monitor.integer("camera_every", &M::camera_every, "", 1, 100000,
                  "record every Nth camera frame per robot (1 = all): frames 1, 1 + N, ...; the "
                  "simulator sends the monitor those alone (record/robot/T/N)");
  return monitor;
}

Schema<LearningConfig> learning_schema() {
  using L = LearningConfig;
  Schema<L> learning("the learning program's rule weights");
  learning.number("C", &L::C, "", 0, 1e6, "weight the selected rule gains on a ball touch")
      .number("B", &L::B, "", 0, 1e7, "weight gained on a goal")
      .number("epsilon", &L::epsilon, "", 0, 0.999,
              "decay per 200 ms cycle of rules that did not fire")
      .text("weights_dir", &L::weights_dir,
            "weights loaded at the start and saved at the end (\"\" = neither)");
  return learning;
}

Schema<M> build_match_schema() {
  Schema<M> teams("the robots of each team");
  teams.section("red", &M::red, team_schema()).section("blue", &M::blue, team_schema());
  Schema<M> s("a match: deploy/matches/*.yaml");
  s.text("name", &M::name, "the match's name")
      .number("duration", &M::duration, "s", 1e-3, 86400, "simulated length of the whole match")
      .integer("halves", &M::halves, "", 1, 4, "each lasts duration / halves")
      .custom(
          "seed", "integer", "", [](const M& m) { return std::to_string(m.seed); },
          "[0, " + std::to_string(kMaxSeed) + "]", "seed of every random choice in the match",
          load_seed, [](YAML::Emitter& out, const M& m) { out << m.seed; })
      .choice("mode", &M::mode,
              {{ClockMode::kLockstep, clock_mode_name(ClockMode::kLockstep)},
               {ClockMode::kRealtime, clock_mode_name(ClockMode::kRealtime)}},
              "lockstep: the simulator waits for every command; realtime: the wall clock")
      .integer("domain", &M::domain, "", 0, kMaxDomainId, "DDS domain id")
      .text("log", &M::log, "recording path (SQLite); \"\" = no monitor")
      .text("field", &M::field, "field file")
      .text("robot_model", &M::robot_model, "robot model file")
      .custom(
          "calibration", "text", "", [](const M&) { return std::string("auto"); }, "",
          "vision calibration file; auto = deploy/calibration/<the field's lighting.kind>.yaml",
          load_calibration, [](YAML::Emitter& out, const M& m) { out << m.calibration; })
      .section("teams", teams)
      .section("timing", timing_schema())
      .section("camera", camera_schema())
      .section("referee", &M::referee, referee_schema())
      .section("monitor", monitor_schema())
      .section("learning", &M::learning, learning_schema());
  return s;
}

}  // namespace

const Schema<MatchConfig>& match_schema() {
  static const Schema<MatchConfig> schema = build_match_schema();
  return schema;
}

std::vector<int> numbers_1_to(int n) {
  std::vector<int> v;
  for (int i = 1; i <= n; ++i) v.push_back(i);
  return v;
}

const char* clock_mode_name(ClockMode m) {
  return m == ClockMode::kLockstep ? "lockstep" : "realtime";
}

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

RefereeConfig MatchConfig::referee_rules() const {
  RefereeConfig r = referee;
  r.duration = duration;
  r.halves = halves;
  return r;
}

void MatchConfig::validate() const {
  const std::string where = file.empty() ? std::string("match") : file;
  auto bad = [&](const std::string& field, const std::string& what) {
    throw ConfigError(where + ": " + field + ": " + what);
  };
  // the words every program uses for a domain id out of range (--domain)
  if (domain > kMaxDomainId)
    bad("domain", "domain id " + std::to_string(domain) + " is out of range (0.." +
                      std::to_string(kMaxDomainId) + ")");
  match_schema().check(*this, where);
  if (red.numbers.size() + blue.numbers.size() == 0) bad("teams", "no robot in the match");
  for (const auto* t : {&red, &blue}) {
    std::set<int> seen;
    for (int n : t->numbers) {
      if (n < 1 || n > kMaxRobotNumber)
        bad("numbers", "robot number " + std::to_string(n) + " is out of range (1.." +
                           std::to_string(kMaxRobotNumber) + ")");
      if (!seen.insert(n).second)
        bad("numbers",
            "duplicate robot " + std::string(t == &red ? "red/" : "blue/") + std::to_string(n));
    }
  }
  if (!(tick >= physics_step)) bad("tick", std::to_string(tick) + " must be at least physics_step");
  const double ratio = tick / physics_step;
  if (std::abs(ratio - std::round(ratio)) > 1e-6)
    bad("tick", "must be a whole number of physics steps");
  if (!(camera_rate <= 1.0 / tick)) bad("camera_rate", "must lie in (0, 1/tick]");
  if (seed > kMaxSeed)
    bad("seed", std::to_string(seed) + " must lie in [0, " + std::to_string(kMaxSeed) + "]");
}

std::string calibration_for_field(const std::string& field_path) {
  std::string kind = "overhead";
  try {
    const YAML::Node lighting = YAML::LoadFile(util::resolve_data_path(field_path))["lighting"];
    if (lighting.IsMap() && lighting["kind"].IsScalar()) kind = lighting["kind"].as<std::string>();
  } catch (const YAML::Exception&) {
  }
  return "deploy/calibration/" + kind + ".yaml";
}

MatchConfig load_match_config(const std::string& path) {
  MatchConfig c;
  c.file = path;
  match_schema().load(MapReader(load_file(path), path), c);
  c.validate();
  return c;
}

MatchConfig parse_match_config(const std::string& text, const std::string& name) {
  MatchConfig c;
  match_schema().load(MapReader(parse_text(text, name), name), c);
  c.validate();
  return c;
}

std::string match_config_yaml(const MatchConfig& m) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  match_schema().emit(out, m);
  out << YAML::EndMap;
  return out.c_str();
}

}  // namespace qs::config
