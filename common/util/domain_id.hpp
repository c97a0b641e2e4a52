// The range of DDS domain ids a match may use: plain, so that configuration checks it
// without the DDS layer.
#pragma once

#include <cstdint>

namespace qs {

// Highest domain id the loopback configuration accepts (ports are 7400 + 250 * id + ...).
constexpr uint32_t kMaxDomainId = 230;

}  // namespace qs
