#include "common/dds/dds.hpp"

#include <pthread.h>
#include <signal.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "common/dds/config_merge.hpp"
#include "common/dds/security.hpp"

namespace qs::dds {

Error::Error(const std::string& what, dds_return_t code)
    : std::runtime_error(what + ": " + dds_strretcode(code)), code_(code) {}

dds_return_t check(dds_return_t rc, const char* what) {
  if (rc < 0) throw Error(what, rc);
  return rc;
}

void DomainConfig::validate() const {
  if (domain_id > kMaxDomainId)
    throw std::invalid_argument("domain id " + std::to_string(domain_id) + " is out of range (0.." +
                                std::to_string(kMaxDomainId) + ")");
  if (lease.count() < 100 || lease.count() > 600000)
    throw std::invalid_argument("lease " + std::to_string(lease.count()) +
                                " ms is out of range (100..600000 ms)");
  if (!config_file.empty()) domain_config_xml(*this);
  if (!secure_dir.empty()) check_security_dir(secure_dir);
}

std::string network_config_xml(const NetworkProfile& profile) {
  std::ostringstream xml;
  xml << "<CycloneDDS><Domain id=\"any\">"
         "<General>"
         "<Interfaces><NetworkInterface name=\""
      << profile.interface
      << "\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast>"
         // large datagrams cut camera-frame latency on loopback (docs/performance.md)
         "<MaxMessageSize>65500B</MaxMessageSize>"
         "<FragmentSize>62000B</FragmentSize>"
         "</General>"
         "<Discovery>"
         "<ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>48</MaxAutoParticipantIndex>"
         "<Peers>";
  for (const auto& p : profile.peers) xml << "<Peer address=\"" << p << "\"/>";
  xml << "</Peers>"
         "<LeaseDuration>"
      << profile.lease.count()
      << "ms</LeaseDuration>"
         "<EnableTopicDiscoveryEndpoints>true</EnableTopicDiscoveryEndpoints>"
         "</Discovery>"
         "</Domain></CycloneDDS>";
  return xml.str();
}

std::string loopback_config_xml(const DomainConfig& config) {
  NetworkProfile loopback;
  loopback.lease = config.lease;
  return network_config_xml(loopback);
}

std::string domain_config_xml(const DomainConfig& config, std::string* merged) {
  if (merged) merged->clear();
  if (config.config_file.empty()) return loopback_config_xml(config);
  std::ifstream in(config.config_file);
  std::stringstream buf;
  if (!(in && buf << in.rdbuf()))
    throw std::invalid_argument("DDS configuration file '" + config.config_file +
                                "' cannot be read");
  const ConfigMerge m = merge_config_xml(loopback_config_xml(config), buf.str());
  if (!m.error.empty())
    throw std::invalid_argument("DDS configuration file '" + config.config_file + "': " + m.error);
  if (merged)
    *merged = "dds: " + config.config_file + " merged into the project's settings: " + m.account;
  return m.xml;
}

// ---- QoS

Qos::Qos() : qos_(dds_create_qos()) {}
Qos::Qos(const Qos& other) : qos_(dds_create_qos()) { dds_copy_qos(qos_, other.qos_); }
Qos& Qos::operator=(const Qos& other) {
  if (this != &other) dds_copy_qos(qos_, other.qos_);
  return *this;
}
Qos::~Qos() { dds_delete_qos(qos_); }

Qos Qos::sensor_stream(int32_t depth, bool reliable) {
  Qos q;
  if (reliable)
    dds_qset_reliability(q.qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  else
    dds_qset_reliability(q.qos_, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q.qos_, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.qos_, DDS_DURABILITY_VOLATILE);
  return q;
}

Qos Qos::command(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.qos_, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.qos_, DDS_DURABILITY_VOLATILE);
  return q;
}

Qos Qos::state(int32_t depth) {
  Qos q;
  dds_qset_reliability(q.qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_history(q.qos_, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q.qos_, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_durability_service(q.qos_, 0, DDS_HISTORY_KEEP_LAST, depth, DDS_LENGTH_UNLIMITED,
                              DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
  return q;
}

Qos Qos::events(int32_t depth) { return state(depth); }

Qos& Qos::entity_name(const std::string& name) {
  dds_qset_entity_name(qos_, name.c_str());
  return *this;
}

Qos& Qos::partitions(const std::vector<std::string>& names) {
  std::vector<const char*> ptrs;
  ptrs.reserve(names.size());
  for (const auto& n : names) ptrs.push_back(n.c_str());
  dds_qset_partition(qos_, static_cast<uint32_t>(ptrs.size()), ptrs.data());
  return *this;
}

Qos& Qos::history_depth(int32_t depth) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, depth);
  return *this;
}

Qos& Qos::keep_all(std::chrono::milliseconds max_blocking) {
  dds_qset_reliability(qos_, DDS_RELIABILITY_RELIABLE, DDS_MSECS(max_blocking.count()));
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  return *this;
}

Qos& Qos::keep_all_up_to(int32_t per_instance) {
  dds_qset_history(qos_, DDS_HISTORY_KEEP_ALL, DDS_LENGTH_UNLIMITED);
  dds_qset_resource_limits(qos_, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED, per_instance);
  return *this;
}

// ---- entities

Entity& Entity::operator=(Entity&& other) noexcept {
  if (this != &other) {
    if (handle_ > 0) dds_delete(handle_);
    handle_ = other.handle_;
    other.handle_ = 0;
  }
  return *this;
}

Entity::~Entity() {
  if (handle_ > 0) dds_delete(handle_);
}

// One Cyclone domain per id per process, shared by the participants in it.
class Domain {
 public:
  Domain(const DomainConfig& config, const std::string& participant_name) {
    std::string merged;
    std::string xml = domain_config_xml(config, &merged);
    // the first line a process prints about its DDS set-up: what of the user's file it took
    if (!merged.empty()) spdlog::info("{}", merged);
    if (!config.secure_dir.empty())
      xml += security_config_document(security_files(config.secure_dir, participant_name));
    handle_ = check(dds_create_domain(config.domain_id, xml.c_str()), "dds_create_domain");
  }
  ~Domain() { dds_delete(handle_); }

 private:
  dds_entity_t handle_;
};

namespace {
std::mutex g_domains_mutex;
std::map<uint32_t, std::weak_ptr<Domain>> g_domains;

std::shared_ptr<Domain> domain_for(const DomainConfig& config, const std::string& name) {
  config.validate();
  std::lock_guard lock(g_domains_mutex);
  auto& slot = g_domains[config.domain_id];
  if (auto d = slot.lock()) return d;
  auto d = std::make_shared<Domain>(config, name);
  slot = d;
  return d;
}
}  // namespace

Participant::Participant(const DomainConfig& config, const std::string& name)
    : domain_(domain_for(config, name)), name_(name), domain_id_(config.domain_id) {
  Qos q;
  q.entity_name(name);
  Entity created(
      check(dds_create_participant(config.domain_id, q.get(), nullptr), "dds_create_participant"));
  static_cast<Entity&>(*this) = std::move(created);
}

Participant::~Participant() {
  // the participant (and its children) must go before the domain it lives in
  static_cast<Entity&>(*this) = Entity();
}

Publisher::Publisher(const Participant& participant, const std::vector<std::string>& partitions)
    : Entity(check(
          dds_create_publisher(participant.handle(), Qos().partitions(partitions).get(), nullptr),
          "dds_create_publisher")) {}

bool writer_wait_for_acks(dds_entity_t writer, std::chrono::milliseconds timeout) {
  const dds_return_t rc = dds_wait_for_acks(writer, DDS_MSECS(timeout.count()));
  if (rc == DDS_RETCODE_TIMEOUT) return false;
  check(rc, "dds_wait_for_acks");
  return true;
}

Subscriber::Subscriber(const Participant& participant, const std::vector<std::string>& partitions)
    : Entity(check(
          dds_create_subscriber(participant.handle(), Qos().partitions(partitions).get(), nullptr),
          "dds_create_subscriber")) {}

bool wait_until(const std::function<size_t()>& count, size_t expected,
                std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (count() < expected) {
    if (std::chrono::steady_clock::now() >= deadline || Shutdown::requested()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

GuardCondition::GuardCondition(const Participant& participant)
    : Entity(check(dds_create_guardcondition(participant.handle()), "dds_create_guardcondition")) {}

void GuardCondition::trigger() const {
  check(dds_set_guardcondition(handle(), true), "dds_set_guardcondition");
}
void GuardCondition::reset() const {
  check(dds_set_guardcondition(handle(), false), "dds_set_guardcondition");
}
bool GuardCondition::triggered() const {
  bool t = false;
  check(dds_read_guardcondition(handle(), &t), "dds_read_guardcondition");
  return t;
}

ReadCondition::ReadCondition(dds_entity_t reader)
    : Entity(check(dds_create_readcondition(reader, DDS_ANY_STATE), "dds_create_readcondition")) {}

WaitSet::WaitSet(const Participant& participant)
    : Entity(check(dds_create_waitset(participant.handle()), "dds_create_waitset")) {}

void WaitSet::attach(const Entity& condition, intptr_t tag) {
  check(dds_waitset_attach(handle(), condition.handle(), tag), "dds_waitset_attach");
}

void WaitSet::detach(const Entity& condition) {
  check(dds_waitset_detach(handle(), condition.handle()), "dds_waitset_detach");
}

std::vector<intptr_t> WaitSet::wait(std::chrono::nanoseconds timeout) const {
  dds_attach_t fired[32];
  const dds_return_t n =
      check(dds_waitset_wait(handle(), fired, 32, static_cast<dds_duration_t>(timeout.count())),
            "dds_waitset_wait");
  return std::vector<intptr_t>(fired, fired + std::min<dds_return_t>(n, 32));
}

// ---- shutdown

namespace {
std::atomic<bool> g_shutdown{false};
std::mutex g_guards_mutex;
std::set<dds_entity_t> g_guards;

void trigger_all() {
  g_shutdown = true;
  std::lock_guard lock(g_guards_mutex);
  for (dds_entity_t g : g_guards) dds_set_guardcondition(g, true);
}
}  // namespace

void Shutdown::install() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int sig = 0;
      while (sigwait(&set, &sig) == 0) {
        trigger_all();
      }
    }).detach();
  });
}

bool Shutdown::requested() { return g_shutdown.load(); }

void Shutdown::request() { trigger_all(); }

void Shutdown::watch(const GuardCondition& guard) {
  std::lock_guard lock(g_guards_mutex);
  g_guards.insert(guard.handle());
  if (g_shutdown) dds_set_guardcondition(guard.handle(), true);
}

void Shutdown::unwatch(const GuardCondition& guard) {
  std::lock_guard lock(g_guards_mutex);
  g_guards.erase(guard.handle());
}

}  // namespace qs::dds
