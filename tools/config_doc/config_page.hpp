// docs/config.md: the reference page of every configuration key, made from the schemas of
// the match, field, robot, calibration, rule and weights files. Reads no file.
#pragma once

#include <string>

namespace qs::config {

// The whole page, markdown.
std::string config_reference_page();

}  // namespace qs::config
