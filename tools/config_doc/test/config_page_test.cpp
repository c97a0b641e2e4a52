// The reference page docs/config.md is made from the schemas and committed: it must be
// current and hold every key of every schema.
#include "tools/config_doc/config_page.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "common/config/match_config.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "common/testing/test_domain.hpp"
#include "services/robot/vision/calibration.hpp"

namespace qs::config {
namespace {

TEST(ConfigDoc, CommittedPageIsCurrent) {
  const std::string path = test_support::source_dir() + "/docs/config.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path
                  << " is missing: make it with build/bin/quadsoccer-config-doc > "
                     "docs/config.md";
  std::stringstream committed;
  committed << in.rdbuf();
  EXPECT_EQ(committed.str(), config_reference_page())
      << path
      << " differs from the schemas: regenerate it with "
         "build/bin/quadsoccer-config-doc > docs/config.md";
}

TEST(ConfigDoc, PageHasEveryKeyOfTheSchemas) {
  std::vector<KeyDoc> rows;
  match_schema().rows("", MatchConfig{}, rows);
  EXPECT_GE(rows.size(), 30u);
  model::field_schema().rows("", model::default_field_model(), rows);
  model::robot_schema().rows("", model::RobotModel{}, rows);
  vision::calibration_schema().rows("", vision::default_calibration(), rows);
  const std::string page = config_reference_page();
  for (const auto& r : rows)
    EXPECT_NE(page.find("| `" + r.key + "` |"), std::string::npos) << r.key;
  EXPECT_NE(page.find("| `legs.knee.max_torque` | number | N m | 1.2 |"), std::string::npos);
  EXPECT_NE(page.find("| `templates.dark-blue.merge_gap_px` |"), std::string::npos);
  EXPECT_NE(page.find("| `rules[i].then` | role |"), std::string::npos);
  EXPECT_NE(page.find("| `referee.halftime_s` | number | s | 2 | [0, 3600] |"), std::string::npos)
      << page;
}

}  // namespace
}  // namespace qs::config
