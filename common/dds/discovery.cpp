#include "common/dds/discovery.hpp"

#include <fnmatch.h>

#include <cstring>

namespace qs::dds {

namespace {

bool same_guid(const dds_guid_t& a, const dds_guid_t& b) {
  return std::memcmp(a.v, b.v, sizeof a.v) == 0;
}

std::vector<std::string> partitions_of(const dds_qos_t* qos) {
  std::vector<std::string> out;
  uint32_t n = 0;
  char** ps = nullptr;
  if (qos && dds_qget_partition(qos, &n, &ps)) {
    for (uint32_t i = 0; i < n; ++i) {
      out.emplace_back(ps[i]);
      dds_free(ps[i]);
    }
    dds_free(ps);
  }
  return out;
}

std::string name_of(const dds_qos_t* qos) {
  char* name = nullptr;
  std::string out;
  if (qos && dds_qget_entity_name(qos, &name) && name) {
    out = name;
    dds_free(name);
  }
  return out;
}

// Reads all samples of a built-in reader; fn(sample) per valid one.
template <class S, class F>
void read_all(dds_entity_t reader, F&& fn) {
  constexpr int kMax = 256;
  void* samples[kMax] = {nullptr};
  dds_sample_info_t infos[kMax];
  const dds_return_t n = check(dds_read(reader, samples, infos, kMax, kMax), "dds_read(builtin)");
  for (dds_return_t i = 0; i < n; ++i)
    if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE)
      fn(*static_cast<const S*>(samples[i]));
  if (n > 0) dds_return_loan(reader, samples, n);
}

}  // namespace

Discovery::Discovery(const Participant& participant)
    : participants_(check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPARTICIPANT,
                                            nullptr, nullptr),
                          "dds_create_reader(DCPSParticipant)")),
      publications_(check(dds_create_reader(participant.handle(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION,
                                            nullptr, nullptr),
                          "dds_create_reader(DCPSPublication)")),
      subscriptions_(check(dds_create_reader(participant.handle(),
                                             DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, nullptr),
                           "dds_create_reader(DCPSSubscription)")) {}

void Discovery::refresh() {
  names_.clear();
  endpoints_.clear();
  read_all<dds_builtintopic_participant_t>(
      participants_.handle(),
      [&](const dds_builtintopic_participant_t& p) { names_.emplace_back(p.key, name_of(p.qos)); });
  auto add = [&](bool is_reader) {
    return [&, is_reader](const dds_builtintopic_endpoint_t& e) {
      EndpointRecord r;
      r.is_reader = is_reader;
      r.topic = e.topic_name ? e.topic_name : "";
      r.type_name = e.type_name ? e.type_name : "";
      r.partitions = partitions_of(e.qos);
      r.participant_key = e.participant_key;
      r.participant = participant_name(e.participant_key);
      endpoints_.push_back(std::move(r));
    };
  };
  read_all<dds_builtintopic_endpoint_t>(publications_.handle(), add(false));
  read_all<dds_builtintopic_endpoint_t>(subscriptions_.handle(), add(true));
}

std::string Discovery::participant_name(const dds_guid_t& key) const {
  for (const auto& [k, n] : names_)
    if (same_guid(k, key)) return n;
  return "";
}

std::vector<std::string> Discovery::matched_writer_participants(const Entity& reader) {
  refresh();
  std::vector<std::string> out;
  dds_instance_handle_t handles[256];
  const dds_return_t n = check(dds_get_matched_publications(reader.handle(), handles, 256),
                               "dds_get_matched_publications");
  for (dds_return_t i = 0; i < n && i < 256; ++i) {
    dds_builtintopic_endpoint_t* e = dds_get_matched_publication_data(reader.handle(), handles[i]);
    if (!e) continue;
    out.push_back(participant_name(e->participant_key));
    dds_builtintopic_free_endpoint(e);
  }
  return out;
}

bool partitions_match(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  const std::vector<std::string> da = a.empty() ? std::vector<std::string>{""} : a;
  const std::vector<std::string> db = b.empty() ? std::vector<std::string>{""} : b;
  for (const auto& x : da)
    for (const auto& y : db)
      if (x == y || fnmatch(x.c_str(), y.c_str(), 0) == 0 || fnmatch(y.c_str(), x.c_str(), 0) == 0)
        return true;
  return false;
}

}  // namespace qs::dds
