#include "common/model/field_model.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

#include "common/config/schema.hpp"

namespace qs::model {

namespace {

using config::ConfigError;
using config::MapReader;
using config::Schema;

[[noreturn]] void invalid(const std::string& file, const std::string& field,
                          const std::string& value, const std::string& what) {
  throw ConfigError(file + ": " + field + " = " + value + ": " + what);
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool is_band_colour(const std::string& c) {
  return c == "pink" || c == "yellow" || c == "blue" || c == "green";
}

// The six beacons of the RoboCup-98 field (docs/paper.md): corners and both ends of the halfway
// line, just outside the walls; pink above on the left (+y) side, below on the right side.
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

const std::vector<std::string> kBandColours = {"pink", "yellow", "blue", "green"};

const Schema<Ball>& ball_schema() {
  static const Schema<Ball> s = [] {
    Schema<Ball> b("the ball");
    b.number("radius", &Ball::radius, "m", 0.005, 0.5, "ball radius")
        .number("mass", &Ball::mass, "kg", 0.001, 10.0, "ball mass")
        .number("rolling_friction", &Ball::rolling_friction, "", 0.0, 1.0,
                "rolling-resistance coefficient (deceleration / g)")
        .number("restitution", &Ball::restitution, "", 0.0, 1.0,
                "coefficient of restitution off the walls");
    return b;
  }();
  return s;
}

// x or y of a beacon's position.
Schema<Beacon>& coordinate(Schema<Beacon>& s, const char* key, int axis) {
  return s.custom(
      key, "number", "m", [axis](const Beacon& b) { return config::number_text(b.position[axis]); },
      "[-50, 50]", std::string(key) + " of the beacon's centre, field frame",
      [key, axis](const MapReader& r, Beacon& b) {
        if (!r.has(key)) r.fail(key, "is required");
        b.position[axis] = r.number_in(key, 0.0, -50.0, 50.0);
      },
      [axis](YAML::Emitter& out, const Beacon& b) { out << b.position[axis]; });
}

const Schema<Beacon>& beacon_schema() {
  static const Schema<Beacon> s = [] {
    Schema<Beacon> b("one beacon: two coloured bands on a post");
    b.integer("id", &Beacon::id, "", 1, 6, "number, 1..6, each once")
        .text("name", &Beacon::name, "default: top-bottom")
        .text("top", &Beacon::top, "upper band colour (one band is pink)", kBandColours)
        .text("bottom", &Beacon::bottom, "lower band colour", kBandColours);
    coordinate(b, "x", 0);
    coordinate(b, "y", 1);
    b.after_load([](const MapReader& r, Beacon& k) {
      for (const char* key : {"top", "bottom"})
        if (!r.has(key)) r.fail(key, "is required");
      if (!r.has("name")) k.name = k.top + "-" + k.bottom;
    });
    return b;
  }();
  return s;
}

const Schema<Light>& light_schema() {
  static const Schema<Light> s = [] {
    Schema<Light> l("one light");
    l.numbers("position", &Light::position, 3, "m", -100.0, 100.0, "field frame")
        .number("intensity", &Light::intensity, "", 0.0, 100.0, "relative brightness");
    l.after_load([](const MapReader& r, Light&) {
      if (!r.has("position")) r.fail("position", "is required");
    });
    return l;
  }();
  return s;
}

const Schema<Lighting>& lighting_schema() {
  static const Schema<Lighting> s = [] {
    Schema<Lighting> l("the lights and the camera noise");
    l.choice("kind", &Lighting::kind,
             {{Lighting::kOverhead, "overhead"}, {Lighting::kSpotlights, "spotlights"}},
             "one overhead light, or several spotlights")
        .list<Light>(
            "lights", &Lighting::lights, light_schema(), 1,
            [](size_t) {
              Light l;
              l.position.setZero();
              return l;
            },
            "the lights (kind overhead: exactly one)")
        .number("ambient", &Lighting::ambient, "", 0.0, 1.0,
                "fraction of full brightness with no direct light")
        .number("specular", &Lighting::specular, "", 0.0, 1.0, "strength of highlights")
        .number("noise_sigma", &Lighting::noise_sigma, "levels", 0.0, 50.0,
                "camera noise, standard deviation in 8-bit levels");
    return l;
  }();
  return s;
}

Schema<FieldModel> colours_schema() {
  Schema<FieldModel> c("named colours, RGB 0..255");
  for (const auto& [name, rgb] : default_colours()) {
    const std::string key = name;
    c.custom(
        key, "list of 3 numbers", "RGB",
        [key](const FieldModel& f) {
          const Rgb& v = f.colours.at(key);
          return "[" + config::number_text(v.r) + ", " + config::number_text(v.g) + ", " +
                 config::number_text(v.b) + "]";
        },
        "[0, 255] each", "reflectance of " + key,
        [key](const MapReader& r, FieldModel& f) {
          if (!r.has(key)) return;
          const auto v = r.numbers_in(key, 3, 0.0, 255.0);
          f.colours[key] = Rgb{v[0], v[1], v[2]};
        },
        [key](YAML::Emitter& out, const FieldModel& f) {
          const Rgb& v = f.colours.at(key);
          out << YAML::Flow << YAML::BeginSeq << v.r << v.g << v.b << YAML::EndSeq;
        });
  }
  return c;
}

}  // namespace

const Schema<FieldModel>& field_schema() {
  using F = FieldModel;
  static const Schema<F> schema = [] {
    Schema<F> carpet("the playing surface"), walls("the wall round the carpet"),
        goals("both goals"), beacons("the six beacons");
    carpet.number("length", &F::length, "m", 0.5, 50.0, "goal line to goal line (x)")
        .number("width", &F::width, "m", 0.5, 50.0, "side to side (y)")
        .number("friction", &F::carpet_friction, "", 0.0, 5.0, "Coulomb friction with the paws");
    walls.number("height", &F::wall_height, "m", 0.01, 2.0, "")
        .number("thickness", &F::wall_thickness, "m", 0.001, 1.0, "");
    goals.number("width", &F::goal_width, "m", 0.05, 10.0, "mouth along y")
        .number("depth", &F::goal_depth, "m", 0.02, 5.0, "behind the goal line")
        .number("height", &F::goal_height, "m", 0.02, 2.0, "");
    beacons.number("radius", &F::beacon_radius, "m", 0.005, 1.0, "")
        .number("band_height", &F::beacon_band_height, "m", 0.005, 1.0, "each of the two bands")
        .number("base_height", &F::beacon_base_height, "m", 0.0, 2.0, "the bottom band starts here")
        .list<Beacon>(
            "list", &F::beacons, beacon_schema(), 6,
            [](size_t i) {
              Beacon b;
              b.id = static_cast<int>(i) + 1;
              b.position.setZero();
              return b;
            },
            "the six beacons; default: corners and halfway line, pink above on the +y side");
    Schema<NeutralSpots> spots(
        "where the referee drops a ball nobody plays: the free one of these nearest the ball");
    spots
        .number("x", &NeutralSpots::x, "m", 0.0, 25.0,
                "the four spots' distance from the halfway line; x = y = 0: the centre spot only")
        .number("y", &NeutralSpots::y, "m", 0.0, 25.0, "their distance from the long axis");
    Schema<F> s("a field file");
    s.text("name", &F::name, "identifier used in logs")
        .section("carpet", carpet)
        .section("walls", walls)
        .section("goals", goals)
        .section("beacons", beacons)
        .section("ball", &F::ball, ball_schema())
        .section("lighting", &F::lighting, lighting_schema())
        .section("neutral_spots", &F::neutral_spots, spots)
        .section("colours", colours_schema());
    return s;
  }();
  return schema;
}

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
  // neutral spots: on the carpet, clear of the walls by a ball
  if (neutral_spots.x > 0.5 * length - 2 * ball.radius)
    invalid(f, "neutral_spots.x", num(neutral_spots.x),
            "must keep a ball's width from the goal line (< " +
                num(0.5 * length - 2 * ball.radius) + ")");
  if (neutral_spots.y > 0.5 * width - 2 * ball.radius)
    invalid(f, "neutral_spots.y", num(neutral_spots.y),
            "must keep a ball's width from the side wall (< " + num(0.5 * width - 2 * ball.radius) +
                ")");
  for (const auto& [name, rgb] : default_colours())
    if (!colours.count(name))
      invalid(f, "colours." + name, "missing", "every named colour is needed");
}

std::vector<Eigen::Vector2d> FieldModel::drop_spots() const {
  std::vector<Eigen::Vector2d> spots{Eigen::Vector2d::Zero()};
  const double x = neutral_spots.x, y = neutral_spots.y;
  if (x == 0 && y == 0) return spots;
  for (const double sx : {x, -x})
    for (const double sy : {y, -y}) {
      const Eigen::Vector2d spot(sx, sy);
      // a spot on an axis (x or y 0) is listed once
      if (std::none_of(spots.begin(), spots.end(), [&](const auto& s) { return s == spot; }))
        spots.push_back(spot);
    }
  return spots;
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
  const MapReader top(config::load_file(path), path);
  FieldModel f = default_field_model();
  field_schema().load(top, f);
  f.file = path;
  place_goals(f);
  const bool beacons_listed = top.has("beacons") && top.map("beacons").has("list");
  if (!beacons_listed) place_default_beacons(f);
  f.validate(path);
  return f;
}

}  // namespace qs::model
