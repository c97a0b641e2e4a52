// What the camera sees where: the label image against the pinhole model and the scene's
// geometry, occlusion, beacons, goals, robots, frame sizes and options.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/render/test/render_test_util.hpp"

namespace qs::render {
namespace {

using namespace testing;

// Pixel (col, row) ray hits the sphere (centre c, radius r), in double precision.
bool pixel_sees_sphere(const Pinhole& p, const Eigen::Isometry3d& X_FieldCamera, int col, int row,
                       const Eigen::Vector3d& c, double r) {
  const Eigen::Vector3d d = (X_FieldCamera.linear() * p.ray(col, row)).normalized();
  const Eigen::Vector3d q = c - X_FieldCamera.translation();
  const double along = q.dot(d);
  return along > 0 && (q - along * d).squaredNorm() <= r * r;
}

TEST(RenderGeometry, BallOnTheOpticalAxisIsADiscOfThePinholeRadiusAtTheImageCentre) {
  const model::FieldModel field = overhead_field();
  Scene s;
  s.ball = {0.6, 0.0, field.ball.radius};
  const Eigen::Vector3d eye(0, 0, 0.25);
  const Eigen::Isometry3d X = look_at(eye, s.ball);
  const RenderOptions o = clean_options();
  const RenderedFrame f = render_frame(field, robot_model(), s, X, o);
  const Pinhole p = Pinhole::of(o);
  EXPECT_NEAR(p.f, 88.0 / std::tan(26.0 * std::numbers::pi / 180), 1e-9);

  const Blob ball = blob(f, Label::kBall);
  EXPECT_NEAR(ball.col, p.cx, 0.15);
  EXPECT_NEAR(ball.row, p.cy, 0.15);
  // a sphere on the axis projects to a circle of radius f tan(asin(r / D))
  const double D = (s.ball - eye).norm();
  const double radius_px = p.f * std::tan(std::asin(field.ball.radius / D));
  const double area = std::numbers::pi * radius_px * radius_px;
  EXPECT_NEAR(ball.n, area, 0.02 * area) << "radius " << radius_px << " px";
  EXPECT_NEAR(ball.col1 - ball.col0 + 1, 2 * radius_px, 1.5);
}

TEST(RenderGeometry, OffAxisBallCoversThePixelsWhoseRaysMeetIt) {
  const model::FieldModel field = overhead_field();
  const RenderOptions o = clean_options();
  const Pinhole p = Pinhole::of(o);
  for (const Eigen::Vector3d& ball :
       {Eigen::Vector3d(0.7, 0.25, 0.04), Eigen::Vector3d(0.45, -0.12, 0.04),
        Eigen::Vector3d(1.2, 0.1, 0.04)}) {
    Scene s;
    s.ball = ball;
    const Eigen::Isometry3d X = look_at({0, 0, 0.22}, {0.6, 0, 0.04});
    const RenderedFrame f = render_frame(field, robot_model(), s, X, o);
    int expected = 0, disagree = 0;
    for (int r = 0; r < f.height; ++r)
      for (int c = 0; c < f.width; ++c) {
        const bool in = pixel_sees_sphere(p, X, c, r, s.ball, field.ball.radius);
        expected += in;
        disagree += in != (label_at(f, c, r) == Label::kBall);
      }
    const Blob b = blob(f, Label::kBall);
    ASSERT_GT(expected, 20);
    EXPECT_LE(disagree, 2) << "of " << expected << " ball pixels";
    // the centre projects where the pinhole model says (the ellipse's centroid is a
    // little off the centre's image away from the axis)
    Eigen::Vector2d centre;
    ASSERT_TRUE(p.project(X.inverse() * s.ball, &centre));
    EXPECT_NEAR(b.col, centre.x(), 0.5);
    EXPECT_NEAR(b.row, centre.y(), 0.5);
  }
}

TEST(RenderGeometry, ProjectAndRayAreInverse) {
  const Pinhole p = Pinhole::of(RenderOptions{});
  Eigen::Vector2d px;
  ASSERT_TRUE(p.project(p.ray(12.25, 101.5) * 3.0, &px));
  EXPECT_NEAR(px.x(), 12.25, 1e-12);
  EXPECT_NEAR(px.y(), 101.5, 1e-12);
  EXPECT_FALSE(p.project({-1, 0, 0}, &px));
  // a point to the left (+y) and above (+z) lands left of and above the centre
  ASSERT_TRUE(p.project({1, 0.1, 0.1}, &px));
  EXPECT_LT(px.x(), p.cx);
  EXPECT_LT(px.y(), p.cy);
}

TEST(RenderGeometry, RobotInFrontHidesTheBallBehindIt) {
  const model::FieldModel field = overhead_field();
  const model::RobotModel m = robot_model();
  const RenderOptions o = clean_options();
  // a robot standing across the view, the camera level with its trunk
  const SceneRobot robot = standing_robot(m, Team::kRed, 0.5, 0.0, std::numbers::pi / 2);
  const double z = robot.X_FieldTrunk.translation().z();
  const Eigen::Isometry3d X = look_at({0, 0, z}, {1, 0, z});

  Scene behind;
  behind.ball = {0.75, 0.0, z};  // floating behind the trunk
  const int alone = count(render_frame(field, m, behind, X, o), Label::kBall);
  ASSERT_GT(alone, 100);
  behind.robots = {robot};
  const RenderedFrame hidden = render_frame(field, m, behind, X, o);
  EXPECT_EQ(count(hidden, Label::kBall), 0);
  EXPECT_GT(count(hidden, Label::kRobotRed), 200);

  // the same ball in front of the robot is seen whole
  Scene front = behind;
  front.ball = {0.3, 0.0, z};
  Scene front_alone = front;
  front_alone.robots.clear();
  EXPECT_EQ(count(render_frame(field, m, front, X, o), Label::kBall),
            count(render_frame(field, m, front_alone, X, o), Label::kBall));
}

TEST(RenderGeometry, PartlyHiddenBallLosesOnlyPixelsTheRobotTakes) {
  const model::FieldModel field = overhead_field();
  const model::RobotModel m = robot_model();
  const RenderOptions o = clean_options();
  Scene s;
  s.ball = {0.8, 0.05, 0.04};
  const Eigen::Isometry3d X = look_at({0, 0, 0.2}, s.ball);
  const RenderedFrame free_view = render_frame(field, m, s, X, o);
  s.robots = {standing_robot(m, Team::kBlue, 0.45, -0.02, 0.3)};
  const RenderedFrame blocked = render_frame(field, m, s, X, o);
  int lost = 0;
  for (size_t i = 0; i < free_view.labels.size(); ++i) {
    if (blocked.labels[i] == Label::kBall) {
      EXPECT_EQ(free_view.labels[i], Label::kBall) << i;
    }
    if (free_view.labels[i] == Label::kBall && blocked.labels[i] != Label::kBall) {
      ++lost;
      EXPECT_TRUE(blocked.labels[i] == Label::kRobotBlue || blocked.labels[i] == Label::kRobotLeg)
          << i;
    }
  }
  EXPECT_GT(lost, 0);
  EXPECT_GT(count(blocked, Label::kBall), 0);
}

TEST(RenderGeometry, BeaconBandsAreInTheFieldFileOrderAndColours) {
  const model::FieldModel field = overhead_field();
  const RenderOptions o = clean_options();
  const Pinhole p = Pinhole::of(o);
  // the hue of each band colour: the angle of (U - 128, V - 128), which lighting scales
  const auto hue = [](const Eigen::Vector3d& yuv) {
    return std::atan2(yuv[2] - 128, yuv[1] - 128);
  };
  const auto nearest_band_colour = [&](const Yuv& c) {
    std::string best;
    double best_d = 1e9;
    for (const char* name : {"pink", "yellow", "blue", "green"}) {
      const model::Rgb rgb = field.colour(name);
      double d =
          std::abs(hue(rgb_to_yuv({rgb.r, rgb.g, rgb.b})) - std::atan2(c.v - 128, c.u - 128));
      d = std::min(d, 2 * std::numbers::pi - d);
      if (d < best_d) best_d = d, best = name;
    }
    return best;
  };
  for (const model::Beacon& b : field.beacons) {
    const Eigen::Vector3d base(b.position.x(), b.position.y(), 0);
    const Eigen::Vector3d band_edge =
        base + Eigen::Vector3d(0, 0, field.beacon_base_height + field.beacon_band_height);
    // from 0.8 m inside the field, at the height where the bands meet
    const Eigen::Vector3d eye(0.55 * b.position.x(), 0.45 * b.position.y(), band_edge.z());
    const RenderedFrame f =
        render_frame(field, robot_model(), no_ball(), look_at(eye, band_edge), o);
    const Blob top = blob(f, beacon_label(b.id, true)), bottom = blob(f, beacon_label(b.id, false));
    ASSERT_GT(top.n, 50) << b.name;
    ASSERT_GT(bottom.n, 50) << b.name;
    EXPECT_LT(top.row1, bottom.row0 + 1) << b.name << ": the top band lies above the bottom band";
    EXPECT_NEAR(top.row1 + 0.5, p.cy, 1.0) << b.name << ": the bands meet at the image centre";
    EXPECT_EQ(nearest_band_colour(top.mean), b.top) << b.name;
    EXPECT_EQ(nearest_band_colour(bottom.mean), b.bottom) << b.name;
    // no other beacon's bands in this view's centre column
    for (int r = 0; r < f.height; ++r) {
      const Label l = label_at(f, static_cast<int>(p.cx), r);
      if (is_beacon(l)) {
        EXPECT_EQ(beacon_id(l), b.id);
      }
    }
  }
}

TEST(RenderGeometry, GoalsSeenFromTheCentreSpotSpanTheirMouths) {
  const model::FieldModel field = overhead_field();
  const RenderOptions o = clean_options();
  const Pinhole p = Pinhole::of(o);
  const double z = 0.2;
  for (int side : {+1, -1}) {
    const Label goal = side > 0 ? Label::kGoalBlue : Label::kGoalYellow;
    const RenderedFrame f =
        render_frame(field, robot_model(), no_ball(), look_at({0, 0, z}, {side * 1.0, 0, z}), o);
    const Blob g = blob(f, goal);
    ASSERT_GT(g.n, 500);
    EXPECT_EQ(count(f, side > 0 ? Label::kGoalYellow : Label::kGoalBlue), 0);
    // widest: the front faces' outer edges at the goal line, y = +-(mouth / 2 + thickness)
    const double half =
        std::atan2(0.5 * field.goal_width + field.wall_thickness, 0.5 * field.length);
    EXPECT_NEAR(g.col0, p.cx - p.f * std::tan(half), 1.5);
    EXPECT_NEAR(g.col1, p.cx + p.f * std::tan(half), 1.5);
    EXPECT_NEAR(g.col, p.cx, 0.5);
    // the top edge: seen from above, the far edge of the back wall's top is highest
    const double up = std::atan2(field.goal_height - z,
                                 0.5 * field.length + field.goal_depth + field.wall_thickness);
    EXPECT_NEAR(g.row0, p.cy - p.f * std::tan(up), 1.5);
    // the white walls either side of the mouth, at half their height
    const int wall_row = static_cast<int>(
        std::lround(p.cy + p.f * (z - 0.5 * field.wall_height) / (0.5 * field.length)));
    EXPECT_EQ(label_at(f, g.col0 - 3, wall_row), Label::kWall);
    EXPECT_EQ(label_at(f, g.col1 + 3, wall_row), Label::kWall);
    // the colour is the goal's: blue has U well above 128, yellow well below
    if (side > 0) {
      EXPECT_GT(g.mean.u, 150);
      EXPECT_LT(g.mean.v, 110);
    } else {
      EXPECT_LT(g.mean.u, 100);
      EXPECT_GT(g.mean.v, 135);
    }
    // the carpet in front of the goal, the room above it
    EXPECT_EQ(label_at(f, static_cast<int>(p.cx), f.height - 1), Label::kCarpet);
    EXPECT_EQ(label_at(f, static_cast<int>(p.cx), 0), Label::kNone);
  }
}

TEST(RenderGeometry, RobotsWearTheirTeamColoursAndGreyLegs) {
  const model::FieldModel field = overhead_field();
  const model::RobotModel m = robot_model();
  const RenderOptions o = clean_options();
  Scene s;
  s.has_ball = false;
  s.robots = {standing_robot(m, Team::kRed, 0.5, 0.12, 0.4),
              standing_robot(m, Team::kBlue, 0.5, -0.12, -0.4)};
  const RenderedFrame f = render_frame(field, m, s, look_at({0, 0, 0.18}, {0.5, 0, 0.1}), o);
  const Blob red = blob(f, Label::kRobotRed), blue = blob(f, Label::kRobotBlue),
             legs = blob(f, Label::kRobotLeg);
  ASSERT_GT(red.n, 300);
  ASSERT_GT(blue.n, 300);
  ASSERT_GT(legs.n, 100);
  EXPECT_LT(red.col, blue.col) << "red stands to the left (+y)";
  EXPECT_GT(red.mean.v, 165);  // red: V high
  EXPECT_LT(blue.mean.y, 45);  // dark blue: dark, U above 128
  EXPECT_GT(blue.mean.u, 135);
  EXPECT_NEAR(legs.mean.u, 128, 2);  // grey legs
  EXPECT_NEAR(legs.mean.v, 128, 2);
}

TEST(RenderGeometry, OwnHeadIsNotInTheImageAndTheStandPoseStandsOnTheCarpet) {
  const model::FieldModel field = overhead_field();
  const model::RobotModel m = robot_model();
  const SceneRobot me = standing_robot(m, Team::kRed, 0, 0, 0, 0.3, -0.2);
  for (const Eigen::Vector3d& paw : me.paw) EXPECT_NEAR(paw.z(), m.paw_radius, 0.003);
  Scene s;
  s.has_ball = false;
  s.robots = {me};
  const RenderedFrame f =
      render_frame(field, m, s, camera_pose(m, me.X_FieldTrunk, 0.3, -0.2), clean_options());
  EXPECT_EQ(count(f, Label::kRobotRed), 0);
  // looking down as far as the head goes: the carpet ahead, not its own body
  const RenderedFrame down =
      render_frame(field, m, s, camera_pose(m, me.X_FieldTrunk, 0.0, -1.2), clean_options());
  EXPECT_EQ(count(down, Label::kCarpet), static_cast<int>(down.labels.size()));
}

TEST(RenderGeometry, FieldLinesAreOptional) {
  const model::FieldModel field = overhead_field();
  RenderOptions o = clean_options();
  const Eigen::Isometry3d X = look_at({-0.6, 0, 0.3}, {0, 0, 0});
  const Scene s = no_ball();
  EXPECT_EQ(count(render_frame(field, robot_model(), s, X, o), Label::kLine), 0);
  o.field_lines = true;
  EXPECT_GT(count(render_frame(field, robot_model(), s, X, o), Label::kLine), 100);
}

TEST(RenderFrame, BufferSizesFollowTheLayout) {
  const model::FieldModel field = overhead_field();
  RenderOptions o;
  const RenderedFrame yuyv =
      render_frame(field, robot_model(), Scene{}, look_at({0, 0, 0.2}, {1, 0, 0.1}), o);
  EXPECT_EQ(yuyv.pixels.size(), 176u * 144u * 2u);
  EXPECT_EQ(yuyv.labels.size(), 176u * 144u);
  o.layout = PixelLayout::kYuv444;
  o.width = 88;
  o.height = 72;
  const RenderedFrame yuv =
      render_frame(field, robot_model(), Scene{}, look_at({0, 0, 0.2}, {1, 0, 0.1}), o);
  EXPECT_EQ(yuv.pixels.size(), 88u * 72u * 3u);
  EXPECT_EQ(yuv.labels.size(), 88u * 72u);
}

TEST(RenderFrame, YuyvIsTheYuv444FrameWithChromaAveragedOverPixelPairs) {
  const model::FieldModel field = spotlight_field();
  Scene s;
  s.ball = {0.4, 0.1, 0.04};
  const Eigen::Isometry3d X = look_at({0, 0, 0.2}, s.ball);
  const RenderedFrame a =
      render_frame(field, robot_model(), s, X, clean_options(PixelLayout::kYuyv));
  const RenderedFrame b =
      render_frame(field, robot_model(), s, X, clean_options(PixelLayout::kYuv444));
  int worst = 0;
  for (size_t i = 0; i < a.labels.size(); i += 2) {
    const uint8_t* pair = &a.pixels[2 * i];
    const uint8_t* p0 = &b.pixels[3 * i];
    const uint8_t* p1 = p0 + 3;
    EXPECT_EQ(pair[0], p0[0]);
    EXPECT_EQ(pair[2], p1[0]);
    worst = std::max(
        {worst, std::abs(2 * pair[1] - p0[1] - p1[1]), std::abs(2 * pair[3] - p0[2] - p1[2])});
  }
  EXPECT_LE(worst, 2);  // rounding of the mean of two rounded values
}

TEST(RenderFrame, InvalidOptionsAreRefusedNamingTheField) {
  const model::FieldModel field = overhead_field();
  const auto message = [&](const RenderOptions& o) {
    try {
      CameraRenderer r(field, robot_model(), o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  RenderOptions o;
  o.width = 175;
  EXPECT_NE(message(o).find("RenderOptions.width = 175"), std::string::npos) << message(o);
  o = {};
  o.horizontal_fov = 0;
  EXPECT_NE(message(o).find("horizontal_fov"), std::string::npos);
  o = {};
  o.height = 0;
  EXPECT_NE(message(o).find("height"), std::string::npos);
  o = {};
  o.width = 175;
  o.layout = PixelLayout::kYuv444;
  EXPECT_EQ(message(o), "");
}

TEST(RenderFrame, SkyAndNonFinitePosesRenderAsTheRoom) {
  const model::FieldModel field = overhead_field();
  RenderOptions o = clean_options();
  const RenderedFrame up =
      render_frame(field, robot_model(), Scene{}, look_at({0, 0, 0.2}, {0.1, 0, 5}), o);
  EXPECT_EQ(count(up, Label::kNone), static_cast<int>(up.labels.size()));
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::nan("");
  Scene s;
  s.robots = {standing_robot(robot_model(), Team::kRed, 0.3, 0, 0)};
  s.robots[0].X_FieldTrunk.translation().y() = std::nan("");
  const RenderedFrame f = render_frame(field, robot_model(), s, bad, o);
  EXPECT_EQ(count(f, Label::kNone), static_cast<int>(f.labels.size()));
  const RenderedFrame g =
      render_frame(field, robot_model(), s, look_at({0, 0, 0.2}, {1, 0, 0.1}), o);
  EXPECT_EQ(count(g, Label::kRobotRed), 0);  // the broken robot is left out
}

TEST(RenderLabels, NamesAndBeaconIds) {
  EXPECT_STREQ(label_name(Label::kBall), "ball");
  EXPECT_STREQ(label_name(beacon_label(3, false)), "beacon-3-bottom");
  EXPECT_EQ(beacon_id(beacon_label(6, true)), 6);
  EXPECT_TRUE(is_top_band(beacon_label(6, true)));
  EXPECT_FALSE(is_top_band(beacon_label(2, false)));
  EXPECT_EQ(beacon_label(6, false), Label::kBeaconLast);
  EXPECT_STREQ(label_name(static_cast<Label>(200)), "?");
}

}  // namespace
}  // namespace qs::render
