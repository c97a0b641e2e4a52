#include "services/robot/vision/calibration.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "common/config/schema.hpp"

namespace qs::vision {

using config::ConfigError;
using config::MapReader;
using config::Schema;

double DistanceTable::distance(double feature) const {
  const size_t n = points.size();
  if (n < 2 || !(feature > 0)) return -1.0;
  // the segment holding the feature, or the end segment beyond either end
  size_t i = 1;
  while (i + 1 < n && points[i].feature < feature) ++i;
  const Point& a = points[i - 1];
  const Point& b = points[i];
  const double t = std::log(feature / a.feature) / std::log(b.feature / a.feature);
  return a.distance * std::exp(t * std::log(b.distance / a.distance));
}

ColourTemplates VisionCalibration::templates() const {
  ColourTemplates t;
  for (size_t i = 0; i < t.size(); ++i) t[i] = colours[i].box;
  return t;
}

bool VisionCalibration::same_as(const VisionCalibration& o) const {
  return name == o.name && reference_width_px == o.reference_width_px && colours == o.colours &&
         beacon == o.beacon && too_close_area_px == o.too_close_area_px &&
         ball_area == o.ball_area && beacon_area == o.beacon_area && goal_height == o.goal_height;
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

[[noreturn]] void invalid(const std::string& file, const std::string& key, const std::string& value,
                          const std::string& what) {
  throw ConfigError((file.empty() ? std::string("calibration") : file) + ": " + key + " = " +
                    value + ": " + what);
}

// A table's shape: at least two points, features and distances positive, features
// increasing and distances decreasing. Empty string if fine, else what is wrong with point i.
std::string table_problem(const DistanceTable& t, size_t* at) {
  if (t.points.size() < 2) {
    *at = 0;
    return "needs at least two [feature, metres] points";
  }
  for (size_t i = 0; i < t.points.size(); ++i) {
    *at = i;
    const auto& p = t.points[i];
    if (!(p.feature > 0) || !(p.distance > 0)) return "feature and distance must be positive";
    if (i > 0 && !(p.feature > t.points[i - 1].feature)) return "features must strictly increase";
    if (i > 0 && !(p.distance < t.points[i - 1].distance))
      return "distances must strictly decrease";
  }
  return "";
}

[[noreturn]] void fail_at(const std::string& file, const YAML::Node& n, const std::string& key,
                          const std::string& what) {
  std::ostringstream m;
  m << file << ":" << n.Mark().line + 1 << ": key '" << key << "'";
  if (n.IsScalar()) m << " = '" << n.Scalar() << "'";
  m << ": " << what;
  throw ConfigError(m.str());
}

ChannelRange read_range(const MapReader& r, const std::string& key) {
  const YAML::Node n = r.node(key);
  if (!n.IsDefined()) r.fail(key, "is required");
  const std::string shape = "must be [min, max] with 0 <= min <= max <= 255";
  if (!n.IsSequence() || n.size() != 2) r.fail(key, shape);
  int v[2];
  for (size_t i = 0; i < 2; ++i) {
    try {
      v[i] = n[i].as<int>();
    } catch (const YAML::Exception&) {
      fail_at(r.file(), n[i], r.key_path(key), shape);
    }
    if (v[i] < 0 || v[i] > 255) fail_at(r.file(), n[i], r.key_path(key), shape);
  }
  if (v[0] > v[1])
    fail_at(r.file(), n, r.key_path(key),
            shape + " (min " + std::to_string(v[0]) + " > max " + std::to_string(v[1]) + ")");
  return {v[0], v[1]};
}

DistanceTable read_table(const MapReader& r, const std::string& key) {
  const YAML::Node n = r.node(key);
  if (!n.IsDefined()) r.fail(key, "is required");
  if (!n.IsSequence()) r.fail(key, "must be a list of [feature, metres] pairs");
  DistanceTable t;
  for (size_t i = 0; i < n.size(); ++i) {
    const std::string at = r.key_path(key) + "[" + std::to_string(i) + "]";
    const YAML::Node p = n[i];
    if (!p.IsSequence() || p.size() != 2)
      fail_at(r.file(), p, at, "must be a [feature, metres] pair");
    try {
      t.points.push_back({p[0].as<double>(), p[1].as<double>()});
    } catch (const YAML::Exception&) {
      fail_at(r.file(), p, at, "must be a pair of numbers");
    }
  }
  size_t bad = 0;
  const std::string problem = table_problem(t, &bad);
  if (!problem.empty()) {
    if (t.points.size() < 2) r.fail(key, problem);
    fail_at(r.file(), n[bad], r.key_path(key) + "[" + std::to_string(bad) + "]", problem);
  }
  return t;
}

DistanceTable table(std::initializer_list<DistanceTable::Point> p) {
  return DistanceTable{std::vector(p)};
}

}  // namespace

VisionCalibration default_calibration() {
  VisionCalibration c;
  c.name = "overhead-default";
  auto set = [&](Colour k, ChannelRange y, ChannelRange u, ChannelRange v, int min_area, int gap) {
    c.colours[static_cast<size_t>(colour_index(k))] = ColourCalibration{{y, u, v}, min_area, gap};
  };
  set(Colour::kOrange, {55, 210}, {40, 97}, {165, 235}, 9, 3);
  set(Colour::kPink, {55, 200}, {127, 145}, {150, 215}, 12, 3);
  set(Colour::kYellow, {75, 230}, {35, 97}, {132, 163}, 12, 3);
  set(Colour::kBlue, {40, 125}, {148, 200}, {60, 108}, 12, 3);
  set(Colour::kGreen, {40, 130}, {114, 127}, {45, 100}, 12, 3);
  set(Colour::kDarkBlue, {5, 40}, {136, 180}, {110, 130}, 12, 6);
  set(Colour::kRed, {25, 100}, {99, 124}, {165, 255}, 12, 6);
  set(Colour::kWhite, {100, 255}, {120, 136}, {120, 136}, 40, 6);
  c.too_close_area_px = 3000;
  // pinhole figures for 176 px at 52 deg (f = 180.4 px): ball radius 0.04 m, beacon
  // 0.1 m x 0.2 m of bands, goal walls 0.12 m high
  c.ball_area = table({{18, 3.0},
                       {41, 2.0},
                       {73, 1.5},
                       {164, 1.0},
                       {291, 0.75},
                       {654, 0.5},
                       {1818, 0.3},
                       {4090, 0.2},
                       {7272, 0.15}});
  c.beacon_area = table({{41, 4.0},
                         {72, 3.0},
                         {163, 2.0},
                         {289, 1.5},
                         {651, 1.0},
                         {1157, 0.75},
                         {2604, 0.5},
                         {7234, 0.3}});
  c.goal_height =
      table({{7, 3.0}, {11, 2.0}, {14, 1.5}, {22, 1.0}, {29, 0.75}, {43, 0.5}, {72, 0.3}});
  return c;
}

void VisionCalibration::validate() const {
  if (reference_width_px < 1 || reference_width_px > kMaxImageSide)
    invalid(file, "reference_width_px", std::to_string(reference_width_px),
            "must lie in [1, 4096]");
  for (int i = 0; i < kColours; ++i) {
    const ColourCalibration& k = colours[static_cast<size_t>(i)];
    const std::string at = std::string("templates.") + colour_name(static_cast<Colour>(i));
    const ChannelRange* r[3] = {&k.box.y, &k.box.u, &k.box.v};
    const char* ch[3] = {"y", "u", "v"};
    for (int c = 0; c < 3; ++c) {
      if (r[c]->min < 0 || r[c]->max > 255 || r[c]->min > r[c]->max)
        invalid(file, at + "." + ch[c],
                "[" + std::to_string(r[c]->min) + ", " + std::to_string(r[c]->max) + "]",
                "must be [min, max] with 0 <= min <= max <= 255");
    }
    if (k.min_area_px < 0)
      invalid(file, at + ".min_area_px", std::to_string(k.min_area_px), "must be >= 0");
    if (k.merge_gap_px < 0 || k.merge_gap_px > 1000)
      invalid(file, at + ".merge_gap_px", std::to_string(k.merge_gap_px), "must lie in [0, 1000]");
  }
  if (beacon.max_gap_px < 0 || beacon.max_gap_px > 1000)
    invalid(file, "beacon.max_gap_px", std::to_string(beacon.max_gap_px), "must lie in [0, 1000]");
  if (!(beacon.min_overlap >= 0 && beacon.min_overlap <= 1))
    invalid(file, "beacon.min_overlap", num(beacon.min_overlap), "must lie in [0, 1]");
  if (!(beacon.max_area_ratio >= 1))
    invalid(file, "beacon.max_area_ratio", num(beacon.max_area_ratio), "must be >= 1");
  if (too_close_area_px < 1)
    invalid(file, "too_close_area_px", std::to_string(too_close_area_px), "must be >= 1");
  const std::pair<const char*, const DistanceTable*> tables[] = {
      {"distance.ball_area", &ball_area},
      {"distance.beacon_area", &beacon_area},
      {"distance.goal_height", &goal_height}};
  for (const auto& [key, t] : tables) {
    size_t bad = 0;
    const std::string problem = table_problem(*t, &bad);
    if (!problem.empty()) {
      const std::string value = t->points.empty() ? "[]"
                                                  : "[" + num(t->points[bad].feature) + ", " +
                                                        num(t->points[bad].distance) + "]";
      invalid(file, std::string(key) + "[" + std::to_string(bad) + "]", value, problem);
    }
  }
}

namespace {

std::string range_text(const ChannelRange& r);
std::string table_text(const DistanceTable& t);
int mode_of(const VisionCalibration& c, int ColourCalibration::*f);

// A channel's [min, max] levels (required).
Schema<ColourCalibration>& channel(Schema<ColourCalibration>& s, const char* key,
                                   ChannelRange ColourTemplate::*m) {
  return s.custom(
      key, "[min, max]", "levels", [m](const ColourCalibration& k) { return range_text(k.box.*m); },
      "0 <= min <= max <= 255", std::string(key) + " levels of the template's box",
      [key, m](const MapReader& r, ColourCalibration& k) { k.box.*m = read_range(r, key); },
      [m](YAML::Emitter& out, const ColourCalibration& k) {
        out << YAML::Flow << YAML::BeginSeq << (k.box.*m).min << (k.box.*m).max << YAML::EndSeq;
      });
}

const Schema<ColourCalibration>& colour_schema() {
  static const Schema<ColourCalibration> s = [] {
    using K = ColourCalibration;
    Schema<K> k("one colour's template box and filters");
    channel(k, "y", &ColourTemplate::y);
    channel(k, "u", &ColourTemplate::u);
    channel(k, "v", &ColourTemplate::v);
    k.integer("min_area_px", &K::min_area_px, "px", 0, 1 << 24,
              "smaller components are dropped; default: the file's min_area_px")
        .integer("merge_gap_px", &K::merge_gap_px, "px", 0, 1000,
                 "parts this close are merged; default: the file's merge_gap_px");
    return k;
  }();
  return s;
}

// A [feature, metres] table (required).
Schema<VisionCalibration>& distance_table(Schema<VisionCalibration>& s, const char* key,
                                          DistanceTable VisionCalibration::*m, const char* doc) {
  return s.custom(
      key, "list of [feature, m]", "px -> m",
      [m](const VisionCalibration& c) { return table_text(c.*m); },
      "features increasing, distances decreasing", doc,
      [key, m](const MapReader& r, VisionCalibration& c) { c.*m = read_table(r, key); },
      [m](YAML::Emitter& out, const VisionCalibration& c) {
        out << YAML::BeginSeq;
        for (const auto& p : (c.*m).points)
          out << YAML::Flow << YAML::BeginSeq << p.feature << p.distance << YAML::EndSeq;
        out << YAML::EndSeq;
      });
}

// The file's default area filter or merge gap: sets every template's before they are read.
Schema<VisionCalibration>& template_default(Schema<VisionCalibration>& s, const char* key,
                                            int ColourCalibration::*f, int hi, const char* doc) {
  return s.custom(
      key, "integer", "px",
      [f](const VisionCalibration& c) { return std::to_string(mode_of(c, f)); },
      "[0, " + std::to_string(hi) + "]", doc,
      [key, f, hi](const MapReader& r, VisionCalibration& c) {
        const int v = r.integer_in(key, ColourCalibration{}.*f, 0, hi);
        for (ColourCalibration& k : c.colours) k.*f = v;
      },
      [f](YAML::Emitter& out, const VisionCalibration& c) { out << mode_of(c, f); });
}

Schema<VisionCalibration> templates_schema() {
  Schema<VisionCalibration> t(
      "per colour, inclusive YUV levels (OpenCV COLOR_BGR2YUV); all required");
  for (Colour k : kAllColours) {
    const size_t i = static_cast<size_t>(colour_index(k));
    t.section<ColourCalibration>(
        colour_name(k), [i](VisionCalibration& c) -> ColourCalibration& { return c.colours[i]; },
        colour_schema());
  }
  t.after_load([](const MapReader& r, VisionCalibration&) {
    for (Colour k : kAllColours)
      if (!r.has(colour_name(k))) r.fail(colour_name(k), "is required");
  });
  return t;
}

}  // namespace

const Schema<VisionCalibration>& calibration_schema() {
  using C = VisionCalibration;
  static const Schema<C> schema = [] {
    Schema<BeaconPairing> beacon("pairing a beacon's two bands");
    beacon
        .integer("max_gap_px", &BeaconPairing::max_gap_px, "px", 0, 1000,
                 "empty rows allowed between the two bands")
        .number("min_overlap", &BeaconPairing::min_overlap, "", 0.0, 1.0,
                "horizontal overlap / narrower band width")
        .number("max_area_ratio", &BeaconPairing::max_area_ratio, "", 1.0, 1e9,
                "larger band area / smaller");
    Schema<C> distance("distance tables: horizontal distance from the camera to the object");
    distance_table(distance, "ball_area", &C::ball_area, "ball: pixel area -> m");
    distance_table(distance, "beacon_area", &C::beacon_area,
                   "beacon: pixel area of both bands -> m");
    distance_table(distance, "goal_height", &C::goal_height, "goal: height in px -> m");
    distance.after_load([](const MapReader& r, C&) {
      for (const char* key : {"ball_area", "beacon_area", "goal_height"})
        if (!r.has(key)) r.fail(key, "is required");
    });
    Schema<C> s("a vision calibration file");
    s.text("name", &C::name, "identifier used in logs")
        .integer("reference_width_px", &C::reference_width_px, "px", 1, kMaxImageSide,
                 "image width the pixel figures refer to");
    template_default(s, "min_area_px", &ColourCalibration::min_area_px, 1 << 24,
                     "default area filter of every template");
    template_default(s, "merge_gap_px", &ColourCalibration::merge_gap_px, 1000,
                     "default merge gap of every template");
    s.integer("too_close_area_px", &C::too_close_area_px, "px", 1, 1 << 24,
              "a player object this large raises the collision alert")
        .section("templates", templates_schema())
        .section("beacon", &C::beacon, beacon)
        .section("distance", distance);
    s.after_load([](const MapReader& r, C&) {
      for (const char* key : {"templates", "distance"})
        if (!r.has(key)) r.fail(key, "is required");
    });
    return s;
  }();
  return schema;
}

VisionCalibration load_calibration(const std::string& path) {
  const MapReader top(config::load_file(path), path);
  VisionCalibration c;
  calibration_schema().load(top, c);
  c.file = path;
  c.validate();
  return c;
}

namespace {

std::string range_text(const ChannelRange& r) {
  std::ostringstream s;
  s << "[" << r.min << ", " << r.max << "]";
  return s.str();
}

std::string table_text(const DistanceTable& t) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < t.points.size(); ++i)
    s << (i ? ", [" : "[") << num(t.points[i].feature) << ", " << num(t.points[i].distance) << "]";
  s << "]";
  return s.str();
}

// The most common value of f over the templates (ties: the smallest).
int mode_of(const VisionCalibration& c, int ColourCalibration::*f) {
  std::map<int, int> n;
  for (const ColourCalibration& k : c.colours) ++n[k.*f];
  return std::max_element(n.begin(), n.end(),
                          [](const auto& a, const auto& b) { return a.second < b.second; })
      ->first;
}

}  // namespace

std::string calibration_to_yaml(const VisionCalibration& c, const std::string& header) {
  std::ostringstream out;
  std::istringstream lines(header);
  for (std::string line; std::getline(lines, line);)
    out << (line.empty() ? "#" : "# ") << line << "\n";
  const int min_area = mode_of(c, &ColourCalibration::min_area_px);
  const int merge_gap = mode_of(c, &ColourCalibration::merge_gap_px);
  out << "name: " << c.name << "\n";
  out << "reference_width_px: " << c.reference_width_px
      << "        # px, image width the pixel figures below refer to\n";
  out << "min_area_px: " << min_area << "                # px, default area filter\n";
  out << "merge_gap_px: " << merge_gap
      << "                # px, default merge gap between parts' boxes\n";
  out << "too_close_area_px: " << c.too_close_area_px
      << "        # px, a player object this large: stop\n\n";
  out << "templates:                     # inclusive YUV levels (OpenCV COLOR_BGR2YUV)\n";
  for (Colour k : kAllColours) {
    const ColourCalibration& t = c.colours[static_cast<size_t>(colour_index(k))];
    std::string name = std::string(colour_name(k)) + ":";
    name.resize(11, ' ');
    out << "  " << name << "{y: " << range_text(t.box.y) << ", u: " << range_text(t.box.u)
        << ", v: " << range_text(t.box.v);
    if (t.min_area_px != min_area) out << ", min_area_px: " << t.min_area_px;
    if (t.merge_gap_px != merge_gap) out << ", merge_gap_px: " << t.merge_gap_px;
    out << "}\n";
  }
  out << "\nbeacon:\n";
  out << "  max_gap_px: " << c.beacon.max_gap_px
      << "                # px, empty rows allowed between the two bands\n";
  out << "  min_overlap: " << num(c.beacon.min_overlap)
      << "             # 1, horizontal overlap / narrower band width\n";
  out << "  max_area_ratio: " << num(c.beacon.max_area_ratio)
      << "            # 1, larger band area / smaller\n\n";
  out << "# [feature, metres]: horizontal distance from the camera to the object's centre\n";
  out << "distance:\n";
  out << "  ball_area:   " << table_text(c.ball_area) << "\n";
  out << "  beacon_area: " << table_text(c.beacon_area) << "\n";
  out << "  goal_height: " << table_text(c.goal_height) << "\n";
  return out.str();
}

}  // namespace qs::vision
