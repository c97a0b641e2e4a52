// Typed decoding of recorded bytes (common/dds/cdr.hpp): what encoding and a real DDS
// reader produce decodes to the sample written; bad bytes are refused, never read wild.
#include "common/dds/cdr.hpp"

#include <gtest/gtest.h>

#include <random>
#include <thread>

#include "common/dds/raw.hpp"
#include "common/testing/test_domain.hpp"

using namespace qs;
using namespace std::chrono_literals;

namespace {

template <class T>
T zeroed() {
  T t;
  std::memset(&t, 0, sizeof t);
  return t;
}

struct TruthSample {
  std::vector<qs_msg_RobotTruth> robots;
  qs_msg_GroundTruth msg = zeroed<qs_msg_GroundTruth>();

  explicit TruthSample(uint32_t tick, int n) {
    msg.tick = tick;
    msg.match_time = 0.01 * tick;
    msg.ball.position = {0.5, -0.25, 0.04};
    for (int i = 0; i < n; ++i) {
      auto r = zeroed<qs_msg_RobotTruth>();
      r.robot.team = i < 3 ? qs_msg_TEAM_RED : qs_msg_TEAM_BLUE;
      r.robot.number = static_cast<uint8_t>(i % 3 + 1);
      r.trunk.position = {0.1 * i, -0.2 * i, 0.12};
      r.trunk.orientation = {1, 0, 0, 0};
      r.fallen = i == 4;
      robots.push_back(r);
    }
    qs_borrow(msg.robots, robots.data(), static_cast<uint32_t>(robots.size()));
  }
};

void expect_same(const qs_msg_GroundTruth& a, const qs_msg_GroundTruth& b) {
  EXPECT_EQ(a.tick, b.tick);
  EXPECT_DOUBLE_EQ(a.match_time, b.match_time);
  EXPECT_DOUBLE_EQ(a.ball.position.y, b.ball.position.y);
  ASSERT_EQ(a.robots._length, b.robots._length);
  for (uint32_t i = 0; i < a.robots._length; ++i) {
    EXPECT_EQ(a.robots._buffer[i].robot.number, b.robots._buffer[i].robot.number);
    EXPECT_EQ(a.robots._buffer[i].robot.team, b.robots._buffer[i].robot.team);
    EXPECT_DOUBLE_EQ(a.robots._buffer[i].trunk.position.x, b.robots._buffer[i].trunk.position.x);
    EXPECT_DOUBLE_EQ(a.robots._buffer[i].trunk.position.y, b.robots._buffer[i].trunk.position.y);
    EXPECT_EQ(a.robots._buffer[i].fallen, b.robots._buffer[i].fallen);
  }
}

}  // namespace

TEST(Cdr, EncodedSamplesDecodeToTheSampleWithItsSequences) {
  const TruthSample in(1234, 6);
  const auto bytes = dds::cdr_encode(in.msg);
  dds::Decoded<qs_msg_GroundTruth> out;
  std::string why;
  ASSERT_TRUE(out.decode(bytes.data(), bytes.size(), &why)) << why;
  expect_same(in.msg, *out);

  // a second decode into the same holder replaces (and frees) the first
  const TruthSample other(7, 2);
  const auto b2 = dds::cdr_encode(other.msg);
  ASSERT_TRUE(out.decode(b2.data(), b2.size()));
  expect_same(other.msg, *out);
}

TEST(Cdr, DecodesWhatADdsReaderRecorded) {
  dds::DomainConfig c;
  c.domain_id = test_support::test_domain();
  dds::Participant p(c, "test/cdr");
  dds::Topic<qs_msg_GroundTruth> topic(p, "cdr_truth");
  dds::Publisher pub(p, {"cdr"});
  dds::Subscriber sub(p, {"cdr"});
  dds::WriterDirectory directory(p);
  dds::RawReader raw(sub, topic, dds::Qos::command(), directory);
  dds::Writer<qs_msg_GroundTruth> w(pub, topic, dds::Qos::command());
  ASSERT_TRUE(w.wait_for_readers(1, 5s));
  const TruthSample in(99, 5);
  w.write(in.msg);
  std::vector<uint8_t> got;
  for (int i = 0; i < 300 && got.empty(); ++i) {
    raw.take([&](dds::RawSample&& s) { got = std::move(s.cdr); });
    if (got.empty()) std::this_thread::sleep_for(10ms);
  }
  ASSERT_FALSE(got.empty());
  dds::Decoded<qs_msg_GroundTruth> out;
  std::string why;
  ASSERT_TRUE(out.decode(got.data(), got.size(), &why)) << why;
  expect_same(in.msg, *out);
}

TEST(Cdr, RefusesTruncatedAndForeignBytesWithAReason) {
  const TruthSample in(5, 6);
  const auto bytes = dds::cdr_encode(in.msg);
  dds::Decoded<qs_msg_GroundTruth> out;
  std::string why;
  EXPECT_FALSE(out.decode(bytes.data(), 3, &why));
  EXPECT_NE(why.find("shorter than the encapsulation header"), std::string::npos) << why;
  // every truncation of the payload is refused
  for (size_t n = 4; n < bytes.size(); ++n) {
    why.clear();
    EXPECT_FALSE(out.decode(bytes.data(), n, &why))
        << "accepted " << n << " of " << bytes.size() << " bytes";
    EXPECT_FALSE(why.empty());
  }
  auto foreign = bytes;
  foreign[1] = 0x03;  // PL_CDR_LE: not how an @final type travels
  EXPECT_FALSE(out.decode(foreign.data(), foreign.size(), &why));
  EXPECT_NE(why.find("unknown encapsulation 0x0003"), std::string::npos) << why;
  // a sequence length far beyond the bytes
  auto huge = bytes;
  const size_t seq_len_at =
      4 + 4 + 4 + 8 + 8 + 13 * 8;  // tick, pad, match_time, world_hash, BodyTruth
  ASSERT_LT(seq_len_at + 4, huge.size());
  huge[seq_len_at + 3] = 0x7f;
  EXPECT_FALSE(out.decode(huge.data(), huge.size(), &why));
}

TEST(Cdr, RandomBytesNeverCrash) {
  std::mt19937 rng(7);
  dds::Decoded<qs_msg_RobotStatus> out;
  size_t accepted = 0;
  for (int i = 0; i < 2000; ++i) {
    std::vector<uint8_t> b(4 + rng() % 600);
    for (auto& x : b) x = static_cast<uint8_t>(rng());
    b[0] = 0;
    b[1] = 1;
    b[2] = b[3] = 0;
    accepted += out.decode(b.data(), b.size());
  }
  // random bytes rarely form a valid status (its sequences' lengths must fit); decoding
  // either way must stay within the buffer, which the sanitiser-free run shows by not crashing
  EXPECT_LT(accepted, 2000u);
}
