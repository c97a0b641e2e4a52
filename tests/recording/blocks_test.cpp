// The compressed blocks of a real match's recording (the fixture recorded_match): every
// block decodes, and coding its samples again gives the very bytes stored, so what a reader
// gets is what the monitor coded (a lossless code is one to one); the camera frames carry
// their noise keys and are stored as frames minus their noise, the 100 Hz streams by the
// predicted codec, and every sample still decodes as its type.
#include <gtest/gtest.h>

#include <map>

#include "common/dds/cdr.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_reader.hpp"
#include "common/recording/sample_block.hpp"
#include "tests/recording/recorded_match.hpp"

using namespace qs;
using namespace qs::recording;

TEST(RecordedBlocks, EveryBlockCodedAgainGivesTheStoredBytes) {
  const LogReader log(rectest::recorded_match_path());
  std::map<int64_t, std::string> topic_of;
  for (const Stream& s : log.streams()) topic_of[s.id] = s.topic;
  sql::Stmt q(log.db(), "SELECT stream, codec, count, raw_bytes, seqs, data FROM sample_blocks");
  std::map<std::string, std::map<int64_t, int>> codecs;      // topic -> codec -> blocks
  std::map<std::string, std::pair<int64_t, int64_t>> bytes;  // topic -> raw, stored
  int blocks = 0;
  while (q.step()) {
    const std::string& topic = topic_of[q.int_at(0)];
    const int codec = static_cast<int>(q.int_at(1));
    size_t seqs_size = 0, data_size = 0;
    const uint8_t* seqs = q.blob_at(4, seqs_size);
    const uint8_t* data = q.blob_at(5, data_size);
    const block::Samples s =
        block::decode(codec, data, data_size, seqs, seqs_size, static_cast<size_t>(q.int_at(2)));
    EXPECT_EQ(static_cast<int64_t>(s.bytes.size()), q.int_at(3)) << topic;
    const block::Encoded again = block::encode_smallest(s, topic);
    EXPECT_EQ(again.codec, codec) << topic;
    EXPECT_TRUE(again.data == std::vector<uint8_t>(data, data + data_size)) << topic << " block";
    EXPECT_TRUE(again.seqs == std::vector<uint8_t>(seqs, seqs + seqs_size)) << topic << " seqs";
    ++codecs[topic][codec];
    bytes[topic].first += q.int_at(3);
    bytes[topic].second += static_cast<int64_t>(data_size + seqs_size);
    ++blocks;
  }
  ASSERT_GT(blocks, 20);
  for (const char* t : {topics::kBodySensors, topics::kJointCommand, topics::kGroundTruth})
    EXPECT_GT(codecs[t][block::kPredicted], codecs[t][block::kColumns]) << t;
  EXPECT_EQ(codecs[topics::kCameraFrame].size(), 1u);
  EXPECT_EQ(codecs[topics::kCameraFrame].count(block::kFrames), 1u);
  // frames minus their noise: a fraction of their pixels
  EXPECT_LT(bytes[topics::kCameraFrame].second * 5, bytes[topics::kCameraFrame].first);
}

TEST(RecordedBlocks, CameraFramesCarryTheirNoiseKeyAndDecodeAsTheirType) {
  const LogReader log(rectest::recorded_match_path());
  size_t frames = 0;
  log.for_each_of({topics::kCameraFrame}, [&](const LoggedSample& s) {
    dds::Decoded<qs_msg_CameraFrame> f;
    EXPECT_TRUE(f.decode(s.cdr, s.size));
    EXPECT_NE(f->noise_key, 0u);
    EXPECT_GT(f->noise_sigma, 0.0f);
    EXPECT_EQ(f->data._length, size_t{f->width} * f->height * 2);
    return ++frames, true;
  });
  EXPECT_GT(frames, 10u);
  size_t sensors = 0;
  log.for_each_of({topics::kBodySensors}, [&](const LoggedSample& s) {
    dds::Decoded<qs_msg_BodySensors> b;
    EXPECT_TRUE(b.decode(s.cdr, s.size));
    return ++sensors, true;
  });
  EXPECT_GT(sensors, 1000u);
}
