// Labelled camera frames for fitting and measuring the vision: random but plausible match
// situations rendered by the simulator's ray caster (sim/render), with ground truth from the
// scene's geometry and the renderer's label image. Used by quadsoccer-calibrate, the
// vision_accuracy benchmark and the tests; never by the robot.
//
// Reads:  a FieldModel (lighting, colours, beacons, goals) and a RobotModel; a seed.
// Writes: per frame index: the situation (scene, camera pose, head angles), the YUYV pixels,
//         the label image and a FrameTruth.
// Situations (DatasetOptions): a camera robot of either team standing at a uniform random
//         pose on the carpet, crouched by a random stand pose so that its camera is about
//         0.10 to 0.21 m high, head pan and tilt within the model's limits (often aimed at
//         the ball with some jitter, otherwise uniform); the ball uniform on the carpet,
//         sometimes near the camera robot, sometimes absent, sometimes behind a robot put
//         between it and the camera, never closer than 0.2 m to a robot's trunk centre; 0
//         to 5 other robots of random teams at random poses. Robots stand level (no walking
//         pitch or roll), so the camera has no roll and its true height and tilt are given
//         to the vision (FrameTruth::camera).
// Seeds:  frame i depends only on (seed, i): situation and camera noise come from a
//         generator seeded with a hash of both, so data sets are reproducible and two seeds
//         share no frames.
// Truth (per object: ball, the six beacons by id, the two goals):
//   visible_px   label-image pixels showing the object (a beacon: both bands);
//   bbox, visible_cx/cy  box and centroid of those pixels (px, pixel centres at integers);
//   azimuth      rad, atan(y / x) of the object's centre in the camera frame (x forward, y
//                left): exactly the vision's pinhole azimuth of that point's image;
//   elevation    rad, atan(z / x) likewise;
//   distance     m, HORIZONTAL distance (in the field's xy plane) from the camera's optical
//                centre to the object's centre. The vision's distance tables are fitted to
//                and measured against this quantity;
//   centres:     ball: its centre; beacon: its axis at the middle of the two bands; goal:
//                the middle of its mouth on the goal line at half the goal height (goals are
//                seldom seen whole, so the goal also carries visible_azimuth, the pinhole
//                azimuth of the visible pixels' centroid).
//   whole        the object's image is neither cut by the image border nor (much) occluded:
//                visible pixels >= kWholeFraction of its unoccluded projected area (ball:
//                exact conic area of the sphere; beacon: the bands' silhouette) and no
//                visible pixel on the outermost rows or columns.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <vector>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "services/robot/vision/identification.hpp"
#include "services/robot/vision/image.hpp"
#include "sim/render/camera_renderer.hpp"

namespace qs::vision::eval {

constexpr double kWholeFraction = 0.8;

struct DatasetOptions {
  uint64_t seed = 1;
  render::RenderOptions render;     // image size, field of view, noise (YUYV is required)
  int max_other_robots = 5;         // others drawn uniformly from 0..this
  double p_ball_absent = 0.05;      // frames with no ball on the field
  double p_ball_near = 0.25;        // ball 0.12..0.6 m ahead of the camera robot
  double p_look_at_ball = 0.6;      // head aimed at the ball (with jitter) instead of uniform
  double p_occluder = 0.25;         // a robot put between the camera and the ball
  double min_stand_rotator = 0.45;  // rad, stand pose rotator range (knee = -2 rotator):
  double max_stand_rotator = 1.0;   // the crouch sets the camera's height

  // Throws std::invalid_argument naming the field.
  void validate() const;
};

// What is in one frame, before rendering.
struct Situation {
  render::Scene scene;  // robots[0] carries the camera
  double pan = 0;       // rad, the camera robot's head
  double tilt = 0;      // rad
  Eigen::Isometry3d X_FieldCamera = Eigen::Isometry3d::Identity();
  uint64_t noise_seed = 1;  // the frame's camera-noise seed
};

struct ObjectTruth {
  bool present = false;         // in the scene (the ball may be absent; beacons, goals always)
  int visible_px = 0;           // px
  BoundingBox bbox;             // px, of the visible pixels (empty if none)
  double visible_cx = 0;        // px, centroid of the visible pixels
  double visible_cy = 0;        // px
  double visible_azimuth = 0;   // rad, pinhole azimuth of that centroid
  double azimuth = 0;           // rad, of the object's centre (see the header)
  double elevation = 0;         // rad
  double distance = 0;          // m, horizontal, camera to the object's centre
  bool in_front = false;        // the centre lies ahead of the camera (camera x > 0)
  bool touches_border = false;  // a visible pixel on the image's outermost rows or columns
  double projected_px = 0;      // px, unoccluded and uncut image area (ball, beacons; 0 for goals)
  bool whole = false;           // see the header

  bool visible() const { return visible_px > 0; }
};

struct BeaconTruth : ObjectTruth {
  int id = 0;         // 1..6
  int top_px = 0;     // px of the top band
  int bottom_px = 0;  // px of the bottom band
};

struct FrameTruth {
  ObjectTruth ball;
  std::array<BeaconTruth, 6> beacons;  // in the field file's order
  std::array<ObjectTruth, 2> goals;    // [0] yellow, [1] blue
  int red_px = 0;                      // px of red uniforms
  int blue_px = 0;                     // px of dark-blue uniforms
  CameraGeometry camera;               // what the vision is told: fov, height, tilt
};

// A rendered, labelled frame.
struct LabelledFrame {
  int index = 0;
  Situation situation;
  int width = 0;                      // px
  int height = 0;                     // px
  std::vector<uint8_t> pixels;        // YUYV
  std::vector<render::Label> labels;  // width * height
  FrameTruth truth;

  ImageView view() const {
    return {width, height, PixelLayout::kYuyv, pixels.data(), pixels.size(), 0};
  }
  render::Label label(int x, int y) const {
    return labels[static_cast<size_t>(y) * static_cast<size_t>(width) + static_cast<size_t>(x)];
  }
};

// The situation of frame `index` of a data set (independent of the other frames).
Situation random_situation(const model::FieldModel& field, const model::RobotModel& robot,
                           const DatasetOptions& options, int index);

// Ground truth of a rendered frame from the scene's geometry and its label image
// (width * height labels, row-major).
FrameTruth compute_truth(const model::FieldModel& field, const render::Scene& scene,
                         const Eigen::Isometry3d& X_FieldCamera,
                         const render::RenderOptions& render_options,
                         const std::vector<render::Label>& labels);

// Renders the frames of a data set; keeps one renderer (one thread per generator).
class DatasetGenerator {
 public:
  // Throws std::invalid_argument for invalid options (or a non-YUYV layout).
  DatasetGenerator(const model::FieldModel& field, const model::RobotModel& robot,
                   const DatasetOptions& options);

  LabelledFrame frame(int index);
  // Renders a given situation (tests build their own).
  LabelledFrame render(const Situation& situation, int index = 0);

  const model::FieldModel& field() const { return field_; }
  const DatasetOptions& options() const { return options_; }

 private:
  model::FieldModel field_;
  model::RobotModel robot_;
  DatasetOptions options_;
  render::CameraRenderer renderer_;
};

// The vision colour a label's pixels should get (a beacon band's colour from the field's
// beacon list, white for walls, lines and beacon posts); false for the background (carpet,
// floor, room, legs).
bool colour_of_label(const model::FieldModel& field, render::Label label, Colour* out);

}  // namespace qs::vision::eval
