#include <gtest/gtest.h>

#include <cstring>
#include <thread>

#include "common/dds/convert.hpp"
#include "common/dds/types.hpp"
#include "common/testing/test_domain.hpp"
#include "common/util/robot_id.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {
dds::DomainConfig cfg() {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  return c;
}

qs_msg_JointCommand command_for(RobotKey key, uint32_t tick) {
  qs_msg_JointCommand c;
  std::memset(&c, 0, sizeof c);
  c.robot = dds::to_msg(key);
  c.tick = tick;
  return c;
}
}  // namespace

TEST(DdsLayer, LoopbackConfigNeverUsesMulticastOrOtherInterfaces) {
  const std::string xml = dds::loopback_config_xml(cfg());
  EXPECT_NE(xml.find("<NetworkInterface name=\"lo\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<AllowMulticast>false</AllowMulticast>"), std::string::npos);
  EXPECT_NE(xml.find("<Peer address=\"127.0.0.1\"/>"), std::string::npos);
  EXPECT_NE(xml.find("<MaxAutoParticipantIndex>48</MaxAutoParticipantIndex>"), std::string::npos);
}

TEST(DdsLayer, BadDomainIdIsRefusedWithItsValue) {
  dds::DomainConfig c;
  c.domain_id = 999;
  try {
    dds::Participant p(c, "x");
    FAIL() << "accepted domain 999";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("999"), std::string::npos);
  }
}

TEST(DdsLayer, ErrorsCarryCycloneText) {
  try {
    dds::check(DDS_RETCODE_BAD_PARAMETER, "dds_frobnicate");
    FAIL();
  } catch (const dds::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              std::string("dds_frobnicate: ") + dds_strretcode(DDS_RETCODE_BAD_PARAMETER));
  }
}

TEST(DdsLayer, PartitionsSeparateRobots) {
  dds::Participant p(cfg(), "test/partitions");
  dds::Topic<qs_msg_JointCommand> topic(p, topics::kJointCommand);
  const RobotKey red2{Team::kRed, 2}, blue1{Team::kBlue, 1};
  dds::Publisher pub_red(p, {red2.partition()});
  dds::Subscriber sub_red(p, {red2.partition()});
  dds::Subscriber sub_blue(p, {blue1.partition()});
  dds::Writer<qs_msg_JointCommand> w(pub_red, topic, dds::Qos::command());
  dds::Reader<qs_msg_JointCommand> r_red(sub_red, topic, dds::Qos::command());
  dds::Reader<qs_msg_JointCommand> r_blue(sub_blue, topic, dds::Qos::command());
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(w.matched_readers(), 1u);
  EXPECT_EQ(r_blue.matched_writers(), 0u);
  w.write(command_for(red2, 7));
  size_t got = 0;
  for (int i = 0; i < 200 && got == 0; ++i) {
    got += r_red.take_each([&](const qs_msg_JointCommand& c, const dds_sample_info_t&) {
      EXPECT_EQ(c.tick, 7u);
      EXPECT_EQ(dds::from_msg(c.robot), red2);
    });
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(got, 1u);
  EXPECT_EQ(r_blue.take_each([](auto&, auto&) {}), 0u);
}

TEST(DdsLayer, StateReachesLateJoiner) {
  dds::Participant p(cfg(), "test/state");
  dds::Topic<qs_msg_GameState> topic(p, topics::kGameState);
  dds::Publisher pub(p, {topics::kGamePartition});
  dds::Writer<qs_msg_GameState> w(pub, topic, dds::Qos::state());
  qs_msg_GameState s;
  std::memset(&s, 0, sizeof s);
  s.score_red = 3;
  s.tick = 1;
  w.write(s);
  s.tick = 2;
  w.write(s);
  // the reader is created after both writes: it gets the latest one only (depth 1)
  dds::Participant late(cfg(), "test/state-late");
  dds::Topic<qs_msg_GameState> topic2(late, topics::kGameState);
  dds::Subscriber sub(late, {topics::kGamePartition});
  dds::Reader<qs_msg_GameState> r(sub, topic2, dds::Qos::state());
  std::vector<uint32_t> ticks;
  for (int i = 0; i < 300 && ticks.empty(); ++i) {
    r.take_each(
        [&](const qs_msg_GameState& g, const dds_sample_info_t&) { ticks.push_back(g.tick); });
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_EQ(ticks.size(), 1u);
  EXPECT_EQ(ticks[0], 2u);
}

TEST(DdsLayer, GuardConditionWakesWaitset) {
  dds::Participant p(cfg(), "test/waitset");
  dds::GuardCondition g(p);
  dds::WaitSet ws(p);
  ws.attach(g, 42);
  EXPECT_TRUE(ws.wait(10ms).empty());
  std::thread t([&] {
    std::this_thread::sleep_for(50ms);
    g.trigger();
  });
  const auto fired = ws.wait(5s);
  t.join();
  ASSERT_EQ(fired.size(), 1u);
  EXPECT_EQ(fired[0], 42);
}

TEST(DdsLayer, ParticipantCarriesEntityName) {
  dds::Participant p(cfg(), "robot/red/2");
  dds_qos_t* q = dds_create_qos();
  ASSERT_GE(dds_get_qos(p.handle(), q), 0);
  char* name = nullptr;
  ASSERT_TRUE(dds_qget_entity_name(q, &name));
  EXPECT_STREQ(name, "robot/red/2");
  dds_free(name);
  dds_delete_qos(q);
}

TEST(RobotId, ParsesAndRejects) {
  EXPECT_EQ(make_robot_key("blue", 3).partition(), "robot/blue/3");
  EXPECT_THROW(make_robot_key("green", 1), std::invalid_argument);
  EXPECT_THROW(make_robot_key("red", 0), std::invalid_argument);
  EXPECT_THROW(make_robot_key("red", 12), std::invalid_argument);
  RobotKey k;
  EXPECT_TRUE(parse_robot_partition("robot/red/11", k));
  EXPECT_EQ(k, (RobotKey{Team::kRed, 11}));
  EXPECT_FALSE(parse_robot_partition("robot/red/x", k));
  EXPECT_FALSE(parse_robot_partition("game", k));
}
