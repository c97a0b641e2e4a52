// What DDS discovery knows about the domain: participants (by entity name), readers and
// writers with their topics and partitions, and who a local reader is matched with.
// Used to audit the no-communication rule (docs/architecture.md, "Isolation") and by tools.
#pragma once

#include <string>
#include <vector>

#include "common/dds/dds.hpp"

namespace qs::dds {

struct EndpointRecord {
  bool is_reader = false;
  std::string topic;
  std::string type_name;
  std::vector<std::string> partitions;  // empty means the default partition ""
  std::string participant;              // entity name of the owning participant
  dds_guid_t participant_key{};
};

class Discovery {
 public:
  explicit Discovery(const Participant& participant);
  // Reads the built-in topics again; call after waiting for discovery to settle.
  void refresh();
  const std::vector<EndpointRecord>& endpoints() const { return endpoints_; }
  // Entity name of a participant, "" if unknown.
  std::string participant_name(const dds_guid_t& key) const;
  // Participant names of all writers that `reader` is matched with.
  std::vector<std::string> matched_writer_participants(const Entity& reader);

 private:
  Entity participants_;
  Entity publications_;
  Entity subscriptions_;
  std::vector<std::pair<dds_guid_t, std::string>> names_;
  std::vector<EndpointRecord> endpoints_;
};

// True if a reader and a writer with these partition lists would match (DDS rules
// without wildcards on both sides; "*" and "?" patterns on one side are honoured).
bool partitions_match(const std::vector<std::string>& a, const std::vector<std::string>& b);

}  // namespace qs::dds
