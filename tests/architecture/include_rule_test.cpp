// The include rule of docs/architecture.md ("Source layout and the include rule"), checked
// on every source file of the tree: the table between the include-rule markers says which
// modules a module may include; this test reads it and every #include, and fails on an edge
// the table does not allow, on a file that belongs to no module, and on a third-party API
// used outside the module that wraps it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

namespace fs = std::filesystem;

namespace {

using Table = std::map<std::string, std::set<std::string>>;  // module -> modules it may include

// The rows of the table between the markers: | `module` | what | `a`, `b` |.
Table read_table(const std::string& doc) {
  const std::string text = qs::test_support::read_file(doc);
  const auto begin = text.find("<!-- include-rule: begin -->");
  const auto end = text.find("<!-- include-rule: end -->");
  if (begin == std::string::npos || end == std::string::npos || end < begin) return {};
  std::istringstream rows(text.substr(begin, end - begin));
  Table table;
  const std::regex quoted("`([^`]+)`");
  for (std::string line; std::getline(rows, line);) {
    if (line.rfind("| `", 0) != 0) continue;
    const auto cells_end = line.rfind('|');
    const auto first = line.find('|', 1), last = line.rfind('|', cells_end - 1);
    std::smatch m;
    const std::string head = line.substr(1, first - 1);
    if (!std::regex_search(head, m, quoted)) continue;
    auto& allowed = table[m[1]];
    const std::string tail = line.substr(last + 1, cells_end - last - 1);
    for (std::sregex_iterator it(tail.begin(), tail.end(), quoted), e; it != e; ++it)
      allowed.insert((*it)[1]);
  }
  return table;
}

bool free_path(const std::string& rel) {
  if (rel.rfind("tests/", 0) == 0 || rel.rfind("tools/", 0) == 0) return true;
  std::istringstream parts(rel);
  for (std::string part; std::getline(parts, part, '/');)
    if (part == "test" || part == "tests" || part == "bench" || part == "tools") return true;
  return false;
}

// The longest module of the table that holds `rel`, or "".
std::string module_of(const Table& table, const std::string& rel) {
  std::string best;
  for (const auto& [module, _] : table)
    if ((rel == module || rel.rfind(module + "/", 0) == 0) && module.size() > best.size())
      best = module;
  return best;
}

const std::set<std::string> kIdlHeaders = {"common.h",   "game.h",       "sensors.h",
                                           "commands.h", "perception.h", "qs_idl_text.hpp"};

struct ThirdParty {
  std::string prefix;  // of a <...> include
  std::string module;  // the only module that may use it
};
const std::vector<ThirdParty> kWrapped = {
    {"dds/", "common/dds"}, {"ode/", "sim/physics"}, {"sqlite3.h", "common/recording"}};

struct Include {
  std::string file;  // relative to the source tree
  int line;
  std::string target;
  bool angled;
};

std::vector<Include> includes_of_tree(const std::string& root) {
  std::vector<Include> out;
  const std::regex inc(R"(^\s*#\s*include\s*([<"])([^>"]+)[>"])");
  for (const char* top : {"common", "sim", "services", "tools", "tests"}) {
    if (!fs::exists(fs::path(root) / top)) continue;
    for (const auto& e : fs::recursive_directory_iterator(fs::path(root) / top)) {
      const auto ext = e.path().extension().string();
      if (!e.is_regular_file() || (ext != ".cpp" && ext != ".hpp" && ext != ".h")) continue;
      const std::string rel = fs::relative(e.path(), root).string();
      std::ifstream in(e.path());
      int n = 0;
      for (std::string line; std::getline(in, line);) {
        ++n;
        std::smatch m;
        if (std::regex_search(line, m, inc)) out.push_back({rel, n, m[2], m[1] == "<"});
      }
    }
  }
  return out;
}

class IncludeRule : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = qs::test_support::source_dir();
    table_ = read_table(root_ + "/docs/architecture.md");
    ASSERT_GE(table_.size(), 10u)
        << "no include-rule table in docs/architecture.md (markers missing?)";
    includes_ = includes_of_tree(root_);
    ASSERT_GT(includes_.size(), 500u);
  }
  // The violations of `includes_` under the rule, one line each.
  std::vector<std::string> violations() const {
    std::vector<std::string> bad;
    for (const auto& i : includes_) {
      if (free_path(i.file)) continue;
      const std::string from = module_of(table_, i.file);
      if (from.empty()) {
        bad.push_back(i.file + ": in no module of the include-rule table");
        continue;
      }
      if (i.angled) {
        for (const auto& w : kWrapped)
          if (i.target.rfind(w.prefix, 0) == 0 && from != w.module)
            bad.push_back(i.file + ":" + std::to_string(i.line) + ": <" + i.target + "> is for " +
                          w.module + " only");
        continue;
      }
      const std::string to = kIdlHeaders.count(i.target) ? "idl" : module_of(table_, i.target);
      if (to.empty()) {
        if (!fs::exists(fs::path(root_) / i.target) &&
            !fs::exists(fs::path(root_) / fs::path(i.file).parent_path() / i.target))
          bad.push_back(i.file + ":" + std::to_string(i.line) + ": \"" + i.target +
                        "\" is no file of the tree");
        else if (!free_path(i.target))
          bad.push_back(i.file + ":" + std::to_string(i.line) + ": \"" + i.target +
                        "\" is in no module");
        continue;
      }
      if (to == from || table_.at(from).count(to)) continue;
      bad.push_back(i.file + ":" + std::to_string(i.line) + ": " + from + " may not include " + to +
                    " (\"" + i.target + "\")");
    }
    return bad;
  }
  std::string root_;
  Table table_;
  std::vector<Include> includes_;
};

TEST_F(IncludeRule, EveryIncludeOfTheTreeIsAnEdgeTheTableAllows) {
  const auto bad = violations();
  std::string text;
  for (const auto& b : bad) text += "  " + b + "\n";
  EXPECT_TRUE(bad.empty()) << bad.size() << " include(s) break the rule of docs/architecture.md:\n"
                           << text;
}

TEST_F(IncludeRule, EveryAllowedModuleIsAModuleOfTheTable) {
  for (const auto& [module, allowed] : table_) {
    EXPECT_TRUE(fs::is_directory(fs::path(root_) / module) || module == "sim/core")
        << module << " is no folder";
    for (const auto& a : allowed)
      EXPECT_TRUE(a == "idl" || table_.count(a)) << module << " names " << a;
  }
}

// The checker itself: a plain module including a DDS edge, an IDL header or Cyclone is
// caught; its own headers, an allowed edge and a test file are not.
TEST_F(IncludeRule, TheCheckerCatchesWhatItShould) {
  includes_ = {{"sim/physics/x.cpp", 1, "sim/physics/physics_world.hpp", false},
               {"sim/physics/x.cpp", 2, "common/model/robot_model.hpp", false},
               {"sim/physics/test/y.cpp", 3, "common/dds/dds.hpp", false},
               {"sim/physics/x.cpp", 4, "sim/bridge/sim_bridge.hpp", false},
               {"sim/physics/x.cpp", 5, "game.h", false},
               {"sim/physics/x.cpp", 6, "dds/dds.h", true},
               {"services/robot/strategy/z.cpp", 7, "services/monitor/recorder.hpp", false},
               {"nowhere/w.cpp", 8, "common/util/robot_id.hpp", false}};
  const auto bad = violations();
  ASSERT_EQ(bad.size(), 5u);
  EXPECT_NE(bad[0].find("sim/physics may not include sim/bridge"), std::string::npos) << bad[0];
  EXPECT_NE(bad[1].find("sim/physics may not include idl"), std::string::npos) << bad[1];
  EXPECT_NE(bad[2].find("<dds/dds.h> is for common/dds only"), std::string::npos) << bad[2];
  EXPECT_NE(bad[3].find("services/robot/strategy may not include services/monitor"),
            std::string::npos)
      << bad[3];
  EXPECT_NE(bad[4].find("in no module"), std::string::npos) << bad[4];
}

// The plain modules' libraries link no DDS: their test programs, which link the library and
// everything it needs, do not load Cyclone DDS.
TEST(LinkRule, PlainLibrariesLinkNoDds) {
  const std::string build = qs::test_support::binary_dir();
  for (const char* test :
       {"sim/physics/physics_ball_test", "sim/referee/referee_test", "sim/render/render_test",
        "sim/core/sim_core_test", "services/robot/strategy/strategy_test",
        "services/robot/vision/vision_test", "services/robot/locomotion/locomotion_test",
        "common/model/model_test"}) {
    const std::string path = build + "/" + test;
    if (!fs::exists(path)) {
      ADD_FAILURE() << path << " is not built";
      continue;
    }
    const auto r = qs::test_support::run({"/usr/bin/ldd", path}, std::chrono::seconds(30));
    ASSERT_EQ(r.exit_code, 0) << r.out;
    EXPECT_NE(r.out.find("libc.so"), std::string::npos) << r.out;  // ldd did list the libraries
    EXPECT_EQ(r.out.find("libddsc"), std::string::npos) << test << " links Cyclone DDS:\n" << r.out;
  }
  // and the check sees DDS where it is linked
  const auto dds = qs::test_support::run({"/usr/bin/ldd", build + "/common/common_test"},
                                         std::chrono::seconds(30));
  EXPECT_NE(dds.out.find("libddsc"), std::string::npos) << dds.out;
}

}  // namespace
