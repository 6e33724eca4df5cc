#include "dds/dds_options.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <stdexcept>
#include <string>

namespace mapunc::dds {
namespace {

bool FileExists(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string ExecutableDir() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n <= 0) return "";
  std::string exe(buf, static_cast<size_t>(n));
  const size_t slash = exe.rfind('/');
  return slash == std::string::npos ? "" : exe.substr(0, slash);
}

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

namespace {
// One spelling per file, so that a file reached by two paths is loaded once.
std::string Canonical(const std::string& path) {
  char buf[PATH_MAX];
  return ::realpath(path.c_str(), buf) != nullptr ? std::string(buf) : path;
}
}  // namespace

std::string ResolveProfilesFile(const std::string& path) {
  if (path.empty()) return path;
  if (FileExists(path)) return Canonical(path);
  if (path.front() == '/') return path;
  const std::string exe_dir = ExecutableDir();
  if (!exe_dir.empty()) {
    const std::string from_exe = exe_dir + "/../../" + path;
    if (FileExists(from_exe)) return Canonical(from_exe);
  }
  return path;
}

}  // namespace mapunc::dds
