#include "dds/dds_options.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "common/repo_files.hpp"

namespace mapunc::dds {
namespace {

int ParseDomainId(const std::string& text, const std::string& origin) {
  size_t used = 0;
  int v = -1;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || v < 0 || v > kMaxDomainId)
    throw std::invalid_argument(origin + ": domain id '" + text + "' is not an integer in 0.." +
                                std::to_string(kMaxDomainId));
  return v;
}

}  // namespace

DdsOptions LocalDdsOptions() {
  DdsOptions o;
  o.profiles_file = "configs/dds/localhost.xml";
  o.participant_profile = "mapunc_localhost";
  return o;
}

DdsOptions ParseDdsOptions(ConfigReader cfg) {
  DdsOptions o;
  o.domain_id = cfg.Int("domain_id", 0, kMaxDomainId);
  o.profiles_file = cfg.String("profiles_file");
  if (o.profiles_file.empty()) throw cfg.Error("profiles_file", "must not be empty");
  o.participant_profile = cfg.String("participant_profile");
  if (o.participant_profile.empty()) throw cfg.Error("participant_profile", "must not be empty");
  o.security_dir = cfg.String("security_dir");  // "" = DDS Security off
  o.naming = ParseTopicNaming(cfg.Enum("naming", {"native", "ros2"}), cfg.origin());
  return o;
}

void ApplyDomainOverride(DdsOptions& options, int domain_id_or_minus1) {
  if (domain_id_or_minus1 >= 0) {
    options.domain_id = ParseDomainId(std::to_string(domain_id_or_minus1), "--domain-id");
    return;
  }
  if (const char* env = std::getenv(kDomainIdEnv); env != nullptr && *env != '\0')
    options.domain_id = ParseDomainId(env, kDomainIdEnv);
}

void ApplyDdsArgs(DdsOptions& options, const Args& args) {
  int flag = -1;
  if (args.Has("domain-id")) flag = ParseDomainId(args.Get("domain-id"), "--domain-id");
  ApplyDomainOverride(options, flag);
  if (args.Has("dds-profiles")) options.profiles_file = args.Get("dds-profiles");
  if (args.Has("dds-participant-profile"))
    options.participant_profile = args.Get("dds-participant-profile");
  if (args.Has("security")) {
    options.security_dir = args.Get("security");
    if (options.security_dir.empty()) throw std::invalid_argument("--security needs a directory");
  }
  if (args.Has("security-identity")) options.security_identity = args.Get("security-identity");
  if (args.Has("dds-naming"))
    options.naming = ParseTopicNaming(args.Get("dds-naming"), "--dds-naming");
}

std::string ResolveProfilesFile(const std::string& path) { return ResolveRepoFile(path); }

}  // namespace mapunc::dds
