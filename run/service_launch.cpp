#include "run/service_launch.hpp"

#include <cstdio>
#include <stdexcept>

#include "common/time.hpp"
#include "dds/dds_options.hpp"
#include "dds/shutdown.hpp"
#include "dds/topic_registry.hpp"
#include "run/config_override.hpp"
#include "run/format_double.hpp"

namespace mapunc::run {

dds::DdsOptions RunParticipantOptions(const RunOptions& o) {
  dds::DdsOptions d = dds::LocalDdsOptions();
  d.domain_id = o.domain_id;
  d.profiles_file = dds::ResolveProfilesFile(
      o.security_dir.empty() ? "configs/dds/localhost.xml" : "configs/dds/localhost-secure.xml");
  d.participant_profile = "mapunc_localhost";
  d.security_dir = o.security_dir;
  d.security_identity = o.security_dir.empty() ? "" : "observer";
  d.naming = o.naming;
  return d;
}

std::vector<std::string> ServiceArgv(const RunOptions& o, const std::string& svc) {
  std::string config = o.config_dir + "/" + svc + ".yaml";
  if (svc == "bridge") config = WriteRunBridgeConfig(o);
  if (svc == "predictor" && o.lockstep) config = WriteLockstepPredictorConfig(o);
  std::vector<std::string> argv = {o.bin_dir + "/mapunc-" + svc,
                                   "--config",
                                   config,
                                   "--domain-id",
                                   std::to_string(o.domain_id),
                                   "--dds-naming",
                                   dds::TopicNamingName(o.naming)};
  if (!o.security_dir.empty())  // each service presents its own identity
    argv.insert(argv.end(), {"--security", o.security_dir, "--dds-profiles",
                             dds::ResolveProfilesFile("configs/dds/localhost-secure.xml")});
  return argv;
}

std::vector<std::string> BridgeReplayArgs(const RunOptions& o) {
  std::vector<std::string> args = {"--dataroot", o.drive,          "--version",
                                   o.version,    "--summary-json", o.out + "/bridge_summary.json"};
  if (o.lockstep) {
    args.push_back("--lockstep");
  } else {
    args.push_back("--rate");
    args.push_back(FormatDouble("%g", o.rate));
  }
  for (const auto& s : o.scenes) args.insert(args.end(), {"--scene", s});
  return args;
}

std::unique_ptr<ChildProcess> StartService(const RunOptions& o, const std::string& svc,
                                           const std::vector<std::string>& extra,
                                           const std::string& who) {
  std::vector<std::string> argv = ServiceArgv(o, svc);
  argv.insert(argv.end(), extra.begin(), extra.end());
  const std::string log = o.out + "/logs/" + svc + ".log";
  std::fprintf(stderr, "%s: starting mapunc-%s (log %s)\n", who.c_str(), svc.c_str(), log.c_str());
  return std::make_unique<ChildProcess>(svc, argv, log);
}

void WaitUntilMapperAndPredictorAreUp(const RunOptions& o, int64_t t0_mono_ns, TopicWatch& watch,
                                      const std::vector<ChildProcess*>& services) {
  const std::string logs = o.out + "/logs";
  const int64_t deadline = t0_mono_ns + static_cast<int64_t>(o.startup_timeout_s * 1e9);
  while (!(watch.Matched(dds::kMapTopic) > 0 && watch.Matched(dds::kPredictionsTopic) > 0)) {
    watch.Poll(std::chrono::milliseconds(50));
    if (dds::ShutdownRequested()) return;
    for (ChildProcess* c : services)
      if (!c->Running())
        throw std::runtime_error("mapunc-" + c->name() + " ended during start-up (" +
                                 c->status()->Describe() + "); see " + logs + "/" + c->name() +
                                 ".log");
    if (MonoNowNs() > deadline)
      throw std::runtime_error("mapper and predictor did not come up within " +
                               FormatDouble("%.0f", o.startup_timeout_s) + " s; see " + logs);
  }
  // Let their readers finish discovery of each other before images flow.
  for (int i = 0; i < 10 && !dds::ShutdownRequested(); ++i)
    watch.Poll(std::chrono::milliseconds(50));
}

}  // namespace mapunc::run
