#include "common/config/referee_config.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

namespace qs::config {
namespace {

std::string validate_error(const RefereeConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(RefereeConfig, DefaultsAreValid) {
  const RefereeConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.ball_stuck_s, 15.0);
  EXPECT_EQ(c.fallen_reset_s, 0.0);
  EXPECT_EQ(c.lost_after_s, 2.0);
  EXPECT_EQ(c.halves, 2);
}

TEST(RefereeConfig, ValidateNamesFieldValueAndConstraint) {
  RefereeConfig c;
  c.halves = 0;
  EXPECT_EQ(validate_error(c), "RefereeConfig.halves = 0: must lie in [1, 9]");
  c = {};
  c.lost_after_s = 0;
  EXPECT_EQ(validate_error(c), "RefereeConfig.lost_after_s = 0: must be > 0");
  c = {};
  c.ball_stuck_s = -1;
  EXPECT_EQ(validate_error(c), "RefereeConfig.ball_stuck_s = -1: must be >= 0");
  c = {};
  c.duration = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validate_error(c), "RefereeConfig.duration = nan: must be finite");
}

}  // namespace
}  // namespace qs::config
