// Security directories for tests: made by the real `mapunc security init`,
// secured DdsOptions and flags for an identity, and a forged variant whose
// permissions CA is a rogue one.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "common/time.hpp"
#include "dds/dds_options.hpp"
#include "dds/security_documents.hpp"
#include "dds/security_grants.hpp"
#include "dds/security_pki.hpp"
#include "dds/topic_registry.hpp"

namespace mapunc::dds::testing {

namespace fs = std::filesystem;

inline const std::string kMapunc = std::string(MAPUNC_BIN_DIR) + "/mapunc";
inline const std::string kForger = std::string(MAPUNC_BIN_DIR) + "/security_forger";
// For a control run that must be delivered: the forger first waits for a
// reader to match (the secured handshake can take seconds on a loaded machine).
inline const std::vector<std::string> kWaitForReader = {"--wait-match-s", "30"};
inline const std::string kSecureProfiles =
    std::string(MAPUNC_SOURCE_DIR) + "/configs/dds/localhost-secure.xml";

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A fresh security directory from the real command; "" and a failure on error.
inline std::string InitSecurity(const std::string& name, const std::string& extra = "") {
  const std::string dir =
      ::testing::TempDir() + "/mapunc_sec_" + name + "_" + std::to_string(::getpid());
  fs::remove_all(dir);
  const std::string log = dir + ".log";
  const int rc = std::system(
      (kMapunc + " security init --out " + dir + " " + extra + " > " + log + " 2>&1").c_str());
  EXPECT_EQ(rc, 0) << ReadFile(log);
  return rc == 0 ? dir : "";
}

inline DdsOptions Secure(int domain, const std::string& dir, const std::string& identity) {
  DdsOptions o = LocalDdsOptions();
  o.domain_id = domain;
  o.profiles_file = kSecureProfiles;
  o.security_dir = dir;
  o.security_identity = identity;
  return o;
}

inline std::vector<std::string> SecureFlags(const std::string& dir,
                                            const std::string& identity = "") {
  std::vector<std::string> f = {"--dds-profiles", kSecureProfiles, "--security", dir};
  if (!identity.empty()) f.insert(f.end(), {"--security-identity", identity});
  return f;
}

inline std::vector<std::string> With(std::vector<std::string> a,
                                     const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A copy of `dir` whose permissions CA is a rogue one: the rogue CA signs the
// governance and a permissions document granting `identity` mapunc/map.
inline std::string ForgePermissions(const std::string& dir, const std::string& identity) {
  const std::string rogue = dir + "_rogue";
  fs::remove_all(rogue);
  fs::copy(dir, rogue, fs::copy_options::recursive);
  MakeCa(rogue + "/private/permissions_ca.key", rogue + "/permissions_ca.pem",
         "/O=mapunc/CN=mapunc test permissions CA", 30);
  SignDocument(rogue + "/permissions_ca.pem", rogue + "/private/permissions_ca.key",
               rogue + "/governance.xml", rogue + "/governance.p7s");
  SecurityGrant grant = GrantFor(identity);
  grant.publish.push_back(kMapTopic);
  const int64_t now = WallNowNs() / 1'000'000'000;
  WriteTextFile(rogue + "/" + identity + "/permissions.xml",
                PermissionsXml(grant, SubjectName(identity), {now, now + 86400}));
  SignDocument(rogue + "/permissions_ca.pem", rogue + "/private/permissions_ca.key",
               rogue + "/" + identity + "/permissions.xml",
               rogue + "/" + identity + "/permissions.p7s");
  return rogue;
}

}  // namespace mapunc::dds::testing
