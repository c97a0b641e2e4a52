#include "services/robot/vision/morphology.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>
#include <random>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/simd.hpp"
#include "services/robot/vision/test/test_util.hpp"

namespace qs::vision {
namespace {

using testing::from_art;
using testing::to_art;

std::vector<std::string> open_art(const std::vector<std::string>& art) {
  ClassImage in = from_art(art);
  ClassImage out;
  Opening3x3 opening;
  opening.apply(in, out);
  return to_art(out);
}

// the pictures stay one row per line
// clang-format off
TEST(VisionOpening, RemovesSinglePixelNoiseAndKeepsAThreeByThreeBlock) {
  EXPECT_EQ(open_art({"..........",
                      ".#......#.",
                      "....###...",
                      "....###..#",
                      "....###...",
                      ".#........",
                      "......#..."}),
            (std::vector<std::string>{"..........",
                                      "..........",
                                      "....###...",
                                      "....###...",
                                      "....###...",
                                      "..........",
                                      ".........."}));
}

TEST(VisionOpening, RemovesBlocksThinnerThanThree) {
  EXPECT_EQ(open_art({".........",
                      ".##..###.",
                      ".##..###.",
                      ".........",
                      ".#.......",
                      ".#.......",
                      ".#......."}),
            std::vector<std::string>(7, "........."));
}

TEST(VisionOpening, KeepsShapesMadeOfThreeByThreeSquaresAndTrimsSpurs) {
  // an L of 3x3 squares survives; the one-pixel spur on its right does not
  EXPECT_EQ(open_art({"...........",
                      ".###.......",
                      ".###.......",
                      ".######....",
                      ".#######...",
                      ".######....",
                      "..........."}),
            (std::vector<std::string>{"...........",
                                      ".###.......",
                                      ".###.......",
                                      ".######....",
                                      ".######....",
                                      ".######....",
                                      "..........."}));
}

TEST(VisionOpening, OutsideTheImageTakesNoPart) {
  // a 2x2 block in a corner and a 2-wide strip along the left edge are kept: erosion sees
  // the outside as set, dilation as clear (OpenCV's default border)
  EXPECT_EQ(open_art({"##......",
                      "##......",
                      "........",
                      "##......",
                      "##......",
                      "##......"}),
            (std::vector<std::string>{"##......",
                                      "##......",
                                      "........",
                                      "##......",
                                      "##......",
                                      "##......"}));
}

// clang-format on

TEST(VisionOpening, PlanesAreIndependent) {
  // plane 0 holds a 3x3 block, plane 1 single pixels on top of it
  ClassImage in(6, 5, kErodeBorder);
  for (int y = 1; y <= 3; ++y)
    for (int x = 1; x <= 3; ++x) in.set(x, y, 1);
  in.set(2, 2, 1 | 2);
  in.set(5, 0, 2);
  ClassImage out;
  Opening3x3().apply(in, out);
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 6; ++x)
      EXPECT_EQ(out.at(x, y), (x >= 1 && x <= 3 && y >= 1 && y <= 3) ? 1 : 0) << x << "," << y;
}

TEST(VisionOpening, MatchesOpenCvOnEveryPlaneOfRandomImages) {
  const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(3, 3));
  std::mt19937 rng(11);
  const cv::Size sizes[] = {{176, 144}, {1, 1}, {2, 7}, {33, 1}, {64, 65}, {17, 3}};
  const bool had_avx2 = avx2_enabled();
  for (bool avx2 : {false, true})
    for (const cv::Size size : sizes) {
      set_avx2_enabled(avx2);
      for (double density : {0.3, 0.6, 0.85, 0.95}) {
        // each bit set with probability `density`, independently per plane
        ClassImage in(size.width, size.height, kErodeBorder);
        std::bernoulli_distribution on(density);
        for (int y = 0; y < size.height; ++y)
          for (int x = 0; x < size.width; ++x) {
            uint8_t v = 0;
            for (int b = 0; b < kColours; ++b) v |= on(rng) ? static_cast<uint8_t>(1u << b) : 0;
            in.set(x, y, v);
          }
        ClassImage out;
        Opening3x3().apply(in, out);
        const cv::Mat bytes = class_image_to_mat(in);
        for (int b = 0; b < kColours; ++b) {
          cv::Mat plane, opened;
          cv::bitwise_and(bytes, cv::Scalar(1 << b), plane);
          cv::morphologyEx(plane, opened, cv::MORPH_OPEN, kernel);
          for (int y = 0; y < size.height; ++y)
            for (int x = 0; x < size.width; ++x)
              ASSERT_EQ((out.at(x, y) >> b) & 1, opened.at<uint8_t>(y, x) ? 1 : 0)
                  << size << " density " << density << " plane " << b << " at " << x << "," << y
                  << " avx2 " << avx2;
        }
      }
    }
  set_avx2_enabled(had_avx2);
}

}  // namespace
}  // namespace qs::vision
