#include "common/dds/raw.hpp"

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

// Takes from `reader` until `n` samples arrived or 5 s passed.
std::vector<dds::RawSample> take_n(dds::RawReader& reader, size_t n) {
  std::vector<dds::RawSample> got;
  for (int i = 0; i < 500 && got.size() < n; ++i) {
    reader.take([&](dds::RawSample&& s) { got.push_back(std::move(s)); });
    if (got.size() < n) std::this_thread::sleep_for(10ms);
  }
  return got;
}

template <class T>
std::vector<T> take_typed(const dds::Reader<T>& reader, size_t n) {
  std::vector<T> got;
  for (int i = 0; i < 500 && got.size() < n; ++i) {
    reader.take_each([&](const T& s, const dds_sample_info_t&) { got.push_back(s); });
    if (got.size() < n) std::this_thread::sleep_for(10ms);
  }
  return got;
}

qs_msg_JointCommand command(RobotKey key, uint32_t tick) {
  qs_msg_JointCommand c;
  std::memset(&c, 0, sizeof c);
  c.robot = dds::to_msg(key);
  c.tick = tick;
  for (int j = 0; j < 12; ++j)
    c.leg_target[j] = 0.1f * static_cast<float>(j) + static_cast<float>(tick);
  c.head_pan = 0.25f;
  return c;
}

// One process-local setup: a writing participant and a recording one, as in the monitor.
struct Pair {
  dds::Participant writer_side{cfg(), "test/writer"};
  dds::Participant raw_side{cfg(), "test/raw"};
  dds::Topic<qs_msg_JointCommand> topic_w{writer_side, topics::kJointCommand};
  dds::RawTopic topic_r{raw_side, topics::kJointCommand, &qs_msg_JointCommand_desc};
  dds::Subscriber all{raw_side, {"*"}};
  dds::WriterDirectory directory{raw_side};
};

}  // namespace

TEST(RawTopic, CarriesItsTypeName) {
  dds::Participant p(cfg(), "test/raw-topic");
  dds::RawTopic t(p, topics::kCameraFrame, &qs_msg_CameraFrame_desc);
  EXPECT_EQ(t.name(), "qs_camera_frame");
  EXPECT_EQ(t.type_name(), "qs::msg::CameraFrame");
}

TEST(RawReader, TakesBytesWithTimestampPartitionAndParticipant) {
  Pair p;
  const RobotKey red2{Team::kRed, 2};
  dds::Publisher pub(p.writer_side, {red2.partition()});
  dds::Writer<qs_msg_JointCommand> w(pub, p.topic_w, dds::Qos::command());
  dds::RawReader r(p.all, p.topic_r, dds::Qos::command(), p.directory);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  const dds_time_t stamp = 1'700'000'000'123'456'789;
  const dds_time_t before = dds_time();
  w.write(command(red2, 7), stamp);
  const auto got = take_n(r, 1);
  ASSERT_EQ(got.size(), 1u);
  const dds::RawSample& s = got[0];
  EXPECT_EQ(s.source_time, stamp);
  EXPECT_GE(s.reception_time, before);
  EXPECT_LE(s.reception_time, dds_time());
  ASSERT_NE(s.writer, nullptr);
  EXPECT_TRUE(s.writer->known);
  EXPECT_EQ(s.writer->partitions, std::vector<std::string>{"robot/red/2"});
  EXPECT_EQ(s.writer->participant, "test/writer");
  // XCDR1 little endian: encapsulation 00 01 00 00, then the key (team enum, number)
  ASSERT_GE(s.cdr.size(), 12u);
  EXPECT_EQ(s.cdr[0], 0x00);
  EXPECT_EQ(s.cdr[1], 0x01);
  EXPECT_EQ(s.cdr[4], 0x00);  // TEAM_RED
  EXPECT_EQ(s.cdr[8], 0x02);  // number
  // tick (offset 8 in the payload after the 8-byte RobotId with padding)
  uint32_t tick = 0;
  std::memcpy(&tick, s.cdr.data() + 4 + 8, sizeof tick);
  EXPECT_EQ(tick, 7u);
}

TEST(RawReader, SeesEveryPartitionOfAWriterAndTheDefaultOne) {
  Pair p;
  dds::Publisher two(p.writer_side, {"game", "truth"});
  dds::Publisher none(p.writer_side, {});
  dds::Writer<qs_msg_JointCommand> w2(two, p.topic_w, dds::Qos::command());
  dds::Writer<qs_msg_JointCommand> w0(none, p.topic_w, dds::Qos::command());
  dds::RawReader r(p.all, p.topic_r, dds::Qos::command(), p.directory);
  ASSERT_TRUE(w2.wait_for_readers(1, 5s));
  ASSERT_TRUE(w0.wait_for_readers(1, 5s));
  w2.write(command({Team::kRed, 1}, 1));
  w0.write(command({Team::kRed, 1}, 2));
  const auto got = take_n(r, 2);
  ASSERT_EQ(got.size(), 2u);
  for (const auto& s : got) {
    uint32_t tick = 0;
    std::memcpy(&tick, s.cdr.data() + 12, sizeof tick);
    if (tick == 1)
      EXPECT_EQ(s.writer->partitions, (std::vector<std::string>{"game", "truth"}));
    else
      EXPECT_TRUE(s.writer->partitions.empty());
  }
}

TEST(RawReader, RemembersAWriterThatLeftBeforeItsSamplesWereTaken) {
  Pair p;
  dds::RawReader r(p.all, p.topic_r, dds::Qos::command(32), p.directory);
  {
    dds::Participant gone(cfg(), "robot/blue/3");
    dds::Topic<qs_msg_JointCommand> t(gone, topics::kJointCommand);
    dds::Publisher pub(gone, {"robot/blue/3"});
    dds::Writer<qs_msg_JointCommand> w(pub, t, dds::Qos::command());
    ASSERT_TRUE(w.wait_for_readers(1, 5s));
    ASSERT_TRUE(r.wait_for_writers(1, 5s));
    // what the monitor's waitset does on the match: the reader notes its new writer
    EXPECT_EQ(r.take([](dds::RawSample&&) {}), 0u);
    w.write(command({Team::kBlue, 3}, 9));
    std::this_thread::sleep_for(100ms);
  }
  const auto got = take_n(r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_TRUE(got[0].writer->known);
  EXPECT_EQ(got[0].writer->participant, "robot/blue/3");
  EXPECT_EQ(got[0].writer->partitions, std::vector<std::string>{"robot/blue/3"});
}

TEST(RawWriter, RepublishesRecordedBytesIdenticallyWithTheirTimestamp) {
  Pair p;
  const RobotKey blue1{Team::kBlue, 1};
  dds::Publisher pub(p.writer_side, {blue1.partition()});
  dds::Writer<qs_msg_JointCommand> w(pub, p.topic_w, dds::Qos::command());
  dds::RawReader r(p.all, p.topic_r, dds::Qos::command(), p.directory);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  w.write(command(blue1, 42), 1'000'000'000);
  auto recorded = take_n(r, 1);
  ASSERT_EQ(recorded.size(), 1u);

  // replay from a third participant into another partition, to a typed and a raw reader
  dds::Participant replay(cfg(), "replay");
  dds::RawTopic topic(replay, topics::kJointCommand, &qs_msg_JointCommand_desc);
  dds::Publisher replay_pub(replay, {"replayed"});
  dds::RawWriter rw(replay_pub, topic, dds::Qos::command());
  dds::Subscriber typed_sub(p.writer_side, {"replayed"});
  dds::Reader<qs_msg_JointCommand> typed(typed_sub, p.topic_w, dds::Qos::command());
  ASSERT_TRUE(rw.wait_for_readers(2, 5s));
  rw.write(recorded[0].cdr, recorded[0].source_time);

  const auto again = take_n(r, 1);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].cdr, recorded[0].cdr);
  EXPECT_EQ(again[0].source_time, 1'000'000'000);
  EXPECT_EQ(again[0].writer->participant, "replay");
  EXPECT_EQ(again[0].writer->partitions, std::vector<std::string>{"replayed"});
  const auto decoded = take_typed(typed, 1);
  ASSERT_EQ(decoded.size(), 1u);
  const qs_msg_JointCommand want = command(blue1, 42);
  EXPECT_EQ(dds::from_msg(decoded[0].robot), blue1);
  EXPECT_EQ(decoded[0].tick, want.tick);
  for (int j = 0; j < 12; ++j) EXPECT_EQ(decoded[0].leg_target[j], want.leg_target[j]);
  EXPECT_EQ(decoded[0].head_pan, want.head_pan);
}

TEST(RawWriter, RepublishesLargeAndVariableSizeSamples) {
  dds::Participant a(cfg(), "test/frames");
  dds::Topic<qs_msg_CameraFrame> typed_topic(a, topics::kCameraFrame);
  dds::RawTopic raw_topic(a, topics::kCameraFrame, &qs_msg_CameraFrame_desc);
  dds::Publisher pub(a, {"robot/red/1"});
  dds::Subscriber sub(a, {"*"});
  dds::WriterDirectory dir(a);
  dds::Writer<qs_msg_CameraFrame> w(pub, typed_topic, dds::Qos::command(4));
  dds::RawReader r(sub, raw_topic, dds::Qos::command(4), dir);
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  std::vector<uint8_t> pixels(176 * 144 * 2);
  for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<uint8_t>(i * 7);
  qs_msg_CameraFrame f;
  std::memset(&f, 0, sizeof f);
  f.robot = dds::to_msg(RobotKey{Team::kRed, 1});
  f.frame = 3;
  f.width = 176;
  f.height = 144;
  qs_borrow(f.data, pixels.data(), static_cast<uint32_t>(pixels.size()));
  w.write(f);
  auto got = take_n(r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_GT(got[0].cdr.size(), pixels.size());

  dds::Publisher pub2(a, {"robot/red/2"});
  dds::RawWriter rw(pub2, raw_topic, dds::Qos::command(4));
  ASSERT_TRUE(rw.wait_for_readers(1, 5s));
  rw.write(got[0].cdr);
  auto again = take_n(r, 1);
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].cdr, got[0].cdr);
  EXPECT_EQ(again[0].writer->partitions, std::vector<std::string>{"robot/red/2"});
}

TEST(RawWriter, RefusesCorruptBlobsAndSendsNothing) {
  Pair p;
  dds::RawReader r(p.all, p.topic_r, dds::Qos::command(), p.directory);
  dds::Publisher pub(p.raw_side, {"x"});
  dds::RawWriter rw(pub, p.topic_r, dds::Qos::command());
  ASSERT_TRUE(rw.wait_for_readers(1, 5s));
  // a valid sample to corrupt
  dds::Publisher wpub(p.writer_side, {"x"});
  dds::Writer<qs_msg_JointCommand> w(wpub, p.topic_w, dds::Qos::command());
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  w.write(command({Team::kRed, 1}, 5));
  const auto good = take_n(r, 1);
  ASSERT_EQ(good.size(), 1u);
  const std::vector<uint8_t> valid = good[0].cdr;

  EXPECT_THROW(rw.write(std::vector<uint8_t>{}), dds::Error);
  EXPECT_THROW(rw.write(std::vector<uint8_t>{0x00, 0x01}), dds::Error);
  std::vector<uint8_t> truncated(valid.begin(), valid.begin() + 10);
  EXPECT_THROW(rw.write(truncated), dds::Error);
  std::vector<uint8_t> bad_encoding = valid;
  bad_encoding[1] = 0x7f;  // no such encapsulation
  EXPECT_THROW(rw.write(bad_encoding), dds::Error);
  std::vector<uint8_t> bad_enum = valid;
  bad_enum[4] = 0x09;  // team 9: not a Team
  EXPECT_THROW(rw.write(bad_enum), dds::Error);
  std::vector<uint8_t> noise(200);
  for (size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<uint8_t>(i * 131 + 17);
  noise[0] = 0x00;  // a valid header in front of noise
  noise[1] = 0x01;
  noise[2] = noise[3] = 0x00;
  EXPECT_THROW(rw.write(noise), dds::Error);

  // the writer still works, and none of the refused blobs went out
  rw.write(valid);
  std::this_thread::sleep_for(200ms);
  const auto got = take_n(r, 1);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].cdr, valid);
}
