// The repository stands alone: no file refers to notes, specifications or paths that a clone
// does not have (a sibling folder, internal notes, work tickets), the reference paper is cited
// in full, every docs/NAME.md a file names exists and the licence is there. Reads every text
// file of the source tree (build folders, node_modules, .git and logs/ left out; about 600
// files, well under a second).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "common/testing/test_domain.hpp"

namespace fs = std::filesystem;

namespace {

// What a file of the project may not say: names of notes and paths outside the repository,
// and the vocabulary of the work that produced it (tickets and the like).
const std::vector<std::regex>& forbidden() {
  static const std::vector<std::regex> r = {
      std::regex(R"(\bSPEC\b)"),
      std::regex(R"(\b[A-Z]+-NOTES\b)"),
      std::regex(R"(\.\./shared\b|/work/|\bshared/(tools|SPEC))"),
      std::regex(R"(\bissues?\b)", std::regex::icase),
      std::regex(R"(\bsessions?\b)", std::regex::icase),
  };
  return r;
}

bool has_forbidden(const std::string& line) {
  for (const auto& re : forbidden())
    if (std::regex_search(line, re)) return true;
  return false;
}

bool skipped_dir(const fs::path& p, const fs::path& root) {
  const std::string name = p.filename().string();
  if (name == ".git" || name == "node_modules" || name == "__pycache__") return true;
  return p.parent_path() == root && (name.rfind("build", 0) == 0 || name == "logs");
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Every text file of the tree: (path relative to root, text).
std::vector<std::pair<std::string, std::string>> text_files(const fs::path& root) {
  std::vector<std::pair<std::string, std::string>> out;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    if (it->is_directory() && skipped_dir(it->path(), root)) {
      it.disable_recursion_pending();
      continue;
    }
    // the licence's standard text, this file (it spells the forms out), a worktree's .git file
    const fs::path rel = fs::relative(it->path(), root);
    if (!it->is_regular_file() || rel == "LICENSE" ||
        rel == "tests/architecture/standalone_test.cpp" || rel == ".git")
      continue;
    if (it->file_size() > (2u << 20)) continue;
    std::string text = read(it->path());
    if (text.find('\0') != std::string::npos) continue;  // binary: images, recordings
    out.emplace_back(rel.string(), std::move(text));
  }
  return out;
}

std::vector<std::string> offending_lines(const std::string& file, const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n)
    if (has_forbidden(line)) out.push_back(file + ":" + std::to_string(n) + ": " + line);
  return out;
}

const fs::path& root() {
  static const fs::path r = qs::test_support::source_dir();
  return r;
}

TEST(StandaloneTree, TheCheckRecognisesEveryForbiddenForm) {
  for (const char* bad :
       {"see SPEC 2.5", "(DDS-NOTES measured)", "ODE-NOTES: falls", "points to ../shared/x.md",
        "read /work/notes", "shared/tools/fresh-machine", "One match (issue 10)",
        "the Issue's list", "this session's code", "Sessions 1-3"})
    EXPECT_TRUE(has_forbidden(bad)) << bad;
  for (const char* good :
       {"the paper's strategy (docs/paper.md)", "start_new_session=True", "specification",
        "/usr/share/quadsoccer", "std::shared_ptr", "CameraFrameSpec"})
    EXPECT_FALSE(has_forbidden(good)) << good;
}

TEST(StandaloneTree, NoFileRefersToNotesOrPathsOutsideTheRepository) {
  const auto files = text_files(root());
  ASSERT_GT(files.size(), 300u) << "the source tree was not found at " << root();
  std::vector<std::string> found;
  for (const auto& [file, text] : files)
    for (auto& l : offending_lines(file, text)) found.push_back(std::move(l));
  std::string list;
  for (const auto& l : found) list += "\n  " + l;
  EXPECT_TRUE(found.empty()) << found.size() << " lines name what a clone does not have "
                             << "(describe it in the project's own words instead):" << list;
}

TEST(StandaloneTree, EveryNamedDocsPageExists) {
  const std::regex page(R"(docs/([A-Za-z0-9_-]+)\.md)");
  std::vector<std::string> missing;
  for (const auto& [file, text] : text_files(root()))
    for (std::sregex_iterator m(text.begin(), text.end(), page), end; m != end; ++m)
      if (!fs::exists(root() / "docs" / ((*m)[1].str() + ".md")))
        missing.push_back(file + ": " + m->str());
  std::string list;
  for (const auto& l : missing) list += "\n  " + l;
  EXPECT_TRUE(missing.empty()) << "pages named but missing:" << list;
}

TEST(StandaloneTree, ThePaperIsCitedInFullAndTheLicenceIsThere) {
  const std::string paper = read(root() / "docs" / "paper.md");
  for (const char* part :
       {"Hugel", "Bonnin", "Bouramoué", "Blazevic",
        "Integration of vision and walking skills together with high-level strategies for "
        "quadruped robots to play soccer",
        "RoboCup-98"})
    EXPECT_NE(paper.find(part), std::string::npos) << "docs/paper.md lacks: " << part;
  const std::string licence = read(root() / "LICENSE");
  EXPECT_NE(licence.find("Apache License"), std::string::npos);
  EXPECT_NE(licence.find("Version 2.0, January 2004"), std::string::npos);
  EXPECT_NE(licence.find("END OF TERMS AND CONDITIONS"), std::string::npos) << "not the full text";
}

}  // namespace
