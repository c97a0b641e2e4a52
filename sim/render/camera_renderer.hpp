// The simulator's head cameras: a CPU ray caster that renders what a robot's camera sees
// of the field, the ball and the robots, in the camera's pixel layout, with the field
// file's lighting and sensor noise; optionally the label image saying which object each
// pixel shows (for tests, benchmarks and the vision's accuracy data sets).
//
// Reads:   at construction the FieldModel (carpet, walls, goals, beacons, colours,
//          lighting) and the RobotModel (link sizes); per frame a Scene (scene.hpp), the
//          camera pose X_FieldCamera and the robot's CameraNoise.
// Writes:  the frame (YUYV: Y0 U Y1 V per pixel pair, or YUV444) and optionally the labels.
// Camera:  pinhole, width x height px, horizontal field of view `horizontal_fov` (vertical
//          from the aspect, square pixels). The camera frame looks along its +x, y to the
//          left of the image, z up in the image. Pixel (col, row) has its centre at integer
//          coordinates (as in OpenCV and services/robot/vision); f = (width / 2) /
//          tan(horizontal_fov / 2), principal point ((width - 1) / 2, (height - 1) / 2); a
//          point (x, y, z) in the camera frame lands at col = cx - f y / x, row = cy - f z / x.
// Colour:  field colours are linear reflectances x 255. A surface's RGB is
//          albedo * (ambient + (1 - ambient) * sum_i intensity_i * max(0, n.l_i) * lit_i)
//          + 255 * specular * gloss * sum_i intensity_i * lit_i * (s + 8) / 8 * max(0, n.h_i)^s
//          (Lambert plus normalised Blinn-Phong; lit_i = 0 in light i's shadow), clipped at 255
//          like a saturating CCD, then YUV as OpenCV's COLOR_BGR2YUV (Y = 0.299 R + 0.587 G +
//          0.114 B, U = 128 + 0.492 (B - Y), V = 128 + 0.877 (R - Y)), rounded, then integer
//          Gaussian noise of lighting.noise_sigma levels (common/util/camera_noise.hpp, keyed
//          per frame) added to every Y, U and V byte, clipped to 0..255.
//          Overhead lighting casts no shadows (a soft light); spotlights cast hard shadows of
//          every object (walls, goals, beacons, ball, robots) on every surface. Gloss: ball 1
//          and goals 0.4 (s = 64: highlights near a lamp's mirror direction, which saturate
//          under spotlights), beacons 0.1 (s = 16); carpet, walls, uniforms and legs are matte.
// Scene:   carpet (with the goals' floors) on z = 0, a darker floor beyond the walls and a
//          dim room (unlit) beyond that; walls, goals (back and side walls) and beacons
//          (white post, two bands) as in docs/physics.md; the ball; per robot the trunk and
//          head boxes in team colour (red, dark blue) and dark-grey capsule legs with paws.
// Method:  per frame every primitive's bounding box is projected (clipped at the near plane)
//          to a pixel rectangle; primitives outside the view are skipped; each pixel of a
//          rectangle intersects the primitive analytically and keeps the nearest hit
//          (z-buffer); then each pixel is shaded once. Carpet shadows are every primitive's
//          outline projected from each light onto the carpet, drawn into the image as
//          polygons; other surfaces cast shadow rays, culled through a grid per light of the
//          occluders' footprints on the carpet.
// Cost:    median 0.55 ms (overhead) and 0.9 ms (spotlights) per 176 x 144 frame on one
//          core; views full of walls and robots up to about 2-3 ms under spotlights
//          (docs/render.md, render_bench).
// Errors:  invalid options throw std::invalid_argument naming the field at construction.
//          Non-finite poses render as nothing hit (the room colour), never crash.
// Threads: a renderer holds scratch buffers; one thread per renderer. Deterministic: the
//          same scene, pose and noise state give the same bytes.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <numbers>
#include <vector>

#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "sim/render/scene.hpp"

namespace qs::render {

enum class PixelLayout : uint8_t {
  kYuyv,    // YUV 4:2:2 packed: Y0 U Y1 V per pixel pair, 2 bytes per pixel (idl PIXEL_YUYV)
  kYuv444,  // Y U V per pixel, 3 bytes per pixel (idl PIXEL_YUV444)
};
constexpr int bytes_per_pixel(PixelLayout l) { return l == PixelLayout::kYuyv ? 2 : 3; }

struct RenderOptions {
  int width = 176;                                        // px, even for YUYV, 2..4096
  int height = 144;                                       // px, 1..4096
  double horizontal_fov = 52.0 * std::numbers::pi / 180;  // rad, in (0, pi)
  PixelLayout layout = PixelLayout::kYuyv;
  bool field_lines = false;  // white halfway line and centre circle on the carpet
  bool shadows = true;       // spotlights cast shadows (overhead lighting never does)
  bool noise = true;         // add the field's lighting.noise_sigma
  double near = 0.005;       // m, depth below which nothing is drawn (the camera sits on
                             // the front face of its own head box)

  // Throws std::invalid_argument naming the field, its value and the rule.
  void validate() const;
};

// The pinhole model of RenderOptions (see the header comment).
struct Pinhole {
  double f = 1;   // px, focal length
  double cx = 0;  // px, principal point
  double cy = 0;  // px

  static Pinhole of(const RenderOptions& options);
  // Pixel coordinates (col, row) of a point in the camera frame; false if it is not in
  // front of the camera (x <= 0).
  bool project(const Eigen::Vector3d& p_Camera, Eigen::Vector2d* pixel) const;
  // Direction (not normalised, x = 1) of the ray through pixel coordinates (col, row).
  Eigen::Vector3d ray(double col, double row) const {
    return {1.0, (cx - col) / f, (cy - row) / f};
  }
};

// Seeded camera noise, one per robot camera so that lockstep matches are reproducible: the
// n-th frame of a camera depends only on its seed and the scenes, not on other cameras.
// Frame n's noise is the counter-based generator of common/util/camera_noise.hpp keyed
// camera_noise::frame_key(seed, n), so the key alone regenerates it (the recorder does).
class CameraNoise {
 public:
  explicit CameraNoise(uint64_t seed = 1) : seed_(seed) {}
  // The key of the next frame; the renderer takes one per frame it adds noise to.
  uint64_t next_key();
  uint64_t last_key() const { return key_; }  // 0 before the first
  uint64_t seed() const { return seed_; }

 private:
  uint64_t seed_;
  uint32_t frames_ = 0;
  uint64_t key_ = 0;
};

// Counters of the last render() call, for the benchmark.
struct RenderStats {
  int primitives = 0;        // primitives in the scene
  int drawn = 0;             // of them inside the view
  int64_t hit_tests = 0;     // ray-primitive tests of the camera pass
  int64_t shadow_tests = 0;  // ray-primitive tests of shadow rays
  uint64_t noise_key = 0;    // key of the frame's noise (camera_noise.hpp), 0: no noise
};

class CameraRenderer {
 public:
  // Throws std::invalid_argument if the options are invalid.
  CameraRenderer(const model::FieldModel& field, const model::RobotModel& robot,
                 const RenderOptions& options = {});
  ~CameraRenderer();
  CameraRenderer(CameraRenderer&&) noexcept;
  CameraRenderer& operator=(CameraRenderer&&) noexcept;

  // Renders `scene` seen from X_FieldCamera into `pixels` (resized to width * height *
  // bytes_per_pixel) and, if `labels` is not null, the label image (resized to width *
  // height, row-major). Draws noise from `noise` only if options().noise is set.
  void render(const Scene& scene, const Eigen::Isometry3d& X_FieldCamera, CameraNoise& noise,
              std::vector<uint8_t>& pixels, std::vector<Label>* labels = nullptr);

  const RenderOptions& options() const;
  const RenderStats& stats() const;
  // Levels of noise added to each byte: the field's lighting.noise_sigma, 0 without noise.
  float noise_sigma() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A rendered frame and its label image.
struct RenderedFrame {
  int width = 0;   // px
  int height = 0;  // px
  PixelLayout layout = PixelLayout::kYuyv;
  std::vector<uint8_t> pixels;  // width * height * bytes_per_pixel(layout)
  std::vector<Label> labels;    // width * height
};

// One frame of an arbitrary camera pose and scene, no physics needed (data sets, tools).
// Builds a renderer per call: for many frames keep a CameraRenderer instead.
RenderedFrame render_frame(const model::FieldModel& field, const model::RobotModel& robot,
                           const Scene& scene, const Eigen::Isometry3d& X_FieldCamera,
                           const RenderOptions& options = {}, uint64_t noise_seed = 1);

// YUV (OpenCV's COLOR_BGR2YUV convention above) of an RGB colour, unrounded.
Eigen::Vector3d rgb_to_yuv(const Eigen::Vector3d& rgb);

}  // namespace qs::render
