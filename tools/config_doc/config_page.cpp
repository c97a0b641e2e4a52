// docs/config.md, made from the schemas: one table per file kind, one row per key.
#include "tools/config_doc/config_page.hpp"

#include <sstream>

#include "common/config/deployment_config.hpp"
#include "common/config/match_config.hpp"
#include "common/model/field_model.hpp"
#include "common/model/robot_model.hpp"
#include "services/robot/strategy/rule_learning.hpp"
#include "services/robot/vision/calibration.hpp"

namespace qs::config {

namespace {

// A table cell: pipes escaped, empty as a dash.
std::string cell(const std::string& text) {
  if (text.empty()) return "-";
  std::string out;
  for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

template <class T>
void table(std::ostringstream& page, const Schema<T>& schema, const T& defaults) {
  std::vector<KeyDoc> rows;
  schema.rows("", defaults, rows);
  page << "| key | type | unit | default | range | meaning |\n";
  page << "|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    page << "| `" << r.key << "` | " << cell(r.type) << " | " << cell(r.unit) << " | "
         << cell(r.default_value) << " | " << cell(r.range) << " | " << cell(r.doc) << " |\n";
}

}  // namespace

std::string config_reference_page() {
  std::ostringstream page;
  page << "# Configuration reference\n\n"
          "Every key of every file the project reads, with its type, unit, default and range.\n"
          "This page is made from the schemas (`match_schema()`, `referee_schema()`,\n"
          "`field_schema()`, `robot_schema()`, `calibration_schema()`, `rule_set_schema()`,\n"
          "`weights_schema()`, `deployment_schema()`), which also load, validate and write the\n"
          "files: do not edit it by hand, regenerate it with\n"
          "`build/bin/quadsoccer-config-doc > docs/config.md` (the\n"
          "unit test `ConfigDoc.CommittedPageIsCurrent` fails when it is stale).\n\n"
          "A key that is absent keeps its default; an unknown key, a value of the wrong type or\n"
          "out of its range is refused with the file, line, key and value. A dotted key is a\n"
          "nested map: `timing.tick` is `tick:` under `timing:`; `[i]` is every element of a\n"
          "list of maps.\n\n";
  page << "## Match files (`deploy/matches/*.yaml`)\n\n";
  table(page, match_schema(), MatchConfig{});
  page << "\nThe launcher writes the effective match (its flags applied, `calibration`\n"
          "resolved) with the same schema into its run folder as `match.yaml`; the simulator,\n"
          "the robots and the monitor read that one.\n";
  page << "\n## Field files (`deploy/fields/*.yaml`)\n\n"
          "Defaults are those of `default_field_model()`; without `beacons.list` the six\n"
          "beacons stand at the corners and at both ends of the halfway line, just outside the\n"
          "walls. After loading, the field is checked as a whole (goal narrower than the carpet,\n"
          "the ball fits the goal, beacons at or outside the edge, band pairs unique).\n\n";
  table(page, model::field_schema(), model::default_field_model());
  page << "\n## Robot files (`deploy/robots/*.yaml`)\n\n"
          "Frames and joint signs: `common/model/robot_model.hpp`. After loading, the model is\n"
          "checked as a whole (hips inside the trunk, the stand pose inside the joint limits\n"
          "and the paws below the trunk).\n\n";
  table(page, model::robot_schema(), model::RobotModel{});
  page << "\n## Vision calibration files (`deploy/calibration/*.yaml`)\n\n"
          "Written by `./quadsoccer calibrate`; the defaults shown are the built-in draft\n"
          "(`default_calibration()`). Every template and every distance table is required.\n\n";
  table(page, vision::calibration_schema(), vision::default_calibration());
  page << "\n## Rule files (`deploy/rules/*.yaml`)\n\n"
          "The weighted rules of the learning team; a condition is a predicate name, a\n"
          "distance interval `{name: [lo, hi]}` (m), or `{all: [...]}`, `{any: [...]}`,\n"
          "`{not: ...}` of conditions.\n\n";
  table(page, strategy::rule_set_schema(), strategy::RuleSet{});
  page << "\n## Weights files (`logs/weights/*.yaml`)\n\n"
          "Written by the robots at the end of a match and read at the start of the next.\n\n";
  const strategy::RuleSet no_rules;
  table(page, strategy::weights_schema(no_rules), strategy::LearnedWeights{});
  page << "\n## Deployment files (`deploy/hosts/*.yaml`)\n\n"
          "One match across several hosts: `./quadsoccer deploy plan FILE` writes each host's\n"
          "DDS configuration, commands and systemd units (docs/deployment.md). After loading,\n"
          "host names and addresses must be unique, `sim` must run on exactly one host and no\n"
          "process may be placed twice; the plan then checks that every robot of the match\n"
          "runs on one host.\n\n";
  table(page, config::deployment_schema(), config::DeploymentConfig{});
  return page.str();
}

}  // namespace qs::config
