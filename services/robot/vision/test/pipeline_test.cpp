#include "services/robot/vision/pipeline.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/simd.hpp"
#include "services/robot/vision/tools/synthetic_scene.hpp"

namespace qs::vision {
namespace {

const ObjectPercept* find(const VisionPercept& p, ObjectLabel label) {
  for (const ObjectPercept& o : p.objects)
    if (o.label == label) return &o;
  return nullptr;
}

int beacon_id(Colour top, Colour bottom) {
  for (const BeaconSignature& b : default_beacon_table())
    if (b.top == top && b.bottom == bottom) return b.id;
  return 0;
}

TEST(VisionPipelineRun, FindsEveryObjectOfSyntheticScenes) {
  VisionPipeline pipeline;
  for (uint64_t seed = 1; seed <= 12; ++seed) {
    const SceneSpec s = example_scene(seed);
    const CameraGeometry& camera = s.camera;
    const cv::Mat yuv = bgr_to_yuv444(render_scene_bgr(s));
    const auto yuyv = yuv444_to_yuyv(yuv);
    const VisionPercept& p = pipeline.process(view_yuyv(yuyv, s.width, s.height), camera);
    ASSERT_EQ(p.error, nullptr);
    SCOPED_TRACE("seed " + std::to_string(seed));

    const ObjectPercept* ball = find(p, ObjectLabel::kBall);
    ASSERT_NE(ball, nullptr);
    EXPECT_NEAR(ball->cx, s.ball.x, 1.0);
    EXPECT_NEAR(ball->cy, s.ball.y, 1.5);  // the shaded underside is darker
    const double true_area = std::numbers::pi * s.ball.radius * s.ball.radius;
    EXPECT_NEAR(ball->area, true_area, 0.2 * true_area);
    EXPECT_GT(ball->distance, 0.0f);

    const ObjectPercept* beacon = find(p, ObjectLabel::kBeacon);
    ASSERT_NE(beacon, nullptr);
    EXPECT_EQ(beacon->beacon_id, beacon_id(s.beacon.top, s.beacon.bottom));
    EXPECT_NEAR(beacon->bbox.x0, s.beacon.x0, 1);
    EXPECT_NEAR(beacon->bbox.x1, s.beacon.x1, 1);

    const ObjectPercept* goal = find(
        p, s.goal.colour == Colour::kYellow ? ObjectLabel::kGoalYellow : ObjectLabel::kGoalBlue);
    ASSERT_NE(goal, nullptr);
    // 4:2:2 chroma is shared by pixel pairs, so a vertical edge may move by a pixel
    EXPECT_NEAR(goal->bbox.x0, s.goal.x0, 1);
    EXPECT_NEAR(goal->bbox.x1, s.goal.x1, 1);
    EXPECT_EQ(goal->bbox.y0, s.goal.y0);
    EXPECT_EQ(goal->bbox.y1, s.goal.y1);

    const ObjectPercept* player = find(p, ObjectLabel::kPlayerRed);
    ASSERT_NE(player, nullptr);
    EXPECT_FALSE(player->too_close);
    EXPECT_EQ(find(p, ObjectLabel::kPlayerBlue), nullptr);

    const ObjectPercept* edge = find(p, ObjectLabel::kEdge);
    ASSERT_NE(edge, nullptr);
    EXPECT_GT(edge->distance, 0.0f);
    // nothing else: one ball, one beacon, one goal, one player, edges
    for (const ObjectPercept& o : p.objects)
      EXPECT_TRUE(o.label == ObjectLabel::kEdge || &o == ball || &o == beacon || &o == goal ||
                  &o == player)
          << label_name(o.label);
  }
}

TEST(VisionPipelineRun, ASplitBallIsOneBall) {
  SceneSpec s;
  s.beacon.on = s.goal.on = s.player.on = false;
  s.ball = {true, 88, 100, 12};
  cv::Mat bgr = render_scene_bgr(s);
  // a leg in front of the ball: a 2-px carpet-coloured stripe through its middle
  cv::rectangle(bgr, cv::Rect(87, 80, 2, 40), cv::Scalar(60, 130, 40), cv::FILLED);
  const cv::Mat yuv = bgr_to_yuv444(bgr);
  VisionPipeline pipeline;
  const VisionPercept& p = pipeline.process(view_yuv444(yuv), {});
  EXPECT_EQ(pipeline.components(Colour::kOrange).size(), 2u);
  ASSERT_EQ(pipeline.objects(Colour::kOrange).size(), 1u);
  EXPECT_EQ(pipeline.objects(Colour::kOrange)[0].parts, 2);
  const ObjectPercept* ball = find(p, ObjectLabel::kBall);
  ASSERT_NE(ball, nullptr);
  EXPECT_NEAR(ball->cx, 88, 1.0);
  EXPECT_LE(ball->bbox.x0, 77);
  EXPECT_GE(ball->bbox.x1, 99);
}

TEST(VisionPipelineRun, AnObjectAtTheImageEdge) {
  // an orange block over the left edge: azimuth from its centre of gravity, at most fov / 2
  cv::Mat bgr(144, 176, CV_8UC3, cv::Scalar(60, 140, 40));
  cv::rectangle(bgr, cv::Rect(0, 60, 6, 12), cv::Scalar(20, 120, 250), cv::FILLED);
  const cv::Mat yuv = bgr_to_yuv444(bgr);
  VisionPipeline pipeline;
  const VisionPercept& p = pipeline.process(view_yuv444(yuv), {});
  ASSERT_EQ(p.objects.size(), 1u);
  const Pinhole ph = Pinhole::of(176, 144, 52 * std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(p.objects[0].cx, 2.5);
  EXPECT_NEAR(p.objects[0].azimuth, std::atan((87.5 - 2.5) / ph.f), 1e-6);
  EXPECT_LT(p.objects[0].azimuth, 26 * std::numbers::pi / 180);
  EXPECT_EQ(p.objects[0].bbox, (BoundingBox{0, 60, 5, 71}));
}

TEST(VisionPipelineRun, ClassesFromOutsideGiveTheSameResult) {
  // a renderer's label image goes in after classification
  const SceneSpec s = example_scene(3);
  const cv::Mat yuv = bgr_to_yuv444(render_scene_bgr(s));
  VisionPipeline a, b;
  const VisionPercept pa = a.process(view_yuv444(yuv), {});
  const cv::Mat classes = class_image_to_mat(a.classes());
  const VisionPercept& pb =
      b.process_classes(classes.data, classes.cols, classes.rows, classes.step[0], {});
  ASSERT_EQ(pa.objects.size(), pb.objects.size());
  for (size_t i = 0; i < pa.objects.size(); ++i) {
    EXPECT_EQ(pa.objects[i].label, pb.objects[i].label);
    EXPECT_EQ(pa.objects[i].area, pb.objects[i].area);
    EXPECT_EQ(pa.objects[i].bbox, pb.objects[i].bbox);
  }
  EXPECT_EQ(pa.components, pb.components);
}

TEST(VisionPipelineRun, Avx2AndPortablePathsGiveTheSameResult) {
  VisionPipeline fast, portable;
  for (uint64_t seed = 1; seed <= 8; ++seed) {
    const SceneSpec s = example_scene(seed);
    const auto yuyv = yuv444_to_yuyv(bgr_to_yuv444(render_scene_bgr(s)));
    const VisionPercept a = fast.process(view_yuyv(yuyv, s.width, s.height), s.camera);
    const bool had_avx2 = set_avx2_enabled(false);
    const VisionPercept& b = portable.process(view_yuyv(yuyv, s.width, s.height), s.camera);
    set_avx2_enabled(had_avx2);
    for (int y = 0; y < s.height; ++y)
      for (int x = 0; x < s.width; ++x)
        ASSERT_EQ(fast.opened().at(x, y), portable.opened().at(x, y));
    ASSERT_EQ(a.objects.size(), b.objects.size());
    for (size_t i = 0; i < a.objects.size(); ++i) {
      EXPECT_EQ(a.objects[i].label, b.objects[i].label);
      EXPECT_EQ(a.objects[i].area, b.objects[i].area);
      EXPECT_EQ(a.objects[i].bbox, b.objects[i].bbox);
      EXPECT_EQ(a.objects[i].azimuth, b.objects[i].azimuth);
    }
  }
}

TEST(VisionPipelineRun, MalformedImagesAreRefusedNotFatal) {
  VisionPipeline pipeline;
  std::vector<uint8_t> bytes(100);
  const VisionPercept& p = pipeline.process(view_yuyv(bytes, 176, 144), {});
  EXPECT_STREQ(p.error, "image data is shorter than width x height x bytes per pixel");
  EXPECT_TRUE(p.objects.empty());
  EXPECT_TRUE(pipeline.components(Colour::kOrange).empty());
  // and the next good frame works
  const cv::Mat yuv = bgr_to_yuv444(render_scene_bgr(example_scene(1)));
  EXPECT_EQ(pipeline.process(view_yuv444(yuv), {}).error, nullptr);
  EXPECT_FALSE(pipeline.percept().objects.empty());
}

TEST(VisionPipelineRun, OtherImageSizesRescaleTheTables) {
  // the same scene at twice the resolution: the ball's distance estimate stays put
  const SceneSpec small = example_scene(4, 176, 144);
  const SceneSpec large = example_scene(4, 352, 288);
  VisionPipeline pipeline;
  const cv::Mat ys = bgr_to_yuv444(render_scene_bgr(small));
  const float d_small = find(pipeline.process(view_yuv444(ys), {}), ObjectLabel::kBall)->distance;
  const cv::Mat yl = bgr_to_yuv444(render_scene_bgr(large));
  const ObjectPercept* ball = find(pipeline.process(view_yuv444(yl), {}), ObjectLabel::kBall);
  ASSERT_NE(ball, nullptr);
  EXPECT_NEAR(ball->distance, d_small, 0.1 * d_small);
}

}  // namespace
}  // namespace qs::vision
