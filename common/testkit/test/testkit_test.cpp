// The test kit's DDS probes: a sample published on a topic in a partition reaches a probe
// of the same topic and partition, and not one of another partition.
#include "common/testkit/testkit.hpp"

#include <gtest/gtest.h>

#include <cstring>

using namespace qs;
using namespace std::chrono_literals;

namespace {

qs_msg_RobotStatus status_of(int number, uint32_t tick) {
  qs_msg_RobotStatus s;
  std::memset(&s, 0, sizeof s);
  s.robot.team = qs_msg_TEAM_RED;
  s.robot.number = static_cast<uint8_t>(number);
  s.tick = tick;
  return s;
}

TEST(TestKit, ProbesPublishAndReadAnyTopicInAnyPartition) {
  const testkit::Bus writer_bus(testkit::test_domain(), "writer"), reader_bus;
  testkit::TopicProbe<qs_msg_RobotStatus> out(writer_bus, topics::kRobotStatus, "robot/red/9",
                                              dds::Qos::state());
  testkit::TopicProbe<qs_msg_RobotStatus> in(reader_bus, topics::kRobotStatus, "robot/red/9",
                                             dds::Qos::state());
  testkit::TopicProbe<qs_msg_RobotStatus> other(reader_bus, topics::kRobotStatus, "robot/red/8",
                                                dds::Qos::state());
  ASSERT_TRUE(in.wait_for_peers(10s));
  out.publish(status_of(9, 42));
  EXPECT_TRUE(in.wait_for([](const qs_msg_RobotStatus& s) { return s.tick == 42; }, 10s));
  size_t foreign = 0;
  other.take_each([&](const qs_msg_RobotStatus&) { ++foreign; });
  EXPECT_EQ(foreign, 0u) << "a sample of robot/red/9 reached a probe of robot/red/8";
}

}  // namespace
