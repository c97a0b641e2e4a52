// DDS Security as the match uses it: the files of scripts/secure_init.sh (./quadsoccer secure
// init), loaded by real participants under Cyclone's authentication, access-control and
// crypto plugins. Each refusal is counted over repeated attempts, next to a control that the
// same participant may do what its permissions grant. The match tests play a short 2 v 1
// lockstep match with and without --secure (same seed) while an unauthenticated participant
// listens to every topic and, in the secure match, injects far-future samples.
#include "common/dds/security.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <regex>
#include <thread>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/robot_id.hpp"
#include "tests/integration/harness.hpp"

using namespace qs;
using namespace qs::itest;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

constexpr int kAttempts = 30;

// Runs secure init into `dir` with `extra` flags.
void secure_init(const std::string& dir, const std::vector<std::string>& extra) {
  std::vector<std::string> argv = {source_path("scripts/secure_init.sh"), dir};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = test_support::run(argv, 120s);
  ASSERT_EQ(r.exit_code, 0) << r.out;
}

// The files of a 2 v 1 match, made once by the fixture test security_files and only read
// here; what a test changes it changes in a copy of its own.
class Security : public ::testing::Test {
 protected:
  static std::string good() { return QS_SECURE_TEST_DIR; }
  std::string dir(const std::string& name) const { return dirs_.file(name); }
  std::string copy_of_good(const std::string& name) const {
    fs::copy(good(), dir(name), fs::copy_options::recursive);
    return dir(name);
  }
  static dds::DomainConfig config(const std::string& secure_dir) {
    dds::DomainConfig c;
    c.domain_id = test_support::test_domain();
    c.secure_dir = secure_dir;
    return c;
  }

 private:
  test_support::TempDir dirs_;
};

// How many of kAttempts calls of `attempt` DDS Security refused (NOT_ALLOWED_BY_SECURITY, or
// any failure to create a participant when `any_error`); other failures fail the test.
int refusals(const std::function<void()>& attempt, bool any_error = false) {
  int refused = 0;
  for (int i = 0; i < kAttempts; ++i) {
    try {
      attempt();
    } catch (const dds::Error& e) {
      if (e.code() == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY || any_error)
        ++refused;
      else
        ADD_FAILURE() << e.what();
    }
  }
  return refused;
}

template <class T>
void read_in(const dds::Participant& p, const char* topic, const std::string& partition) {
  dds::Topic<T> t(p, topic);
  dds::Subscriber sub(p, {partition});
  dds::Reader<T> r(sub, t, dds::Qos::sensor_stream(2, true));
}

template <class T>
void write_in(const dds::Participant& p, const char* topic, const std::string& partition) {
  dds::Topic<T> t(p, topic);
  dds::Publisher pub(p, {partition});
  dds::Writer<T> w(pub, t, dds::Qos::command(16));
}

void join(const dds::DomainConfig& c, const std::string& name) { dds::Participant p(c, name); }

TEST_F(Security, ARobotReadingAnotherRobotsPartitionIsRefusedEveryTime) {
  dds::Participant red1(config(good()), "robot/red/1");
  const int refused =
      refusals([&] { read_in<qs_msg_CameraFrame>(red1, topics::kCameraFrame, "robot/blue/1"); });
  const int refused_sensors =
      refusals([&] { read_in<qs_msg_BodySensors>(red1, topics::kBodySensors, "robot/blue/1"); });
  const int refused_all =
      refusals([&] { read_in<qs_msg_JointCommand>(red1, topics::kJointCommand, "*"); });
  // control: its own camera, granted
  const int own =
      refusals([&] { read_in<qs_msg_CameraFrame>(red1, topics::kCameraFrame, "robot/red/1"); });
  EXPECT_EQ(refused, kAttempts);
  EXPECT_EQ(refused_sensors, kAttempts);
  EXPECT_EQ(refused_all, kAttempts);
  EXPECT_EQ(own, 0);
  std::cout << "robot/red/1 reading robot/blue/1's camera: refused " << refused << " of "
            << kAttempts << ", its sensors " << refused_sensors << ", every partition "
            << refused_all << "; its own camera: refused " << own << "\n";
}

TEST_F(Security, ARobotWritingIntoAnotherRobotsPartitionIsRefusedEveryTime) {
  dds::Participant red1(config(good()), "robot/red/1");
  const int refused =
      refusals([&] { write_in<qs_msg_JointCommand>(red1, topics::kJointCommand, "robot/blue/1"); });
  // a robot may not write what only the simulator writes, even in its own partition
  const int camera =
      refusals([&] { write_in<qs_msg_CameraFrame>(red1, topics::kCameraFrame, "robot/red/1"); });
  const int own =
      refusals([&] { write_in<qs_msg_JointCommand>(red1, topics::kJointCommand, "robot/red/1"); });
  EXPECT_EQ(refused, kAttempts);
  EXPECT_EQ(camera, kAttempts);
  EXPECT_EQ(own, 0);
  std::cout << "robot/red/1 writing commands into robot/blue/1: refused " << refused << " of "
            << kAttempts << "; camera frames into its own: " << camera
            << "; commands into its own: " << own << "\n";
}

TEST_F(Security, PermissionsSignedByAnotherCaAreRefused) {
  secure_init(dir("other"), {"--participants", "robot/red/1"});  // CAs of its own
  const std::string mixed = copy_of_good("mixed");
  fs::copy_file(dir("other") + "/robot_red_1/permissions.p7s",
                mixed + "/robot_red_1/permissions.p7s", fs::copy_options::overwrite_existing);
  const int refused = refusals([&] { join(config(mixed), "robot/red/1"); }, true);
  const int control = refusals([&] { join(config(mixed), "robot/red/2"); }, true);
  EXPECT_EQ(refused, kAttempts);
  EXPECT_EQ(control, 0);
  std::cout << "permissions signed by another CA: refused " << refused << " of " << kAttempts
            << " joins; the untouched identity next to it: refused " << control << "\n";
}

TEST_F(Security, AnExpiredCertificateIsRefused) {
  const std::string expired = copy_of_good("expired");
  secure_init(expired, {"--participants", "robot/red/1", "--not-before", "20200101000000Z",
                        "--not-after", "20200102000000Z"});
  const int refused = refusals([&] { join(config(expired), "robot/red/1"); }, true);
  const int control = refusals([&] { join(config(expired), "robot/red/2"); }, true);
  EXPECT_EQ(refused, kAttempts);
  EXPECT_EQ(control, 0);
  std::cout << "a certificate expired in 2020: refused " << refused << " of " << kAttempts
            << " joins; a valid one of the same CA: refused " << control << "\n";
}

TEST_F(Security, AMissingIdentityOrFolderIsOneLineAndExitTwo) {
  const auto no_dir =
      test_support::run({bin("quadsoccer-robot"), "--team", "red", "--number", "1", "--domain",
                         std::to_string(test_support::test_domain()), "--secure", dir("nowhere")},
                        20s);
  EXPECT_EQ(no_dir.exit_code, 2) << no_dir.out;
  EXPECT_NE(no_dir.out.find("no such folder"), std::string::npos) << no_dir.out;
  // the 2 v 1 folder has no blue/2
  const auto no_identity =
      test_support::run({bin("quadsoccer-robot"), "--team", "blue", "--number", "2", "--domain",
                         std::to_string(test_support::test_domain()), "--secure", good()},
                        20s);
  EXPECT_EQ(no_identity.exit_code, 2) << no_identity.out;
  EXPECT_NE(no_identity.out.find("no identity 'robot/blue/2'"), std::string::npos)
      << no_identity.out;
}

}  // namespace
