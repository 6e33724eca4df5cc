// Where a process finds its DDS set-up: the domain id, the Fast DDS XML profiles
// file and the participant profile in it, and (DDS Security) the security
// directory and the identity in it. Parsed from the `dds:` section of a
// service YAML, or defaulted for tools and tests, then overridable from the
// command line (--domain-id) or the environment (MAPUNC_DOMAIN_ID).
#pragma once

#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/config_reader.hpp"
#include "dds/topic_naming.hpp"

namespace mapunc::dds {

struct DdsOptions {
  int domain_id = 0;  // 0..232 (RTPS port mapping limit)
  std::string profiles_file;
  std::string participant_profile;
  // DDS Security: a directory made by `mapunc security init` ("" = off). It
  // needs a secure participant profile (configs/dds/localhost-secure.xml,
  // deploy/dds/secure.xml), and a secure profile needs it.
  std::string security_dir{};
  // The identity (sub-directory of security_dir) this process presents; the
  // program sets it (services: their own name), "" = the read-only observer.
  std::string security_identity{};
  // Topic and type names on the wire: native ("mapunc/map") or as ROS 2 names
  // them ("rt/mapunc/map", "mapunc::msg::dds_::ProbVectorMap_"); see
  // dds/topic_naming.hpp. Every participant of one pipeline uses the same.
  TopicNaming naming = TopicNaming::kNative;
};

constexpr int kMaxDomainId = 232;
constexpr const char* kDomainIdEnv = "MAPUNC_DOMAIN_ID";

/// The set-up of a program that reads no service YAML (tools, tests): the
/// loopback profiles (configs/dds/localhost.xml, found as ResolveProfilesFile
/// says; participant profile mapunc_localhost), domain 0, native naming, no
/// security. Command-line flags then override it (ApplyDdsArgs).
DdsOptions LocalDdsOptions();

/// Reads the `dds:` section of a service YAML (pass the child reader):
///   domain_id: 0..232, profiles_file: path, participant_profile: name,
///   security_dir: path or "" (DDS Security off), naming: native | ros2.
/// Throws ConfigError naming file and key path.
DdsOptions ParseDdsOptions(ConfigReader cfg);

/// A --domain-id value (>= 0) wins; with -1 the MAPUNC_DOMAIN_ID environment
/// variable is used when set. Throws std::invalid_argument on a bad value.
void ApplyDomainOverride(DdsOptions& options, int domain_id_or_minus1);

/// Applies the flags every DDS tool accepts: --domain-id N, --dds-profiles FILE,
/// --dds-participant-profile NAME, --security DIR, --security-identity NAME,
/// --dds-naming native|ros2 (then
/// MAPUNC_DOMAIN_ID when --domain-id is absent).
/// The Args must have been built with these value flags (see kDdsValueFlags).
void ApplyDdsArgs(DdsOptions& options, const Args& args);
inline const char* const kDdsFlagsHelp =
    "  --domain-id N                  DDS domain id (default 0, or $MAPUNC_DOMAIN_ID)\n"
    "  --dds-profiles FILE            Fast DDS XML profiles (default configs/dds/localhost.xml)\n"
    "  --dds-participant-profile NAME participant profile in that file (default "
    "mapunc_localhost)\n"
    "  --security DIR                 DDS Security: identities from `mapunc security init`;\n"
    "                                 needs a secure profile (configs/dds/localhost-secure.xml)\n"
    "  --security-identity NAME       identity in DIR (default: the program's own; tools: "
    "observer)\n"
    "  --dds-naming native|ros2       topic/type names: native (mapunc/map) or as ROS 2 names\n"
    "                                 them (rt/mapunc/map, mapunc::msg::dds_::ProbVectorMap_)\n";
/// Value flags ApplyDdsArgs reads; append them to a command's own flags.
inline const std::vector<std::string> kDdsValueFlags = {
    "domain-id", "dds-profiles",      "dds-participant-profile",
    "security",  "security-identity", "dds-naming"};

/// Finds a profiles file: the path itself when it exists (absolute, or relative
/// to the working directory), else relative to the repository root seen from
/// the running executable (<exe dir>/../..), as build/bin/<exe> sits there.
/// Returns the path unchanged when nothing matches (the caller reports it).
std::string ResolveProfilesFile(const std::string& path);

}  // namespace mapunc::dds
