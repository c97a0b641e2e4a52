#include "services/robot/vision/classify.hpp"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

#include "services/robot/vision/cv_image.hpp"
#include "services/robot/vision/morphology.hpp"
#include "services/robot/vision/simd.hpp"

namespace qs::vision {
namespace {

ColourTemplates two_templates() {
  ColourTemplates t;
  for (auto& k : t) k = {{1, 0}, {1, 0}, {1, 0}};  // empty ranges match nothing
  t[colour_index(Colour::kOrange)] = {{10, 20}, {30, 40}, {50, 60}};
  t[colour_index(Colour::kWhite)] = {{15, 255}, {35, 200}, {55, 200}};
  return t;
}

TEST(VisionClassify, TableBoundsAreInclusive) {
  const ColourTable t = make_colour_table(two_templates());
  const uint8_t orange = colour_bit(Colour::kOrange);
  EXPECT_EQ(t.classify(10, 30, 50), orange);
  EXPECT_EQ(t.classify(9, 30, 50), 0);
  EXPECT_EQ(t.classify(10, 29, 50), 0);
  EXPECT_EQ(t.classify(10, 30, 49), 0);
  EXPECT_EQ(t.classify(14, 40, 60), orange);
  EXPECT_EQ(t.classify(21, 40, 60) & orange, 0);
}

TEST(VisionClassify, OverlappingTemplatesSetSeveralBits) {
  const ColourTable t = make_colour_table(two_templates());
  EXPECT_EQ(t.classify(18, 38, 58), colour_bit(Colour::kOrange) | colour_bit(Colour::kWhite));
  EXPECT_EQ(t.classify(100, 100, 100), colour_bit(Colour::kWhite));
  EXPECT_EQ(t.classify(0, 0, 0), 0);
}

TEST(VisionClassify, YuyvSharesTheChromaOfAPixelPair) {
  const ColourTable t = make_colour_table(two_templates());
  // pair 0: Y0 = 12 (orange), Y1 = 100 (white only), U = 38, V = 58
  // pair 1: Y0 = 0 (nothing), Y1 = 16 (both), U = 36, V = 56
  const std::vector<uint8_t> yuyv = {12, 38, 100, 58, 0, 36, 16, 56};
  ClassImage out(4, 1, kErodeBorder);
  classify(view_yuyv(yuyv, 4, 1), t, out);
  const uint8_t o = colour_bit(Colour::kOrange), w = colour_bit(Colour::kWhite);
  EXPECT_EQ(out.at(0, 0), o);  // Y 12 is below white's 15
  EXPECT_EQ(out.at(1, 0), w);
  EXPECT_EQ(out.at(2, 0), 0);
  EXPECT_EQ(out.at(3, 0), o | w);
}

TEST(VisionClassify, MatchesBruteForceOnRandomYuv444WithStride) {
  // every template its own random box; a stride wider than the row
  std::mt19937 rng(7);
  ColourTemplates t;
  for (auto& k : t) {
    auto range = [&] {
      int a = static_cast<int>(rng() % 256), b = static_cast<int>(rng() % 256);
      return ChannelRange{std::min(a, b), std::max(a, b)};
    };
    k = {range(), range(), range()};
  }
  const ColourTable table = make_colour_table(t);
  cv::Mat big(37, 60, CV_8UC3);
  cv::randu(big, 0, 256);
  const cv::Mat yuv = big(cv::Rect(3, 2, 51, 33));  // a view: stride > 51 * 3
  ClassImage out(yuv.cols, yuv.rows, kErodeBorder);
  classify(view_yuv444(yuv), table, out);
  for (int y = 0; y < yuv.rows; ++y)
    for (int x = 0; x < yuv.cols; ++x) {
      const cv::Vec3b p = yuv.at<cv::Vec3b>(y, x);
      uint8_t expect = 0;
      for (int c = 0; c < kColours; ++c)
        if (t[static_cast<size_t>(c)].contains(p[0], p[1], p[2]))
          expect |= static_cast<uint8_t>(1u << c);
      ASSERT_EQ(out.at(x, y), expect) << "at " << x << "," << y;
    }
  // the border is untouched
  EXPECT_EQ(out.at(-1, 0), kErodeBorder);
  EXPECT_EQ(out.at(yuv.cols, yuv.rows - 1), kErodeBorder);
}

TEST(VisionClassify, YuyvOfUniformChromaEqualsYuv444) {
  cv::Mat yuv(20, 30, CV_8UC3);
  cv::randu(yuv, 0, 256);
  for (int y = 0; y < yuv.rows; ++y)
    for (int x = 0; x < yuv.cols; x += 2) {  // same U, V in each pair, so 4:2:2 loses nothing
      yuv.at<cv::Vec3b>(y, x + 1)[1] = yuv.at<cv::Vec3b>(y, x)[1];
      yuv.at<cv::Vec3b>(y, x + 1)[2] = yuv.at<cv::Vec3b>(y, x)[2];
    }
  const ColourTable table = make_colour_table(two_templates());
  const auto yuyv = yuv444_to_yuyv(yuv);
  ClassImage a(30, 20, kErodeBorder), b(30, 20, kErodeBorder);
  classify(view_yuv444(yuv), table, a);
  classify(view_yuyv(yuyv, 30, 20), table, b);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 30; ++x) ASSERT_EQ(a.at(x, y), b.at(x, y));
}

ColourTemplates random_templates(std::mt19937& rng) {
  ColourTemplates t;
  for (auto& k : t) {
    auto range = [&] {
      const int a = static_cast<int>(rng() % 256), b = static_cast<int>(rng() % 256);
      return rng() % 8 == 0 ? ChannelRange{b, a}
                            : ChannelRange{std::min(a, b), std::max(a, b)};  // some empty
    };
    k = {range(), range(), range()};
  }
  return t;
}

TEST(VisionClassify, NibbleTablesEqualTheByteTables) {
  std::mt19937 rng(3);
  for (int rep = 0; rep < 50; ++rep) {
    ColourTemplates t = random_templates(rng);
    t[0].y = {0, 255};  // the ends of the range too
    t[1].u = {0, 0};
    t[2].v = {255, 255};
    t[3].y = {16, 31};
    const ColourTable table = make_colour_table(t);
    for (int x = 0; x < 256; ++x) {
      const auto i = static_cast<size_t>(x);
      ASSERT_EQ(table.ny.mask(x), table.y[i]) << x;
      ASSERT_EQ(table.nu.mask(x), table.u[i]) << x;
      ASSERT_EQ(table.nv.mask(x), table.v[i]) << x;
    }
  }
}

TEST(VisionClassify, Avx2PathEqualsScalarPath) {
  if (!avx2_enabled()) GTEST_SKIP() << "no AVX2 on this CPU";
  std::mt19937 rng(9);
  for (int width : {2, 30, 32, 34, 64, 94, 176, 350}) {
    const ColourTable table = make_colour_table(random_templates(rng));
    std::vector<uint8_t> yuyv(static_cast<size_t>(width) * 2 * 7);
    for (auto& b : yuyv) b = static_cast<uint8_t>(rng());
    ClassImage a(width, 7, kErodeBorder), b(width, 7, kErodeBorder);
    classify(view_yuyv(yuyv, width, 7), table, a);
    set_avx2_enabled(false);
    classify(view_yuyv(yuyv, width, 7), table, b);
    set_avx2_enabled(true);
    for (int y = 0; y < 7; ++y)
      for (int x = 0; x < width; ++x)
        ASSERT_EQ(a.at(x, y), b.at(x, y)) << "width " << width << " at " << x << "," << y;
    EXPECT_EQ(a.at(width, 3), kErodeBorder) << "the border stays";
  }
}

TEST(VisionClassify, MalformedImagesAreNamed) {
  std::vector<uint8_t> bytes(176 * 144 * 2);
  ImageView v = view_yuyv(bytes, 176, 144);
  EXPECT_EQ(image_problem(v), nullptr);
  v.width = 175;
  EXPECT_STREQ(image_problem(v), "YUYV image width must be even");
  v = view_yuyv(bytes, 176, 145);
  EXPECT_STREQ(image_problem(v), "image data is shorter than width x height x bytes per pixel");
  v = view_yuyv(bytes, 0, 144);
  EXPECT_STREQ(image_problem(v), "image width and height must be positive");
  v = view_yuyv(bytes, 176, 144);
  v.data = nullptr;
  EXPECT_STREQ(image_problem(v), "image has no data");
}

}  // namespace
}  // namespace qs::vision
