// The DDS Security governance and permissions documents (OMG DDS Security 1.1,
// as Fast DDS 2.9's Access-Permissions plugin reads them), as plain XML text.
// Signing them is dds/security_pki.hpp's job.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dds/security_grants.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds {

/// The names a registry topic is secured under: its native name and its ROS 2
/// name ("rt/" + name), so one `mapunc security init` directory serves either
/// dds.naming. Granting both gives an identity no other data: the same topic,
/// under the name the naming option gives it.
std::vector<std::string> SecuredTopicNames(const std::string& registry_name);

/// Governance for every domain 0..232: unauthenticated participants refused,
/// join access control on, discovery and liveliness traffic encrypted, and one
/// topic rule per secured name of every registered topic with read and write access control, data
/// encrypted and submessages signed (MetadataProtection). Topics outside the
/// registry match no rule, so no secured participant can create them.
std::string GovernanceXml();

/// "SIGN" (submessages carry a MAC per reader), except "NONE" for the camera
/// images, whose payload encryption (authenticated) is what protects them:
/// signing each fragment of a raw frame costs more than the frame rate allows
/// (docs/deploy.md, "What security costs").
const char* MetadataProtection(const TopicInfo& topic);

/// Validity window of a permissions grant, in seconds since the epoch (UTC).
struct Validity {
  int64_t not_before_s = 0;
  int64_t not_after_s = 0;
};

/// The permissions document of one identity: its subject (SubjectName), the
/// validity, an allow rule with exactly the grant's topics (both their secured
/// names) on domains 0..232,
/// default DENY.
std::string PermissionsXml(const SecurityGrant& grant, const std::string& subject_name,
                           const Validity& validity);

/// "YYYY-MM-DDTHH:MM:SS" (UTC), the dateTime form the documents use.
std::string XmlDateTime(int64_t epoch_s);

}  // namespace mapunc::dds
