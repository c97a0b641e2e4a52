// docs/config.md, made from the schemas: one table per file kind, one row per key.
#include <sstream>

#include "common/config/match_config.hpp"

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
          "Every key of a match file, with its type, unit, default and range. This page is made\n"
          "from the schemas in `common/config` (`match_schema()`, `referee_schema()`), which\n"
          "also load, validate and write the files: do not edit it by hand, regenerate it with\n"
          "`build/bin/quadsoccer-config-doc > docs/config.md` (the unit test\n"
          "`ConfigDoc.CommittedPageIsCurrent` fails when it is stale).\n\n"
          "A key that is absent keeps its default; an unknown key, a value of the wrong type or\n"
          "out of its range is refused with the file, line, key and value. A dotted key is a\n"
          "nested map: `timing.tick` is `tick:` under `timing:`.\n\n";
  page << "## Match files (`deploy/matches/*.yaml`)\n\n";
  table(page, match_schema(), MatchConfig{});
  page << "\nThe launcher writes the effective match (its flags applied, `calibration`\n"
          "resolved) with the same schema into its run folder as `match.yaml`; the simulator,\n"
          "the robots and the monitor read that one.\n";
  return page.str();
}

}  // namespace qs::config
