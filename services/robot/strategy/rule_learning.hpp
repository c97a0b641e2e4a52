// Rule selection and the learning of rule weights (the paper's "bucket brigade").
//
// Selection policy (RuleSet::selection): among the rules whose condition holds
// ("triggered"), the one with the highest weight is selected; equal weights go to the rule
// earlier in the file. Or (kProportional) a triggered rule is drawn with probability in
// proportion to its weight, from a seeded stream, whenever the triggered set differs from
// the last cycle's; an unchanged set keeps its rule. With no rule triggered, none is
// selected (the caller plays RuleSet::default_role).
// Learning, per 200 ms cycle: every rule that did not fire decays, P <- (1 - epsilon) P;
// "fired" is read as FireReading (default: selected this cycle). A ball touch adds C to
// the selected rule; a goal adds B to the rule that was selected at the robot's last touch
// before it (the touch that scored), or to the selected rule if there was none.
//
// Reads:    the triggered flags of each cycle, touch and goal events.
// Provides: the weights, the selected rule.
// Weights file (one per robot, e.g. logs/weights/red_2.yaml):
//   robot: red/2                       # whose weights
//   rule_file: deploy/rules/red.yaml   # what they belong to
//   matches: 3                         # matches learned so far
//   weights: {kick_to_goal: 512.25, ...}   # by rule name, > 0
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "common/config/match_config.hpp"
#include "services/robot/strategy/geometry.hpp"
#include "services/robot/strategy/rule_set.hpp"

namespace qs::strategy {

struct LearningParams {
  double C = 120;          // weight added to the selected rule on a ball touch
  double B = 3000;         // weight added on a goal
  double epsilon = 0.003;  // decay per cycle of the rules that did not fire
  double initial_weight = 500;
  FireReading fire = FireReading::kSelected;
  SelectionPolicy selection = SelectionPolicy::kHighest;
  uint64_t seed = 1;  // the draws of SelectionPolicy::kProportional

  // C, B, epsilon from the match; the initial weight, the fire reading and the selection from
  // the rules (the seed is the caller's).
  static LearningParams from(const config::LearningConfig& match, const RuleSet& rules);
  // Throws std::invalid_argument naming the field, its value and the broken constraint.
  void validate() const;
};

// The selection policy above; -1 when nothing is triggered. Sizes must agree.
int select_rule(std::span<const double> weights, const std::vector<bool>& triggered);
// SelectionPolicy::kProportional: rule i of the triggered ones with probability w_i / sum w,
// u uniform in [0, 1); -1 when nothing is triggered. Sizes must agree.
int draw_rule(std::span<const double> weights, const std::vector<bool>& triggered, double u);

class RuleLearner {
 public:
  RuleLearner(size_t rule_count, const LearningParams& params);

  // One cycle: select, then decay every rule that did not fire. Returns the selection.
  int cycle(const std::vector<bool>& triggered);
  // The robot touched the ball: + C to the selected rule, which becomes the credited one.
  void on_touch();
  // The robot scored: + B to the credited rule (the selected one if no touch came first).
  void on_goal();

  int selected() const { return selected_; }  // -1: none this cycle
  int credited() const { return credited_; }  // rule selected at the last touch, -1: none
  const std::vector<double>& weights() const { return weights_; }
  // Replaces the weights (loaded from a file); the size must equal the rule count.
  void set_weights(std::vector<double> weights);
  const LearningParams& params() const { return params_; }

 private:
  LearningParams params_;
  std::vector<double> weights_;
  int selected_ = -1;
  int credited_ = -1;
  Rng rng_;
  std::vector<bool> last_triggered_;
};

struct LearnedWeights {
  std::vector<double> weights;  // by rule index
  int matches = 0;              // matches learned before
  std::string robot;            // who learned them, as the file says
  std::string rule_file;        // the rule file they were learned with, as the file says
};

// The keys of a weights file for the rules of `rules` (load, docs/config.md); it refers to
// `rules`, which must outlive it.
config::Schema<LearnedWeights> weights_schema(const RuleSet& rules);

// Writes the weights file atomically (temporary file, then rename), creating its folder.
// Throws std::runtime_error if it cannot be written.
void save_weights(const std::string& path, const RuleSet& rules, std::span<const double> weights,
                  const std::string& robot, int matches);
// Reads a weights file for these rules: a rule missing from the file keeps the initial
// weight (a rule added since); a name the rules do not have, a weight <= 0 or not finite,
// an unknown key is a config::ConfigError naming file, line and key.
LearnedWeights load_weights(const std::string& path, const RuleSet& rules);

}  // namespace qs::strategy
