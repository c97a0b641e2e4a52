// `cmake --install` of the runtime component into a fresh prefix: the programs, their data
// and docs are there, and a short match plays from the installed files alone, started in an
// empty working folder (nothing of the source or build tree is reachable from there); without
// the installed data it names the file it lacks; QUADSOCCER_DATA_DIR moves the data. Writes
// only under /tmp; matches on the test's DDS domain. About 10 s.
#include "tests/install/installed.hpp"

namespace {

using namespace qs::test_support;

TEST_F(Installed, InstallProgramsRunFromTheInstalledFilesAlone) {
  const RunResult inst = run({QS_CMAKE, "--install", binary_dir(), "--prefix",
                              prefix_.path().string(), "--component", "runtime"},
                             120s);
  ASSERT_EQ(inst.exit_code, 0) << inst.out;
  const fs::path p = prefix_.path();
  for (const char* f :
       {"bin/quadsoccer", "bin/quadsoccer-launch", "bin/quadsoccer-sim", "bin/quadsoccer-robot",
        "bin/quadsoccer-monitor", "bin/quadsoccer-replay", "bin/quadsoccer-view",
        "bin/quadsoccer-vision", "bin/match_bench", "share/quadsoccer/deploy/matches/default.yaml",
        "share/quadsoccer/deploy/rules/red.yaml", "share/quadsoccer/tools/experiment/experiment.py",
        "share/quadsoccer/scripts/secure_init.sh", "share/doc/quadsoccer/LICENSE"})
    EXPECT_TRUE(fs::exists(p / f)) << f << " was not installed";

  ChildOptions in_cwd;
  in_cwd.workdir = cwd_.path().string();
  const RunResult data = run({(p / "bin/quadsoccer").string(), "data"}, 10s, in_cwd);
  EXPECT_EQ(data.exit_code, 0) << data.out;
  EXPECT_EQ(data.out, fs::canonical(p / "share/quadsoccer").string() + "\n");

  const std::string log = out_.file("installed.db");
  expect_played(play_installed(p / "bin/quadsoccer", cwd_.path(), 3, log), log);

  // without the installed data the same command has nothing to read: it names the file
  fs::rename(p / "share/quadsoccer", p / "share/elsewhere");
  const SummaryRun none = play_installed(p / "bin/quadsoccer", cwd_.path(), 3, out_.file("x.db"));
  EXPECT_EQ(none.result.exit_code, 2) << none.result.out;
  EXPECT_NE(none.result.out.find("deploy/matches/default.yaml: cannot be read"), std::string::npos)
      << none.result.out;
  // ... and QUADSOCCER_DATA_DIR points the programs at data anywhere
  setenv("QUADSOCCER_DATA_DIR", (p / "share/elsewhere").c_str(), 1);
  const std::string log2 = out_.file("env.db");
  expect_played(play_installed(p / "bin/quadsoccer", cwd_.path(), 1, log2), log2);
}

}  // namespace
