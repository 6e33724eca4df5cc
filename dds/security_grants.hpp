// Who may publish and subscribe what under DDS Security: one least-privilege
// grant per mapunc identity, derived from the topic registry (never a copied
// topic name), and the X.509 subject each identity's certificate carries.
#pragma once

#include <string>
#include <vector>

namespace mapunc::dds {

/// The identities `mapunc security init` creates by default.
inline const std::vector<std::string> kSecurityIdentities = {"bridge", "mapper", "predictor",
                                                             "observer"};
/// The identity a process uses when its program names none: read-only.
inline const char* const kObserverIdentity = "observer";

struct SecurityGrant {
  std::string identity;                // "mapper", ...
  std::vector<std::string> publish;    // topic names, registry order
  std::vector<std::string> subscribe;  // topic names, registry order
};

/// The grant of a known identity:
///   bridge    publishes the camera images, the camera rig, ego state, tracks and
///             health; subscribes to the lockstep answers (map, predictions);
///   mapper    subscribes to the camera images, rig and ego state; publishes the map
///             and health;
///   predictor subscribes to the map, tracks and ego state; publishes the
///             predictions and health;
///   observer  subscribes to every registered topic; publishes nothing.
/// Throws std::invalid_argument naming the identity when it is not one of these.
SecurityGrant GrantFor(const std::string& identity);

/// "CN=mapunc-<identity>,O=mapunc": the certificate subject in RFC 2253 order
/// (most specific first), as Fast DDS compares it with the permissions document.
std::string SubjectName(const std::string& identity);
/// The same subject for `openssl req -subj` ("/O=mapunc/CN=mapunc-<identity>").
std::string OpensslSubject(const std::string& identity);

}  // namespace mapunc::dds
