// Synthetic camera frames for the vision benchmark and tests: a dim room above a white wall
// band, the green carpet below, and optionally an orange ball with its shadow, a beacon, a
// goal and a player, flat-shaded with the field's colours (deploy/fields/default.yaml) under
// an overhead light, plus Gaussian camera noise. Not a renderer: a stand-in with known
// object positions until the simulator's renderer exists.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "services/robot/vision/identification.hpp"
#include "services/robot/vision/image.hpp"

namespace qs::vision {

struct SceneSpec {
  int width = 176;           // px
  int height = 144;          // px
  double noise_sigma = 2.0;  // 8-bit levels, per BGR channel
  uint64_t seed = 1;
  // the camera these frames roughly correspond to: 0.17 m up, looking 20 deg down, so the
  // wall's foot lies on the carpet about half a metre ahead
  CameraGeometry camera{52.0 * std::numbers::pi / 180.0, 0.17, -20.0 * std::numbers::pi / 180.0};

  int wall_top_left = 40;   // px, row of the wall's top edge at x = 0
  int wall_top_right = 46;  // px, at x = width - 1
  int wall_height = 16;     // px

  struct Ball {
    bool on = true;
    double x = 100, y = 100;  // px, centre
    double radius = 9;        // px
  } ball;

  struct Beacon {
    bool on = true;
    int x0 = 20, x1 = 34;  // px, columns
    int y_top = 12;        // px, top of the upper band
    int band_height = 13;  // px, each band
    Colour top = Colour::kPink;
    Colour bottom = Colour::kYellow;
  } beacon;

  struct Block {
    bool on = true;
    int x0 = 120, y0 = 36, x1 = 160, y1 = 60;  // px, inclusive
    Colour colour = Colour::kBlue;
  };
  Block goal;                                        // on the wall
  Block player{true, 60, 70, 78, 84, Colour::kRed};  // on the carpet
};

// The scene as BGR (CV_8UC3).
cv::Mat render_scene_bgr(const SceneSpec& spec);
// A varied scene for seed `seed` (object positions, sizes, wall slope); every object is in.
SceneSpec example_scene(uint64_t seed, int width = 176, int height = 144);

}  // namespace qs::vision
