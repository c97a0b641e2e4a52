// quadsoccer's test kit: GoogleTest support for a user's own multi-process tests (and the
// project's). It starts a whole match (quadsoccer-launch) or single programs on a DDS
// domain reserved for the test, waits until they are ready, publishes and reads samples
// of any of the project's topics in any partition, and opens the recording for assertions.
// Built on common/testing (ChildProcess, TempDir, eventually, test_domain).
//
// Isolation: every process joins with the project's loopback configuration; link
// quadsoccer::testkit_main (instead of GTest::gtest_main) and the test binary first moves
// into a network namespace of its own holding only loopback (testkit_main.cpp), so its
// matches meet no other process's traffic. Under `./quadsoccer test` it already is in one.
// Programs: $QS_BINARY_DIR/bin/quadsoccer-*; their working folder (deploy/...):
// $QS_SOURCE_DIR. Both default to the build tree the kit was built in, or, installed,
// to what the package configuration sets (quadsoccerConfig.cmake).
// Cost: a match costs what the match costs (a 3 v 3 lockstep second is about 1-2 s of wall
// time on two cores); a Bus is one DDS participant (about 10 ms to create).
#pragma once

#include <chrono>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "common/dds/cdr.hpp"
#include "common/dds/dds.hpp"
#include "common/dds/types.hpp"
#include "common/recording/log_reader.hpp"
#include "common/testing/child_process.hpp"
#include "common/testing/test_domain.hpp"

namespace qs::testkit {

using test_support::ChildOptions;
using test_support::ChildProcess;
using test_support::eventually;
using test_support::TempDir;
using test_support::test_domain;

// The path of one of the project's programs ("quadsoccer-launch").
std::string program(const std::string& name);
// Waits until `child` printed `text` (stdout, and stderr merged); false after `timeout`.
bool wait_for_output(const ChildProcess& child, const std::string& text,
                     std::chrono::milliseconds timeout);

struct MatchOptions {
  std::string config = "deploy/matches/default.yaml";  // match file, from the working folder
  double duration = 5;                                 // s, simulated
  uint64_t seed = 1;
  std::vector<std::string> external;  // robots another program plays ("red/3")
  bool record = true;                 // with the monitor; recording() is its file
  std::string log;                    // the recording's path; "" = in a temporary folder
  std::vector<std::string> args;      // more flags for quadsoccer-launch
};

// A match played by quadsoccer-launch on test_domain(), fresh weights, with --summary.
class Match {
 public:
  explicit Match(const MatchOptions& options = {});
  uint32_t domain() const { return test_domain(); }
  // Every process (external robots included) joined and the match kicked off.
  bool wait_ready(std::chrono::milliseconds timeout);
  // Waits for the launcher's exit code (-1 on timeout).
  int wait(std::chrono::milliseconds timeout);
  nlohmann::json summary() const;  // the launcher's --summary, after wait()
  const std::string& recording() const { return recording_; }
  std::string output() const { return launcher_->output(); }
  ChildProcess& launcher() { return *launcher_; }

 private:
  TempDir dir_;
  std::string recording_, summary_;
  std::unique_ptr<ChildProcess> launcher_;
};

// One DDS participant on the test's domain, for publishing and reading samples directly.
class Bus {
 public:
  explicit Bus(uint32_t domain = test_domain(), const std::string& name = "testkit");
  const dds::Participant& participant() const { return participant_; }

 private:
  dds::Participant participant_;
};

// One topic in one partition (e.g. "qs_robot_status" in "robot/red/3", or "qs_game_state"
// in "game"), typed with its IDL type, with the QoS its writers use (dds::Qos::state(),
// sensor_stream(), events(), ...).
template <class T>
class TopicProbe {
 public:
  TopicProbe(const Bus& bus, const std::string& topic, const std::string& partition,
             const dds::Qos& qos)
      : topic_(bus.participant(), topic),
        sub_(bus.participant(), {partition}),
        pub_(bus.participant(), {partition}),
        reader_(sub_, topic_, qos),
        writer_(pub_, topic_, qos) {}

  void publish(const T& sample) const { writer_.write(sample); }
  // Takes what arrived; fn(const T&) for each (the sample is valid during the call).
  template <class F>
  size_t take_each(F&& fn) const {
    return reader_.take_each([&](const T& s, const auto&) { fn(s); });
  }
  // Takes samples until pred(sample) holds for one (true) or `timeout` passes (false).
  bool wait_for(const std::function<bool(const T&)>& pred, std::chrono::milliseconds timeout) {
    bool hit = false;
    return eventually(
        [&] {
          take_each([&](const T& s) { hit = hit || pred(s); });
          return hit;
        },
        timeout);
  }
  bool wait_for_peers(std::chrono::milliseconds timeout) const {
    return eventually(
        [&] { return reader_.matched_writers() > 0 || writer_.matched_readers() > 0; }, timeout);
  }

 private:
  dds::Topic<T> topic_;
  dds::Subscriber sub_;
  dds::Publisher pub_;
  dds::Reader<T> reader_;
  dds::Writer<T> writer_;
};

// A recording opened for assertions: its samples decoded with their IDL types.
class Recording {
 public:
  explicit Recording(const std::string& path) : log_(path) {}
  const recording::LogReader& log() const { return log_; }
  // fn(const T&, partition) for every sample of `topic` (in any partition unless given).
  template <class T, class F>
  size_t each(const std::string& topic, F&& fn, const std::string& partition = "") const {
    size_t n = 0;
    const auto parts = partitions_of(topic);
    log_.for_each_of({topic}, [&](const recording::LoggedSample& s) {
      const auto p = parts.find(s.stream);
      if (p == parts.end() || (!partition.empty() && p->second != partition)) return true;
      dds::Decoded<T> d;
      if (!d.decode(s.cdr, s.size)) return true;
      fn(*d, p->second);
      ++n;
      return true;
    });
    return n;
  }
  size_t count(const std::string& topic, const std::string& partition = "") const;

 private:
  std::map<int64_t, std::string> partitions_of(const std::string& topic) const;
  recording::LogReader log_;
};

}  // namespace qs::testkit
