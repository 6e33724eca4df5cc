// The start-up every long-running service shares: flags (--config plus the DDS
// overrides), --help, typed configuration, shutdown handlers, the node, and the
// systemd notifications around its loop. A service's main() then only names
// its usage text, its config loader and its node:
//
//   return dds::RunService<MapperNode>(argc, argv, "mapunc-mapper", kUsage,
//                                      LoadMapperServiceConfig);
#pragma once

#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "common/args.hpp"
#include "common/sd_notify.hpp"
#include "dds/dds_options.hpp"
#include "dds/shutdown.hpp"

namespace mapunc::dds {

/// `Config` has a `dds` member (DdsOptions); `Node` is constructed from the
/// config and has Run(). Exit codes: 0 clean stop, 2 usage error, 1 start-up or run error.
template <class Node, class Config>
int RunService(int argc, char** argv, const char* name, const char* usage,
               Config (*load_config)(const std::string& path)) {
  try {
    std::vector<std::string> flags = {"config"};
    flags.insert(flags.end(), kDdsValueFlags.begin(), kDdsValueFlags.end());
    const Args args(argc, argv, flags, {});
    if (args.Help()) {
      std::printf("%s", usage);
      return 0;
    }
    Config config = load_config(args.Required("config"));
    ApplyDdsArgs(config.dds, args);
    InstallShutdownHandlers();
    Node node(config);
    sd::NotifyReady();  // DDS entities exist (systemd Type=notify)
    node.Run();
    sd::NotifyStopping();
    return 0;
  } catch (const std::exception& e) {
    return ReportFailure(name, e);
  }
}

}  // namespace mapunc::dds
