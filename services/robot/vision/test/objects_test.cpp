#include "services/robot/vision/objects.hpp"

#include <gtest/gtest.h>

namespace qs::vision {
namespace {

Component part(uint32_t area, double cx, double cy, BoundingBox b, Colour c = Colour::kOrange) {
  Component k;
  k.colour = c;
  k.area = area;
  k.cx = cx;
  k.cy = cy;
  k.bbox = b;
  return k;
}

TEST(VisionObjects, BoxGapCountsEmptyColumnsOrRows) {
  const BoundingBox a{0, 0, 4, 4};
  EXPECT_EQ(box_gap(a, {5, 0, 9, 4}), 0);  // touching
  EXPECT_EQ(box_gap(a, {7, 2, 9, 3}), 2);  // two empty columns (5, 6)
  EXPECT_EQ(box_gap(a, {0, 8, 4, 9}), 3);  // three empty rows
  EXPECT_EQ(box_gap(a, {7, 9, 9, 9}), 4);  // diagonal: the larger of the two
  EXPECT_LT(box_gap(a, {2, 2, 9, 9}), 0);  // overlapping
}

TEST(VisionObjects, ASplitBallIsMergedFromItsParts) {
  // the left and right halves of a ball cut by a 2-px stripe (e.g. a leg in front)
  const std::vector<Component> parts = {part(40, 12.0, 20.0, {8, 15, 15, 25}),
                                        part(60, 21.0, 21.0, {18, 14, 25, 26})};
  ObjectMerger merger;
  std::vector<ImageObject> out;
  merger.merge(parts, 9, 3, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].area, 100u);
  EXPECT_DOUBLE_EQ(out[0].cx, (40 * 12.0 + 60 * 21.0) / 100);
  EXPECT_DOUBLE_EQ(out[0].cy, (40 * 20.0 + 60 * 21.0) / 100);
  EXPECT_EQ(out[0].bbox, (BoundingBox{8, 14, 25, 26}));
  EXPECT_EQ(out[0].parts, 2);
  EXPECT_EQ(out[0].colour, Colour::kOrange);

  // with a merge gap below the stripe's width they stay apart, largest first
  out.clear();
  merger.merge(parts, 9, 1, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].area, 60u);
  EXPECT_EQ(out[1].area, 40u);
}

TEST(VisionObjects, MergingIsTransitiveAndTheAreaFilterComesFirst) {
  const std::vector<Component> parts = {
      part(20, 1, 1, {0, 0, 3, 3}),    part(5, 6, 1, {5, 0, 6, 3}),  // small: dropped, so no bridge
      part(20, 9, 1, {8, 0, 11, 3}),   part(20, 14, 1, {13, 0, 16, 3}),
      part(20, 19, 1, {18, 0, 21, 3}), part(30, 40, 40, {38, 38, 42, 42})};
  ObjectMerger merger;
  std::vector<ImageObject> out;
  merger.merge(parts, 9, 1, out);
  ASSERT_EQ(out.size(), 3u);
  // 8..21 chained through 13..16; 0..3 is four columns from 8 (gap 4 > 1)
  EXPECT_EQ(out[0].area, 60u);
  EXPECT_EQ(out[0].bbox, (BoundingBox{8, 0, 21, 3}));
  EXPECT_EQ(out[0].parts, 3);
  EXPECT_EQ(out[1].area, 30u);
  EXPECT_EQ(out[2].area, 20u);
  EXPECT_EQ(out[2].bbox, (BoundingBox{0, 0, 3, 3}));
}

TEST(VisionObjects, TooManyPartsKeepTheLargest) {
  std::vector<Component> parts;
  for (int i = 0; i < 100; ++i)
    parts.push_back(part(10 + static_cast<uint32_t>(i), i * 10, 0, {i * 10, 0, i * 10 + 1, 1}));
  ObjectMerger merger;
  std::vector<ImageObject> out;
  EXPECT_EQ(merger.merge(parts, 0, 0, out), 36u);
  ASSERT_EQ(out.size(), ObjectMerger::kMaxParts);
  EXPECT_EQ(out.front().area, 109u);
  EXPECT_EQ(out.back().area, 46u);
}

}  // namespace
}  // namespace qs::vision
