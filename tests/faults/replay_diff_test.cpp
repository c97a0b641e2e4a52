// One seed, one game: two recorded 1 v 1 lockstep matches of the same seed (launcher,
// simulator, two robot processes and the monitor) compare identical with replay --diff,
// and their hash trails (replay --trail --digest) are equal and equal to the digest the
// simulator printed; a third match with another seed parts at a tick --diff names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <string>

#include "common/testing/test_domain.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;

namespace {

std::string db_path(const std::string& name) {
  return "/tmp/qs-itest-" + std::to_string(getpid()) + "-" + name + ".db";
}

// The 18 characters "0x...." after `marker` in `text`, or "".
std::string hex_after(const std::string& text, const std::string& marker) {
  const size_t at = text.find(marker);
  if (at == std::string::npos || at + marker.size() + 18 > text.size()) return "";
  return text.substr(at + marker.size(), 18);
}

struct Played {
  std::string db;
  std::string sim_digest;  // the simulator's, from the launcher's summary
  std::string log_digest;  // replay --trail --digest of the recording
};

// A 3 s 1 v 1 lockstep match of the default match file (learning red against fixed blue,
// two halves) with `seed`, recorded; no learned weights loaded or saved.
Played play(const std::string& name, uint64_t seed) {
  Played r;
  r.db = db_path(name);
  const SummaryFile summary;
  ChildProcess launch(
      name, summary.with(
                {bin("quadsoccer-launch"), "--config", "deploy/matches/default.yaml", "--red", "1",
                 "--blue", "1", "--duration", "3", "--seed", std::to_string(seed), "--domain",
                 std::to_string(test_support::test_domain()), "--log", r.db, "--weights-dir", ""}));
  const int rc = launch.wait(90s);
  const std::string out = launch.output();
  EXPECT_EQ(rc, 0) << out;
  r.sim_digest = summary.read().value("hash_trail_digest", "");
  EXPECT_FALSE(r.sim_digest.empty()) << out;
  ChildProcess trail(name + "-trail", {bin("quadsoccer-replay"), "--trail", "--digest", r.db});
  EXPECT_EQ(trail.wait(30s), 0) << trail.output();
  r.log_digest = hex_after(trail.output(), "hash trail digest ");
  return r;
}

}  // namespace

TEST(ReplayDiff, OneSeedRecordsOneGameAndAnotherSeedPartsAtANamedTick) {
  const Played a = play("diff-a", 5);
  const Played b = play("diff-b", 5);
  ASSERT_FALSE(a.log_digest.empty());
  // the recordings hold the whole trail the simulator walked
  EXPECT_EQ(a.log_digest, a.sim_digest);
  EXPECT_EQ(b.log_digest, b.sim_digest);
  EXPECT_EQ(a.log_digest, b.log_digest);

  ChildProcess same("diff-same", {bin("quadsoccer-replay"), "--diff", a.db, b.db});
  const int same_rc = same.wait(60s);
  EXPECT_EQ(same_rc, 0) << same.output()
                        << (same_rc == 3
                                ? "(exit 3: no difference, but a recording lacks samples the other "
                                  "holds: the monitor lost them)"
                                : "");
  EXPECT_EQ(same.output().rfind("identical: compared ", 0), 0u) << same.output();

  const Played c = play("diff-c", 6);
  EXPECT_NE(c.log_digest, a.log_digest);
  ChildProcess other("diff-other", {bin("quadsoccer-replay"), "--diff", a.db, c.db, "--json"});
  EXPECT_EQ(other.wait(60s), 1) << other.output();
  const std::string json = other.output();
  EXPECT_EQ(json.rfind("{\"result\":\"different\",\"exit_code\":1,", 0), 0u) << json;
  EXPECT_EQ(json.find("\"first_difference\":null"), std::string::npos) << json;
  EXPECT_NE(json.find("\"kind\":\"hash\""), std::string::npos) << json;
  ChildProcess text("diff-text", {bin("quadsoccer-replay"), "--diff", a.db, c.db});
  EXPECT_EQ(text.wait(60s), 1);
  EXPECT_EQ(text.output().rfind("different: first difference at tick ", 0), 0u) << text.output();
  std::cout << text.output();
  for (const auto& db : {a.db, b.db, c.db}) unlink(db.c_str());
}
