// Merges a user's Cyclone DDS configuration into the project's, element by element, so
// that a user's file adds to or overrides the project's settings instead of replacing them
// whole (a file that names only a tracing level keeps the interface, the peers and the
// message sizes).
//
// Reads:  two XML texts, each <CycloneDDS><Domain ...>...</Domain></CycloneDDS>.
// Writes: the merged XML and a one-line account of what was replaced, added and kept.
// Rule:   sections (General, Discovery, Internal, ...) merge child by child; an element
//         without child elements (a value), or whose children carry attributes or repeat
//         (a list: Interfaces, Peers, Partitioning), is the user's whole when the user
//         gives it. Costs one parse of each text (tinyxml2), microseconds.
#pragma once

#include <string>

namespace qs::dds {

struct ConfigMerge {
  std::string xml;      // the merged configuration (empty on error)
  std::string account;  // "replaced General/Interfaces; added Tracing/Verbosity; kept ..."
  std::string error;    // non-empty: why the user's text is no configuration
};

ConfigMerge merge_config_xml(const std::string& project_xml, const std::string& user_xml);

}  // namespace qs::dds
