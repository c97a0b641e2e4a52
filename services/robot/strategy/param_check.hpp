// Checks of the option structs' values: a failed check throws std::invalid_argument whose
// message names the field, its value and the broken constraint, e.g.
// "BehaviourParams.walk_speed = 0: must be > 0".
#pragma once

#include <sstream>
#include <stdexcept>

namespace qs::strategy {

class ParamCheck {
 public:
  explicit ParamCheck(const char* owner) : owner_(owner) {}
  void operator()(bool ok, const char* field, double value, const char* constraint) const {
    if (ok) return;
    std::ostringstream m;
    m << owner_ << "." << field << " = " << value << ": " << constraint;
    throw std::invalid_argument(m.str());
  }

 private:
  const char* owner_;
};

}  // namespace qs::strategy
