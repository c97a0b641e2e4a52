#include "services/robot/strategy/rule_learning.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "common/config/yaml_config.hpp"
#include "common/util/check.hpp"
#include "services/robot/strategy/param_check.hpp"

namespace qs::strategy {

LearningParams LearningParams::from(const config::LearningConfig& match, const RuleSet& rules) {
  LearningParams p;
  p.C = match.C;
  p.B = match.B;
  p.epsilon = match.epsilon;
  p.initial_weight = rules.initial_weight;
  p.fire = rules.fire;
  p.selection = rules.selection;
  return p;
}

void LearningParams::validate() const {
  const ParamCheck require("LearningParams");
  require(std::isfinite(C) && C >= 0, "C", C, "must be a finite number >= 0");
  require(std::isfinite(B) && B >= 0, "B", B, "must be a finite number >= 0");
  require(epsilon >= 0 && epsilon < 1, "epsilon", epsilon, "must lie in [0, 1)");
  require(std::isfinite(initial_weight) && initial_weight > 0, "initial_weight", initial_weight,
          "must be > 0");
}

int select_rule(std::span<const double> weights, const std::vector<bool>& triggered) {
  QS_CHECK(weights.size() == triggered.size());
  int best = -1;
  for (size_t i = 0; i < weights.size(); ++i)
    if (triggered[i] && (best < 0 || weights[i] > weights[best])) best = static_cast<int>(i);
  return best;
}

int draw_rule(std::span<const double> weights, const std::vector<bool>& triggered, double u) {
  QS_CHECK(weights.size() == triggered.size());
  double total = 0;
  int last = -1;
  for (size_t i = 0; i < weights.size(); ++i)
    if (triggered[i]) total += weights[i], last = static_cast<int>(i);
  if (last < 0) return -1;
  double left = u * total;
  for (size_t i = 0; i < weights.size(); ++i) {
    if (!triggered[i]) continue;
    if (left < weights[i]) return static_cast<int>(i);
    left -= weights[i];
  }
  return last;  // u * total rounded up to the total
}

RuleLearner::RuleLearner(size_t rule_count, const LearningParams& params)
    : params_(params), weights_(rule_count, params.initial_weight), rng_(params.seed) {
  params_.validate();
}

int RuleLearner::cycle(const std::vector<bool>& triggered) {
  if (params_.selection == SelectionPolicy::kHighest) {
    selected_ = select_rule(weights_, triggered);
  } else if (selected_ < 0 || triggered != last_triggered_) {
    // a new situation: draw afresh; the same one keeps its rule (a draw every cycle would
    // switch the role, and with it the robot's target, five times a second)
    selected_ = draw_rule(weights_, triggered, rng_.uniform());
  }
  last_triggered_ = triggered;
  const double keep = 1.0 - params_.epsilon;
  for (size_t i = 0; i < weights_.size(); ++i) {
    const bool fired =
        params_.fire == FireReading::kSelected ? static_cast<int>(i) == selected_ : triggered[i];
    if (!fired) weights_[i] *= keep;
  }
  return selected_;
}

void RuleLearner::on_touch() {
  credited_ = selected_;
  if (selected_ >= 0) weights_[selected_] += params_.C;
}

void RuleLearner::on_goal() {
  const int rule = credited_ >= 0 ? credited_ : selected_;
  if (rule >= 0) weights_[rule] += params_.B;
}

void RuleLearner::set_weights(std::vector<double> weights) {
  QS_CHECK(weights.size() == weights_.size());
  weights_ = std::move(weights);
}

void save_weights(const std::string& path, const RuleSet& rules, std::span<const double> weights,
                  const std::string& robot, int matches) {
  QS_CHECK(weights.size() == rules.rules.size());
  const std::filesystem::path target(path);
  if (target.has_parent_path()) std::filesystem::create_directories(target.parent_path());
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary);
    if (!out) throw std::runtime_error(temporary + ": cannot be written");
    out.precision(17);  // round trip: the text reads back to the same double
    out << "# Learned rule weights (services/robot/strategy); read back at the next match.\n"
        << "robot: " << robot << "\n"
        << "rule_file: " << rules.file << "\n"
        << "matches: " << matches << "\n"
        << "weights:\n";
    for (size_t i = 0; i < weights.size(); ++i)
      out << "  " << rules.rules[i].name << ": " << weights[i] << "\n";
    if (!out) throw std::runtime_error(temporary + ": cannot be written");
  }
  std::filesystem::rename(temporary, target);
}

config::Schema<LearnedWeights> weights_schema(const RuleSet& rules) {
  using W = LearnedWeights;
  config::Schema<W> s("a weights file (written by the robots, read at the next match)");
  s.text("robot", &W::robot, "the robot that learned them, e.g. red/1")
      .text("rule_file", &W::rule_file, "the rule file they belong to")
      .integer("matches", &W::matches, "", 0, 1000000000, "matches learned before");
  s.custom(
      "weights", "map", "", [](const W& w) { return std::to_string(w.weights.size()) + " rules"; },
      "> 0 each", "rule name: weight; absent rules keep the rule file's initial_weight",
      [&rules](const config::MapReader& top, W& out) {
        if (!top.has("weights")) return;
        const config::MapReader w = top.map("weights");
        for (const auto& kv : top.node("weights")) {
          const std::string name = kv.first.as<std::string>();
          const int index = rules.find(name);
          if (index < 0) w.fail(name, "is not a rule of " + rules.file);
          const double v = w.number(name);
          if (!(v > 0)) w.fail(name, "must be a weight > 0");
          out.weights[static_cast<size_t>(index)] = v;
        }
      },
      [&rules](YAML::Emitter& out, const W& w) {
        out << YAML::BeginMap;
        for (size_t i = 0; i < w.weights.size(); ++i)
          out << YAML::Key << rules.rules[i].name << YAML::Value << w.weights[i];
        out << YAML::EndMap;
      });
  return s;
}

LearnedWeights load_weights(const std::string& path, const RuleSet& rules) {
  const config::MapReader top(config::load_file(path), path);
  LearnedWeights out;
  out.weights.assign(rules.rules.size(), rules.initial_weight);
  weights_schema(rules).load(top, out);
  return out;
}

}  // namespace qs::strategy
