#include "common/model/field_model.hpp"

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/config/yaml_config.hpp"

namespace qs::model {

namespace {

using config::ConfigError;
using config::MapReader;

[[noreturn]] void invalid(const std::string& file, const std::string& field,
                          const std::string& value, const std::string& what) {
  throw ConfigError(file + ": " + field + " = " + value + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A list of `n` numbers in [lo, hi].
std::vector<double> numbers(const MapReader& r, const std::string& key, size_t n, double lo,
                            double hi) {
  const YAML::Node node = r.node(key);
  const std::string shape = "must be a list of " + std::to_string(n) + " numbers";
  if (!node.IsSequence() || node.size() != n) r.fail(key, shape);
  std::vector<double> v(n);
  for (size_t i = 0; i < n; ++i) {
    try {
      v[i] = node[i].as<double>();
    } catch (const YAML::Exception&) {
      r.fail(key, shape);
    }
    if (!std::isfinite(v[i]) || v[i] < lo || v[i] > hi)
      r.fail(key, "element " + std::to_string(i) + " = " + node[i].Scalar() + " must lie in [" +
                      num(lo) + ", " + num(hi) + "]");
  }
  return v;
}

bool is_band_colour(const std::string& c) {
  return c == "pink" || c == "yellow" || c == "blue" || c == "green";
}

// The six beacons of SPEC section 3: corners and both ends of the halfway line, just
// outside the walls; pink above on the left (+y) side, below on the right side.
void place_default_beacons(FieldModel& f) {
  const double x = 0.5 * f.length + f.wall_thickness + f.beacon_radius;
  const double y = 0.5 * f.width + f.wall_thickness + f.beacon_radius;
  const struct {
    double x, y;
    const char* top;
    const char* bottom;
  } b[6] = {{-x, y, "pink", "yellow"}, {-x, -y, "yellow", "pink"}, {0, y, "pink", "green"},
            {0, -y, "green", "pink"},  {x, y, "pink", "blue"},     {x, -y, "blue", "pink"}};
  for (int i = 0; i < 6; ++i) {
    Beacon& k = f.beacons[i];
    k.id = i + 1;
    k.top = b[i].top;
    k.bottom = b[i].bottom;
    k.name = k.top + "-" + k.bottom;
    k.position = {b[i].x, b[i].y};
  }
}

void place_goals(FieldModel& f) {
  f.goals[0] = Goal{"yellow", -0.5 * f.length};
  f.goals[1] = Goal{"blue", 0.5 * f.length};
}

Rgb read_rgb(const MapReader& r, const std::string& key) {
  const auto v = numbers(r, key, 3, 0.0, 255.0);
  return Rgb{v[0], v[1], v[2]};
}

}  // namespace

std::map<std::string, Rgb> default_colours() {
  return {
      {"carpet", {40, 140, 60}},  {"wall", {235, 235, 235}}, {"pink", {240, 110, 170}},
      {"yellow", {235, 215, 40}}, {"blue", {40, 110, 220}},  {"green", {30, 170, 90}},
      {"orange", {250, 120, 20}}, {"red", {210, 30, 30}},    {"dark-blue", {20, 30, 110}},
  };
}

Rgb FieldModel::colour(const std::string& name) const {
  const auto it = colours.find(name);
  if (it == colours.end()) throw std::invalid_argument("unknown colour '" + name + "'");
  return it->second;
}

void FieldModel::validate(const std::string& f) const {
  const auto positive = [&](const char* field, double v) {
    if (!(v > 0) || !std::isfinite(v)) invalid(f, field, num(v), "must be positive");
  };
  positive("carpet.length", length);
  positive("carpet.width", width);
  positive("walls.height", wall_height);
  positive("walls.thickness", wall_thickness);
  positive("goals.width", goal_width);
  positive("goals.depth", goal_depth);
  positive("goals.height", goal_height);
  positive("beacons.radius", beacon_radius);
  positive("beacons.band_height", beacon_band_height);
  positive("ball.radius", ball.radius);
  positive("ball.mass", ball.mass);
  if (length < width)
    invalid(f, "carpet.length", num(length), "must not be shorter than carpet.width");
  if (goal_width >= width)
    invalid(f, "goals.width", num(goal_width), "must be narrower than carpet.width");
  if (2 * ball.radius >= goal_width)
    invalid(f, "ball.radius", num(ball.radius), "ball does not fit the goal mouth");
  if (2 * ball.radius >= goal_height)
    invalid(f, "ball.radius", num(ball.radius), "ball does not fit under goals.height");
  if (ball.restitution < 0 || ball.restitution > 1)
    invalid(f, "ball.restitution", num(ball.restitution), "must lie in [0, 1]");
  if (ball.rolling_friction < 0)
    invalid(f, "ball.rolling_friction", num(ball.rolling_friction), "must be >= 0");
  if (carpet_friction < 0) invalid(f, "carpet.friction", num(carpet_friction), "must be >= 0");
  // beacons: ids 1..6 unique, a pink band and a yellow, blue or green one, unique pairs
  std::set<int> ids;
  std::set<std::string> pairs, names;
  for (size_t i = 0; i < beacons.size(); ++i) {
    const Beacon& b = beacons[i];
    const std::string at = "beacons.list[" + std::to_string(i) + "]";
    if (b.id < 1 || b.id > 6 || !ids.insert(b.id).second)
      invalid(f, at + ".id", std::to_string(b.id), "ids must be 1..6, each once");
    if (!is_band_colour(b.top))
      invalid(f, at + ".top", b.top, "must be pink, yellow, blue or green");
    if (!is_band_colour(b.bottom))
      invalid(f, at + ".bottom", b.bottom, "must be pink, yellow, blue or green");
    if ((b.top == "pink") == (b.bottom == "pink"))
      invalid(f, at + ".top", b.top,
              "exactly one band must be pink (bottom is '" + b.bottom + "')");
    if (!pairs.insert(b.top + "/" + b.bottom).second)
      invalid(f, at + ".top", b.top, "band pair " + b.top + "/" + b.bottom + " is not unique");
    if (!names.insert(b.name).second) invalid(f, at + ".name", b.name, "names must be unique");
    if (std::abs(b.position.x()) < 0.5 * length && std::abs(b.position.y()) < 0.5 * width)
      invalid(f, at + ".x", num(b.position.x()) + ", y = " + num(b.position.y()),
              "a beacon must stand at or outside the carpet edge");
  }
  // lighting
  if (lighting.lights.empty()) invalid(f, "lighting.lights", "[]", "at least one light is needed");
  if (lighting.kind == Lighting::kOverhead && lighting.lights.size() != 1)
    invalid(f, "lighting.lights", std::to_string(lighting.lights.size()) + " lights",
            "kind 'overhead' takes exactly one light");
  for (size_t i = 0; i < lighting.lights.size(); ++i) {
    const Light& l = lighting.lights[i];
    const std::string at = "lighting.lights[" + std::to_string(i) + "]";
    if (!(l.position.z() > wall_height))
      invalid(f, at + ".position[2]", num(l.position.z()), "light must hang above the walls");
    if (!(l.intensity > 0)) invalid(f, at + ".intensity", num(l.intensity), "must be positive");
  }
  if (lighting.ambient < 0 || lighting.ambient > 1)
    invalid(f, "lighting.ambient", num(lighting.ambient), "must lie in [0, 1]");
  if (lighting.specular < 0 || lighting.specular > 1)
    invalid(f, "lighting.specular", num(lighting.specular), "must lie in [0, 1]");
  if (lighting.noise_sigma < 0)
    invalid(f, "lighting.noise_sigma", num(lighting.noise_sigma), "must be >= 0");
  for (const auto& [name, rgb] : default_colours())
    if (!colours.count(name))
      invalid(f, "colours." + name, "missing", "every named colour is needed");
}

FieldModel default_field_model() {
  FieldModel f;
  place_default_beacons(f);
  place_goals(f);
  Light overhead;
  overhead.position = {0.0, 0.0, 2.5};
  overhead.intensity = 1.0;
  f.lighting.lights = {overhead};
  return f;
}

FieldModel load_field_model(const std::string& path) {
  const YAML::Node root = config::load_file(path);
  const MapReader top(root, path);
  top.allow_only({"name", "carpet", "walls", "goals", "beacons", "ball", "lighting", "colours"});
  FieldModel f = default_field_model();
  f.file = path;
  f.name = top.text("name", f.name);
  if (top.has("carpet")) {
    const MapReader c = top.map("carpet");
    c.allow_only({"length", "width", "friction"});
    f.length = c.number_in("length", f.length, 0.5, 50.0);
    f.width = c.number_in("width", f.width, 0.5, 50.0);
    f.carpet_friction = c.number_in("friction", f.carpet_friction, 0.0, 5.0);
  }
  if (top.has("walls")) {
    const MapReader w = top.map("walls");
    w.allow_only({"height", "thickness"});
    f.wall_height = w.number_in("height", f.wall_height, 0.01, 2.0);
    f.wall_thickness = w.number_in("thickness", f.wall_thickness, 0.001, 1.0);
  }
  if (top.has("goals")) {
    const MapReader g = top.map("goals");
    g.allow_only({"width", "depth", "height"});
    f.goal_width = g.number_in("width", f.goal_width, 0.05, 10.0);
    f.goal_depth = g.number_in("depth", f.goal_depth, 0.02, 5.0);
    f.goal_height = g.number_in("height", f.goal_height, 0.02, 2.0);
  }
  place_goals(f);
  bool beacons_listed = false;
  if (top.has("beacons")) {
    const MapReader b = top.map("beacons");
    b.allow_only({"radius", "band_height", "base_height", "list"});
    f.beacon_radius = b.number_in("radius", f.beacon_radius, 0.005, 1.0);
    f.beacon_band_height = b.number_in("band_height", f.beacon_band_height, 0.005, 1.0);
    f.beacon_base_height = b.number_in("base_height", f.beacon_base_height, 0.0, 2.0);
    if (b.has("list")) {
      const YAML::Node list = b.node("list");
      if (!list.IsSequence() || list.size() != f.beacons.size())
        b.fail("list", "must be a list of 6 beacons");
      for (size_t i = 0; i < list.size(); ++i) {
        const MapReader e(list[i], path, "beacons.list[" + std::to_string(i) + "]");
        e.allow_only({"id", "name", "x", "y", "top", "bottom"});
        Beacon& k = f.beacons[i];
        k.id = e.integer_in("id", static_cast<int>(i) + 1, 1, 6);
        k.top = e.text("top");
        k.bottom = e.text("bottom");
        if (!is_band_colour(k.top)) e.fail("top", "must be pink, yellow, blue or green");
        if (!is_band_colour(k.bottom)) e.fail("bottom", "must be pink, yellow, blue or green");
        k.name = e.text("name", k.top + "-" + k.bottom);
        k.position = {e.number_in("x", 0.0, -50.0, 50.0), e.number_in("y", 0.0, -50.0, 50.0)};
        if (!e.has("x") || !e.has("y")) e.fail(e.has("x") ? "y" : "x", "is required");
      }
      beacons_listed = true;
    }
  }
  if (!beacons_listed) place_default_beacons(f);
  if (top.has("ball")) {
    const MapReader b = top.map("ball");
    b.allow_only({"radius", "mass", "rolling_friction", "restitution"});
    f.ball.radius = b.number_in("radius", f.ball.radius, 0.005, 0.5);
    f.ball.mass = b.number_in("mass", f.ball.mass, 0.001, 10.0);
    f.ball.rolling_friction = b.number_in("rolling_friction", f.ball.rolling_friction, 0.0, 1.0);
    f.ball.restitution = b.number_in("restitution", f.ball.restitution, 0.0, 1.0);
  }
  if (top.has("lighting")) {
    const MapReader l = top.map("lighting");
    l.allow_only({"kind", "lights", "ambient", "specular", "noise_sigma"});
    const std::string kind = l.text("kind", "overhead");
    if (kind == "overhead") {
      f.lighting.kind = Lighting::kOverhead;
    } else if (kind == "spotlights") {
      f.lighting.kind = Lighting::kSpotlights;
    } else {
      l.fail("kind", "must be 'overhead' or 'spotlights'");
    }
    f.lighting.ambient = l.number_in("ambient", f.lighting.ambient, 0.0, 1.0);
    f.lighting.specular = l.number_in("specular", f.lighting.specular, 0.0, 1.0);
    f.lighting.noise_sigma = l.number_in("noise_sigma", f.lighting.noise_sigma, 0.0, 50.0);
    if (l.has("lights")) {
      const YAML::Node list = l.node("lights");
      if (!list.IsSequence() || list.size() == 0)
        l.fail("lights", "must be a non-empty list of lights");
      f.lighting.lights.clear();
      for (size_t i = 0; i < list.size(); ++i) {
        const MapReader e(list[i], path, "lighting.lights[" + std::to_string(i) + "]");
        e.allow_only({"position", "intensity"});
        if (!e.has("position")) e.fail("position", "is required");
        const auto p = numbers(e, "position", 3, -100.0, 100.0);
        Light light;
        light.position = {p[0], p[1], p[2]};
        light.intensity = e.number_in("intensity", 1.0, 0.0, 100.0);
        f.lighting.lights.push_back(light);
      }
    }
  }
  if (top.has("colours")) {
    const MapReader c = top.map("colours");
    c.allow_only(
        {"carpet", "wall", "pink", "yellow", "blue", "green", "orange", "red", "dark-blue"});
    for (auto& [name, rgb] : f.colours)
      if (c.has(name)) rgb = read_rgb(c, name);
  }
  f.validate(path);
  return f;
}

}  // namespace qs::model
