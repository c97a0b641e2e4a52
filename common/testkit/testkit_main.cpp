// main() for tests built on the test kit (link quadsoccer::testkit_main instead of
// GTest::gtest_main): before GoogleTest starts, the process moves into a network namespace
// of its own that holds only loopback, brought up, so that the DDS traffic of the matches
// it starts stays inside it. Already inside one (QS_IN_NETNS=1, as `./quadsoccer test`
// sets), or without the right to make one (neither root nor unprivileged user
// namespaces), it says so in one line and runs where it is.
#include <gtest/gtest.h>
#include <net/if.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <string>

namespace {

bool loopback_up() {
  const int fd = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  bool ok = ioctl(fd, SIOCGIFFLAGS, &ifr) == 0;
  ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_RUNNING);
  ok = ok && ioctl(fd, SIOCSIFFLAGS, &ifr) == 0;
  close(fd);
  return ok;
}

// An unprivileged user: a user namespace first, mapping it to root inside.
bool enter_as_user() {
  const uid_t uid = getuid();
  const gid_t gid = getgid();
  if (unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) return false;
  std::ofstream("/proc/self/setgroups") << "deny";
  std::ofstream("/proc/self/uid_map") << "0 " << uid << " 1";
  std::ofstream("/proc/self/gid_map") << "0 " << gid << " 1";
  return true;
}

void enter_loopback_namespace() {
  const char* in = std::getenv("QS_IN_NETNS");
  if (in && std::string(in) == "1") return;
  if (unshare(CLONE_NEWNET) != 0 && !enter_as_user()) {
    std::fprintf(stderr, "testkit: no network namespace of its own (%s): running on the host's\n",
                 std::strerror(errno));
    return;
  }
  if (!loopback_up()) {
    std::fprintf(stderr, "testkit: loopback could not be brought up: %s\n", std::strerror(errno));
    std::exit(1);
  }
  setenv("QS_IN_NETNS", "1", 1);
}

}  // namespace

int main(int argc, char** argv) {
  enter_loopback_namespace();
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
