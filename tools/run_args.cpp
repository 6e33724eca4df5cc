#include "tools/run_args.hpp"

#include <unistd.h>

#include <ctime>
#include <filesystem>

#include "common/repo_files.hpp"
#include "dds/dds_options.hpp"
#include "run/child_process.hpp"

namespace mapunc::tools {

namespace fs = std::filesystem;

std::string UtcStamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y%m%d-%H%M%S", &tm);
  return buf;
}

const std::vector<std::string>& RunBasicFlags() {
  static const std::vector<std::string> f = {"drive",   "version",           "out",
                                             "rate",    "domain-id",         "config-dir",
                                             "bin-dir", "startup-timeout-s", "stop-timeout-s"};
  return f;
}

run::RunOptions ParseRunBasics(const Args& args, const std::string& default_out) {
  run::RunOptions o;
  // Subcommands run this very executable (the same build even if the file is
  // replaced while the run goes on).
  o.self = "/proc/self/exe";
  o.drive = fs::absolute(args.Required("drive")).lexically_normal().string();
  o.version = args.Get("version");
  o.out = fs::absolute(args.Get("out", default_out)).lexically_normal().string();
  o.bin_dir = args.Get("bin-dir", ExecutableDir());
  std::string repo = fs::weakly_canonical(fs::path(ExecutableDir()) / ".." / "..").string();
  std::string config_default = repo + "/configs";
  if (!fs::exists(config_default + "/mapper.yaml") && fs::exists("configs/mapper.yaml"))
    config_default = fs::absolute("configs").string();
  o.config_dir = args.Get("config-dir", config_default);
  o.rate = args.Double("rate", 1.0);
  if (!(o.rate >= 0.0)) throw ArgError("--rate must be >= 0");
  o.domain_id =
      args.Has("domain-id") ? args.Int("domain-id", 0) : 150 + static_cast<int>(::getpid() % 80);
  if (o.domain_id < 0 || o.domain_id > dds::kMaxDomainId)
    throw ArgError("--domain-id must be in 0.." + std::to_string(dds::kMaxDomainId));
  o.startup_timeout_s = args.Double("startup-timeout-s", 60.0);
  o.stop_timeout_s = args.Double("stop-timeout-s", 10.0);
  return o;
}

}  // namespace mapunc::tools
