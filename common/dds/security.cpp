#include "common/dds/security.hpp"

#include <unistd.h>

#include <algorithm>
#include <filesystem>

#ifndef QS_DDS_SECURITY_PLUGIN_DIR
#define QS_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace qs::dds {

namespace {

void require_readable(const std::string& path, const std::string& what) {
  if (access(path.c_str(), R_OK) != 0)
    throw SecurityConfigError("--secure: " + what + " " + path +
                              " is missing or unreadable (make it with ./quadsoccer secure init)");
}

// The plugin `name` by full path when the build found its folder, else by name.
std::string plugin(const char* name) {
  const std::string dir = QS_DDS_SECURITY_PLUGIN_DIR;
  if (dir.empty()) return name;
  return dir + "/lib" + name + ".so";
}

std::string library(const char* name, const char* init, const char* finalize) {
  return "<Library path=\"" + plugin(name) + "\" initFunction=\"" + init +
         "\" finalizeFunction=\"" + finalize + "\"/>";
}

std::string file_uri(const std::string& path) {
  return "file:" + std::filesystem::absolute(path).string();
}

}  // namespace

std::string identity_folder(const std::string& participant_name) {
  std::string f = participant_name;
  std::replace(f.begin(), f.end(), '/', '_');
  return f;
}

void check_security_dir(const std::string& dir) {
  if (dir.empty() || !std::filesystem::is_directory(dir))
    throw SecurityConfigError("--secure " + dir + ": no such folder (make it with " +
                              "./quadsoccer secure init " + (dir.empty() ? "DIR" : dir) + ")");
  require_readable(dir + "/ca/identity_ca.pem", "identity CA");
  require_readable(dir + "/ca/permissions_ca.pem", "permissions CA");
  require_readable(dir + "/governance.p7s", "governance");
}

SecurityFiles security_files(const std::string& dir, const std::string& participant_name) {
  check_security_dir(dir);
  const std::string id = dir + "/" + identity_folder(participant_name);
  if (!std::filesystem::is_directory(id))
    throw SecurityConfigError("--secure " + dir + ": no identity '" + participant_name + "' (" +
                              id + " is missing)");
  SecurityFiles f{dir + "/ca/identity_ca.pem",
                  dir + "/ca/permissions_ca.pem",
                  dir + "/governance.p7s",
                  id + "/cert.pem",
                  id + "/key.pem",
                  id + "/permissions.p7s"};
  require_readable(f.certificate, "certificate");
  require_readable(f.private_key, "private key");
  require_readable(f.permissions, "permissions");
  return f;
}

std::string security_config_xml(const SecurityFiles& f) {
  return "<Security><Authentication>" +
         library("dds_security_auth", "init_authentication", "finalize_authentication") +
         "<IdentityCertificate>" + file_uri(f.certificate) + "</IdentityCertificate>" +
         "<IdentityCA>" + file_uri(f.identity_ca) + "</IdentityCA>" + "<PrivateKey>" +
         file_uri(f.private_key) + "</PrivateKey>" + "</Authentication><AccessControl>" +
         library("dds_security_ac", "init_access_control", "finalize_access_control") +
         "<PermissionsCA>" + file_uri(f.permissions_ca) + "</PermissionsCA>" + "<Governance>" +
         file_uri(f.governance) + "</Governance>" + "<Permissions>" + file_uri(f.permissions) +
         "</Permissions>" + "</AccessControl><Cryptographic>" +
         library("dds_security_crypto", "init_crypto", "finalize_crypto") +
         "</Cryptographic></Security>";
}

std::string security_config_document(const SecurityFiles& files) {
  // Cyclone 0.10.2 aborts creating a topic of a secure participant when topic discovery
  // endpoints are on (there is no secure DCPSTopic writer); nothing here needs them
  return "<CycloneDDS><Domain id=\"any\">" + security_config_xml(files) +
         "<Discovery><EnableTopicDiscoveryEndpoints>false</EnableTopicDiscoveryEndpoints>"
         "</Discovery></Domain></CycloneDDS>";
}

}  // namespace qs::dds
