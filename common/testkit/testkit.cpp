#include "common/testkit/testkit.hpp"

#include <thread>

namespace qs::testkit {

using namespace std::chrono_literals;

std::string program(const std::string& name) { return test_support::bin(name); }

bool wait_for_output(const ChildProcess& child, const std::string& text,
                     std::chrono::milliseconds timeout) {
  return eventually([&] { return child.output().find(text) != std::string::npos; }, timeout, 20ms);
}

Match::Match(const MatchOptions& o)
    : recording_(!o.record       ? ""
                 : o.log.empty() ? dir_.file("match.db")
                                 : o.log),
      summary_(dir_.file("summary.json")) {
  std::vector<std::string> argv = {program("quadsoccer-launch"),
                                   "--config",
                                   o.config,
                                   "--domain",
                                   std::to_string(test_domain()),
                                   "--duration",
                                   std::to_string(o.duration),
                                   "--seed",
                                   std::to_string(o.seed),
                                   "--weights-dir",
                                   "",
                                   "--summary",
                                   summary_};
  if (o.record) argv.insert(argv.end(), {"--log", recording_});
  if (!o.record) argv.push_back("--no-log");
  for (const std::string& e : o.external) argv.insert(argv.end(), {"--external", e});
  argv.insert(argv.end(), o.args.begin(), o.args.end());
  launcher_ = std::make_unique<ChildProcess>("match", argv);
}

bool Match::wait_ready(std::chrono::milliseconds timeout) {
  return wait_for_output(*launcher_, "every process ready", timeout);
}

int Match::wait(std::chrono::milliseconds timeout) { return launcher_->wait(timeout); }

nlohmann::json Match::summary() const {
  const std::string text = test_support::read_file(summary_);
  return text.empty() ? nlohmann::json() : nlohmann::json::parse(text, nullptr, false);
}

Bus::Bus(uint32_t domain, const std::string& name)
    : participant_(dds::DomainConfig{domain, "", "", std::chrono::milliseconds(1000)}, name) {}

std::map<int64_t, std::string> Recording::partitions_of(const std::string& topic) const {
  std::map<int64_t, std::string> out;
  for (const auto& s : log_.streams())
    if (s.topic == topic) out[s.id] = s.partition;
  return out;
}

size_t Recording::count(const std::string& topic, const std::string& partition) const {
  size_t n = 0;
  const auto parts = partitions_of(topic);
  log_.for_each_of({topic}, [&](const recording::LoggedSample& s) {
    const auto p = parts.find(s.stream);
    n += p != parts.end() && (partition.empty() || p->second == partition);
    return true;
  });
  return n;
}

}  // namespace qs::testkit
