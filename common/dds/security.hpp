// DDS Security for one process: the files `./quadsoccer secure init DIR` makes for each
// participant and the Cyclone <Security> element that loads them (the authentication,
// access-control and cryptographic plugins of Debian's Cyclone DDS, by full path).
//
// Reads: security_files() and check_security_dir() only test that files exist and can be
// read; Cyclone reads them when the domain is created. Writes nothing. Costs a few stat
// calls; the plugins' own cost (the handshake, signing or encrypting every message) is in
// docs/security.md.
#pragma once

#include <stdexcept>
#include <string>

namespace qs::dds {

// Bad security input (a missing or unreadable folder or identity): the process exits 2.
class SecurityConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// The --secure flag's help, the same in every process.
inline constexpr const char* kSecureFlagHelp =
    "DDS Security with this process's identity in DIR (made by ./quadsoccer secure init)";

// The files one participant loads, as paths.
struct SecurityFiles {
  std::string identity_ca;     // DIR/ca/identity_ca.pem
  std::string permissions_ca;  // DIR/ca/permissions_ca.pem
  std::string governance;      // DIR/governance.p7s
  std::string certificate;     // DIR/NAME/cert.pem
  std::string private_key;     // DIR/NAME/key.pem
  std::string permissions;     // DIR/NAME/permissions.p7s
};

// "robot/red/2" -> "robot_red_2": the identity folder (and certificate common name) of
// the participant named `participant_name`.
std::string identity_folder(const std::string& participant_name);

// Throws SecurityConfigError unless `dir` is a folder holding the CAs and governance.
void check_security_dir(const std::string& dir);

// The files of participant `participant_name` in `dir`; throws SecurityConfigError naming
// the first one missing or unreadable.
SecurityFiles security_files(const std::string& dir, const std::string& participant_name);

// The <Security> element that loads `files`.
std::string security_config_xml(const SecurityFiles& files);

// A configuration document holding that element (and topic discovery endpoints off, which
// Cyclone 0.10.2 cannot combine with security): Cyclone reads it after, and merged with, the
// configuration it follows in one configuration string.
std::string security_config_document(const SecurityFiles& files);

}  // namespace qs::dds
