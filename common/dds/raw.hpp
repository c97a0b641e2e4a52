// Serialized (raw CDR) access to any topic, for recording and replay.
//
// Reads: RawReader takes samples as the bytes that travelled on the wire (the 4-byte
// encapsulation header first, then XCDR1 for our @final types) together with where they
// came from: source timestamp, reception time, the writer's partitions and the name of
// the writer's participant. Writer details come from discovery once per writer and are
// cached in a WriterDirectory shared by every raw reader of a participant.
//
// Writes: RawWriter republishes recorded bytes on a topic. The writer's own type parses
// them again before sending, so bytes that are not a valid sample of the topic's type
// are refused with an Error (nothing is sent, nothing crashes).
//
// Threads: a RawReader may be used from one thread at a time; RawWriter::write may be called from
// any thread.
#pragma once

#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/dds/dds.hpp"
#include "common/dds/discovery.hpp"

namespace qs::dds {

// A topic created from an idlc descriptor, for code that handles every type alike.
class RawTopic : public Entity {
 public:
  RawTopic(const Participant& participant, const std::string& name,
           const dds_topic_descriptor_t* descriptor);
  const std::string& name() const { return name_; }
  // The IDL type name, e.g. "qs::msg::CameraFrame".
  const std::string& type_name() const { return type_name_; }

 private:
  std::string name_;
  std::string type_name_;
};

// Who wrote a sample, as discovery describes the writer.
struct WriterInfo {
  // The partitions of the writer's publisher; empty means the default partition "".
  std::vector<std::string> partitions;
  // The entity name of the writer's participant ("sim", "robot/red/2", ...); empty if
  // it has none or could not be found.
  std::string participant;
  // Whether the writer is reliable (then a reliable reader gets all it keeps).
  bool reliable = false;
  // False when the writer had gone before it could be looked up: the fields are empty.
  bool known = false;
};

// Writer details per publication handle, looked up once per writer (partitions through
// dds_get_matched_publication_data, the participant's name through Discovery, that is the
// DCPSParticipant built-in topic) and kept for the life of the directory.
class WriterDirectory {
 public:
  explicit WriterDirectory(const Participant& participant);
  // The writer `publication` as seen by `reader`, which must be matched with it when it
  // is first asked about. The reference stays valid while the directory lives.
  const WriterInfo& lookup(dds_entity_t reader, dds_instance_handle_t publication);
  // Looks up every writer currently matched with `reader` that is not cached yet, so that
  // a writer that writes and disappears between two takes is still known.
  void note_matched(dds_entity_t reader);

 private:
  std::string participant_name(const dds_guid_t& key);

  Discovery discovery_;
  std::mutex mutex_;
  std::unordered_map<dds_instance_handle_t, WriterInfo> writers_;
};

// One sample as taken by a RawReader.
struct RawSample {
  std::vector<uint8_t> cdr;               // serialized sample, encapsulation header first
  dds_time_t source_time = 0;             // ns since the epoch, stamped by the writer
  dds_time_t reception_time = 0;          // ns since the epoch, when this process took it
  dds_instance_handle_t publication = 0;  // the writer's handle in this process
  dds_instance_handle_t instance = 0;     // the sample's instance (its key) in this process
  const WriterInfo* writer = nullptr;     // never null; owned by the WriterDirectory
};

// A reader of any topic that hands out samples as bytes.
class RawReader : public Entity {
 public:
  RawReader(const Subscriber& subscriber, const Entity& topic, const Qos& qos,
            WriterDirectory& directory);
  // Makes `waitset` fire with `tag` while samples wait and when a writer matches (so that
  // a take notes it before it can leave).
  void attach(WaitSet& waitset, intptr_t tag) const;
  // Takes up to `max` samples, calling fn for each one carrying data (dispose and
  // unregister notifications are skipped). Returns the number passed to fn.
  size_t take(const std::function<void(RawSample&&)>& fn, uint32_t max = UINT32_MAX);
  size_t matched_writers() const;
  // The reader's cumulative DDS loss statuses.
  struct LossStatus {
    uint64_t lost = 0;      // sample lost: samples DDS knows it never delivered
    uint64_t rejected = 0;  // sample rejected: refused by the reader's resource limits
  };
  LossStatus loss_status() const;
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_until([this] { return matched_writers(); }, n, timeout);
  }

 private:
  WriterDirectory* directory_;
  ReadCondition data_;
  uint32_t noted_matches_ = 0;  // total matches when the directory last noted them
};

// A writer that publishes serialized samples on any topic.
class RawWriter : public Entity {
 public:
  RawWriter(const Publisher& publisher, const Entity& topic, const Qos& qos);
  // Publishes `cdr` (encapsulation header first) stamped with `source_time` (ns since the
  // epoch). Throws Error if the bytes are not a valid sample of the topic's type, or on
  // any other failure of the write.
  void write(const uint8_t* cdr, size_t size, dds_time_t source_time) const;
  void write(const std::vector<uint8_t>& cdr, dds_time_t source_time) const {
    write(cdr.data(), cdr.size(), source_time);
  }
  // The same, stamped with the current time.
  void write(const std::vector<uint8_t>& cdr) const;
  size_t matched_readers() const;
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_until([this] { return matched_readers(); }, n, timeout);
  }
  // Waits until every reliable reader acknowledged what was written; false on timeout.
  bool wait_for_acks(std::chrono::milliseconds timeout) const;
};

}  // namespace qs::dds
