#include "services/robot/vision/components.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>
#include <tuple>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/simd.hpp"
#include "services/robot/vision/test/test_util.hpp"

namespace qs::vision {
namespace {

using testing::from_art;

std::vector<Component> label_art(const std::vector<std::string>& art, uint32_t min_area = 0,
                                 uint32_t* found = nullptr) {
  const ClassImage img = from_art(art, 1, 0);
  BitPlanes planes;
  to_bit_planes(img, planes);
  ComponentLabeller labeller;
  std::vector<Component> out;
  const uint32_t n = labeller.label(planes, 0, min_area, out);
  if (found) *found = n;
  return out;
}

// the pictures stay one row per line
// clang-format off
TEST(VisionComponents, AreasCentroidsAndBoxesOfHandMadeShapes) {
  const auto c = label_art({"...........",
                            ".###....#..",
                            ".###...#...",
                            ".###..#....",
                            "...........",
                            "#.#.#.....#",
                            "#.###.....#"});
  ASSERT_EQ(c.size(), 5u);
  // the block
  EXPECT_EQ(c[0].area, 9u);
  EXPECT_DOUBLE_EQ(c[0].cx, 2.0);
  EXPECT_DOUBLE_EQ(c[0].cy, 2.0);
  EXPECT_EQ(c[0].bbox, (BoundingBox{1, 1, 3, 3}));
  // the diagonal: 8-connected, one component
  EXPECT_EQ(c[1].area, 3u);
  EXPECT_DOUBLE_EQ(c[1].cx, 7.0);
  EXPECT_DOUBLE_EQ(c[1].cy, 2.0);
  EXPECT_EQ(c[1].bbox, (BoundingBox{6, 1, 8, 3}));
  // the column on the left
  EXPECT_EQ(c[2].area, 2u);
  EXPECT_EQ(c[2].bbox, (BoundingBox{0, 5, 0, 6}));
  // a "U" whose two prongs only join in the last row: two labels merged during the scan
  EXPECT_EQ(c[3].area, 5u);
  EXPECT_DOUBLE_EQ(c[3].cx, 3.0);
  EXPECT_DOUBLE_EQ(c[3].cy, (5 + 5 + 6 + 6 + 6) / 5.0);
  EXPECT_EQ(c[3].bbox, (BoundingBox{2, 5, 4, 6}));
  // the column on the right
  EXPECT_EQ(c[4].area, 2u);
  EXPECT_EQ(c[4].bbox, (BoundingBox{10, 5, 10, 6}));
}

TEST(VisionComponents, TheRightColumnIsItsOwnComponent) {
  uint32_t found = 0;
  const auto c = label_art({"#.#", "#.#"}, 0, &found);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(found, 2u);
  EXPECT_EQ(c[0].bbox, (BoundingBox{0, 0, 0, 1}));
  EXPECT_EQ(c[1].bbox, (BoundingBox{2, 0, 2, 1}));
}

TEST(VisionComponents, ASpiralNeedsManyEquivalences) {
  const auto c = label_art({"#.#.#.#.#",
                            "#.#.#.#.#",
                            "#.#.#.#.#",
                            "#########"});
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].area, 5u * 3 + 9);
  EXPECT_EQ(c[0].bbox, (BoundingBox{0, 0, 8, 3}));
}

// clang-format on

TEST(VisionComponents, RunsCrossingWordBoundaries) {
  std::string row(130, '.');
  for (int x = 60; x <= 70; ++x) row[static_cast<size_t>(x)] = '#';
  for (int x = 127; x <= 129; ++x) row[static_cast<size_t>(x)] = '#';
  row[63] = '#';
  std::string below(130, '.');
  below[64] = '#';   // under the run, in the next word
  below[126] = '#';  // diagonal to 127
  const auto c = label_art({row, below});
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0].area, 12u);
  EXPECT_EQ(c[0].bbox, (BoundingBox{60, 0, 70, 1}));
  EXPECT_EQ(c[1].area, 4u);
  EXPECT_EQ(c[1].bbox, (BoundingBox{126, 0, 129, 1}));
}

TEST(VisionComponents, AreaFilterKeepsTheCountFound) {
  uint32_t found = 0;
  const auto c = label_art({"##..#", "##...", ".....", "#...."}, 2, &found);
  EXPECT_EQ(found, 3u);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].area, 4u);
}

TEST(VisionComponents, BitPlanesHoldEveryPlane) {
  ClassImage img(70, 2, 0xFF);  // a set border must not leak into the padding bits
  img.set(0, 0, 0x81);
  img.set(69, 1, 0x10);
  img.set(64, 0, 0xFF);
  BitPlanes p, q;
  to_bit_planes(img, p);
  const bool had_avx2 = set_avx2_enabled(false);
  to_bit_planes(img, q);
  set_avx2_enabled(had_avx2);
  for (int b = 0; b < kColours; ++b)
    for (int y = 0; y < 2; ++y)
      for (int w = 0; w < 2; ++w)
        EXPECT_EQ(p.row(b, y)[w], q.row(b, y)[w]) << "AVX2 and SSE2 paths agree";
  EXPECT_EQ(p.words_per_row(), 2);
  for (int b = 0; b < kColours; ++b) {
    EXPECT_EQ(p.get(b, 0, 0), b == 0 || b == 7);
    EXPECT_EQ(p.get(b, 69, 1), b == 4);
    EXPECT_TRUE(p.get(b, 64, 0));
    EXPECT_EQ(p.row(b, 0)[1] >> 6, 0u) << "padding bits beyond the width are clear";
  }
}

// (bbox, area) tuples sorted, and centroids in the same order, for comparing labellings
struct Summary {
  std::vector<std::tuple<int, int, int, int, uint32_t, double, double>> items;
};

Summary ours(const cv::Mat& binary) {
  ClassImage img(binary.cols, binary.rows, 0);
  for (int y = 0; y < binary.rows; ++y)
    for (int x = 0; x < binary.cols; ++x) img.set(x, y, binary.at<uint8_t>(y, x) ? 0x20 : 0);
  BitPlanes planes;
  to_bit_planes(img, planes);
  ComponentLabeller labeller;
  std::vector<Component> out;
  labeller.label(planes, 5, 0, out);
  Summary s;
  for (const Component& c : out)
    s.items.emplace_back(c.bbox.y0, c.bbox.x0, c.bbox.x1, c.bbox.y1, c.area, c.cx, c.cy);
  std::sort(s.items.begin(), s.items.end());
  return s;
}

Summary opencv(const cv::Mat& binary) {
  cv::Mat labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(binary, labels, stats, centroids, 8, CV_32S);
  Summary s;
  for (int i = 1; i < n; ++i) {
    const int x0 = stats.at<int>(i, cv::CC_STAT_LEFT), y0 = stats.at<int>(i, cv::CC_STAT_TOP);
    s.items.emplace_back(y0, x0, x0 + stats.at<int>(i, cv::CC_STAT_WIDTH) - 1,
                         y0 + stats.at<int>(i, cv::CC_STAT_HEIGHT) - 1,
                         static_cast<uint32_t>(stats.at<int>(i, cv::CC_STAT_AREA)),
                         centroids.at<double>(i, 0), centroids.at<double>(i, 1));
  }
  std::sort(s.items.begin(), s.items.end());
  return s;
}

TEST(VisionComponents, AgreeWithOpenCvOnRandomBinaryImages) {
  std::mt19937 rng(2024);
  const cv::Size sizes[] = {{176, 144}, {64, 64},  {65, 3},   {1, 50},
                            {50, 1},    {200, 37}, {130, 70}, {1, 1}};
  int images = 0;
  for (const cv::Size size : sizes) {
    for (double density : {0.05, 0.3, 0.5, 0.62, 0.8, 0.97}) {
      for (int rep = 0; rep < 3; ++rep, ++images) {
        cv::Mat binary(size, CV_8UC1);
        std::bernoulli_distribution on(density);
        for (int y = 0; y < size.height; ++y)
          for (int x = 0; x < size.width; ++x) binary.at<uint8_t>(y, x) = on(rng) ? 255 : 0;
        const Summary a = ours(binary);
        const Summary b = opencv(binary);
        ASSERT_EQ(a.items.size(), b.items.size()) << size << " density " << density;
        for (size_t i = 0; i < a.items.size(); ++i) {
          const auto& [ay0, ax0, ax1, ay1, aarea, acx, acy] = a.items[i];
          const auto& [by0, bx0, bx1, by1, barea, bcx, bcy] = b.items[i];
          ASSERT_EQ(std::tie(ay0, ax0, ax1, ay1, aarea), std::tie(by0, bx0, bx1, by1, barea))
              << size << " #" << i;
          ASSERT_NEAR(acx, bcx, 1e-9);
          ASSERT_NEAR(acy, bcy, 1e-9);
        }
      }
    }
  }
  EXPECT_EQ(images, 8 * 6 * 3);
}

TEST(VisionComponents, AgreeWithOpenCvOnBlobs) {
  // larger shapes: random filled circles and rectangles, which make long runs and merges
  std::mt19937 rng(5);
  for (int rep = 0; rep < 40; ++rep) {
    cv::Mat binary = cv::Mat::zeros(144, 176, CV_8UC1);
    for (int k = 0; k < 12; ++k) {
      const cv::Point c(static_cast<int>(rng() % 176), static_cast<int>(rng() % 144));
      if (rng() % 2)
        cv::circle(binary, c, static_cast<int>(rng() % 25), cv::Scalar(255), cv::FILLED);
      else
        cv::ellipse(binary, c, cv::Size(static_cast<int>(rng() % 40), static_cast<int>(rng() % 6)),
                    static_cast<double>(rng() % 180), 0, 360, cv::Scalar(255), 2);
    }
    const Summary a = ours(binary);
    const Summary b = opencv(binary);
    ASSERT_EQ(a.items.size(), b.items.size());
    for (size_t i = 0; i < a.items.size(); ++i) {
      ASSERT_EQ(std::get<4>(a.items[i]), std::get<4>(b.items[i]));
      ASSERT_EQ(std::get<0>(a.items[i]), std::get<0>(b.items[i]));
      ASSERT_EQ(std::get<3>(a.items[i]), std::get<3>(b.items[i]));
      ASSERT_NEAR(std::get<5>(a.items[i]), std::get<5>(b.items[i]), 1e-9);
    }
  }
}

}  // namespace
}  // namespace qs::vision
