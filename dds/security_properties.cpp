#include "dds/security_properties.hpp"

#include <unistd.h>

#include <climits>
#include <cstdlib>

#include "dds/security_pki.hpp"

namespace mapunc::dds {
namespace {

std::string Absolute(const std::string& path) {
  char buf[PATH_MAX];
  if (::realpath(path.c_str(), buf) == nullptr)
    throw SecurityError("security directory '" + path +
                        "' does not exist (create one with `mapunc security init --out " + path +
                        "`)");
  return buf;
}

std::string FileUri(const std::string& path) {
  if (::access(path.c_str(), R_OK) != 0)
    throw SecurityError("DDS Security file '" + path +
                        "' is missing or unreadable (`mapunc security init` creates it)");
  return "file://" + path;  // Fast DDS 2.9 wants file://, then the absolute path
}

}  // namespace

PropertyList SecurityProperties(const std::string& dir, const std::string& identity) {
  const std::string d = Absolute(dir);
  const std::string id = d + "/" + identity;
  const std::string pki = "dds.sec.auth.builtin.PKI-DH.";
  const std::string ac = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {kAuthPluginProperty, "builtin.PKI-DH"},
      {pki + "identity_ca", FileUri(d + "/identity_ca.pem")},
      {pki + "identity_certificate", FileUri(id + "/cert.pem")},
      {pki + "private_key", FileUri(id + "/key.pem")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {ac + "permissions_ca", FileUri(d + "/permissions_ca.pem")},
      {ac + "governance", FileUri(d + "/governance.p7s")},
      {ac + "permissions", FileUri(id + "/permissions.p7s")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

}  // namespace mapunc::dds
