#include "services/robot/vision/identification.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "common/model/field_model.hpp"

namespace qs::vision {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr int kW = 176;
constexpr int kH = 144;

ImageObject object(Colour c, uint32_t area, BoundingBox b) {
  ImageObject o;
  o.colour = c;
  o.area = area;
  o.bbox = b;
  o.cx = 0.5 * (b.x0 + b.x1);
  o.cy = 0.5 * (b.y0 + b.y1);
  o.parts = 1;
  return o;
}

// Runs identify() on objects given per colour.
struct Scene {
  std::array<std::vector<ImageObject>, kColours> by_colour;
  void add(const ImageObject& o) {
    by_colour[static_cast<size_t>(colour_index(o.colour))].push_back(o);
  }
  std::vector<ObjectPercept> identify(const CameraGeometry& camera = {}) const {
    ObjectsByColour spans;
    for (size_t i = 0; i < kColours; ++i) spans[i] = by_colour[i];
    std::vector<ObjectPercept> out;
    vision::identify(spans, kW, kH, default_calibration(), default_beacon_table(), camera, out);
    return out;
  }
};

TEST(VisionSpotting, AnObjectAtTheImageEdgeHasHalfTheFieldOfView) {
  const Pinhole p = Pinhole::of(kW, kH, 52 * kDeg);
  EXPECT_NEAR(p.azimuth(-0.5), 26 * kDeg, 1e-12);       // the left edge of pixel 0
  EXPECT_NEAR(p.azimuth(kW - 0.5), -26 * kDeg, 1e-12);  // the right edge of the last pixel
  EXPECT_NEAR(p.azimuth(0.5 * (kW - 1)), 0.0, 1e-12);
  EXPECT_NEAR(p.f, 88 / std::tan(26 * kDeg), 1e-9);
  // elevation: same focal length, positive up
  EXPECT_NEAR(p.elevation(-0.5), std::atan(72 / p.f), 1e-12);
  EXPECT_NEAR(p.elevation(0.5 * (kH - 1)), 0.0, 1e-12);

  // through identify(): an orange object centred on the left edge
  Scene s;
  ImageObject ball = object(Colour::kOrange, 50, {0, 60, 4, 70});
  ball.cx = -0.5;
  s.add(ball);
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].label, ObjectLabel::kBall);
  EXPECT_NEAR(out[0].azimuth, 26 * kDeg, 1e-6);
}

TEST(VisionSpotting, GroundDistanceFromCameraHeightAndTilt) {
  const Pinhole p = Pinhole::of(kW, kH, 52 * kDeg);
  // level camera 0.17 m up: a ray 0.17 / 1.0 below the axis meets the carpet 1 m away
  EXPECT_NEAR(p.ground_distance(p.cx, p.cy + p.f * 0.17, 0.17, 0.0), 1.0, 1e-9);
  // looking down at the point 0.5 m ahead along the axis
  EXPECT_NEAR(p.ground_distance(p.cx, p.cy, 0.17, -std::atan(0.17 / 0.5)), 0.5, 1e-9);
  // off axis: the ground point 1 m ahead and 0.3 m to the left, level camera
  const double x = p.cx - p.f * 0.3;
  EXPECT_NEAR(p.ground_distance(x, p.cy + p.f * 0.17, 0.17, 0.0), std::hypot(1.0, 0.3), 1e-9);
  // at or above the horizon: no intersection
  EXPECT_LT(p.ground_distance(p.cx, p.cy, 0.17, 0.0), 0.0);
  EXPECT_LT(p.ground_distance(p.cx, 0, 0.17, 0.0), 0.0);
}

TEST(VisionSpotting, DistanceTablesInterpolateInLogSpace) {
  DistanceTable t{{{100, 2.0}, {400, 1.0}, {1600, 0.5}}};
  EXPECT_NEAR(t.distance(100), 2.0, 1e-12);
  EXPECT_NEAR(t.distance(400), 1.0, 1e-12);
  EXPECT_NEAR(t.distance(200), std::sqrt(2.0), 1e-12);  // area ~ 1 / d^2 holds between points
  EXPECT_NEAR(t.distance(6400), 0.25, 1e-12);           // the end segment extended
  EXPECT_NEAR(t.distance(25), 4.0, 1e-12);
  EXPECT_LT(t.distance(0), 0.0);
  EXPECT_LT(DistanceTable{}.distance(10), 0.0);
}

TEST(VisionIdentification, BallIsTheLargestOrangeObject) {
  Scene s;
  s.add(object(Colour::kOrange, 654, {80, 80, 107, 107}));  // a 28 px disc has 616 px
  s.add(object(Colour::kOrange, 20, {10, 10, 14, 14}));
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].area, 654u);
  EXPECT_NEAR(out[0].distance, 0.5, 1e-6);  // a table point of the default calibration
}

// A ball cut by the image border (or partly hidden) reads its distance from the disc of its
// box's larger side, not from the smaller area it shows.
TEST(VisionIdentification, ACutBallReadsTheDiscOfItsBox) {
  EXPECT_DOUBLE_EQ(ball_size_feature(654, {80, 80, 107, 107}), 654.0);
  EXPECT_NEAR(ball_size_feature(300, {0, 80, 13, 107}), 0.25 * std::numbers::pi * 28 * 28, 1e-9);
  Scene s;
  s.add(object(Colour::kOrange, 300, {0, 80, 13, 107}));  // the left half of a 28 px ball
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].distance,
              default_calibration().ball_area.distance(0.25 * std::numbers::pi * 28 * 28), 1e-6);
  EXPECT_LT(out[0].distance, default_calibration().ball_area.distance(300));
}

struct PairCase {
  Colour top, bottom;
  int id;
  const char* name;
};

class VisionBeaconPairs : public ::testing::TestWithParam<PairCase> {};

TEST_P(VisionBeaconPairs, ThePairOrderAndColourGiveTheIdentity) {
  const PairCase c = GetParam();
  Scene s;
  s.add(object(c.top, 300, {40, 10, 59, 24}));
  s.add(object(c.bottom, 300, {41, 26, 60, 40}));  // one empty row between the bands
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 1u) << "the band must not also be reported as a goal";
  EXPECT_EQ(out[0].label, ObjectLabel::kBeacon);
  EXPECT_EQ(out[0].beacon_id, c.id);
  EXPECT_EQ(percept_name(out[0], default_beacon_table()), std::string("beacon-") + c.name);
  EXPECT_EQ(out[0].area, 600u);
  EXPECT_EQ(out[0].bbox, (BoundingBox{40, 10, 60, 40}));
  EXPECT_NEAR(out[0].distance, default_calibration().beacon_area.distance(600), 1e-6);
  EXPECT_EQ(out[0].colours, colour_bit(c.top) | colour_bit(c.bottom));
}

INSTANTIATE_TEST_SUITE_P(
    VisionAllSix, VisionBeaconPairs,
    ::testing::Values(PairCase{Colour::kPink, Colour::kYellow, 1, "pink-yellow"},
                      PairCase{Colour::kYellow, Colour::kPink, 2, "yellow-pink"},
                      PairCase{Colour::kPink, Colour::kGreen, 3, "pink-green"},
                      PairCase{Colour::kGreen, Colour::kPink, 4, "green-pink"},
                      PairCase{Colour::kPink, Colour::kBlue, 5, "pink-blue"},
                      PairCase{Colour::kBlue, Colour::kPink, 6, "blue-pink"}),
    [](const ::testing::TestParamInfo<PairCase>& info) {
      std::string n = info.param.name;
      std::replace(n.begin(), n.end(), '-', '_');
      return n;
    });

TEST(VisionIdentification, TheFieldFileNamesTheBeacons) {
  const BeaconTable t = beacon_table_from(model::default_field_model());
  const BeaconTable d = default_beacon_table();
  ASSERT_EQ(t.size(), d.size());
  for (size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(t[i].id, d[i].id);
    EXPECT_EQ(t[i].name, d[i].name);
    EXPECT_EQ(t[i].top, d[i].top);
    EXPECT_EQ(t[i].bottom, d[i].bottom);
  }
}

TEST(VisionIdentification, AGoalIsAYellowObjectThatIsNoBeaconBand) {
  Scene s;
  s.add(object(Colour::kPink, 200, {10, 5, 24, 18}));
  s.add(object(Colour::kYellow, 1500, {90, 40, 150, 64}));  // the goal, larger than the band
  s.add(object(Colour::kYellow, 210, {10, 20, 24, 33}));    // the beacon's band
  std::sort(s.by_colour[colour_index(Colour::kYellow)].begin(),
            s.by_colour[colour_index(Colour::kYellow)].end(),
            [](const ImageObject& a, const ImageObject& b) { return a.area > b.area; });
  CameraGeometry looking_down;  // the horizon at row 16: both objects end below it
  looking_down.tilt = -0.3;
  const auto out = s.identify(looking_down);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].label, ObjectLabel::kBeacon);
  EXPECT_EQ(out[0].beacon_id, 1);
  EXPECT_EQ(out[1].label, ObjectLabel::kGoalYellow);
  EXPECT_EQ(out[1].area, 1500u);
  EXPECT_NEAR(out[1].distance, default_calibration().goal_height.distance(25), 1e-6);
}

// A near ball whose centre's ray goes down steeply is placed where the ray meets the plane
// of ball centres; a shallow ray keeps the size table's distance; in between, a blend.
TEST(VisionIdentification, ANearBallsDistanceIsWhereItsRayMeetsTheBallCentresPlane) {
  const Pinhole pin = Pinhole::of(kW, kH, 52 * kDeg);
  CameraGeometry camera;
  camera.height = 0.14;
  camera.tilt = -0.8;
  Scene s;
  s.add(object(Colour::kOrange, 3000, {60, 40, 120, 100}));  // centre (90, 70), clear of the border
  auto out = s.identify(camera);
  ASSERT_EQ(out.size(), 1u);
  const double ray = pin.ground_distance(90, 70, camera.height - camera.ball_radius, camera.tilt);
  ASSERT_GT(-pin.ray_elevation(90, 70, camera.tilt), kBallGroundFull);
  EXPECT_NEAR(out[0].distance, ray, 1e-5);
  const double size = default_calibration().ball_area.distance(
      ball_size_feature(3000, BoundingBox{60, 40, 120, 100}));
  EXPECT_GT(std::abs(size - ray), 0.01) << "the test tells the two apart";
  // the same blob touching the border: the size table
  Scene cut;
  cut.add(object(Colour::kOrange, 3000, {60, 84, 120, 143}));
  out = cut.identify(camera);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].distance,
              default_calibration().ball_area.distance(
                  ball_size_feature(3000, BoundingBox{60, 84, 120, 143})),
              1e-5);
  // level camera: the ray barely goes down, the size table stands
  camera.tilt = 0;
  out = s.identify(camera);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_LT(-pin.ray_elevation(90, 70, 0), kBallGroundFrom);
  EXPECT_NEAR(out[0].distance, size, 1e-5);
}

// A goal stands on the carpet: a yellow or blue object whose lowest row is not well below
// the horizon is a lone beacon band (its pink partner hidden), not a goal.
TEST(VisionIdentification, ABandThatDoesNotStandOnTheCarpetIsNoGoal) {
  Scene s;
  s.add(object(Colour::kBlue, 300, {60, 20, 79, 34}));
  CameraGeometry level;  // the horizon at row 71.5: the object floats above it
  EXPECT_TRUE(s.identify(level).empty());
  CameraGeometry down;  // the horizon at row 71.5 - f tan(0.3) = 15.7
  down.tilt = -0.3;
  const auto out = s.identify(down);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].label, ObjectLabel::kGoalBlue);
  // the limit: half the carpet's depression at the table distance, plus the slack
  const Pinhole pin = Pinhole::of(kW, kH, down.horizontal_fov);
  const double limit = goal_bottom_limit(down.height, out[0].distance);
  EXPECT_NEAR(limit, -0.5 * std::atan(down.height / out[0].distance) + kGoalBottomSlack, 1e-12);
  CameraGeometry at = down;
  at.tilt = down.tilt + (limit - pin.ray_elevation(69.5, 34.5, down.tilt)) - 0.002;
  EXPECT_EQ(s.identify(at).size(), 1u);
  at.tilt += 0.004;
  EXPECT_TRUE(s.identify(at).empty());
}

TEST(VisionIdentification, PairsThatAreNotStackedAreNoBeacon) {
  CameraGeometry camera;  // looking down: every object here ends below the horizon
  camera.tilt = -0.3;
  {  // side by side
    Scene s;
    s.add(object(Colour::kPink, 200, {10, 10, 24, 24}));
    s.add(object(Colour::kBlue, 200, {30, 10, 44, 24}));
    const auto out = s.identify(camera);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].label, ObjectLabel::kGoalBlue);
  }
  {  // too far apart vertically
    Scene s;
    s.add(object(Colour::kPink, 200, {10, 10, 24, 24}));
    s.add(object(Colour::kBlue, 200, {10, 35, 24, 49}));
    EXPECT_EQ(s.identify(camera)[0].label, ObjectLabel::kGoalBlue);
  }
  {  // areas too different
    Scene s;
    s.add(object(Colour::kPink, 100, {10, 10, 24, 16}));
    s.add(object(Colour::kBlue, 1000, {10, 17, 24, 70}));
    EXPECT_EQ(s.identify(camera)[0].label, ObjectLabel::kGoalBlue);
  }
}

TEST(VisionIdentification, PlayersRaiseTheAlertWhenLarge) {
  Scene s;
  s.add(object(Colour::kRed, 3500, {0, 60, 80, 110}));
  s.add(object(Colour::kRed, 200, {100, 60, 110, 80}));
  s.add(object(Colour::kDarkBlue, 150, {120, 60, 130, 75}));
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].label, ObjectLabel::kPlayerRed);
  EXPECT_TRUE(out[0].too_close);
  EXPECT_LT(out[0].distance, 0.0f);
  EXPECT_EQ(out[1].label, ObjectLabel::kPlayerRed);
  EXPECT_FALSE(out[1].too_close);
  EXPECT_EQ(out[2].label, ObjectLabel::kPlayerBlue);
  EXPECT_EQ(percept_name(out[2], {}), "player-blue");
}

TEST(VisionIdentification, TheFieldEdgeDistanceComesFromTheLowestWhiteRow) {
  const Pinhole p = Pinhole::of(kW, kH, 52 * kDeg);
  // the wall's foot 1 m ahead: row y1 + 0.5 = cy + f * h / 1 m
  const double y_foot = p.cy + p.f * 0.17;
  const int y1 = static_cast<int>(std::lround(y_foot - 0.5));
  Scene s;
  ImageObject wall = object(Colour::kWhite, 2000, {0, y1 - 15, 175, y1});
  wall.cx = p.cx;
  s.add(wall);
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].label, ObjectLabel::kEdge);
  EXPECT_NEAR(out[0].distance, p.ground_distance(p.cx, y1 + 0.5, 0.17, 0.0), 1e-5);
  EXPECT_NEAR(out[0].distance, 1.0, 0.02);
}

TEST(VisionIdentification, OutputOrder) {
  Scene s;
  s.add(object(Colour::kWhite, 2000, {0, 40, 175, 55}));
  s.add(object(Colour::kRed, 300, {100, 60, 120, 80}));
  s.add(object(Colour::kOrange, 300, {60, 90, 80, 110}));
  const auto out = s.identify();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].label, ObjectLabel::kBall);
  EXPECT_EQ(out[1].label, ObjectLabel::kPlayerRed);
  EXPECT_EQ(out[2].label, ObjectLabel::kEdge);
  EXPECT_EQ(out[0].area, 300u);
  EXPECT_EQ(out[0].bbox.x0, 60);
  EXPECT_EQ(out[0].bbox.y1, 110);
  EXPECT_FALSE(out[0].too_close);
}

}  // namespace
}  // namespace qs::vision
