// quadsoccer's DDS layer: the only code that calls the Cyclone DDS C API.
//
// Provides RAII owners for the entities a process needs (domain, participant, topic,
// publisher, subscriber, typed reader and writer, waitset, guard condition), QoS
// profiles named by intent, and the loopback domain configuration every process uses
// unless the user passes a configuration file. Every negative return code becomes a
// qs::dds::Error carrying the text of dds_strretcode.
//
// Types: T is an idlc-generated C struct registered with QS_DDS_TYPE (see types.hpp).
// Samples handed to callbacks are loans, valid only during the callback.
#pragma once

#include <dds/dds.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/util/domain_id.hpp"

namespace qs::dds {

// A failed DDS call: what was attempted and Cyclone's text for the return code.
class Error : public std::runtime_error {
 public:
  Error(const std::string& what, dds_return_t code);
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Returns rc when it is not negative, throws Error(what) otherwise.
dds_return_t check(dds_return_t rc, const char* what);

using qs::kMaxDomainId;  // common/util/domain_id.hpp

// How a process joins DDS.
struct DomainConfig {
  uint32_t domain_id = 0;
  // Empty: the project's loopback configuration. Otherwise a Cyclone XML file (multi-host
  // use, e.g. the one `deploy plan` writes for a host) merged over the project's settings
  // (common/dds/config_merge.hpp): its elements replace or add to the project's, the
  // project's others stay.
  std::string config_file;
  // Not empty: DDS Security with the files `./quadsoccer secure init` made in this folder,
  // each participant with the identity of its name ("robot/red/2": DIR/robot_red_2).
  std::string secure_dir;
  // Lease after which a silently dead process disappears for its peers.
  std::chrono::milliseconds lease{1000};
  // Throws std::invalid_argument naming the field when out of range, or the file when it
  // cannot be read or is no Cyclone configuration (SecurityConfigError when secure_dir is
  // not a folder of secure init).
  void validate() const;
};

// Where a domain's traffic goes: one interface, unicast discovery to fixed peers.
struct NetworkProfile {
  std::string interface = "lo";
  std::vector<std::string> peers{"127.0.0.1"};  // addresses discovery is sent to
  std::chrono::milliseconds lease{1000};
};

// The project's configuration for a network profile: its interface, no multicast, its
// unicast peers, participant index auto with room for 48 processes per host, 65500 B
// messages in 62000 B fragments, topic discovery on. Every process builds its domain from
// it (the loopback profile unless --dds-config adds to it); `deploy plan` writes it per host.
std::string network_config_xml(const NetworkProfile& profile);
// The loopback-only configuration: network_config_xml of interface lo, peer 127.0.0.1.
std::string loopback_config_xml(const DomainConfig& config);
// The configuration a domain is created with: the loopback one, or with a config_file the
// merge of that file over it; `*merged` (if given) gets the one-line account of the merge
// ("" without a file). Throws std::invalid_argument for an unreadable or invalid file.
std::string domain_config_xml(const DomainConfig& config, std::string* merged = nullptr);

// A QoS object with named profiles. Copyable.
class Qos {
 public:
  Qos();
  Qos(const Qos& other);
  Qos& operator=(const Qos& other);
  ~Qos();
  const dds_qos_t* get() const { return qos_; }
  dds_qos_t* get() { return qos_; }

  // Sensor stream: best effort (or reliable in lockstep, where no tick may be lost),
  // keep last `depth`, volatile.
  static Qos sensor_stream(int32_t depth = 1, bool reliable = false);
  // Command: reliable, keep last `depth`, volatile.
  static Qos command(int32_t depth = 8);
  // State for late joiners: reliable, transient local, keep last `depth`, with the
  // durability-service history depth set to `depth` (that, not the writer's history,
  // decides what a late joiner receives).
  static Qos state(int32_t depth = 1);
  // Events: reliable, transient local with `depth` kept for late joiners.
  static Qos events(int32_t depth = 64);

  Qos& entity_name(const std::string& name);
  Qos& partitions(const std::vector<std::string>& names);
  Qos& history_depth(int32_t depth);
  // Reliable keep-all: a writer keeps every sample until each reliable reader acknowledged
  // it and a write waits (up to `max_blocking`, then fails with a timeout) while too much
  // is unacknowledged: flow control instead of loss.
  Qos& keep_all(std::chrono::milliseconds max_blocking);
  // Reader side: keep-all history holding at most `per_instance` untaken samples per
  // instance; a reliable sample beyond that is rejected (sample-rejected status) and the
  // writer resends it later instead of the reader overwriting an older one.
  Qos& keep_all_up_to(int32_t per_instance);

 private:
  dds_qos_t* qos_;
};

// Owns one entity handle; deletes it (and its children) on destruction. Move-only.
class Entity {
 public:
  Entity() = default;
  explicit Entity(dds_entity_t handle) : handle_(handle) {}
  Entity(Entity&& other) noexcept : handle_(other.handle_) { other.handle_ = 0; }
  Entity& operator=(Entity&& other) noexcept;
  Entity(const Entity&) = delete;
  Entity& operator=(const Entity&) = delete;
  ~Entity();
  dds_entity_t handle() const { return handle_; }
  explicit operator bool() const { return handle_ > 0; }

 private:
  dds_entity_t handle_ = 0;
};

class Domain;

// A participant named after its role ("sim", "robot/red/2", "monitor", ...) through
// the entity-name QoS, so that discovery shows who is who. With a secure_dir the name also
// picks the identity; the first participant of a domain in a process decides it for all.
class Participant : public Entity {
 public:
  Participant(const DomainConfig& config, const std::string& name);
  ~Participant();
  Participant(Participant&&) noexcept = default;
  const std::string& name() const { return name_; }
  uint32_t domain_id() const { return domain_id_; }

 private:
  std::shared_ptr<Domain> domain_;
  std::string name_;
  uint32_t domain_id_ = 0;
};

// A topic of type T.
template <class T>
class Topic : public Entity {
 public:
  Topic(const Participant& participant, const std::string& name);
  const std::string& name() const { return name_; }

 private:
  std::string name_;
};

// A publisher or subscriber restricted to a list of partitions.
class Publisher : public Entity {
 public:
  Publisher(const Participant& participant, const std::vector<std::string>& partitions);
};
class Subscriber : public Entity {
 public:
  Subscriber(const Participant& participant, const std::vector<std::string>& partitions);
};

// Waits until `count()` reaches `expected` or the timeout passes; true on success.
bool wait_until(const std::function<size_t()>& count, size_t expected,
                std::chrono::milliseconds timeout);

bool writer_wait_for_acks(dds_entity_t writer, std::chrono::milliseconds timeout);

template <class T>
class Writer : public Entity {
 public:
  Writer(const Publisher& publisher, const Topic<T>& topic, const Qos& qos);
  void write(const T& sample) const;
  // Writes with an explicit source timestamp (ns since the epoch), as replay does.
  void write(const T& sample, dds_time_t source_timestamp) const;
  size_t matched_readers() const;
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_until([this] { return matched_readers(); }, n, timeout);
  }
  // Waits until every matched reliable reader acknowledged every sample written (a
  // process about to exit); false on timeout. (Cyclone 0.10.2 supports it per writer only.)
  bool wait_for_acks(std::chrono::milliseconds timeout) const {
    return writer_wait_for_acks(handle(), timeout);
  }
};

template <class T>
class Reader : public Entity {
 public:
  Reader(const Subscriber& subscriber, const Topic<T>& topic, const Qos& qos);
  // Takes up to `max` samples; calls fn(const T&, const dds_sample_info_t&) for each
  // valid one (the sample is a loan, valid during the call). Returns the count.
  template <class F>
  size_t take_each(F&& fn, uint32_t max = 64) const;
  size_t matched_writers() const;
  bool wait_for_writers(size_t n, std::chrono::milliseconds timeout) const {
    return wait_until([this] { return matched_writers(); }, n, timeout);
  }
};

// A guard condition: triggered from any thread to wake a waitset.
class GuardCondition : public Entity {
 public:
  explicit GuardCondition(const Participant& participant);
  void trigger() const;
  void reset() const;
  bool triggered() const;
};

// A read condition on a reader: ready while it holds unread samples.
class ReadCondition : public Entity {
 public:
  explicit ReadCondition(dds_entity_t reader);
};

// A waitset the process sleeps on. Attach conditions with an integer tag; wait returns
// the tags that fired (empty on timeout).
class WaitSet : public Entity {
 public:
  explicit WaitSet(const Participant& participant);
  void attach(const Entity& condition, intptr_t tag);
  void detach(const Entity& condition);
  std::vector<intptr_t> wait(std::chrono::nanoseconds timeout) const;
};

// Process-wide shutdown on SIGINT/SIGTERM. install() must run first in main, before
// any thread starts: it blocks both signals in every thread and waits for them on a
// thread of its own, which triggers every registered guard condition.
class Shutdown {
 public:
  static void install();
  static bool requested();
  // Requests shutdown from inside the program (as a signal would).
  static void request();
  // The guard condition is triggered on shutdown; it must outlive the registration.
  static void watch(const GuardCondition& guard);
  static void unwatch(const GuardCondition& guard);
};

}  // namespace qs::dds

#include "common/dds/dds_impl.hpp"
