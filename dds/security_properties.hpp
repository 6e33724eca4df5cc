// The participant properties that turn on Fast DDS's builtin DDS Security
// plugins for one identity of a security directory (dds/security_pki.hpp):
// PKI-DH authentication, Access-Permissions access control, AES-GCM-GMAC
// cryptography, every file as a file:// URI.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace mapunc::dds {

using PropertyList = std::vector<std::pair<std::string, std::string>>;

/// The property that names the authentication plugin; a participant profile
/// that sets it is a secure profile.
inline const char* const kAuthPluginProperty = "dds.sec.auth.plugin";

/// Properties for `identity` in `dir` (made absolute). Throws SecurityError
/// naming the first missing or unreadable file, and what creates it.
PropertyList SecurityProperties(const std::string& dir, const std::string& identity);

}  // namespace mapunc::dds
