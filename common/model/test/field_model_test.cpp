#include "common/model/field_model.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <set>

#include "common/config/yaml_config.hpp"

using qs::config::ConfigError;
using qs::model::FieldModel;
using qs::model::Lighting;

namespace {

std::string source_dir() {
  const char* s = std::getenv("QS_SOURCE_DIR");
  return s ? s : ".";
}

std::string write_tmp(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/qs_field_model_test_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(FieldModel, DefaultFileMatchesTheCodeDefaults) {
  const std::string path = source_dir() + "/deploy/fields/default.yaml";
  const FieldModel f = qs::model::load_field_model(path);
  const FieldModel d = qs::model::default_field_model();
  EXPECT_EQ(f.file, path);
  EXPECT_DOUBLE_EQ(f.length, 2.8);
  EXPECT_DOUBLE_EQ(f.width, 1.8);
  EXPECT_DOUBLE_EQ(f.goal_width, d.goal_width);
  EXPECT_DOUBLE_EQ(f.ball.radius, 0.04);
  EXPECT_EQ(f.lighting.kind, Lighting::kOverhead);
  EXPECT_EQ(f.lighting.lights.size(), 1u);
  EXPECT_EQ(f.goals[0].colour, "yellow");
  EXPECT_DOUBLE_EQ(f.goals[0].x, -1.4);
  EXPECT_EQ(f.goals[1].colour, "blue");
  EXPECT_DOUBLE_EQ(f.goals[1].x, 1.4);
  for (size_t i = 0; i < f.beacons.size(); ++i) {
    EXPECT_EQ(f.beacons[i].id, d.beacons[i].id);
    EXPECT_EQ(f.beacons[i].name, d.beacons[i].name);
    EXPECT_EQ(f.beacons[i].top, d.beacons[i].top);
    EXPECT_TRUE(f.beacons[i].position.isApprox(d.beacons[i].position, 1e-9)) << i;
  }
  for (const auto& [name, rgb] : d.colours) {
    EXPECT_DOUBLE_EQ(f.colour(name).g, rgb.g) << name;
  }
  EXPECT_DOUBLE_EQ(f.neutral_spots.x, d.neutral_spots.x);
  EXPECT_DOUBLE_EQ(f.neutral_spots.y, d.neutral_spots.y);
  d.validate("defaults");
}

TEST(FieldModel, NeutralSpotsAreTheCentreAndFourMore) {
  const FieldModel d = qs::model::default_field_model();
  const std::vector<Eigen::Vector2d> spots = d.drop_spots();
  ASSERT_EQ(spots.size(), 5u);
  EXPECT_EQ(spots[0], Eigen::Vector2d::Zero());
  for (const Eigen::Vector2d& s : {Eigen::Vector2d(0.7, 0.45), Eigen::Vector2d(0.7, -0.45),
                                   Eigen::Vector2d(-0.7, 0.45), Eigen::Vector2d(-0.7, -0.45)})
    EXPECT_NE(std::find(spots.begin(), spots.end(), s), spots.end()) << s.transpose();
  // x = y = 0: the centre only; a spot on an axis is listed once
  auto path = write_tmp("spots0.yaml", "neutral_spots:\n  x: 0\n  y: 0\n");
  EXPECT_EQ(qs::model::load_field_model(path).drop_spots().size(), 1u);
  path = write_tmp("spots_axis.yaml", "neutral_spots:\n  x: 0.9\n  y: 0\n");
  EXPECT_EQ(qs::model::load_field_model(path).drop_spots().size(), 3u);
  // a spot must leave a ball's width to the wall
  path = write_tmp("spots_wall.yaml", "neutral_spots:\n  x: 1.36\n");
  EXPECT_EQ(
      error_of([&] { qs::model::load_field_model(path); }),
      path + ": neutral_spots.x = 1.36: must keep a ball's width from the goal line (< 1.32)");
  path = write_tmp("spots_neg.yaml", "neutral_spots:\n  y: -0.4\n");
  EXPECT_NE(error_of([&] { qs::model::load_field_model(path); }).find("neutral_spots.y"),
            std::string::npos);
}

TEST(FieldModel, SixUniqueBeaconsAtTheEdge) {
  const FieldModel f = qs::model::default_field_model();
  std::set<std::string> pairs;
  int corners = 0, halfway = 0;
  for (const auto& b : f.beacons) {
    EXPECT_TRUE((b.top == "pink") != (b.bottom == "pink")) << b.name;
    pairs.insert(b.top + b.bottom);
    EXPECT_GT(std::abs(b.position.y()), f.width / 2);
    if (std::abs(b.position.x()) > f.length / 2) ++corners;
    if (b.position.x() == 0) ++halfway;
  }
  EXPECT_EQ(pairs.size(), 6u);
  EXPECT_EQ(corners, 4);
  EXPECT_EQ(halfway, 2);
}

TEST(FieldModel, SpotlightsFileHasFourObliqueLights) {
  const FieldModel f = qs::model::load_field_model(source_dir() + "/deploy/fields/spotlights.yaml");
  EXPECT_EQ(f.lighting.kind, Lighting::kSpotlights);
  ASSERT_EQ(f.lighting.lights.size(), 4u);
  for (const auto& l : f.lighting.lights) {
    // oblique: horizontally further from the centre than the light is high above the walls
    EXPECT_GT(l.position.head<2>().norm(), l.position.z());
  }
  EXPECT_GT(f.lighting.specular, 0.5);
}

TEST(FieldModel, UnknownColourThrows) {
  const FieldModel f = qs::model::default_field_model();
  EXPECT_THROW(f.colour("purple"), std::invalid_argument);
  EXPECT_DOUBLE_EQ(f.colour("orange").r, 250);
}

TEST(FieldModel, BadValueNamesFileLineKeyAndValue) {
  const auto path = write_tmp("bad.yaml", "ball:\n  radius: 0.04\n  restitution: 1.5\n");
  const auto msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_EQ(msg, path + ":3: key 'ball.restitution' = '1.5': must lie in [0, 1]");
}

TEST(FieldModel, UnknownKeysAreRejected) {
  auto path = write_tmp("unknown.yaml", "carpet:\n  length: 2.8\n  colour: green\n");
  auto msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_NE(msg.find(path + ":3: unknown key 'carpet.colour'"), std::string::npos) << msg;
  path =
      write_tmp("unknown_light.yaml",
                "lighting:\n  kind: overhead\n  lights:\n    - {position: [0, 0, 2], power: 3}\n");
  msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_NE(msg.find(path + ":4: unknown key 'lighting.lights[0].power'"), std::string::npos)
      << msg;
}

TEST(FieldModel, InconsistentValuesAreNamed) {
  auto path = write_tmp("kind.yaml", "lighting:\n  kind: candles\n");
  auto msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_EQ(msg, path + ":2: key 'lighting.kind' = 'candles': must be overhead or spotlights");
  path = write_tmp("goal.yaml", "goals:\n  width: 1.9\n");
  msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_EQ(msg, path + ": goals.width = 1.9: must be narrower than carpet.width");
  path = write_tmp("beacons.yaml",
                   "beacons:\n  list:\n"
                   "    - {id: 1, x: -1.47, y: 0.97, top: pink, bottom: yellow}\n"
                   "    - {id: 2, x: -1.47, y: -0.97, top: pink, bottom: yellow}\n"
                   "    - {id: 3, x: 0, y: 0.97, top: pink, bottom: green}\n"
                   "    - {id: 4, x: 0, y: -0.97, top: green, bottom: pink}\n"
                   "    - {id: 5, x: 1.47, y: 0.97, top: pink, bottom: blue}\n"
                   "    - {id: 6, x: 1.47, y: -0.97, top: blue, bottom: pink}\n");
  msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_NE(msg.find("beacons.list[1]"), std::string::npos) << msg;
  path = write_tmp("overhead.yaml",
                   "lighting:\n  kind: overhead\n  lights:\n    - {position: [0, 0, 2]}\n    - "
                   "{position: [1, 0, 2]}\n");
  msg = error_of([&] { qs::model::load_field_model(path); });
  EXPECT_NE(msg.find("kind 'overhead' takes exactly one light"), std::string::npos) << msg;
}

TEST(FieldModel, SchemaWritesBackWhatItReads) {
  for (const char* name : {"default", "spotlights"}) {
    const FieldModel f =
        qs::model::load_field_model(source_dir() + "/deploy/fields/" + name + ".yaml");
    const std::string text = qs::model::field_schema().yaml(f);
    const FieldModel g = qs::model::load_field_model(write_tmp(std::string(name) + ".yaml", text));
    EXPECT_EQ(qs::model::field_schema().yaml(g), text) << name;
    EXPECT_EQ(g.lighting.lights.size(), f.lighting.lights.size());
    EXPECT_EQ(g.beacons[3].name, f.beacons[3].name);
    EXPECT_DOUBLE_EQ(g.beacons[3].position.y(), f.beacons[3].position.y());
  }
}

TEST(FieldModel, SchemaDocumentsNestedKeys) {
  std::vector<qs::config::KeyDoc> rows;
  qs::model::field_schema().rows("", qs::model::default_field_model(), rows);
  std::set<std::string> keys;
  for (const auto& r : rows) keys.insert(r.key);
  for (const char* k : {"carpet.friction", "beacons.list", "beacons.list[i].top",
                        "lighting.lights[i].position", "ball.mass", "colours.dark-blue"})
    EXPECT_TRUE(keys.count(k)) << k;
}

TEST(FieldModel, BeaconsNeedTheirBandsAndPosition) {
  std::string text = "beacons:\n  list:\n";
  for (int i = 0; i < 6; ++i)
    text += "    - {top: pink, bottom: yellow, x: 2, y: " + std::to_string(i) + "}\n";
  const std::string no_y = text.substr(0, text.rfind(", y:")) + "}\n";
  const std::string msg =
      error_of([&] { qs::model::load_field_model(write_tmp("noy.yaml", no_y)); });
  EXPECT_NE(msg.find("key 'beacons.list[5].y': is required"), std::string::npos) << msg;
}
