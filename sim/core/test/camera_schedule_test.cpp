// Camera frames at the configured rate per robot, the robots' cameras taking turns.
#include "sim/core/camera_schedule.hpp"

#include <gtest/gtest.h>

#include <vector>

using qs::sim::CameraSchedule;

TEST(CameraSchedule, SixCamerasAtFifteenPerSecondTakeTurnsOnAHundredHertzTick) {
  const int n = 6;
  std::vector<CameraSchedule> cams;
  for (int i = 0; i < n; ++i)
    cams.emplace_back(15.0, 0.01, CameraSchedule::staggered_phase(15.0, i, n));
  std::vector<std::vector<uint32_t>> frames(n);
  for (uint32_t k = 0; k < 1000; ++k) {
    int due = 0;
    for (int i = 0; i < n; ++i)
      if (cams[i].due(k)) {
        frames[i].push_back(k);
        ++due;
      }
    EXPECT_LE(due, 1) << "tick " << k;
  }
  for (int i = 0; i < n; ++i) {
    EXPECT_EQ(frames[i].size(), 150u) << "camera " << i;  // 15/s for 10 s
    for (size_t f = 1; f < frames[i].size(); ++f) {
      const uint32_t gap = frames[i][f] - frames[i][f - 1];
      EXPECT_TRUE(gap == 6 || gap == 7) << "camera " << i << " gap " << gap;
    }
  }
  EXPECT_EQ(frames[0].front(), 0u);
  EXPECT_EQ(frames[1].front(), 2u);  // phase 1/90 s = 1.1 ticks: the first tick after it
}

TEST(CameraSchedule, OneCameraAtTheTickRateTakesEveryTick) {
  CameraSchedule c(100.0, 0.01);
  for (uint32_t k = 0; k < 500; ++k) EXPECT_TRUE(c.due(k)) << k;
}
