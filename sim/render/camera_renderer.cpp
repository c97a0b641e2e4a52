#include "sim/render/camera_renderer.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

#include "common/util/camera_noise.hpp"
#include "sim/render/primitives.hpp"

namespace qs::render {

using detail::dot;
using detail::kMiss;
using detail::normalized;
using detail::Prim;
using detail::Shape;
using detail::V3;
using detail::v3;

namespace {

// colours the field file does not name (RGB 0..255, linear reflectance x 255)
constexpr float kRoom[3] = {45, 45, 50};       // unlit: what lies beyond the floor
constexpr float kFloor[3] = {70, 70, 70};      // the floor outside the walls
constexpr float kLegColour[3] = {50, 50, 50};  // the robots' limbs and paws
constexpr double kLineWidth = 0.025;           // m, field lines
constexpr double kCentreCircle = 0.3;          // m, radius of the centre circle
constexpr double kGridCell = 0.05;             // m, shadow-culling grid
constexpr double kGridMargin = 0.6;            // m, the grid's reach beyond the goals and walls
constexpr uint16_t kGround = 0xfffe;           // id of the carpet plane in the z-buffer
constexpr uint16_t kSky = 0xffff;              // nothing hit

[[noreturn]] void invalid(const char* field, double value, const std::string& rule) {
  std::ostringstream m;
  m << "RenderOptions." << field << " = " << value << ": " << rule;
  throw std::invalid_argument(m.str());
}

// Inverse of the standard normal CDF at (i + 0.5) / 4096, i = 0..4095.
inline uint8_t to_byte(float v) {
  v = v < 0 ? 0 : (v > 255 ? 255 : v);
  return static_cast<uint8_t>(v + 0.5f);
}

struct Material {
  float rgb[3] = {0, 0, 0};
  Label label = Label::kNone;
  float gloss = 0;     // specular weight, (s + 8) / 8 included
  int shine_log2 = 0;  // Blinn-Phong exponent s = 2^shine_log2
};

// x^(2^k) by repeated squaring
inline float pow2k(float x, int k) {
  for (int i = 0; i < k; ++i) x *= x;
  return x;
}

struct Light {
  V3 position;
  float intensity = 1;
};

// Four lights side by side so that shading treats them in one go (SIMD lanes). Unused
// lanes hold a dark light far above.
constexpr int kLanes = 4;
typedef float F4 __attribute__((vector_size(16)));
inline F4 splat(float v) { return F4{v, v, v, v}; }
inline F4 sqrt4(F4 a) {
#if defined(__SSE2__)
  return _mm_sqrt_ps(a);
#else
  for (int i = 0; i < kLanes; ++i) a[i] = std::sqrt(a[i]);
  return a;
#endif
}
// lanes summed in a fixed order (bit-identical results)
inline float sum4(F4 a) { return (a[0] + a[1]) + (a[2] + a[3]); }

struct LightBlock {
  F4 x = splat(0), y = splat(0), z = splat(1e3f), intensity = splat(0);
  size_t first = 0;  // index of lane 0's light
  int count = 0;     // lanes in use
};

// Occluders grouped for shadow culling: a wall box, a beacon, the ball, a robot's trunk
// and head, one of its legs.
struct Group {
  uint32_t first = 0, last = 0;  // prims [first, last)
  V3 lo, hi;                     // field-frame bounds
  V3 centre;                     // bounding sphere
  float radius = 0;
};

// Where an occluder's shadow from one light may fall on the plane z = 0 (a box).
struct Footprint {
  float x0 = -kMiss, x1 = kMiss, y0 = -kMiss, y1 = kMiss;  // m; the default is everywhere
  bool contains(float x, float y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

struct P2 {
  float x = 0, y = 0;
};

// The camera of one frame in the field frame: position and axes (forward, left, up).
struct Camera {
  V3 o, r0, r1, r2;
};

// Convex hull of pts[0..n) (Andrew's monotone chain), counter-clockwise, into hull;
// returns its size. hull needs room for n + 1 points.
int convex_hull(P2* pts, int n, P2* hull) {
  std::sort(pts, pts + n, [](P2 a, P2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  const auto cross = [](P2 o, P2 a, P2 b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  };
  int k = 0;
  for (int i = 0; i < n; ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  for (int i = n - 2, lower = k + 1; i >= 0; --i) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0) --k;
    hull[k++] = pts[i];
  }
  return std::max(k - 1, 0);
}

// A set of occluder groups: bit g for group g; groups kMaskBits - 1 and above share the
// last bit.
constexpr int kMaskWords = 2;
constexpr size_t kMaskBits = 64 * kMaskWords;
struct Mask {
  uint64_t w[kMaskWords] = {};
  void set(size_t g) {
    const size_t b = std::min(g, kMaskBits - 1);
    w[b / 64] |= uint64_t{1} << (b % 64);
  }
  Mask operator|(const Mask& o) const {
    Mask m;
    for (int i = 0; i < kMaskWords; ++i) m.w[i] = w[i] | o.w[i];
    return m;
  }
  bool any() const {
    uint64_t a = 0;
    for (int i = 0; i < kMaskWords; ++i) a |= w[i];
    return a != 0;
  }
};

// Footprints of occluder groups seen from each light on the plane z = 0, one Mask per
// cell and light. The lights of a cell are adjacent: a carpet point looks up all at once.
struct ShadowGrid {
  std::vector<Mask> cells;       // (row * nx + col) * lights + light
  std::vector<Mask> everywhere;  // per light: groups reaching above it, tested everywhere
};

}  // namespace

void RenderOptions::validate() const {
  if (width < 2 || width > 4096) invalid("width", width, "must lie in [2, 4096]");
  if (height < 1 || height > 4096) invalid("height", height, "must lie in [1, 4096]");
  if (layout == PixelLayout::kYuyv && width % 2 != 0)
    invalid("width", width, "must be even for YUYV");
  if (!(horizontal_fov > 0 && horizontal_fov < std::numbers::pi))
    invalid("horizontal_fov", horizontal_fov, "must lie in (0, pi) rad");
  if (!(near > 0 && near < 1)) invalid("near", near, "must lie in (0, 1) m");
}

Pinhole Pinhole::of(const RenderOptions& o) {
  Pinhole p;
  p.f = 0.5 * o.width / std::tan(0.5 * o.horizontal_fov);
  p.cx = 0.5 * (o.width - 1);
  p.cy = 0.5 * (o.height - 1);
  return p;
}

bool Pinhole::project(const Eigen::Vector3d& p, Eigen::Vector2d* pixel) const {
  if (!(p.x() > 0)) return false;
  *pixel = {cx - f * p.y() / p.x(), cy - f * p.z() / p.x()};
  return true;
}

uint64_t CameraNoise::next_key() {
  key_ = camera_noise::frame_key(seed_, ++frames_);
  return key_;
}

Eigen::Vector3d rgb_to_yuv(const Eigen::Vector3d& c) {
  const double y = 0.299 * c[0] + 0.587 * c[1] + 0.114 * c[2];
  return {y, 128 + 0.492 * (c[2] - y), 128 + 0.877 * (c[0] - y)};
}

struct CameraRenderer::Impl {
  RenderOptions opt;
  model::FieldModel field;
  model::RobotModel robot;
  Pinhole pinhole;
  std::vector<float> col_a, row_b;  // ray direction = R0 + col_a[c] R1 + row_b[r] R2

  // materials: fixed indices, then two per beacon (top, bottom band)
  enum : uint16_t {
    kWallMat,
    kGoalYellowMat,
    kGoalBlueMat,
    kBallMat,
    kRedMat,
    kBlueMat,
    kLegMat,
    kPoleMat,
    kBeaconMat
  };
  std::vector<Material> materials;
  Material carpet, line, floor_mat;
  float ambient = 0.35f, specular = 0;
  std::vector<Light> lights;
  std::vector<LightBlock> light_blocks;
  bool cast_shadows = false;

  // the scene: static prims and groups first, then this frame's ball and robots
  std::vector<Prim> prims;
  struct Box {
    V3 lo, hi;
  };
  std::vector<Box> boxes;  // field-frame bounds per prim
  std::vector<Group> groups;
  size_t static_prims = 0, static_groups = 0;
  float beacon_base = 0, beacon_band = 0;

  // shadow grids, one per light
  double grid_x0 = 0, grid_y0 = 0;
  float grid_x0f = 0, grid_y0f = 0, inv_cell = static_cast<float>(1 / kGridCell);
  int grid_nx = 0, grid_ny = 0;
  ShadowGrid static_grid, grid;  // the walls, goals and beacons; those plus this frame's
  std::vector<size_t> dirty;     // grid cells this frame's groups marked
  std::vector<Footprint> group_foot, prim_foot;  // [group or prim * lights + light]
  // Carpet points take their shadows from ground_shadow: bit li of a pixel is set when
  // the pixel's carpet point lies in some primitive's shadow from light li. Each shadow
  // is the convex outline of the primitive projected from the light onto z = 0, drawn into
  // the image as a polygon. Lights in raster_lights are done so; the others (any beyond
  // the eighth, or one that something reaches above) use the grid like other surfaces.
  std::vector<uint8_t> ground_shadow;
  uint8_t raster_lights = 0;
  std::vector<std::vector<P2>> static_shadows;  // [static prim * lights + light]

  // per-frame buffers
  std::vector<float> depth;
  std::vector<uint16_t> ids;
  std::vector<float> yuv;  // per pixel Y U V of one frame, before noise
  std::vector<int16_t> noise_samples;
  camera_noise::Levels noise_levels{};  // of the field's noise sigma
  RenderStats stats;

  Impl(const model::FieldModel& f, const model::RobotModel& r, const RenderOptions& o)
      : opt(o), field(f), robot(r), pinhole(Pinhole::of(o)) {
    opt.validate();
    for (int c = 0; c < opt.width; ++c)
      col_a.push_back(static_cast<float>((pinhole.cx - c) / pinhole.f));
    for (int row = 0; row < opt.height; ++row)
      row_b.push_back(static_cast<float>((pinhole.cy - row) / pinhole.f));
    noise_levels = camera_noise::noise_levels(noise_sigma());
    build_materials();
    build_lights();
    build_static_scene();
    if (cast_shadows) build_static_grids();
    const size_t n = static_cast<size_t>(opt.width) * opt.height;
    depth.resize(n);
    ids.resize(n);
    ground_shadow.resize(n);
    yuv.resize(3 * n);
  }

  Material material(const model::Rgb& c, Label label, float gloss = 0, int shine_log2 = 0) const {
    Material m;
    m.rgb[0] = static_cast<float>(c.r);
    m.rgb[1] = static_cast<float>(c.g);
    m.rgb[2] = static_cast<float>(c.b);
    m.label = label;
    const float s = static_cast<float>(1 << shine_log2);
    m.gloss = gloss * (s + 8) / 8;
    m.shine_log2 = shine_log2;
    return m;
  }
  static model::Rgb rgb(const float c[3]) { return {c[0], c[1], c[2]}; }

  void build_materials() {
    materials.resize(kBeaconMat + 2 * field.beacons.size());
    materials[kWallMat] = material(field.colour("wall"), Label::kWall);
    // glossy paint and plastic: highlights only near the lamps' mirror directions
    materials[kGoalYellowMat] = material(field.colour("yellow"), Label::kGoalYellow, 0.4f, 6);
    materials[kGoalBlueMat] = material(field.colour("blue"), Label::kGoalBlue, 0.4f, 6);
    materials[kBallMat] = material(field.colour("orange"), Label::kBall, 1.0f, 6);
    // matte uniforms
    materials[kRedMat] = material(field.colour("red"), Label::kRobotRed);
    materials[kBlueMat] = material(field.colour("dark-blue"), Label::kRobotBlue);
    materials[kLegMat] = material(rgb(kLegColour), Label::kRobotLeg);
    materials[kPoleMat] = material(field.colour("wall"), Label::kBeaconPole);
    for (size_t b = 0; b < field.beacons.size(); ++b) {
      const model::Beacon& k = field.beacons[b];
      materials[kBeaconMat + 2 * b] =
          material(field.colour(k.top), beacon_label(k.id, true), 0.1f, 4);
      materials[kBeaconMat + 2 * b + 1] =
          material(field.colour(k.bottom), beacon_label(k.id, false), 0.1f, 4);
    }
    carpet = material(field.colour("carpet"), Label::kCarpet);
    line = material(field.colour("wall"), Label::kLine);
    floor_mat = material(rgb(kFloor), Label::kFloor);
  }

  void build_lights() {
    ambient = static_cast<float>(field.lighting.ambient);
    specular = static_cast<float>(field.lighting.specular);
    for (const model::Light& l : field.lighting.lights)
      lights.push_back({v3(l.position), static_cast<float>(l.intensity)});
    for (size_t i = 0; i < lights.size(); ++i) {
      if (i % kLanes == 0) {
        light_blocks.emplace_back();
        light_blocks.back().first = i;
      }
      LightBlock& b = light_blocks.back();
      b.x[b.count] = lights[i].position.x;
      b.y[b.count] = lights[i].position.y;
      b.z[b.count] = lights[i].position.z;
      b.intensity[b.count] = lights[i].intensity;
      ++b.count;
    }
    cast_shadows = opt.shadows && field.lighting.kind == model::Lighting::kSpotlights;
  }

  // scene building: every primitive belongs to the group opened last
  void open_group() {
    Group g;
    g.first = g.last = static_cast<uint32_t>(prims.size());
    groups.push_back(g);
  }
  void add(const Prim& p) {
    prims.push_back(p);
    prims.back().group = static_cast<uint16_t>(groups.size() - 1);
    groups.back().last = static_cast<uint32_t>(prims.size());
  }
  void close_group() {
    Group& g = groups.back();
    g.lo = {kMiss, kMiss, kMiss};
    g.hi = {-kMiss, -kMiss, -kMiss};
    for (uint32_t i = g.first; i < g.last; ++i) {
      V3 lo, hi;
      detail::bounds(prims[i], &lo, &hi);
      g.lo = {std::min(g.lo.x, lo.x), std::min(g.lo.y, lo.y), std::min(g.lo.z, lo.z)};
      g.hi = {std::max(g.hi.x, hi.x), std::max(g.hi.y, hi.y), std::max(g.hi.z, hi.z)};
    }
    g.centre = 0.5f * (g.lo + g.hi);
    const V3 e = g.hi - g.centre;
    g.radius = std::sqrt(dot(e, e));
    boxes.resize(prims.size());
    for (uint32_t i = g.first; i < g.last; ++i)
      detail::bounds(prims[i], &boxes[i].lo, &boxes[i].hi);
  }

  static Prim box(const Eigen::Vector3d& centre, const Eigen::Matrix3d& R,
                  const Eigen::Vector3d& half, uint16_t mat) {
    Prim p;
    p.shape = Shape::kBox;
    p.material = mat;
    p.c = v3(centre);
    p.ax = v3(R.col(0));
    p.ay = v3(R.col(1));
    p.az = v3(R.col(2));
    p.h = v3(half);
    return p;
  }
  static Prim aabox(const Eigen::Vector3d& centre, const Eigen::Vector3d& size, uint16_t mat) {
    return box(centre, Eigen::Matrix3d::Identity(), 0.5 * size, mat);
  }
  static Prim sphere(const Eigen::Vector3d& centre, double r, uint16_t mat) {
    Prim p;
    p.shape = Shape::kSphere;
    p.material = mat;
    p.c = v3(centre);
    p.h = {static_cast<float>(r), 0, 0};
    return p;
  }
  // a capsule centred on X's origin along X's z axis, total length `length`
  static Prim capsule(const Eigen::Isometry3d& X, double length, double r, uint16_t mat) {
    const Eigen::Vector3d axis = X.linear().col(2);
    const double seg = std::max(length - 2 * r, 1e-4);
    Prim p;
    p.shape = Shape::kCapsule;
    p.material = mat;
    p.c = v3(X.translation() - 0.5 * seg * axis);
    p.az = v3(axis);
    p.h = {static_cast<float>(r), 0, static_cast<float>(seg)};
    return p;
  }

  // walls, goals and beacons as in docs/physics.md; the short walls stop where the goals'
  // side walls begin so that no two faces coincide
  void build_static_scene() {
    const double L = field.length, W = field.width, t = field.wall_thickness, h = field.wall_height;
    const double gw = field.goal_width, gd = field.goal_depth, gh = field.goal_height;
    for (int s : {-1, 1}) {
      open_group();
      add(aabox({0, s * (0.5 * W + 0.5 * t), 0.5 * h}, {L + 2 * t, t, h}, kWallMat));
      close_group();
      const double seg = 0.5 * (W - gw) - t;
      for (int side : {-1, 1}) {
        open_group();
        add(aabox({s * (0.5 * L + 0.5 * t), side * (0.5 * gw + t + 0.5 * seg), 0.5 * h},
                  {t, seg, h}, kWallMat));
        close_group();
      }
    }
    for (const model::Goal& goal : field.goals) {
      const double s = goal.x < 0 ? -1 : 1;
      const uint16_t mat = goal.colour == "yellow" ? kGoalYellowMat : kGoalBlueMat;
      open_group();
      add(aabox({s * (0.5 * L + gd + 0.5 * t), 0, 0.5 * gh}, {t, gw + 2 * t, gh}, mat));
      close_group();
      for (int side : {-1, 1}) {
        open_group();
        add(aabox({s * (0.5 * L + 0.5 * gd), side * (0.5 * gw + 0.5 * t), 0.5 * gh}, {gd, t, gh},
                  mat));
        close_group();
      }
    }
    beacon_base = static_cast<float>(field.beacon_base_height);
    beacon_band = static_cast<float>(field.beacon_band_height);
    for (size_t b = 0; b < field.beacons.size(); ++b) {
      Prim p;
      p.shape = Shape::kCylinder;
      p.material = static_cast<uint16_t>(kBeaconMat + 2 * b);
      p.c = v3(Eigen::Vector3d(field.beacons[b].position.x(), field.beacons[b].position.y(), 0));
      p.h = {static_cast<float>(field.beacon_radius), 0, static_cast<float>(field.beacon_top())};
      open_group();
      add(p);
      close_group();
    }
    static_prims = prims.size();
    static_groups = groups.size();
  }

  void add_dynamic(const Scene& scene) {
    prims.resize(static_prims);
    boxes.resize(static_prims);
    groups.resize(static_groups);
    if (scene.has_ball && scene.ball.allFinite()) {
      open_group();
      add(sphere(scene.ball, field.ball.radius, kBallMat));
      close_group();
    }
    const model::RobotModel& m = robot;
    for (const SceneRobot& r : scene.robots) {
      if (!r.X_FieldTrunk.matrix().allFinite() || !r.X_FieldHead.matrix().allFinite()) continue;
      const uint16_t uniform = r.team == Team::kRed ? kRedMat : kBlueMat;
      open_group();
      add(box(r.X_FieldTrunk.translation(), r.X_FieldTrunk.linear(),
              0.5 * Eigen::Vector3d(m.trunk_length, m.trunk_width, m.trunk_height), uniform));
      add(box(r.X_FieldHead * m.head_box_centre(), r.X_FieldHead.linear(),
              0.5 * Eigen::Vector3d(m.head_length, m.head_width, m.head_height), uniform));
      close_group();
      for (int leg = 0; leg < kLegs; ++leg) {
        if (!r.X_FieldThigh[leg].matrix().allFinite() || !r.X_FieldShin[leg].matrix().allFinite() ||
            !r.paw[leg].allFinite())
          continue;
        open_group();
        add(capsule(r.X_FieldThigh[leg], m.thigh_length, m.limb_radius, kLegMat));
        add(capsule(r.X_FieldShin[leg], m.shin_length, m.limb_radius, kLegMat));
        add(sphere(r.paw[leg], m.paw_radius, kLegMat));
        close_group();
      }
    }
  }

  // shadow grids --------------------------------------------------------------------

  void build_static_grids() {
    const double xr = 0.5 * field.length + field.goal_depth + field.wall_thickness + kGridMargin;
    const double yr =
        0.5 * field.width + field.wall_thickness + 2 * field.beacon_radius + kGridMargin;
    grid_x0 = -xr;
    grid_y0 = -yr;
    grid_x0f = static_cast<float>(grid_x0);
    grid_y0f = static_cast<float>(grid_y0);
    grid_nx = static_cast<int>(std::ceil(2 * xr / kGridCell));
    grid_ny = static_cast<int>(std::ceil(2 * yr / kGridCell));
    static_grid.cells.assign(static_cast<size_t>(grid_nx) * grid_ny * lights.size(), Mask{});
    static_grid.everywhere.assign(lights.size(), Mask{});
    for (size_t li = 0; li < lights.size(); ++li)
      for (size_t g = 0; g < static_groups; ++g) add_footprint(static_grid, li, g, nullptr);
    grid = static_grid;
    static_shadows.resize(static_prims * lights.size());
    for (size_t i = 0; i < static_prims; ++i)
      for (size_t li = 0; li < lights.size(); ++li)
        ground_outline(prims[i], lights[li], &static_shadows[i * lights.size() + li]);
  }

  // The cell column (row) of x (y), clamped to the grid. On [0, n - 1] truncation is the
  // floor; a NaN lands in cell 0.
  int cell_x(float x) const {
    const float c = (x - grid_x0f) * inv_cell;
    return static_cast<int>(std::min(c > 0 ? c : 0.0f, static_cast<float>(grid_nx - 1)));
  }
  int cell_y(float y) const {
    const float c = (y - grid_y0f) * inv_cell;
    return static_cast<int>(std::min(c > 0 ? c : 0.0f, static_cast<float>(grid_ny - 1)));
  }

  // Marks the cells where group g's shadow from `light` may fall: the bounding box's
  // corners projected from the light onto z = 0. Every point whose shadow ray meets the
  // group projects (from the light, through itself) into that footprint. Clamping point
  // and footprint to the grid keeps that true outside the grid.
  // The footprint of the box [lo, hi] from `light`: its corners projected from the light.
  static Footprint footprint(const Light& light, V3 lo, V3 hi) {
    const float lz = light.position.z;
    if (hi.z >= lz - 1e-3f) return Footprint{};
    Footprint f{kMiss, -kMiss, kMiss, -kMiss};
    for (int k = 0; k < 8; ++k) {
      const V3 c{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z};
      const float s = lz / (lz - c.z);
      const float qx = light.position.x + s * (c.x - light.position.x);
      const float qy = light.position.y + s * (c.y - light.position.y);
      f.x0 = std::min(f.x0, qx), f.x1 = std::max(f.x1, qx), f.y0 = std::min(f.y0, qy),
      f.y1 = std::max(f.y1, qy);
    }
    return f;
  }

  void add_footprint(ShadowGrid& sg, size_t li, size_t g, std::vector<size_t>* touched) {
    const Light& light = lights[li];
    const Group& gr = groups[g];
    const size_t nl = lights.size();
    group_foot.resize(groups.size() * nl);
    prim_foot.resize(prims.size() * nl);
    for (uint32_t i = gr.first; i < gr.last; ++i) {
      V3 lo, hi;
      detail::bounds(prims[i], &lo, &hi);
      prim_foot[i * nl + li] = footprint(light, lo, hi);
    }
    const Footprint f = group_foot[g * nl + li] = footprint(light, gr.lo, gr.hi);
    if (f.x0 == -kMiss) {
      sg.everywhere[li].set(g);
      return;
    }
    const int cx0 = cell_x(f.x0), cx1 = cell_x(f.x1), cy0 = cell_y(f.y0), cy1 = cell_y(f.y1);
    for (int cy = cy0; cy <= cy1; ++cy)
      for (int cx = cx0; cx <= cx1; ++cx) {
        const size_t i = cell(cx, cy) + li;
        sg.cells[i].set(g);
        if (touched) touched->push_back(i);
      }
  }

  size_t cell(int cx, int cy) const {
    return (static_cast<size_t>(cy) * grid_nx + cx) * lights.size();
  }

  void build_frame_grids() {
    for (size_t i : dirty) grid.cells[i] = static_grid.cells[i];
    dirty.clear();
    grid.everywhere = static_grid.everywhere;
    for (size_t li = 0; li < lights.size(); ++li)
      for (size_t g = static_groups; g < groups.size(); ++g) add_footprint(grid, li, g, &dirty);
  }

  // A shadow ray: from p (on a surface, offset along its normal) to light li at p + d;
  // (qx, qy) is where the ray's line meets z = 0; self is the surface's primitive.
  struct ShadowRay {
    V3 p, d;
    V3 inv_d;  // 1 / d per component
    uint32_t self = 0;
    size_t li = 0;
    float qx = 0, qy = 0;
    ShadowRay(V3 p_, V3 d_, uint32_t self_, size_t li_, float qx_, float qy_)
        : p(p_),
          d(d_),
          inv_d{1.0f / d_.x, 1.0f / d_.y, 1.0f / d_.z},
          self(self_),
          li(li_),
          qx(qx_),
          qy(qy_) {}
  };

  // Does the segment p..p+d meet the box [lo, hi]? (slabs; a NaN from a zero component
  // leaves the bounds as they were)
  static bool meets_box(const ShadowRay& r, V3 lo, V3 hi) {
    const float a[3] = {(lo.x - r.p.x) * r.inv_d.x, (lo.y - r.p.y) * r.inv_d.y,
                        (lo.z - r.p.z) * r.inv_d.z};
    const float b[3] = {(hi.x - r.p.x) * r.inv_d.x, (hi.y - r.p.y) * r.inv_d.y,
                        (hi.z - r.p.z) * r.inv_d.z};
    float enter = 0, leave = 1;
    for (int i = 0; i < 3; ++i) {
      const float t0 = a[i] < b[i] ? a[i] : b[i], t1 = a[i] < b[i] ? b[i] : a[i];
      if (t0 > enter) enter = t0;
      if (t1 < leave) leave = t1;
    }
    return enter <= leave;
  }

  // Does group g block the ray?
  bool group_shadows(size_t g, const ShadowRay& r) {
    const Group& gr = groups[g];
    // a convex primitive does not shadow its own lit side
    if (gr.first == r.self && gr.last == r.self + 1) return false;
    const size_t nl = lights.size();
    // every light is above p, so the segment only rises: nothing wholly below p blocks it
    if (gr.hi.z < r.p.z || !group_foot[g * nl + r.li].contains(r.qx, r.qy)) return false;
    if (!meets_box(r, gr.lo, gr.hi)) return false;
    for (uint32_t i = gr.first; i < gr.last; ++i) {
      if (i == r.self) continue;
      const Box& b = boxes[i];
      if (b.hi.z < r.p.z || !prim_foot[i * nl + r.li].contains(r.qx, r.qy)) continue;
      if (!meets_box(r, b.lo, b.hi)) continue;
      ++stats.shadow_tests;
      if (detail::segment_hits(prims[i], r.p, r.d)) return true;
    }
    return false;
  }

  // Is the segment from p (on a surface, already offset along its normal) to light li blocked?
  bool shadowed(V3 p, V3 to_light, size_t li, uint32_t self) {
    const Light& light = lights[li];
    const float lz = light.position.z;
    if (p.z >= lz) return false;
    const float s = lz / (lz - p.z);
    const float qx = light.position.x + s * (p.x - light.position.x);
    const float qy = light.position.y + s * (p.y - light.position.y);
    const Mask mask = grid.everywhere[li] | grid.cells[cell(cell_x(qx), cell_y(qy)) + li];
    return mask.any() && blocked(mask, ShadowRay(p, to_light, self, li, qx, qy));
  }

  // Does one of the groups in `mask` block the ray?
  bool blocked(const Mask& mask, const ShadowRay& r) {
    for (int w = 0; w < kMaskWords; ++w)
      for (uint64_t bits = mask.w[w]; bits; bits &= bits - 1) {
        const size_t g = 64 * static_cast<size_t>(w) + static_cast<size_t>(std::countr_zero(bits));
        if (g < kMaskBits - 1) {
          if (g < groups.size() && group_shadows(g, r)) return true;
        } else {
          for (size_t k = g; k < groups.size(); ++k)
            if (group_shadows(k, r)) return true;
        }
      }
    return false;
  }

  // The shadow of p from `light` on z = 0 as a convex polygon; false (and empty) if some
  // of p reaches up to the light.
  static bool ground_outline(const Prim& p, const Light& light, std::vector<P2>* poly) {
    poly->clear();
    V3 pts[detail::kMaxOutline];
    const int n = detail::outline_points(p, light.position, pts);
    const float lz = light.position.z;
    P2 q[detail::kMaxOutline], hull[detail::kMaxOutline + 1];
    for (int i = 0; i < n; ++i) {
      if (pts[i].z >= lz - 1e-3f) return false;
      const float s = lz / (lz - pts[i].z);
      q[i] = {light.position.x + s * (pts[i].x - light.position.x),
              light.position.y + s * (pts[i].y - light.position.y)};
    }
    if (n == 0) return false;
    const int h = convex_hull(q, n, hull);
    poly->assign(hull, hull + h);
    return true;
  }

  // Sets `bit` in ground_shadow for the pixels whose carpet point lies in the convex
  // polygon `poly` (on z = 0): the polygon is clipped at the near plane, projected and
  // filled row by row at the pixel centres.
  void fill_ground_polygon(const Camera& cam, const std::vector<P2>& poly, uint8_t bit) {
    if (poly.size() < 3) return;
    const float near = static_cast<float>(opt.near), f = static_cast<float>(pinhole.f);
    const float cx = static_cast<float>(pinhole.cx), cy = static_cast<float>(pinhole.cy);
    // camera coordinates, clipped at x = near (Sutherland-Hodgman)
    V3 in[detail::kMaxOutline + 2], clipped[2 * detail::kMaxOutline + 4];
    const size_t n = std::min(poly.size(), static_cast<size_t>(detail::kMaxOutline + 1));
    for (size_t i = 0; i < n; ++i) {
      const V3 w = V3{poly[i].x, poly[i].y, 0} - cam.o;
      in[i] = {dot(w, cam.r0), dot(w, cam.r1), dot(w, cam.r2)};
    }
    int m = 0;
    for (size_t i = 0; i < n; ++i) {
      const V3 a = in[i], b = in[(i + 1) % n];
      const bool ina = a.x >= near, inb = b.x >= near;
      if (ina) clipped[m++] = a;
      if (ina != inb) clipped[m++] = a + ((near - a.x) / (b.x - a.x)) * (b - a);
    }
    if (m < 3) return;
    float u[2 * detail::kMaxOutline + 4], v[2 * detail::kMaxOutline + 4];
    float vmin = kMiss, vmax = -kMiss;
    for (int i = 0; i < m; ++i) {
      u[i] = cx - f * clipped[i].y / clipped[i].x;
      v[i] = cy - f * clipped[i].z / clipped[i].x;
      vmin = std::min(vmin, v[i]), vmax = std::max(vmax, v[i]);
    }
    const int r0 = std::max(0, static_cast<int>(std::ceil(std::max(vmin, -1.0f))));
    const int r1 =
        std::min(opt.height - 1, static_cast<int>(std::floor(std::min(vmax, opt.height + 1.0f))));
    for (int r = r0; r <= r1; ++r) {
      // the polygon's span on this row of pixel centres
      const float y = static_cast<float>(r);
      float ul = kMiss, ur = -kMiss;
      for (int i = 0; i < m; ++i) {
        const int j = i + 1 == m ? 0 : i + 1;
        if ((v[i] <= y && y <= v[j]) || (v[j] <= y && y <= v[i])) {
          const float x = v[i] == v[j] ? u[i] : u[i] + (y - v[i]) * (u[j] - u[i]) / (v[j] - v[i]);
          ul = std::min(ul, x), ur = std::max(ur, x);
          if (v[i] == v[j]) ul = std::min(ul, u[j]), ur = std::max(ur, u[j]);
        }
      }
      const int c0 = std::max(0, static_cast<int>(std::ceil(std::max(ul, -1.0f))));
      const int c1 =
          std::min(opt.width - 1, static_cast<int>(std::floor(std::min(ur, opt.width + 1.0f))));
      uint8_t* row = &ground_shadow[static_cast<size_t>(r) * opt.width];
      for (int c = c0; c <= c1; ++c) row[c] |= bit;
    }
  }

  // (one call per frame; kept out of line so that profiles show the passes)
  [[gnu::noinline]] void ground_shadow_pass(const Camera& cam) {
    std::fill(ground_shadow.begin(), ground_shadow.end(), 0);
    const size_t nl = lights.size();
    raster_lights = 0;
    for (size_t li = 0; li < std::min<size_t>(nl, 8); ++li) {
      bool ok = true;
      for (size_t i = 0; i < static_prims && ok; ++i) ok = !static_shadows[i * nl + li].empty();
      if (ok) raster_lights |= static_cast<uint8_t>(1u << li);
    }
    // a primitive reaching up to a light (footprint everywhere) leaves that light to the grid
    for (size_t i = static_prims; i < prims.size(); ++i)
      for (size_t li = 0; li < nl && li < 8; ++li)
        if (prim_foot[i * nl + li].x0 == -kMiss) raster_lights &= static_cast<uint8_t>(~(1u << li));
    for (size_t li = 0; li < nl && li < 8; ++li) {
      if (!(raster_lights >> li & 1)) continue;
      const uint8_t bit = static_cast<uint8_t>(1u << li);
      for (size_t i = 0; i < static_prims; ++i)
        fill_ground_polygon(cam, static_shadows[i * nl + li], bit);
      for (size_t i = static_prims; i < prims.size(); ++i) {
        // only shadows whose footprint is in view
        const Footprint& f = prim_foot[i * nl + li];
        int c0, c1, r0, r1;
        if (!screen_rect(cam, {f.x0, f.y0, 0}, {f.x1, f.y1, 0}, &c0, &c1, &r0, &r1)) continue;
        if (ground_outline(prims[i], lights[li], &scratch_poly))
          fill_ground_polygon(cam, scratch_poly, bit);
      }
    }
  }
  std::vector<P2> scratch_poly;

  // camera pass ----------------------------------------------------------------------

  // The pixel rectangle covered by the box [lo, hi], clipped at the near plane.
  bool screen_rect(const Camera& cam, V3 lo, V3 hi, int* c0, int* c1, int* r0, int* r1) const {
    V3 pc[8];
    for (int k = 0; k < 8; ++k) {
      const V3 w = V3{k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z} - cam.o;
      pc[k] = {dot(w, cam.r0), dot(w, cam.r1), dot(w, cam.r2)};
    }
    const float near = static_cast<float>(opt.near), f = static_cast<float>(pinhole.f);
    const float cx = static_cast<float>(pinhole.cx), cy = static_cast<float>(pinhole.cy);
    float umin = kMiss, umax = -kMiss, vmin = kMiss, vmax = -kMiss;
    int n = 0;
    const auto take = [&](V3 p) {
      const float u = cx - f * p.y / p.x, v = cy - f * p.z / p.x;
      umin = std::min(umin, u), umax = std::max(umax, u), vmin = std::min(vmin, v),
      vmax = std::max(vmax, v);
      ++n;
    };
    for (int k = 0; k < 8; ++k) {
      if (pc[k].x >= near) take(pc[k]);
      // edges to the corners differing in one coordinate, each once
      for (int bit = 1; bit < 8; bit <<= 1) {
        const int j = k | bit;
        if (j == k) continue;
        if ((pc[k].x >= near) != (pc[j].x >= near)) {
          const float s = (near - pc[k].x) / (pc[j].x - pc[k].x);
          take(pc[k] + s * (pc[j] - pc[k]));
        }
      }
    }
    if (n == 0) return false;
    const auto clampi = [](float v, int hi_) {
      return static_cast<int>(std::clamp(v, -1.0f, hi_ + 1.0f));
    };
    *c0 = std::max(0, clampi(std::floor(umin), opt.width));
    *c1 = std::min(opt.width - 1, clampi(std::ceil(umax), opt.width));
    *r0 = std::max(0, clampi(std::floor(vmin), opt.height));
    *r1 = std::min(opt.height - 1, clampi(std::ceil(vmax), opt.height));
    return *c0 <= *c1 && *r0 <= *r1;
  }

  // (one call per frame; kept out of line so that profiles show the passes)
  [[gnu::noinline]] void ground_pass(const Camera& cam) {
    const float near = static_cast<float>(opt.near);
    for (int r = 0; r < opt.height; ++r) {
      const V3 base = cam.r0 + row_b[r] * cam.r2;
      float* dp = &depth[static_cast<size_t>(r) * opt.width];
      uint16_t* ip = &ids[static_cast<size_t>(r) * opt.width];
      for (int c = 0; c < opt.width; ++c) {
        const float dz = base.z + col_a[c] * cam.r1.z;
        const float t = dz < 0 ? -cam.o.z / dz : -1.0f;
        const bool hit = t > near;
        dp[c] = hit ? t : kMiss;
        ip[c] = hit ? kGround : kSky;
      }
    }
  }

  // A box in its own frame for the camera pass: the camera's position and the ray
  // direction's parts (d = r0 + a r1 + b r2) in box coordinates.
  struct BoxLocal {
    float o[3], r0[3], r1[3], r2[3], h[3];
  };
  static BoxLocal box_local(const Prim& p, const Camera& cam) {
    BoxLocal b;
    const V3 q = cam.o - p.c;
    const V3 axes[3] = {p.ax, p.ay, p.az};
    const float h[3] = {p.h.x, p.h.y, p.h.z};
    for (int i = 0; i < 3; ++i) {
      b.o[i] = dot(q, axes[i]);
      b.r0[i] = dot(cam.r0, axes[i]);
      b.r1[i] = dot(cam.r1, axes[i]);
      b.r2[i] = dot(cam.r2, axes[i]);
      b.h[i] = h[i];
    }
    return b;
  }
  // the slab test of detail::hit_box for the ray with direction row_d + a r1 (box frame)
  static float hit_box_local(const BoxLocal& b, const float row_d[3], float a, float tmin,
                             float tmax) {
    float enter = -kMiss, leave = kMiss;
    for (int i = 0; i < 3; ++i) {
      const float inv = 1.0f / (row_d[i] + a * b.r1[i]);
      float ta = (-b.h[i] - b.o[i]) * inv, tb = (b.h[i] - b.o[i]) * inv;
      if (ta > tb) std::swap(ta, tb);
      if (ta > enter) enter = ta;
      if (tb < leave) leave = tb;
    }
    return enter <= leave && enter > tmin && enter < tmax ? enter : kMiss;
  }

  template <Shape S>
  void raster(const Camera& cam, uint32_t k, int c0, int c1, int r0, int r1) {
    const Prim& p = prims[k];
    const float near = static_cast<float>(opt.near);
    BoxLocal bl{};
    if constexpr (S == Shape::kBox) bl = box_local(p, cam);
    for (int r = r0; r <= r1; ++r) {
      const V3 base = cam.r0 + row_b[r] * cam.r2;
      float row_d[3] = {0, 0, 0};
      if constexpr (S == Shape::kBox)
        for (int i = 0; i < 3; ++i) row_d[i] = bl.r0[i] + row_b[r] * bl.r2[i];
      const size_t row = static_cast<size_t>(r) * opt.width;
      for (int c = c0; c <= c1; ++c) {
        const V3 d = base + col_a[c] * cam.r1;
        float t;
        if constexpr (S == Shape::kBox)
          t = hit_box_local(bl, row_d, col_a[c], near, depth[row + c]);
        if constexpr (S == Shape::kSphere)
          t = detail::hit_sphere(p.c, p.h.x, cam.o, d, near, depth[row + c]);
        if constexpr (S == Shape::kCapsule)
          t = detail::hit_capsule(p, cam.o, d, near, depth[row + c]);
        if constexpr (S == Shape::kCylinder)
          t = detail::hit_cylinder(p, cam.o, d, near, depth[row + c]);
        if (t < kMiss) {
          depth[row + c] = t;
          ids[row + c] = static_cast<uint16_t>(k);
        }
      }
    }
    stats.hit_tests += static_cast<int64_t>(c1 - c0 + 1) * (r1 - r0 + 1);
  }

  // (one call per frame; kept out of line so that profiles show the passes)
  [[gnu::noinline]] void primitive_pass(const Camera& cam) {
    for (uint32_t k = 0; k < prims.size(); ++k) {
      V3 lo, hi;
      detail::bounds(prims[k], &lo, &hi);
      int c0, c1, r0, r1;
      if (!screen_rect(cam, lo, hi, &c0, &c1, &r0, &r1)) continue;
      ++stats.drawn;
      switch (prims[k].shape) {
        case Shape::kBox:
          raster<Shape::kBox>(cam, k, c0, c1, r0, r1);
          break;
        case Shape::kSphere:
          raster<Shape::kSphere>(cam, k, c0, c1, r0, r1);
          break;
        case Shape::kCapsule:
          raster<Shape::kCapsule>(cam, k, c0, c1, r0, r1);
          break;
        case Shape::kCylinder:
          raster<Shape::kCylinder>(cam, k, c0, c1, r0, r1);
          break;
      }
    }
  }

  // shading ---------------------------------------------------------------------------

  const Material& ground_material(float x, float y) const {
    const float ax = std::abs(x), ay = std::abs(y);
    const float hl = static_cast<float>(0.5 * field.length),
                hw = static_cast<float>(0.5 * field.width);
    if (ax <= hl && ay <= hw) {
      if (opt.field_lines) {
        const float lw = static_cast<float>(0.5 * kLineWidth);
        const float rc = std::sqrt(x * x + y * y) - static_cast<float>(kCentreCircle);
        if (ax <= lw || std::abs(rc) <= lw) return line;
      }
      return carpet;
    }
    if (ax <= hl + static_cast<float>(field.goal_depth) &&
        ay <= static_cast<float>(0.5 * field.goal_width))
      return carpet;
    return floor_mat;
  }

  const Material& prim_material(const Prim& p, V3 x) const {
    if (p.shape != Shape::kCylinder) return materials[p.material];
    if (x.z < beacon_base) return materials[kPoleMat];
    return materials[p.material + (x.z < beacon_base + beacon_band ? 1 : 0)];
  }

  // RGB of the surface point x with normal n and material m seen along d.
  void shade(V3 x, V3 n, V3 d, const Material& m, uint32_t self, float out[3]) {
    const V3 v = -1.0f * normalized(d);
    const V3 xs = x + 1e-4f * n;  // shadow rays start just off the surface
    float diffuse = 0, spec = 0;
    const F4 zero = splat(0);
    for (const LightBlock& b : light_blocks) {
      const F4 lx = b.x - x.x, ly = b.y - x.y, lz = b.z - x.z;
      const F4 inv = splat(1) / sqrt4(lx * lx + ly * ly + lz * lz);
      const F4 nl = (n.x * lx + n.y * ly + n.z * lz) * inv;
      F4 lit = nl > zero ? b.intensity : zero;
      if (cast_shadows)
        for (int k = 0; k < b.count; ++k)
          if (lit[k] > 0 && shadowed(xs, V3{b.x[k], b.y[k], b.z[k]} - xs, b.first + k, self))
            lit[k] = 0;
      diffuse += sum4(lit * nl);
      if (m.gloss > 0) {
        // half vector of the light and view directions
        const F4 hx = lx * inv + v.x, hy = ly * inv + v.y, hz = lz * inv + v.z;
        F4 nh = (n.x * hx + n.y * hy + n.z * hz) / sqrt4(hx * hx + hy * hy + hz * hz);
        nh = nh > zero ? nh : zero;
        for (int i = 0; i < m.shine_log2; ++i) nh *= nh;
        spec += sum4(lit * nh);
      }
    }
    const float k = ambient + (1 - ambient) * diffuse;
    const float s = 255.0f * specular * m.gloss * spec;
    for (int i = 0; i < 3; ++i) out[i] = std::min(255.0f, m.rgb[i] * k + s);
  }

  // The same for a point x on the carpet plane (normal +z, matte, every light above it):
  // one grid cell serves all lights, and most cells hold no occluder.
  void shade_ground(V3 x, size_t pixel, const Material& m, float out[3]) {
    float diffuse = 0;
    const uint8_t shadow = cast_shadows ? ground_shadow[pixel] : 0;
    const bool all_raster =
        !cast_shadows || (lights.size() <= 8 && raster_lights == (1u << lights.size()) - 1);
    const Mask* masks = all_raster ? nullptr : &grid.cells[cell(cell_x(x.x), cell_y(x.y))];
    const V3 xs = x + V3{0, 0, 1e-4f};
    for (const LightBlock& b : light_blocks) {
      // every light hangs above the walls (FieldModel::validate), so n.l = lz > 0
      const F4 lx = b.x - x.x, ly = b.y - x.y, lz = b.z;
      F4 dif = b.intensity * lz / sqrt4(lx * lx + ly * ly + lz * lz);
      for (int k = 0; k < b.count; ++k) {
        const size_t li = b.first + k;
        if (li < 8 && (raster_lights >> li & 1)) {
          if (shadow >> li & 1) dif[k] = 0;
        } else if (masks) {
          const Mask mask = masks[li] | grid.everywhere[li];
          if (!mask.any()) continue;
          const V3 d = lights[li].position - xs;
          if (blocked(mask, ShadowRay(xs, d, 0xffffffffu, li, x.x, x.y))) dif[k] = 0;
        }
      }
      diffuse += sum4(dif);
    }
    const float k = ambient + (1 - ambient) * diffuse;
    for (int i = 0; i < 3; ++i) out[i] = std::min(255.0f, m.rgb[i] * k);
  }

  static void to_yuv(const float c[3], float* yuv) {
    const float y = 0.299f * c[0] + 0.587f * c[1] + 0.114f * c[2];
    yuv[0] = y;
    yuv[1] = 128 + 0.492f * (c[2] - y);
    yuv[2] = 128 + 0.877f * (c[0] - y);
  }

  // (one call per frame; kept out of line so that profiles show the passes)
  [[gnu::noinline]] void shade_pass(const Camera& cam, std::vector<Label>* labels) {
    float room_yuv[3];
    to_yuv(kRoom, room_yuv);
    for (int r = 0; r < opt.height; ++r) {
      const V3 base = cam.r0 + row_b[r] * cam.r2;
      for (int c = 0; c < opt.width; ++c) {
        const size_t i = static_cast<size_t>(r) * opt.width + c;
        float* out = &yuv[3 * i];
        const uint16_t id = ids[i];
        if (id == kSky) {
          out[0] = room_yuv[0], out[1] = room_yuv[1], out[2] = room_yuv[2];
          if (labels) (*labels)[i] = Label::kNone;
          continue;
        }
        const V3 d = base + col_a[c] * cam.r1;
        V3 x = cam.o + depth[i] * d;
        float rgb[3];
        const Material* m;
        if (id == kGround) {
          x.z = 0;
          m = &ground_material(x.x, x.y);
          shade_ground(x, i, *m, rgb);
        } else {
          const Prim& p = prims[id];
          m = &prim_material(p, x);
          shade(x, detail::normal_at(p, x), d, *m, id, rgb);
        }
        to_yuv(rgb, out);
        if (labels) (*labels)[i] = m->label;
      }
    }
  }

  // noise, rounding, clipping and the byte layout
  // (one call per frame; kept out of line so that profiles show the passes)
  [[gnu::noinline]] void pack(CameraNoise& noise, std::vector<uint8_t>& pixels) {
    const size_t n = static_cast<size_t>(opt.width) * opt.height;
    // one noise level per output byte, in byte order
    const size_t bytes = static_cast<size_t>(bytes_per_pixel(opt.layout)) * n;
    pixels.resize(bytes);
    if (opt.layout == PixelLayout::kYuyv) {
      for (size_t i = 0; i < n; i += 2) {
        const float* a = &yuv[3 * i];
        const float* b = a + 3;
        uint8_t* o = &pixels[2 * i];
        o[0] = to_byte(a[0]);
        o[1] = to_byte(0.5f * (a[1] + b[1]));
        o[2] = to_byte(b[0]);
        o[3] = to_byte(0.5f * (a[2] + b[2]));
      }
    } else {
      for (size_t i = 0; i < bytes; ++i) pixels[i] = to_byte(yuv[i]);
    }
    stats.noise_key = 0;
    if (noise_sigma() <= 0) return;
    stats.noise_key = noise.next_key();
    noise_samples.resize(bytes);
    camera_noise::fill(stats.noise_key, noise_levels, noise_samples.data(), bytes);
    for (size_t i = 0; i < bytes; ++i)
      pixels[i] = static_cast<uint8_t>(std::clamp(int{pixels[i]} + noise_samples[i], 0, 255));
  }

  float noise_sigma() const {
    return opt.noise ? static_cast<float>(field.lighting.noise_sigma) : 0.0f;
  }

  void render(const Scene& scene, const Eigen::Isometry3d& X, CameraNoise& noise,
              std::vector<uint8_t>& pixels, std::vector<Label>* labels) {
    stats = RenderStats{};
    add_dynamic(scene);
    stats.primitives = static_cast<int>(prims.size());
    if (labels) labels->resize(static_cast<size_t>(opt.width) * opt.height);
    Camera cam;
    cam.o = v3(X.translation());
    cam.r0 = v3(X.linear().col(0));
    cam.r1 = v3(X.linear().col(1));
    cam.r2 = v3(X.linear().col(2));
    if (!X.matrix().allFinite()) {
      std::fill(ids.begin(), ids.end(), kSky);
    } else {
      ground_pass(cam);
      primitive_pass(cam);
      if (cast_shadows) {
        build_frame_grids();
        ground_shadow_pass(cam);
      }
    }
    shade_pass(cam, labels);
    pack(noise, pixels);
  }
};

CameraRenderer::CameraRenderer(const model::FieldModel& field, const model::RobotModel& robot,
                               const RenderOptions& options)
    : impl_(std::make_unique<Impl>(field, robot, options)) {}
CameraRenderer::~CameraRenderer() = default;
CameraRenderer::CameraRenderer(CameraRenderer&&) noexcept = default;
CameraRenderer& CameraRenderer::operator=(CameraRenderer&&) noexcept = default;

void CameraRenderer::render(const Scene& scene, const Eigen::Isometry3d& X_FieldCamera,
                            CameraNoise& noise, std::vector<uint8_t>& pixels,
                            std::vector<Label>* labels) {
  impl_->render(scene, X_FieldCamera, noise, pixels, labels);
}

const RenderOptions& CameraRenderer::options() const { return impl_->opt; }
const RenderStats& CameraRenderer::stats() const { return impl_->stats; }
float CameraRenderer::noise_sigma() const { return impl_->noise_sigma(); }

RenderedFrame render_frame(const model::FieldModel& field, const model::RobotModel& robot,
                           const Scene& scene, const Eigen::Isometry3d& X_FieldCamera,
                           const RenderOptions& options, uint64_t noise_seed) {
  CameraRenderer renderer(field, robot, options);
  CameraNoise noise(noise_seed);
  RenderedFrame f;
  f.width = options.width;
  f.height = options.height;
  f.layout = options.layout;
  renderer.render(scene, X_FieldCamera, noise, f.pixels, &f.labels);
  return f;
}

}  // namespace qs::render
