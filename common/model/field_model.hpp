// The field's fixed description (deploy/fields/*.yaml), shared by the simulator (physics,
// rendering, referee) and the robots (self-localisation needs beacon and goal positions).
//
// Field frame: origin at the centre spot, x along the long axis toward the blue goal,
// y to the left seen from the red (yellow-goal) side, z up. SI units. Colours are RGB 0..255.
// The red team defends the yellow goal (x < 0) and attacks the blue goal (x > 0).
#pragma once

#include <Eigen/Core>
#include <array>
#include <map>
#include <string>
#include <vector>

#include "common/config/schema.hpp"

namespace qs::model {

struct Rgb {
  double r = 0, g = 0, b = 0;  // 0..255, linear reflectance x 255
};

// The named colours of the world and their default values (see FieldModel::colour).
std::map<std::string, Rgb> default_colours();

struct Beacon {
  int id = 1;                // 1..6, unique
  std::string name;          // e.g. "pink-yellow"
  Eigen::Vector2d position;  // m, field frame (outside the carpet edge, on the wall)
  std::string top;           // band colour name: pink, yellow, blue or green
  std::string bottom;
};

struct Goal {
  std::string colour;  // "yellow" or "blue"
  double x = 0;        // m, the goal line (field frame)
};

struct Light {
  Eigen::Vector3d position;  // m, field frame
  double intensity = 1.0;    // relative
};

struct Lighting {
  enum Kind { kOverhead, kSpotlights } kind = kOverhead;
  std::vector<Light> lights;
  double ambient = 0.35;     // fraction of full brightness with no direct light
  double specular = 0.0;     // 0..1, strength of highlights (spotlights saturate)
  double noise_sigma = 2.0;  // camera noise, standard deviation in 8-bit levels
};

struct Ball {
  double radius = 0.04;            // m
  double mass = 0.05;              // kg
  double rolling_friction = 0.02;  // rolling-resistance coefficient (deceleration / g)
  double restitution = 0.6;        // coefficient of restitution off walls
};

// Where the referee drops a ball nobody plays (the walled RoboCup leagues' "neutral spots",
// marked on the carpet): the centre spot and, unless x and y are both 0, the four spots
// (+-x, +-y). The referee takes the free one nearest the ball; a robot told of the drop
// believes the ball at the spot nearest where it believed it.
struct NeutralSpots {
  double x = 0.7;   // m, from the halfway line (a quarter of the default carpet's length);
                    // x = y = 0: the centre spot only
  double y = 0.45;  // m, from the long axis (a quarter of its width)
};

struct FieldModel {
  std::string name = "legged-1998";
  double length = 2.8;              // m, carpet along x (goal line to goal line)
  double width = 1.8;               // m, carpet along y
  double wall_height = 0.10;        // m
  double wall_thickness = 0.02;     // m
  double goal_width = 0.6;          // m, mouth along y
  double goal_depth = 0.2;          // m, behind the goal line
  double goal_height = 0.12;        // m
  double beacon_radius = 0.05;      // m
  double beacon_band_height = 0.1;  // m, each of the two bands
  double beacon_base_height = 0.1;  // m, bottom band starts here
  double carpet_friction = 0.8;
  std::array<Beacon, 6> beacons;
  std::array<Goal, 2> goals;  // [0] yellow at -length/2, [1] blue at +length/2
  Lighting lighting;
  Ball ball;
  NeutralSpots neutral_spots;
  std::map<std::string, Rgb> colours = default_colours();  // by name, see colour()
  std::string file;                                        // where it was loaded from

  // Named colours of the world: carpet, wall, pink, yellow, blue, green, orange, red,
  // dark-blue (team uniforms). Throws std::invalid_argument for another name.
  Rgb colour(const std::string& name) const;
  // Total height of a beacon (base plus both bands), m.
  double beacon_top() const { return beacon_base_height + 2 * beacon_band_height; }
  // The centre spot first, then (x, y), (x, -y), (-x, y), (-x, -y) of neutral_spots (a spot
  // listed once if x or y is 0).
  std::vector<Eigen::Vector2d> drop_spots() const;
  // Throws config::ConfigError naming the file, the field and the value when inconsistent.
  void validate(const std::string& file) const;
};

// Loads deploy/fields/NAME.yaml; strict about unknown keys; messages name the file,
// line, key and value.
FieldModel load_field_model(const std::string& path);
// The keys of a field file (load, docs/config.md).
const config::Schema<FieldModel>& field_schema();
// The defaults above with the six beacons of the RoboCup-98 field placed.
FieldModel default_field_model();

}  // namespace qs::model
