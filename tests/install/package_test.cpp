// The Debian package (cpack -G DEB, as ./quadsoccer package makes it) unpacked into a clean
// root with dpkg-deb -x: its fields (name, version, maintainer, Depends derived from the
// programs' libraries) and a 1 v 1 match of 5 s from the unpacked files alone, with the
// system's libraries. Writes only under /tmp. Label long: packing takes most of a minute.
#include "tests/install/installed.hpp"

namespace {

using namespace qs::test_support;

// The first line of `dpkg-deb -f DEB FIELD`.
std::string deb_field(const std::string& deb, const std::string& field) {
  const RunResult r = run({"/usr/bin/dpkg-deb", "-f", deb, field}, 20s);
  return r.exit_code == 0 ? r.out : "";
}

TEST_F(Installed, PackageInstallsIntoACleanRootAndPlays) {
  ChildOptions in_build;
  in_build.workdir = binary_dir();
  const RunResult pack = run({QS_CPACK, "-G", "DEB", "-B", prefix_.file("cpack"), "-D",
                              "CPACK_OUTPUT_FILE_PREFIX=" + out_.path().string()},
                             300s, in_build);
  ASSERT_EQ(pack.exit_code, 0) << pack.out;
  std::string deb;
  for (const auto& e : fs::directory_iterator(out_.path()))
    if (e.path().extension() == ".deb") deb = e.path().string();
  ASSERT_FALSE(deb.empty()) << pack.out;

  EXPECT_EQ(deb_field(deb, "Package"), "quadsoccer\n");
  EXPECT_EQ(deb_field(deb, "Version"), std::string(QS_VERSION) + "\n");
  EXPECT_NE(deb_field(deb, "Maintainer"), "");
  const std::string depends = deb_field(deb, "Depends");
  for (const char* lib : {"libddsc0debian", "libode8", "libopencv-core", "libsqlite3-0", "libzstd1",
                          "libyaml-cpp", "python3-yaml"})
    EXPECT_NE(depends.find(lib), std::string::npos) << "Depends lacks " << lib << ": " << depends;

  const fs::path root = prefix_.path() / "root";
  const RunResult x = run({"/usr/bin/dpkg-deb", "-x", deb, root.string()}, 60s);
  ASSERT_EQ(x.exit_code, 0) << x.out;
  EXPECT_TRUE(fs::exists(root / "usr/share/doc/quadsoccer/copyright"));
  const std::string log = out_.file("package.db");
  expect_played(play_installed(root / "usr/bin/quadsoccer", cwd_.path(), 5, log), log);
}

}  // namespace
