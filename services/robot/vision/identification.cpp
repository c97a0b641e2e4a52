#include "services/robot/vision/identification.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/config/yaml_config.hpp"
#include "common/model/field_model.hpp"

namespace qs::vision {

Pinhole Pinhole::of(int width, int height, double horizontal_fov) {
  Pinhole p;
  p.f = 0.5 * width / std::tan(0.5 * horizontal_fov);
  p.cx = 0.5 * (width - 1);
  p.cy = 0.5 * (height - 1);
  return p;
}

double Pinhole::azimuth(double x) const { return std::atan((cx - x) / f); }

double Pinhole::elevation(double y) const { return std::atan((cy - y) / f); }

double Pinhole::ray_elevation(double x, double y, double tilt) const {
  const double left = (cx - x) / f;
  const double up = (cy - y) / f;
  const double c = std::cos(tilt);
  const double s = std::sin(tilt);
  return std::atan2(s + up * c, std::hypot(c - up * s, left));
}

double Pinhole::ground_distance(double x, double y, double height, double tilt) const {
  // the ray in camera axes (forward, left, up) turned by the tilt about the left axis
  const double left = (cx - x) / f;
  const double up = (cy - y) / f;
  const double c = std::cos(tilt);
  const double s = std::sin(tilt);
  const double forward_h = c - up * s;  // horizontal component along the viewing direction
  const double down = -(s + up * c);
  if (!(down > 1e-9)) return -1.0;
  const double scale = height / down;
  return scale * std::hypot(forward_h, left);
}

double ball_size_feature(uint32_t area, const BoundingBox& box) {
  const double side = std::max(box.width(), box.height());
  return std::max(static_cast<double>(area), 0.25 * std::numbers::pi * side * side);
}

double goal_bottom_limit(double camera_height, double d) {
  const double depression = d > 0 && camera_height > 0 ? std::atan(camera_height / d) : 0.0;
  return -0.5 * depression + kGoalBottomSlack;
}

BeaconTable default_beacon_table() {
  return {{1, "pink-yellow", Colour::kPink, Colour::kYellow},
          {2, "yellow-pink", Colour::kYellow, Colour::kPink},
          {3, "pink-green", Colour::kPink, Colour::kGreen},
          {4, "green-pink", Colour::kGreen, Colour::kPink},
          {5, "pink-blue", Colour::kPink, Colour::kBlue},
          {6, "blue-pink", Colour::kBlue, Colour::kPink}};
}

BeaconTable beacon_table_from(const model::FieldModel& field) {
  BeaconTable t;
  for (const model::Beacon& b : field.beacons) {
    BeaconSignature s;
    s.id = b.id;
    s.name = b.name;
    if (!parse_colour(b.top, &s.top))
      throw config::ConfigError(field.file + ": beacon " + std::to_string(b.id) +
                                " top = " + b.top + ": the vision has no template of that colour");
    if (!parse_colour(b.bottom, &s.bottom))
      throw config::ConfigError(field.file + ": beacon " + std::to_string(b.id) + " bottom = " +
                                b.bottom + ": the vision has no template of that colour");
    t.push_back(s);
  }
  return t;
}

const char* label_name(ObjectLabel l) {
  switch (l) {
    case ObjectLabel::kBall:
      return "ball";
    case ObjectLabel::kBeacon:
      return "beacon";
    case ObjectLabel::kGoalYellow:
      return "goal-yellow";
    case ObjectLabel::kGoalBlue:
      return "goal-blue";
    case ObjectLabel::kPlayerRed:
      return "player-red";
    case ObjectLabel::kPlayerBlue:
      return "player-blue";
    case ObjectLabel::kEdge:
      return "edge";
  }
  return "unknown";
}

std::string percept_name(const ObjectPercept& p, const BeaconTable& beacons) {
  if (p.label != ObjectLabel::kBeacon) return label_name(p.label);
  for (const BeaconSignature& b : beacons)
    if (b.id == p.beacon_id) return "beacon-" + b.name;
  return "beacon-" + std::to_string(p.beacon_id);
}

namespace {

struct Spotter {
  Pinhole pinhole;
  double area_scale;    // reference px^2 per px^2 of this image
  double length_scale;  // reference px per px

  ObjectPercept percept(ObjectLabel label, uint32_t area, double cx, double cy,
                        const BoundingBox& bbox, uint8_t colours) const {
    ObjectPercept p;
    p.label = label;
    p.area = area;
    p.cx = static_cast<float>(cx);
    p.cy = static_cast<float>(cy);
    p.bbox = bbox;
    p.colours = colours;
    p.azimuth = static_cast<float>(pinhole.azimuth(cx));
    p.elevation = static_cast<float>(pinhole.elevation(cy));
    return p;
  }
  ObjectPercept percept(ObjectLabel label, const ImageObject& o) const {
    return percept(label, o.area, o.cx, o.cy, o.bbox, colour_bit(o.colour));
  }
};

struct BeaconPair {
  uint8_t pink;    // index among the pink objects
  uint8_t colour;  // colour_index of the other band
  uint8_t other;   // index among that colour's objects
  int id;
  int gap;  // empty rows between the bands (negative: overlap)
  uint32_t area;
};

const BeaconSignature* find_beacon(const BeaconTable& beacons, Colour top, Colour bottom) {
  for (const BeaconSignature& b : beacons)
    if (b.top == top && b.bottom == bottom) return &b;
  return nullptr;
}

}  // namespace

void identify(const ObjectsByColour& objects, int width, int height, const VisionCalibration& cal,
              const BeaconTable& beacons, const CameraGeometry& camera,
              std::vector<ObjectPercept>& out) {
  const double s = static_cast<double>(cal.reference_width_px) / width;
  const Spotter spot{Pinhole::of(width, height, camera.horizontal_fov), s * s, s};
  auto of = [&](Colour c) { return objects[static_cast<size_t>(colour_index(c))]; };
  const size_t first = out.size();
  auto push = [&](const ObjectPercept& p) {
    if (out.size() - first < kMaxPercepts) out.push_back(p);
  };

  // ball: the largest orange object
  if (!of(Colour::kOrange).empty()) {
    ObjectPercept p = spot.percept(ObjectLabel::kBall, of(Colour::kOrange)[0]);
    double d = cal.ball_area.distance(ball_size_feature(p.area, p.bbox) * spot.area_scale);
    const bool clear =
        p.bbox.x0 > 0 && p.bbox.y0 > 0 && p.bbox.x1 < width - 1 && p.bbox.y1 < height - 1;
    const double depression = -spot.pinhole.ray_elevation(p.cx, p.cy, camera.tilt);
    const double w =
        std::clamp((depression - kBallGroundFrom) / (kBallGroundFull - kBallGroundFrom), 0.0, 1.0);
    if (clear && w > 0) {
      const double g =
          spot.pinhole.ground_distance(p.cx, p.cy, camera.height - camera.ball_radius, camera.tilt);
      if (g > 0) d = w * g + (1 - w) * d;
    }
    p.distance = static_cast<float>(d);
    push(p);
  }

  // beacons: candidate pairs of a pink object and a band of another colour
  constexpr Colour kBands[] = {Colour::kYellow, Colour::kBlue, Colour::kGreen};
  std::array<BeaconPair, kBeaconCandidates * kBeaconCandidates * 3> pairs;
  size_t n_pairs = 0;
  const auto pinks = of(Colour::kPink);
  const size_t n_pink = std::min(pinks.size(), kBeaconCandidates);
  for (size_t i = 0; i < n_pink; ++i) {
    const ImageObject& p = pinks[i];
    for (Colour band : kBands) {
      const auto others = of(band);
      for (size_t j = 0; j < std::min(others.size(), kBeaconCandidates); ++j) {
        const ImageObject& o = others[j];
        const int overlap = std::min(p.bbox.x1, o.bbox.x1) - std::max(p.bbox.x0, o.bbox.x0) + 1;
        if (overlap <= 0 ||
            overlap < cal.beacon.min_overlap * std::min(p.bbox.width(), o.bbox.width()))
          continue;
        const bool pink_on_top = p.cy < o.cy;
        const ImageObject& upper = pink_on_top ? p : o;
        const ImageObject& lower = pink_on_top ? o : p;
        const int gap = lower.bbox.y0 - upper.bbox.y1 - 1;
        if (gap > cal.beacon.max_gap_px ||
            2 * -gap > std::min(upper.bbox.height(), lower.bbox.height()))
          continue;
        const double ratio =
            static_cast<double>(std::max(p.area, o.area)) / std::min(p.area, o.area);
        if (ratio > cal.beacon.max_area_ratio) continue;
        const BeaconSignature* b = find_beacon(beacons, upper.colour, lower.colour);
        if (b == nullptr) continue;
        pairs[n_pairs++] = BeaconPair{static_cast<uint8_t>(i),
                                      static_cast<uint8_t>(colour_index(band)),
                                      static_cast<uint8_t>(j),
                                      b->id,
                                      gap,
                                      p.area + o.area};
      }
    }
  }
  // best pairs first: fewest rows apart, then the largest
  std::sort(pairs.begin(), pairs.begin() + static_cast<ptrdiff_t>(n_pairs),
            [](const BeaconPair& a, const BeaconPair& b) {
              const int ga = std::abs(a.gap);
              const int gb = std::abs(b.gap);
              return ga != gb ? ga < gb : a.area > b.area;
            });
  bool pink_used[kBeaconCandidates] = {};
  bool band_used[kColours][kBeaconCandidates] = {};
  int ids_used[8] = {};
  size_t n_ids = 0;
  for (size_t k = 0; k < n_pairs; ++k) {
    const BeaconPair& b = pairs[k];
    if (pink_used[b.pink] || band_used[b.colour][b.other]) continue;
    if (std::find(ids_used, ids_used + n_ids, b.id) != ids_used + n_ids) continue;
    pink_used[b.pink] = true;
    band_used[b.colour][b.other] = true;
    if (n_ids < std::size(ids_used)) ids_used[n_ids++] = b.id;
    const ImageObject& p = pinks[b.pink];
    const ImageObject& o = objects[b.colour][b.other];
    const uint32_t area = p.area + o.area;
    const double cx = (p.cx * p.area + o.cx * o.area) / area;
    const double cy = (p.cy * p.area + o.cy * o.area) / area;
    ObjectPercept q = spot.percept(ObjectLabel::kBeacon, area, cx, cy, box_union(p.bbox, o.bbox),
                                   colour_bit(Colour::kPink) | colour_bit(o.colour));
    q.beacon_id = b.id;
    q.distance = static_cast<float>(cal.beacon_area.distance(area * spot.area_scale));
    push(q);
  }

  // goals: the largest yellow / blue object that is no beacon band
  const std::pair<Colour, ObjectLabel> goals[] = {{Colour::kYellow, ObjectLabel::kGoalYellow},
                                                  {Colour::kBlue, ObjectLabel::kGoalBlue}};
  for (const auto& [colour, label] : goals) {
    const auto list = of(colour);
    for (size_t j = 0; j < list.size(); ++j) {
      if (j < kBeaconCandidates && band_used[colour_index(colour)][j]) continue;
      const double d = cal.goal_height.distance(list[j].bbox.height() * spot.length_scale);
      if (spot.pinhole.ray_elevation(list[j].cx, list[j].bbox.y1 + 0.5, camera.tilt) >
          goal_bottom_limit(camera.height, d))
        continue;
      ObjectPercept p = spot.percept(label, list[j]);
      p.distance = static_cast<float>(d);
      push(p);
      break;
    }
  }

  // players: every red and dark-blue object, with the collision alert
  const std::pair<Colour, ObjectLabel> teams[] = {{Colour::kRed, ObjectLabel::kPlayerRed},
                                                  {Colour::kDarkBlue, ObjectLabel::kPlayerBlue}};
  for (const auto& [colour, label] : teams) {
    const auto list = of(colour);
    for (size_t j = 0; j < std::min(list.size(), kMaxPlayerObjects); ++j) {
      ObjectPercept p = spot.percept(label, list[j]);
      p.too_close = p.area * spot.area_scale > cal.too_close_area_px;
      push(p);
    }
  }

  // field edges: white, distance on the carpet below the lowest white row
  const auto whites = of(Colour::kWhite);
  for (size_t j = 0; j < std::min(whites.size(), kMaxEdgeObjects); ++j) {
    ObjectPercept p = spot.percept(ObjectLabel::kEdge, whites[j]);
    p.distance = static_cast<float>(spot.pinhole.ground_distance(
        whites[j].cx, whites[j].bbox.y1 + 0.5, camera.height, camera.tilt));
    push(p);
  }
}

}  // namespace qs::vision
